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

/// Writes `mesh` atomically as ASCII VTU (deterministic bytes). Cells in this order: hexes (VTK type
/// 12), then with `include_boundary_cells` the quads (9), lines (3) and one vertex cell (1) per
/// captured B-Rep vertex. Cell arrays `owner_dim` (3/2/1/0) and `owner_id` (B-Rep id, 0-based), then
/// each of `hex_arrays` (Float64; 0 on the other cells); point arrays `owner_dim`, `owner_id`
/// (-1 for a node without an owner). Throws IOError when it cannot be written; std::logic_error for
/// an inconsistent mesh or a hex array whose size is not the number of hexes.
void write_vtu(const HexMesh& mesh, const std::filesystem::path& path, const VtuOptions& options = {});

}  // namespace hexembed
