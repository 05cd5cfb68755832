#pragma once
/// @file probes.hpp
/// Measurements on the facets shared by `measure_brep` (one feature per entity, measure.hpp) and
/// `measure_size_field` (every place that needs a cell size, size_field.hpp): the rays across thin
/// walls and narrow gaps, a surface's triangle adjacency and rim, the width of the rectangle with a
/// surface's area and perimeter, a curve's midpoint. Model units throughout.

#include "hexembed/brep/brep.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

namespace hexembed {

class BRepQuery;

/// The point at half the arc length `length` of curve c (its first point for a zero length).
Vec3 curve_midpoint(const BRep& brep, CurveId c, double length);

/// `SurfaceAdjacency::across` of an edge shared by more than two triangles of the surface.
inline constexpr Index kManyAcross = -2;

/// The triangle adjacency of one surface.
struct SurfaceAdjacency {
  /// Per triangle k and side j (the edge from corner j to corner (j + 1) % 3): 3 * k' + j' for the
  /// triangle k' across and its side j' on the same edge; kNone on the surface's rim (an edge of one
  /// triangle), kManyAcross where more than two triangles share the edge.
  std::vector<std::array<Index, 3>> across;
  /// The rim edges as (edge_key of its two points, 3 * triangle + side), in edge_key order.
  std::vector<std::pair<std::uint64_t, Index>> rim;
  double perimeter = 0.0;  ///< total length of the rim edges, summed in edge_key order
};

/// The adjacency of surface s. O(T log T) for its T triangles.
SurfaceAdjacency surface_adjacency(const BRep& brep, SurfaceId s);

/// The width w of the rectangle with area A and perimeter P (A = wL, P = 2(w + L)): exact for
/// rectangles and strips; a quarter of the perimeter for round shapes (no real solution). The
/// "narrow surface" width of `measure_brep`, and of `measure_size_field` where no walk across the
/// surface counts.
double rectangle_width(double area, double perimeter);

/// A ray from a triangle's centroid along its normal into a volume or the outside, to the first
/// surface it crosses, which is not a curve neighbour of the triangle's surface.
struct FeatureRay {
  Index triangle = kNone;  ///< in the source surface
  SurfaceId from = kNone, hit = kNone;
  Vec3 origin = Vec3::Zero();  ///< the triangle's centroid
  Vec3 normal = Vec3::Zero();  ///< the triangle's unit normal
  double sign = 1.0;           ///< -1: into `inner` (a thin wall); +1: into `outer` (a wall, or a gap outside)
  double length = 0.0;         ///< to the hit
  bool gap = false;            ///< through the outside (`outer` is kNone): a narrow gap, else a thin wall
  [[nodiscard]] Vec3 midpoint() const { return origin + (0.5 * length * sign) * normal; }
  [[nodiscard]] Vec3 end() const { return origin + (length * sign) * normal; }
};

/// The thin-wall and narrow-gap rays of a B-Rep (measure.hpp): from each triangle centroid a ray
/// into each volume side (-n into `inner`, +n into `outer`) and into the outside (+n when `outer`
/// is kNone; -n is not shot where `inner` is kNone, into a cavity), to its first crossing beyond
/// 1e-9 of the diagonal (`BRepQuery::first_hit`). A ray
/// counts unless the surface it reaches shares a curve with the source surface (reached across a
/// corner, not across the material). Triangles are numbered surface by surface and cut into fixed
/// chunks of `kChunk`, so that callers reduce chunk results in order, whatever the thread count.
class FeatureRays {
 public:
  static constexpr std::size_t kChunk = 4096;
  /// `query` built on `brep`; `diagonal` the model's bounding-box diagonal. Keeps references.
  FeatureRays(const BRep& brep, const BRepQuery& query, double diagonal);
  [[nodiscard]] std::size_t chunks() const { return (offset_.back() + kChunk - 1) / kChunk; }
  /// Shoots the rays of chunk ci and calls `visit` on each one that counts, in triangle order
  /// (side -n before +n). Thread-safe for distinct or equal chunks.
  void shoot(std::size_t ci, const std::function<void(const FeatureRay&)>& visit) const;

 private:
  const BRep& brep_;
  const BRepQuery& query_;
  double t_min_ = 0.0;
  std::vector<std::vector<SurfaceId>> neighbours_;  ///< per surface, sorted curve neighbours
  std::vector<std::size_t> offset_;                 ///< first global triangle of each surface, and the total
};

}  // namespace hexembed
