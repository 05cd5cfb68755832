#pragma once
/// @file query.hpp
/// Geometric queries on a faceted B-Rep, accelerated by Embree BVHs (float boxes; every distance and
/// intersection is computed again in double in the callbacks, so results are exact on the facets).
/// All inputs and outputs are in model units. Thread-safe for concurrent const queries.

#include "hexembed/brep/brep.hpp"

#include <memory>
#include <vector>

namespace hexembed {

/// Closest point on a surface.
struct SurfacePoint {
  Vec3 point = Vec3::Zero();
  Vec3 normal = Vec3::Zero();  ///< unit normal of the triangle hit, oriented as the surface
  double distance = 0.0;
  SurfaceId surface = kNone;
  Index triangle = kNone;  ///< index into Surface::triangles
};

/// Closest point on a curve.
struct CurvePoint {
  Vec3 point = Vec3::Zero();
  Vec3 tangent = Vec3::Zero();  ///< unit tangent of the segment hit, in the curve's direction
  double distance = 0.0;
  double arc_length = 0.0;  ///< from the curve's first point to `point`, along the polyline
  CurveId curve = kNone;
  Index segment = kNone;  ///< segment i joins points[i] and points[i+1]
};

/// One crossing of a ray with the B-Rep's surfaces.
struct RayHit {
  double t = 0.0;  ///< ray parameter, origin + t * direction (direction need not be unit)
  SurfaceId surface = kNone;
  Index triangle = kNone;
  bool along_normal = false;  ///< the ray direction has a positive dot product with the surface normal
};

/// BVHs over a B-Rep's triangles and curve segments. Holds a reference: the B-Rep must outlive it.
class BRepQuery {
 public:
  /// Builds the BVHs: one Embree scene per surface and per curve, and one over all triangles and
  /// one over all segments for rays and the "any" queries (user geometries: float boxes, relative
  /// to the model's centre and padded outward; double math in the callbacks). Cost O(T log T),
  /// memory ~2 BVHs over the T triangles. Throws std::runtime_error if Embree cannot be initialised.
  explicit BRepQuery(const BRep& brep);
  ~BRepQuery();
  BRepQuery(const BRepQuery&) = delete;
  BRepQuery& operator=(const BRepQuery&) = delete;

  [[nodiscard]] const BRep& brep() const { return brep_; }

  /// Closest point on surface `s` to `p` (ties between facets at equal distance go to the smallest
  /// triangle id). Throws InvalidInput if `s` is out of range.
  [[nodiscard]] SurfacePoint closest_on_surface(SurfaceId s, const Vec3& p) const;
  /// Closest point on any surface to `p` (ties: smallest surface, then triangle; surface = kNone and
  /// distance = +inf when the model has no surfaces).
  [[nodiscard]] SurfacePoint closest_on_any_surface(const Vec3& p) const;
  /// Closest point on curve `c` to `p` (ties: smallest segment). Throws InvalidInput if `c` is out
  /// of range.
  [[nodiscard]] CurvePoint closest_on_curve(CurveId c, const Vec3& p) const;
  /// Closest point on any curve to `p` (curve = kNone when the model has no curves).
  [[nodiscard]] CurvePoint closest_on_any_curve(const Vec3& p) const;
  /// Closest point to `p` on any curve not in `skip` (sorted ascending ids; e.g. a vertex's own
  /// curves, `Vertex::curves`); ties as `closest_on_any_curve`; curve = kNone and distance = +inf
  /// when every curve is skipped. One walk of the global BVH: skipped segments are visited but not
  /// taken, so the cost grows with the skipped segments near `p`.
  [[nodiscard]] CurvePoint closest_on_other_curve(const Vec3& p, const std::vector<CurveId>& skip) const;

  /// Every crossing of the infinite-forward ray origin + t*dir, t > 0, with any surface, sorted by t
  /// (ties by surface, then triangle). `hits` is cleared first. Intersections are computed in double
  /// with a watertight ray-triangle test (Woop, Benthin, Wald 2013), so a ray through an edge or a
  /// vertex shared by triangles is never missed; hits of one surface at one point (t within 1e-12
  /// relative to the ray's extent over the model) with the same `along_normal` are reported once
  /// (the smallest triangle id). A zero or non-finite `dir` gives no hits.
  void ray_hits(const Vec3& origin, const Vec3& dir, std::vector<RayHit>& hits) const;

  /// The nearest crossing with t > t_min of the ray origin + t*dir (ties by surface, triangle);
  /// false (hit untouched) when there is none. Cheaper than `ray_hits` (the BVH walk stops early).
  bool first_hit(const Vec3& origin, const Vec3& dir, double t_min, RayHit& hit) const;

  /// The volume containing `p` (kNone outside): majority over several ray directions, each ray
  /// walked hit by hit through the surfaces' inner/outer volumes. Robust on real tessellations.
  ///
  /// Each walk follows a fixed line through p, from outside the model's bounding box (state kNone)
  /// on the side where the line leaves the box sooner (fewer crossings to walk), to p, setting the
  /// state to `volume_after(hit)` at each crossing. Crossings at one
  /// point (within the `ray_hits` tolerance) are taken together: a surface touched from both sides
  /// there (a tangential graze) is ignored; if the remaining crossings disagree on the volume after
  /// them, or a crossing's volume before it differs from the state, the walk counts as unreliable.
  /// The directions d are five fixed unit vectors, near the diagonals of the octants, perturbed by
  /// irrational offsets (never parallel to an axis, a face diagonal or a lattice direction):
  /// normalize(+-(1 + sqrt(k)/m), ...) as listed in query.cpp. Three walks are made; if they are
  /// reliable and agree that is the answer, else two more and the majority of the reliable walks
  /// (of all walks when none is reliable) wins, ties to the earlier walk.
  /// A point on a surface (within rounding) may be reported on either side.
  [[nodiscard]] VolumeId locate(const Vec3& p) const;

  /// The volume a ray is in just after `hit` (uses the surface's inner/outer and `along_normal`).
  [[nodiscard]] VolumeId volume_after(const RayHit& hit) const;

 private:
  const BRep& brep_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexembed
