#pragma once
/// @file inp.hpp
/// Abaqus input (.inp) output: nodes, C3D8 elements with an element set per volume, an
/// element-based surface per CAD surface, a node set per curve and per vertex (CalculiX reads it
/// too), optionally a node set per surface.

#include "hexembed/mesh/hex_mesh.hpp"

#include <filesystem>
#include <string_view>

namespace hexembed {

/// The 8-node hexahedron of the deck (Abaqus and CalculiX both have these three).
enum class InpElement {
  C3D8,   ///< full integration (locks in bending when a few elements span the thickness)
  C3D8I,  ///< incompatible modes: full integration plus bubble modes, accurate in bending
  C3D8R,  ///< reduced integration (one point; needs hourglass control and finer meshes)
};

/// "C3D8", "C3D8I", "C3D8R".
std::string_view inp_element_name(InpElement element);

/// The element type of a name above (upper or lower case). Throws InvalidInput naming it and the known ones.
InpElement parse_inp_element(std::string_view name);

/// Options of `write_inp`.
struct InpOptions {
  InpElement element = InpElement::C3D8;  ///< the TYPE of every *ELEMENT block
  /// Also a node set per surface (every node of its quads), named as the surface (Abaqus and CalculiX
  /// keep node sets and surfaces apart), or "<name>_nodes" where that is a curve's or vertex's node set:
  /// what *BOUNDARY and *CLOAD take (they take no element surface).
  bool surface_node_sets = false;
};

/// Writes `mesh` atomically as an Abaqus .inp deck: *NODE (1-based ids), *ELEMENT TYPE=<element>
/// per volume with ELSET=<volume name>, *SURFACE TYPE=ELEMENT NAME=<surface name> with (element,
/// Sn) lines on the surface's inner-volume side, *NSET per curve and per vertex (and per surface
/// with `surface_node_sets`). Names as in ownership_sets.hpp. Deterministic bytes. Throws IOError
/// when it cannot be written.
void write_inp(const HexMesh& mesh, const std::filesystem::path& path, const InpOptions& options = {});

/// Abaqus' C3D8 face identifier number (1-6 for S1-S6) of face `f` of `kHexFaces`.
int abaqus_face_of_face(int f);

}  // namespace hexembed
