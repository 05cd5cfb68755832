#pragma once
/// @file brep.hpp
/// The faceted B-Rep: the geometry and topology every later stage works from (paper section 4: the
/// geometry is evaluated on planar triangles and linear segments only).
///
/// All coordinates are in model units. Every entity kind has dense ids 0..n-1. Curves and surfaces
/// share one point pool (`BRep::points`), so a curve's polyline points are exactly the triangle
/// corners along it: the tessellation is watertight by construction.
///
/// Orientation: a surface's triangles are oriented (counter-clockwise seen from the side the normal
/// points to) so that the normal points *out of* `Surface::inner` and *into* `Surface::outer`
/// (`kNone` = outside the model). A single solid has inner = 0, outer = kNone on every surface.

#include "hexembed/core/types.hpp"

#include <Eigen/Geometry>  // Vec3::cross for everyone computing normals

#include <array>
#include <string>
#include <vector>

namespace hexembed {

using VertexId = Index;
using CurveId = Index;
using SurfaceId = Index;
using VolumeId = Index;

/// A triangle of a surface: three indices into `BRep::points`.
using Triangle = std::array<Index, 3>;

/// One oriented use of a curve in a surface loop.
struct CurveUse {
  CurveId curve = kNone;
  bool reversed = false;  ///< true when the loop runs from the curve's end to its start
};

/// One oriented use of a surface by a volume.
struct SurfaceUse {
  SurfaceId surface = kNone;
  bool reversed = false;  ///< true when the surface normal points into this volume (volume is `outer`)
};

/// The cyclic order of curves and surfaces around a vertex, seen from outside `volume` (paper 4.1):
/// `surfaces[i]` lies between `curves[i]` and `curves[(i+1) % n]`, counter-clockwise about the
/// outward direction. A curve that starts and ends at the vertex appears twice, with
/// `curve_at_start[i]` telling which end touches the vertex.
struct VertexStar {
  VolumeId volume = kNone;
  std::vector<CurveId> curves;
  std::vector<bool> curve_at_start;  ///< per entry of `curves`: the curve leaves the vertex at its start
  std::vector<SurfaceId> surfaces;
};

/// A B-Rep vertex: a point that ends one or more curves.
struct Vertex {
  Index point = kNone;            ///< index into BRep::points
  std::vector<CurveId> curves;    ///< incident curves (a closed curve through the vertex once)
  std::vector<VertexStar> stars;  ///< one cyclic order per volume around the vertex (finalize.hpp)
  std::string name;
};

/// A B-Rep curve: a polyline over pool points from `start` to `end`.
/// A closed curve has points.front() == points.back() and start == end (a vertex on it) or
/// start == end == kNone (no vertex: a circle of a cylinder made without a seam vertex).
struct Curve {
  std::vector<Index> points;  ///< polyline, indices into BRep::points, at least 2
  VertexId start = kNone;
  VertexId end = kNone;
  std::vector<SurfaceId> surfaces;  ///< surfaces this curve bounds (2 for a manifold solid edge)
  std::string name;

  [[nodiscard]] bool closed() const { return !points.empty() && points.front() == points.back(); }
};

/// A B-Rep surface: a connected set of oriented triangles over pool points.
struct Surface {
  std::vector<Triangle> triangles;
  /// Boundary loops of oriented curve uses, each loop closed (counter-clockwise about the normal for
  /// the outer boundary). A surface with no boundary (a sphere) has no loops.
  std::vector<std::vector<CurveUse>> loops;
  VolumeId inner = kNone;  ///< the volume the normal points out of
  VolumeId outer = kNone;  ///< the volume the normal points into (kNone: outside of the model)
  std::string name;
};

/// A B-Rep volume: the region bounded by oriented surface uses (one outer shell, maybe cavities).
struct Volume {
  std::vector<SurfaceUse> surfaces;
  std::string name;
};

/// Two solids of an assembly that overlapped, resolved by the importer (OverlapPolicy::Subtract):
/// `kept` keeps the common volume, `cut` was cut by `kept`.
struct ResolvedOverlap {
  std::string kept, cut;      ///< "solid 1 'frame'" (1-based, file order)
  double volume = 0.0;        ///< the common volume, model units cubed
  Vec3 where = Vec3::Zero();  ///< its centre of mass
};

/// Where the model came from and what the importer removed, for `hexembed info` and reports.
struct ImportInfo {
  std::string source;          ///< file name
  std::string format;          ///< "STEP", "IGES", "BREP", "STL", "OBJ", "OFF", "PLY", "generated"
  std::string length_unit;     ///< e.g. "mm" (empty when the file does not say)
  double unit_to_metre = 0.0;  ///< 0 when unknown
  // Counts as the CAD kernel sees them (after imprinting solids), before excluding anything.
  Index kernel_vertices = 0, kernel_edges = 0, kernel_faces = 0, kernel_solids = 0;
  Index seam_edges = 0;                  ///< edges merged away (a parametrisation artefact, not a feature)
  Index degenerate_edges = 0;            ///< edges collapsed to a point (poles, apexes)
  Index seam_only_vertices = 0;          ///< kernel vertices that end no feature curve (dropped)
  double tessellation_deflection = 0.0;  ///< chordal deflection used, model units
  double feature_angle_deg = 0.0;        ///< triangle meshes: feature angle used
  /// Pairs of triangles that cross each other (self_intersect.hpp), -1 when not checked; with the
  /// first pair's point and what is there ("between shell 0 and shell 1", "where face 3 crosses
  /// itself").
  Index self_intersections = -1;
  Vec3 first_self_intersection = Vec3::Zero();
  std::string self_intersection_place;
  std::vector<ResolvedOverlap> resolved_overlaps;  ///< overlapping solids resolved (file order of `cut`)
  std::vector<std::string> warnings;               ///< things the user should know (sewn, healed, ...)
};

/// The faceted boundary representation. Plain data; build it with an importer (cad/) or by hand,
/// then call `finalize_brep` to derive adjacency and vertex stars and validate it.
struct BRep {
  std::vector<Vec3> points;  ///< the point pool, model units
  std::vector<Vertex> vertices;
  std::vector<Curve> curves;
  std::vector<Surface> surfaces;
  std::vector<Volume> volumes;
  ImportInfo info;

  [[nodiscard]] Index num_vertices() const { return static_cast<Index>(vertices.size()); }
  [[nodiscard]] Index num_curves() const { return static_cast<Index>(curves.size()); }
  [[nodiscard]] Index num_surfaces() const { return static_cast<Index>(surfaces.size()); }
  [[nodiscard]] Index num_volumes() const { return static_cast<Index>(volumes.size()); }
  [[nodiscard]] const Vec3& vertex_point(VertexId v) const { return points[vertices[v].point]; }
};

/// Axis-aligned box in model units.
struct Box3 {
  Vec3 lo = Vec3::Constant(1e300);
  Vec3 hi = Vec3::Constant(-1e300);
  void extend(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  [[nodiscard]] bool empty() const { return (hi.array() < lo.array()).any(); }
  [[nodiscard]] Vec3 size() const { return empty() ? Vec3::Zero() : Vec3(hi - lo); }
  friend bool operator==(const Box3&, const Box3&) = default;
};

/// Bounding box of every point used by a triangle, curve or vertex.
Box3 bounding_box(const BRep& brep);

}  // namespace hexembed
