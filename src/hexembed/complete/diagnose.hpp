#pragma once
/// @file diagnose.hpp
/// Why hexes stay below the quality target after completion (paper section 5): the regions of
/// such hexes (quality/inverted_regions.hpp), each with the entity at its worst corner and the
/// configuration there, in one sentence for the user and the JSON report.

#include "hexembed/brep/query.hpp"
#include "hexembed/mesh/hex_mesh.hpp"
#include "hexembed/quality/inverted_regions.hpp"

#include <string>
#include <vector>

namespace hexembed {

/// One region of hexes below the target and what limits it.
struct LowQualityRegion {
  InvertedRegion where;  ///< its hexes, worst value, centre, volume and entity
  /// The owner of the node at the worst corner of the region's worst hex (Dim::None when the
  /// hex's centre frame is its worst: the hex is twisted rather than sheared at a corner).
  EntityRef corner_at{Dim::None, kNone};
  Index hexes_at_node = 0;  ///< hexes sharing that node
  /// Degrees: at a curve the dihedral angle between its surfaces inside the volume there; at a
  /// vertex the sharpest such angle along its curves (NaN when not measured).
  double dihedral_deg = 0.0;
  /// Degrees, at a vertex: the smallest angle between two of its curves (NaN elsewhere).
  double curve_angle_deg = 0.0;
  std::string reason;  ///< the entity and the configuration, one sentence
};

/// The regions of hexes with a scaled Jacobian below `below` (`scaled_jacobian` per hex, as
/// MeshQuality::scaled_jacobian) and their reasons, largest first (as `low_quality_regions`).
/// `query` is on the B-Rep the mesh was made from (same ids). Deterministic. Throws
/// std::invalid_argument when the size of `scaled_jacobian` is wrong.
std::vector<LowQualityRegion> explain_low_quality(const BRepQuery& query, const HexMesh& mesh,
                                                  const std::vector<double>& scaled_jacobian, double below);

}  // namespace hexembed
