#pragma once
/// @file half_turn.hpp
/// Entities that turn by half a turn (a half circle, a half cylinder between two straight rims),
/// judged on their facets. Past the bound of such an entity the opposite point of its untrimmed
/// circle lies inside the trimmed range, so a projection that searches the distance's extrema
/// within that range (a CAD kernel's, gmsh's `getClosestPoint`) returns the far side. The
/// embedding keeps curve chains in front of such rims and the verifier names meshes that overhang
/// them (docs/embedding.md). Model units throughout; angles in radians.

#include "hexembed/brep/brep.hpp"

#include <cstddef>
#include <map>
#include <vector>

namespace hexembed {

/// Half a turn less 2 degrees: an arc a little shorter (nist_ftc_10's 174-degree half cylinders)
/// has no opposite point in range for a node a little past its bound.
inline constexpr double kHalfTurn = 3.14159265358979323846 * (1.0 - 2.0 / 180.0);

/// True when every point of the curve's polyline lies on the chord between its ends (within 1e-6
/// of the chord's length): a straight curve. False for a closed curve (a zero chord).
bool curve_is_straight(const BRep& brep, const Curve& curve);

/// The angle the curve's tangent turns through: its polyline's turning scaled by n/(n-1) for n
/// segments (a polyline inscribed in an arc turns by one segment's angle less than the arc).
/// 0 for a straight curve or one of a single segment.
double curve_turning(const BRep& brep, const Curve& curve);

/// The cosine of the angle between the two unit normals of `normals` that face each other most,
/// by two farthest-point passes (exact for the facets of a cylinder or cone patch; elsewhere a
/// pair at least as close as the widest one). Zero vectors (degenerate facets) are ignored; 1 when
/// none is left. O(n).
double widest_normal_cosine(const std::vector<Vec3>& normals);

/// A surface's facets as the half-turn tests need them.
struct SurfaceFacets {
  std::vector<Vec3> normals;                           ///< per triangle, unit (zero for a degenerate triangle)
  std::vector<Vec3> centroids;                         ///< per triangle
  std::map<Index, std::vector<std::size_t>> at_point;  ///< point -> the triangles using it
  double facet_turn = 0.0;                             ///< median angle between the normals of non-coplanar neighbours
  /// The cosine below which two normals face each other by half a turn (kHalfTurn less one
  /// facet's turn: the extreme facets of a tessellated half cylinder face each other by that).
  double opposite = -1.0;
  bool half_turn = false;  ///< two of its normals face each other by half a turn
};

/// The facets of surface s. O(T log T) for T triangles. Where the normals span less than a quarter
/// turn only `normals` and `centroids` are filled (`half_turn` false, `facet_turn` 0).
SurfaceFacets surface_facets(const BRep& brep, SurfaceId s);

/// The direction past the rim edge (pa, pb) of triangle k of the surface, in the smooth surface's
/// tangent plane at the rim (unit, perpendicular to the edge, pointing away from the triangle):
/// the facet's own direction turned on by half the turn from the nearest non-coplanar facet at
/// the triangle, as the smooth surface continues to bend past the facet.
Vec3 rim_outward(const BRep& brep, const Surface& surface, const SurfaceFacets& facets, std::size_t k, Index pa,
                 Index pb);

}  // namespace hexembed
