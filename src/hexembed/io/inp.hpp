#pragma once
/// @file inp.hpp
/// Abaqus input (.inp) output: nodes, C3D8 elements with an element set per volume, an
/// element-based surface per CAD surface, a node set per curve and per vertex (CalculiX reads it
/// too).

#include "hexembed/mesh/hex_mesh.hpp"

#include <filesystem>

namespace hexembed {

/// Writes `mesh` atomically as an Abaqus .inp deck: *NODE (1-based ids), *ELEMENT TYPE=C3D8 per
/// volume with ELSET=<volume name>, *SURFACE TYPE=ELEMENT NAME=<surface name> with (element, Sn)
/// lines on the surface's inner-volume side, *NSET per curve and per vertex. Names as in
/// ownership_sets.hpp. Deterministic bytes. Throws IOError when it cannot be written.
void write_inp(const HexMesh& mesh, const std::filesystem::path& path);

/// Abaqus' C3D8 face identifier number (1-6 for S1-S6) of face `f` of `kHexFaces`.
int abaqus_face_of_face(int f);

}  // namespace hexembed
