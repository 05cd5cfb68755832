#pragma once
/// @file ownership_sets.hpp
/// The groups solver formats attach boundary conditions to, derived from a mesh's ownership: per
/// volume its hexes (element blocks), per surface its (hex, side) pairs (side sets), per curve and
/// per vertex its nodes (node sets), with names from the CAD or made from the entity's id.

#include "hexembed/mesh/hex_mesh.hpp"

#include <array>
#include <string>
#include <vector>

namespace hexembed {

/// Ownership groups in a solver's terms. Elements are numbered block by block (volume order,
/// then hex order within a volume): `element_of_hex[h]` is hex h's 0-based element number.
struct OwnershipSets {
  std::vector<std::vector<Index>> block_hexes;  ///< per volume, its hexes in order
  std::vector<Index> element_of_hex;            ///< per hex, its element number (0-based)
  /// Per surface: (hex, local face index into kHexFaces) of each quad, on the side of the surface's
  /// inner volume (its outer volume when it has no inner one).
  std::vector<std::vector<std::array<Index, 2>>> surface_sides;
  std::vector<std::vector<Index>> curve_nodes;   ///< per curve: its nodes (lines' nodes), sorted
  std::vector<Index> vertex_node;                ///< per vertex: its node or kNone
  std::vector<std::string> volume_names, surface_names, curve_names, vertex_names;
};

/// Builds the groups. Names are the CAD names made safe for solver decks (letters, digits and
/// underscores, starting with a letter; duplicates get the id appended) or, without one,
/// "volume_<id+1>", "surface_<id+1>", "curve_<id+1>", "vertex_<id+1>". Throws std::logic_error for an
/// inconsistent mesh or a quad that is no face of a hex of its volume.
OwnershipSets ownership_sets(const HexMesh& mesh);

}  // namespace hexembed
