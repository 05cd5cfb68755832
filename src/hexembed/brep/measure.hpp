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
  double size = 0.0;   ///< model units
  Vec3 where = Vec3::Zero();
  EntityRef a, b;      ///< the entities involved (e.g. the two surfaces across a thin wall)
  std::string kind;    ///< "short curve", "thin wall", "narrow gap", "small surface"
};

/// Summary figures of a B-Rep.
struct BRepStats {
  Box3 box;
  double diagonal = 0.0;
  Index max_vertex_valence = 0;  ///< curves meeting at a vertex (a closed curve counts twice)
  VertexId max_valence_vertex = kNone;
  FeatureSize smallest_feature;  ///< smallest over short curves, thin walls, narrow gaps
  double total_volume = 0.0;
  Index triangles = 0;
};

/// Computes the summary. The feature-size search casts rays along inward normals from triangle
/// centroids (thin walls) and outward (narrow gaps), and measures curves; O(triangles log triangles).
BRepStats measure_brep(const BRep& brep, const BRepQuery& query);

/// Number of curve ends at vertex v (its valence in the paper's sense: curves to pair with grid edges).
Index vertex_valence(const BRep& brep, VertexId v);

}  // namespace hexembed
