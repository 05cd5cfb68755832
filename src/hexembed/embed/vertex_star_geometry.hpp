#pragma once
/// @file vertex_star_geometry.hpp
/// The geometry the vertex metrics of the paper's section 4.1 need about one B-Rep vertex, read
/// from the facets only (planar triangles and straight segments, as the paper prescribes):
/// per curve end the outward direction V_G and the point P_G (eq. 1), per surface sector between
/// consecutive curves the angle theta (eq. 3), the bisecting tangent T_G (eq. 2) and the mean
/// outward normal (for the inside/outside cross-check).
///
/// Everything is in model units; the embedding stage maps it to grid space (a rigid motion keeps
/// angles and lengths).

#include "hexembed/brep/brep.hpp"

#include <vector>

namespace hexembed {

/// One curve end at a vertex.
struct CurveEndGeometry {
  CurveId curve = kNone;
  bool at_start = true;               ///< the curve leaves the vertex at its start
  Vec3 direction = Vec3::Zero();      ///< V_G: unit direction of the first facet segment from the vertex
  Vec3 point = Vec3::Zero();          ///< P_G: on the polyline at the requested arc length from the vertex
  double arc_length = 0.0;            ///< arc length actually walked (less when clamped at the far end)
};

/// One surface sector of a star: the fan triangles of `surface` at the vertex between the star's
/// curves i and i+1 (counter-clockwise about the outward direction).
struct SurfaceSectorGeometry {
  SurfaceId surface = kNone;
  double theta = 0.0;              ///< sum of the fan triangles' angles at the vertex, radians (eq. 3)
  Vec3 bisector = Vec3::Zero();    ///< T_G: unit in-fan direction at theta/2 from curve i (eq. 2)
  Vec3 normal = Vec3::Zero();      ///< unit mean normal pointing out of the star's volume (angle-weighted)
  Index triangles = 0;             ///< fan triangles in the sector
};

/// The geometry of one `VertexStar`: `ends[i]` for `star.curves[i]`, `sectors[i]` for
/// `star.surfaces[i]` (between curves i and (i+1) % n). A star without curves has no ends and one
/// sector over the whole fan (theta about 2 pi, bisector from an arbitrary fan edge).
struct StarGeometry {
  VolumeId volume = kNone;
  std::vector<CurveEndGeometry> ends;
  std::vector<SurfaceSectorGeometry> sectors;
};

/// V_G and P_G of curve `c` at its start (`at_start`) or end: the first segment's direction from
/// the vertex, and the point at arc length `distance` (model units, >= 0) along the polyline,
/// clamped at the far end. Throws InvalidInput for a bad id or a curve without a non-degenerate
/// segment.
CurveEndGeometry curve_end_geometry(const BRep& brep, CurveId c, bool at_start, double distance);

/// The geometry of `star` (one of `brep.vertices[v].stars`) with P_G at arc length `distance`
/// (model units; the paper uses half a cell edge). The sector of surface i is the fan walk, inside
/// surface `star.surfaces[i]`, from the neighbour point of curve i to that of curve i+1, with the
/// triangles oriented out of `star.volume`. Throws InvalidInput for bad ids and TopologyError when
/// the fan cannot be walked (a B-Rep not made by `finalize_brep`), naming the vertex and surface.
StarGeometry star_geometry(const BRep& brep, VertexId v, const VertexStar& star, double distance);

/// `star_geometry` for every star of vertex v, in the order of `Vertex::stars`.
std::vector<StarGeometry> vertex_star_geometry(const BRep& brep, VertexId v, double distance);

}  // namespace hexembed
