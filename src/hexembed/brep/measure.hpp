#pragma once
/// @file measure.hpp
/// Figures of a B-Rep used by `hexembed info`, the default resolution, and diagnostics.

#include "hexembed/brep/brep.hpp"

#include <string>
#include <vector>

namespace hexembed {

class BRepQuery;

/// A local feature size: a place where the model is thin or two entities are close.
struct FeatureSize {
  double size = 0.0;  ///< model units
  Vec3 where = Vec3::Zero();
  EntityRef a, b;    ///< the entities involved (e.g. the two surfaces across a thin wall)
  std::string kind;  ///< "short curve", "narrow surface", "thin wall", "narrow gap" (size fields: size_kinds())
  friend bool operator==(const FeatureSize&, const FeatureSize&) = default;
};

/// Summary figures of a B-Rep.
struct BRepStats {
  Box3 box;
  double diagonal = 0.0;
  Index max_vertex_valence = 0;  ///< curves meeting at a vertex (a closed curve counts twice)
  VertexId max_valence_vertex = kNone;
  FeatureSize smallest_feature;  ///< smallest over short curves, thin walls, narrow gaps
  /// The smallest feature of each curve (its length) and of each surface (the smaller of its
  /// narrow-surface width and its thinnest wall or narrowest gap), sorted by `smaller_feature`;
  /// features.front() is `smallest_feature`. What diagnostics name when the cell size is too large.
  std::vector<FeatureSize> features;
  double total_volume = 0.0;
  Index triangles = 0;
};

/// Computes the summary (model units). `smallest_feature` is the smallest of:
/// - "short curve": the shortest curve polyline (where = its arc-length midpoint, a = the curve);
/// - "thin wall": from each triangle centroid a ray into each adjacent volume (-n into `inner`,
///   +n into `outer`) to its first crossing (`BRepQuery::first_hit`); the distance counts unless
///   the surface crossed shares a curve with the source surface (reached across a corner, not
///   across the material). where = the ray's midpoint, a = source surface, b = surface hit;
/// - "narrow gap": the same outward (+n where `outer` is kNone) through the space outside.
/// Ties go to the smaller (dimension, id) of a, then b (a curve before a wall of the same size).
/// O(T) rays for T triangles, in parallel over fixed chunks (same result for any thread count).
/// `query` must have been built on `brep`. An empty model gives a default (size 0) feature.
BRepStats measure_brep(const BRep& brep, const BRepQuery& query);

/// The order of features: smaller size first, ties by (dimension, id) of a, then of b.
bool smaller_feature(const FeatureSize& x, const FeatureSize& y);

/// The features of `stats.features` smaller than `size` (model units), smallest first: the
/// entities a grid of that cell size may merge or lose (paper section 4: cells must be smaller than
/// the smallest feature).
std::vector<FeatureSize> features_below(const BRepStats& stats, double size);

/// The feature size (model units) of an entity from `stats.features`: a curve's or surface's own,
/// a vertex's the smallest of its curves' and surfaces', a volume's the smallest of its surfaces';
/// infinity when none is known. For a diagnostic's suggested cell size (half of it).
double feature_of(const BRep& brep, const BRepStats& stats, EntityRef entity);

/// Number of curve ends at vertex v (its valence in the paper's sense: curves to pair with grid edges).
Index vertex_valence(const BRep& brep, VertexId v);

}  // namespace hexembed
