#pragma once
/// @file inverted_regions.hpp
/// Where a mesh's inverted hexes are: grouped into regions of hexes that share a node, each named
/// by its volume and the B-Rep entity it sits at, so that a failed completion can be reported
/// entity by entity (the CLI's "meshing failed" lines and the JSON report's `inverted_regions`).

#include "hexembed/mesh/hex_mesh.hpp"

#include <vector>

namespace hexembed {

/// One region of inverted hexes (hexes with a scaled Jacobian <= 0, connected through shared nodes),
/// or of hexes below a quality threshold (`low_quality_regions`).
struct InvertedRegion {
  Index volume = kNone;        ///< the volume of most of its hexes (the smallest id on a tie)
  std::int64_t hexes = 0;      ///< how many (inverted or low-quality) hexes it has
  double worst = 0.0;          ///< its smallest scaled Jacobian
  Index worst_hex = kNone;     ///< the hex with that value (the smallest id on a tie)
  Vec3 centre = Vec3::Zero();  ///< mean of its hexes' centres (model units)
  /// The B-Rep entity it sits at: among the owners of its hexes' nodes, those of the lowest
  /// dimension (vertex, then curve, then surface), the most frequent (the smallest id on a tie);
  /// the volume itself when all its nodes are interior.
  EntityRef at;
};

/// The regions of inverted hexes of `mesh`, given each hex's scaled Jacobian (`scaled_jacobian`,
/// size num_hexes(), as MeshQuality::scaled_jacobian), largest first (then by smallest hex index):
/// deterministic. Empty when no hex is inverted. Throws std::invalid_argument when the size is wrong.
std::vector<InvertedRegion> inverted_regions(const HexMesh& mesh, const std::vector<double>& scaled_jacobian);

/// The same for the hexes with a scaled Jacobian below `below` (connected through shared nodes,
/// named and ordered as above): where a mesh stays below a quality target. Throws
/// std::invalid_argument when the size is wrong.
std::vector<InvertedRegion> low_quality_regions(const HexMesh& mesh, const std::vector<double>& scaled_jacobian,
                                                double below);

}  // namespace hexembed
