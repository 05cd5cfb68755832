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
  /// Builds the BVHs. Throws std::runtime_error if Embree cannot be initialised.
  explicit BRepQuery(const BRep& brep);
  ~BRepQuery();
  BRepQuery(const BRepQuery&) = delete;
  BRepQuery& operator=(const BRepQuery&) = delete;

  [[nodiscard]] const BRep& brep() const { return brep_; }

  /// Closest point on surface `s` to `p`.
  [[nodiscard]] SurfacePoint closest_on_surface(SurfaceId s, const Vec3& p) const;
  /// Closest point on any surface to `p`.
  [[nodiscard]] SurfacePoint closest_on_any_surface(const Vec3& p) const;
  /// Closest point on curve `c` to `p`.
  [[nodiscard]] CurvePoint closest_on_curve(CurveId c, const Vec3& p) const;
  /// Closest point on any curve to `p` (curve = kNone when the model has no curves).
  [[nodiscard]] CurvePoint closest_on_any_curve(const Vec3& p) const;

  /// Every crossing of the infinite-forward ray origin + t*dir, t > 0, with any surface, sorted by t
  /// (ties by surface, then triangle). `hits` is cleared first.
  void ray_hits(const Vec3& origin, const Vec3& dir, std::vector<RayHit>& hits) const;

  /// The volume containing `p` (kNone outside): majority over several ray directions, each ray
  /// walked hit by hit through the surfaces' inner/outer volumes. Robust on real tessellations.
  [[nodiscard]] VolumeId locate(const Vec3& p) const;

  /// The volume a ray is in just after `hit` (uses the surface's inner/outer and `along_normal`).
  [[nodiscard]] VolumeId volume_after(const RayHit& hit) const;

 private:
  const BRep& brep_;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hexembed
