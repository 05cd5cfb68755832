#pragma once
/// @file vtu.hpp
/// VTK XML unstructured grid (.vtu) for ParaView: hexes, boundary quads, curve lines and vertex
/// points as cells, with cell arrays `owner_dim`, `owner_id` (the B-Rep entity, id as in the B-Rep)
/// and point arrays `owner_dim`, `owner_id`; extra per-hex arrays (quality) optional.

#include "hexembed/mesh/hex_mesh.hpp"

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace hexembed {

/// Options of `write_vtu`.
struct VtuOptions {
  /// Extra per-hex scalar arrays (name, one value per hex); the lower-dimensional cells get 0.
  std::vector<std::pair<std::string, std::vector<double>>> hex_arrays;
  bool include_boundary_cells = true;  ///< also write the quads, lines and vertex cells
};

/// Writes `mesh` atomically as ASCII VTU. Throws IOError when it cannot be written.
void write_vtu(const HexMesh& mesh, const std::filesystem::path& path, const VtuOptions& options = {});

}  // namespace hexembed
