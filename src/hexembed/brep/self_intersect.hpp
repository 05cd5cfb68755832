#pragma once
/// @file self_intersect.hpp
/// Self-intersection check of a triangle set (a triangle-mesh model after welding, or the
/// tessellation of a CAD model over its shared point pool): which pairs of triangles cross each
/// other. The embedding (paper section 4) assumes surfaces meet only along their curves; a model
/// whose surfaces cross cannot be captured, and the importers refuse it with this check's figures.
///
/// Broad phase: a bounding-volume hierarchy over the triangles' boxes descended against itself;
/// narrow phase: a transversal crossing test in double per pair of overlapping boxes (below).

#include "hexembed/brep/brep.hpp"
#include "hexembed/core/progress.hpp"

#include <vector>

namespace hexembed {

/// Options of `find_self_intersections`.
struct SelfIntersectionOptions {
  /// A crossing counts when each triangle reaches more than this far (model units) to both sides of
  /// the other's plane and the two meet along more than this length. 0 = 1e-6 of the bounding-box
  /// diagonal of the triangles (above the rounding of float STL coordinates, far below any cell).
  double tolerance = 0.0;
  ProgressFn progress;
};

/// What `find_self_intersections` found. Pairs are counted once; `first_*` is the pair with the
/// smallest first triangle index, then the smallest second one (deterministic).
struct SelfIntersections {
  Index crossing_pairs = 0;  ///< pairs of triangles that cross
  Index first_a = kNone;     ///< the first pair: two indices into the triangle list, first_a < first_b
  Index first_b = kNone;
  Vec3 first_point = Vec3::Zero();  ///< a point on both triangles of the first pair (model units)
};

/// The pairs of `triangles` (indices into `points`) that cross transversally.
///
/// Two triangles cross when each has corners farther than the tolerance on both sides of the other's
/// plane and the two segments those planes cut from them overlap by more than the tolerance. So
/// triangles that only touch are never reported: neighbours of a closed mesh (a shared corner or
/// edge, however sharp the angle), a corner or an edge resting on another triangle, coplanar
/// contact (two solids of an assembly on either side of one imprinted face, which is one surface
/// whose triangles are listed once). Pairs sharing a corner (by index or by equal coordinates)
/// cross only if they fold through each other away from that corner, which the same test finds.
/// Degenerate triangles (zero area) are skipped. Cost: O(T) to build the hierarchy (a radix sort)
/// plus a test per pair of triangles whose boxes overlap (about 13 per triangle on a regular mesh,
/// nearly all rejected by their planes or shared corners); parallel (TBB). The result does not depend
/// on the thread count or the triangles' order (but for which pair is first). Throws InvalidInput
/// beyond 2^31 triangles, Cancelled from the progress hook.
SelfIntersections find_self_intersections(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                                          const SelfIntersectionOptions& options = {});

/// The crossing test of `find_self_intersections` for one pair of triangles given by their corners:
/// true when they cross by more than `tolerance`, with `where` set to a point on both.
bool triangles_cross(const std::array<Vec3, 3>& a, const std::array<Vec3, 3>& b, double tolerance, Vec3& where);

}  // namespace hexembed
