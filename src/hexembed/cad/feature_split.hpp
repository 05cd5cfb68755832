#pragma once
/// @file feature_split.hpp
/// Topology of a triangle mesh and its segmentation into B-Rep surfaces, curves and vertices by a
/// feature angle (steps 3, 5 and 6 of `brep_from_triangles`, see import.hpp).
///
/// Half-edge convention: half-edge `h = 3 t + k` of triangle t runs from corner `triangles[t][k]` to
/// corner `triangles[t][(k + 1) % 3]`.

#include "hexembed/brep/brep.hpp"

#include <array>
#include <vector>

namespace hexembed {

/// The undirected edges of a triangle mesh, pairing the two half-edges of each manifold edge.
struct HalfEdgePairing {
  /// Per half-edge: the other half-edge on the same undirected edge when the edge lies on exactly
  /// two triangles; kNone when it lies on one (open) or on more than two (non-manifold).
  std::vector<Index> mate;
  Index open_edges = 0;         ///< undirected edges on exactly one triangle
  Index nonmanifold_edges = 0;  ///< undirected edges on three or more triangles
  /// The point ids of the first open / non-manifold edge in (smaller id, larger id) order; kNone if none.
  std::array<Index, 2> first_open = {kNone, kNone};
  std::array<Index, 2> first_nonmanifold = {kNone, kNone};
};

/// Pairs the half-edges of `triangles` (indices into a pool of `num_points` points, no repeated
/// corner in a triangle). O(triangles), deterministic. Throws InvalidInput for an index out of range.
HalfEdgePairing pair_half_edges(const std::vector<Triangle>& triangles, Index num_points);

/// Points where the triangles around the point do not form one fan (two shells touching at a point,
/// or a surface pinched there), for a mesh whose edges all have a mate. Returns the point ids in
/// increasing order. Orientation-independent. O(triangles).
std::vector<Index> nonmanifold_points(const std::vector<Triangle>& triangles, const std::vector<Index>& mate,
                                      Index num_points);

/// A feature curve: a polyline over pool points from vertex `start` to vertex `end`
/// (both kNone for a closed chain without a corner; then points.front() == points.back()).
struct FeatureCurve {
  std::vector<Index> points;
  Index start = kNone;
  Index end = kNone;
};

/// The segmentation of a closed, consistently oriented triangle mesh.
struct FeatureSplit {
  std::vector<Index> triangle_surface;  ///< per triangle: its surface id
  Index num_surfaces = 0;
  std::vector<Index> surface_group;     ///< per surface: the group of its triangles (kNone without groups)
  std::vector<FeatureCurve> curves;     ///< curves, ordered by their first point (corners, then closed chains)
  std::vector<Index> vertex_points;     ///< per vertex: its pool point (increasing)
  Index feature_edges = 0;              ///< edges above the angle or on a group change
  /// Feature edges with the same surface on both sides (a crease that fades out inside a smooth
  /// region): they bound nothing, so they make no curve.
  Index dropped_feature_edges = 0;
};

/// Splits a closed, consistently oriented mesh (every half-edge has a mate, mates run opposite ways):
///  - feature edges: the angle between the two unit triangle normals exceeds `feature_angle_deg`
///    (degrees), or `groups` (empty, or one id per triangle) differ across the edge; an edge next to
///    a zero-area triangle has no angle and is a feature only by groups;
///  - surfaces: flood fill of triangles across non-feature edges, numbered by their smallest triangle;
///  - curves: the feature edges with different surfaces on their two sides, chained between corners
///    (points with a number of such edges other than 2, or where the pair of surfaces changes);
///    chains without a corner are closed curves without a vertex; vertices = the corners.
/// Deterministic, O(triangles). Throws InvalidInput when a precondition is violated.
FeatureSplit split_by_features(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                               const std::vector<Index>& mate, const std::vector<Index>& groups,
                               double feature_angle_deg);

}  // namespace hexembed
