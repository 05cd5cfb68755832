#pragma once
/// @file curve_paths.hpp
/// Curve embedding, first part (paper section 4.2): each B-Rep curve becomes a chain of grid edges
/// from the edge its start vertex chose (section 4.1) to the edge its end vertex chose.
///
/// The paper walks edge by edge, taking the best of the 5 edges at the current end by mu (eq. 1)
/// and notes that a greedy walk may need alternatives (the other end, another curve order) and
/// that good paths minimise direction changes while maximising the mean mu. hexembed makes that
/// search exact: a shortest path over (node, incoming direction) states in a tube around the curve,
/// with a cost per grid edge that grows as mu falls (misalignment with the curve tangent V_G at the
/// edge midpoint's projection P_G, and distance to P_G) plus a cost per direction change. Nodes
/// owned by vertices or by other curves are never entered (collision-free); a blocked curve is
/// retried in a wider tube and after the others, then reported.

#include "hexembed/brep/query.hpp"
#include "hexembed/core/progress.hpp"
#include "hexembed/embed/embedding.hpp"

#include <utility>
#include <vector>

namespace hexembed {

/// Options of `embed_curve_paths`.
struct CurvePathOptions {
  double tube_cells = 1.75;       ///< first search tube radius around the curve, in cells
  int widenings = 3;              ///< how many times a blocked curve's tube is widened (by 1 cell each)
  double distance_weight = 4.0;   ///< cost of (distance to the curve / h)^2 per edge
  double alignment_weight = 3.0;  ///< cost of (1 - V_M.V_G) per edge (V_G: curve tangent, eq. 1)
  double turn_weight = 0.35;      ///< cost of a direction change (paper: fewer direction changes)
  /// Cost of entering a node past the rim of a half-turn surface the (straight) curve bounds, per
  /// edge: more than the distance term's difference between the grid lines a quarter and three
  /// quarters of a cell from the curve (4 (0.75^2 - 0.25^2) = 2), so that the chain takes the line
  /// in front of the rim (docs/embedding.md).
  double rim_weight = 3.0;
  /// Walk only along manifold boundary edges of the cells already labelled (the cells of the
  /// curve's volume around each edge form one run of 1 to 3): the chain then lies on the boundary
  /// that the surface stage splits into surfaces. Off: any grid edge (cells decided afterwards).
  bool on_boundary = true;
  ProgressFn progress;
};

/// The chain of grid edges of one curve.
struct CurvePath {
  std::vector<GridIndex> nodes;  ///< nodes in curve order, first = start vertex node (or, for a
                                 ///< closed curve without vertex, the chosen start node, repeated last)
  std::vector<GridIndex> edges;  ///< edges[i] joins nodes[i] and nodes[i+1]
  [[nodiscard]] bool empty() const { return edges.empty(); }
};

/// Per curve, its path (empty when it could not be embedded).
struct CurveEmbedding {
  std::vector<CurvePath> paths;
};

/// The node each vertex owns (kNoGrid when none), from `embedding.node_owners()`.
std::vector<GridIndex> vertex_nodes(const BRep& brep, const Embedding& embedding);

/// True when, for every pair (a, b) with a < b (kNone = outside: no cell, excluded or undecided),
/// two face-adjacent cells around grid edge `edge` (Grid::edge_cells order is cyclic) lie in a and
/// in b: the edge lies on each of the interfaces the pairs name. A curve of an assembly walks only
/// such edges for the pairs of volumes its surfaces separate (section 6: the curve sits where all
/// its volumes meet), else one surface's front runs past the curve onto its neighbour.
bool separates_all(const Embedding& embedding, GridIndex edge, const std::vector<std::pair<VolumeId, VolumeId>>& pairs);

/// Embeds every curve as a collision-free chain of grid edges and claims its edges in `embedding`.
/// Needs the vertex stage first: each vertex node owned, and for each curve end the grid edge at
/// the vertex node owned by the curve (the edge-curve pairing of eq. 1). Curves with no vertex
/// (closed, start = end = kNone) start at the free node nearest their first point.
/// Failures (no collision-free path within the widest tube) become per-curve diagnostics.
EmbedReport embed_curve_paths(const BRepQuery& query, Embedding& embedding, CurveEmbedding& out,
                              const CurvePathOptions& options = {});

}  // namespace hexembed
