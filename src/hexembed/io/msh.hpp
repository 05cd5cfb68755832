#pragma once
/// @file msh.hpp
/// Gmsh MSH 4.1 with ownership: `$Entities` lists the B-Rep's points, curves, surfaces and volumes
/// with their bounding entities; `$Nodes` holds each node in the block of the entity that owns it;
/// `$Elements` holds hexes (type 5) per volume, quads (3) per surface, lines (1) per curve and one
/// point element (15) per vertex. Entity tags are B-Rep id + 1; node and element tags start at 1.

#include "hexembed/mesh/hex_mesh.hpp"

#include <filesystem>

namespace hexembed {

/// Options of `write_msh`.
struct MshOptions {
  bool binary = false;  ///< binary MSH 4.1 (little-endian, 8-byte sizes) instead of ASCII
};

/// Writes `mesh` atomically (temporary file in the target folder, then rename).
/// Throws IOError when the file cannot be written; std::logic_error for an inconsistent mesh.
void write_msh(const HexMesh& mesh, const std::filesystem::path& path, const MshOptions& options = {});

/// Reads an MSH 4.1 file (ASCII or binary) with `$Entities` into a HexMesh: elements other than
/// hexes, quads, lines and points are refused; node owners come from the node blocks, topology from
/// `$Entities` (tags renumbered densely in order of appearance; names from `$PhysicalNames` are not
/// needed). Throws IOError for a missing file, InvalidInput (naming the file and the line or
/// section) for anything truncated, garbled or not version 4.1.
HexMesh read_msh(const std::filesystem::path& path);

}  // namespace hexembed
