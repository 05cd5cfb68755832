#pragma once
/// @file exodus.hpp
/// Exodus II output through libexodusii (the format of Sierra, Cubit, MOOSE, ParaView): one element
/// block (HEX8) per volume, one side set per surface, one node set per curve and per vertex, named
/// after the CAD entities (ownership_sets.hpp).

#include "hexembed/mesh/hex_mesh.hpp"

#include <filesystem>

namespace hexembed {

/// Writes `mesh` atomically (a temporary file in the target folder, renamed when complete) as an
/// Exodus II file with double-precision coordinates. Ids: block = volume + 1, side set = surface + 1
/// (its (element, side) pairs on the surface's inner volume side, Exodus side numbers 1-6), node
/// set = curve + 1 for curves and number of curves + vertex + 1 for vertices. Element numbers run
/// block by block. Throws IOError when the file cannot be written (with libexodus' error text).
void write_exodus(const HexMesh& mesh, const std::filesystem::path& path);

/// Exodus' (and Cubit's) side number, 1-6, of face `f` of `kHexFaces` (hex_mesh.hpp).
int exodus_side_of_face(int f);

}  // namespace hexembed
