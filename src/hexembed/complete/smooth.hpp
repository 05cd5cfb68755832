#pragma once
/// @file smooth.hpp
/// Smoothing and untangling (paper section 5): node-by-node optimisation of the worst scaled
/// Jacobian around each node, with surface nodes sliding on their surface, curve nodes on their
/// curve and vertex nodes fixed. Deterministic and multithreaded: the nodes are coloured so that no
/// two nodes of one hex share a colour; the colours run in order, the nodes of one colour in
/// parallel (each reads only nodes of other colours).

#include "hexembed/brep/query.hpp"
#include "hexembed/core/progress.hpp"
#include "hexembed/mesh/hex_mesh.hpp"

namespace hexembed {

/// Options of `smooth_mesh`.
struct SmoothOptions {
  /// Stop when every hex has at least this scaled Jacobian (Verdict's, quality/metrics.hpp).
  double min_quality = 0.3;
  /// Nodes of hexes below `min_quality + margin` are optimised in each sweep (the margin lets the
  /// neighbours of bad hexes make room).
  double margin = 0.2;
  /// Upper limit on sweeps over the active nodes.
  int max_iterations = 120;
  /// Stop after this many sweeps without a gain of 1e-3 in the worst scaled Jacobian.
  int patience = 6;
  /// At a tangled local optimum, up to this many restarts with the interior nodes of the inverted
  /// hexes moved to the mean of their neighbours.
  int max_kicks = 12;
  /// Pattern-search rounds per node and sweep (each halves the step when nothing improves).
  int node_rounds = 10;
  /// A move may not make a hex edge at the node shorter than this fraction of its length before
  /// smoothing (an edge already shorter may not shrink further). The scaled Jacobian of a hex
  /// flattened into a pancake stays high, so without this the sheets' hexes can end up with edge
  /// ratios of 1e3 and more. 0 switches it off.
  double min_edge_fraction = 0.1;
  ProgressFn progress;
};

/// What `smooth_mesh` reached.
struct SmoothReport {
  double initial_min = 0.0;  ///< worst scaled Jacobian before
  double final_min = 0.0;    ///< worst scaled Jacobian after
  double final_mean = 0.0;   ///< mean scaled Jacobian after
  int iterations = 0;        ///< sweeps run
  int colours = 0;           ///< colours of the node colouring
  bool reached = false;      ///< final_min >= min_quality
  std::int64_t moves = 0;    ///< accepted node moves
};

/// Optimises the node positions of `mesh` (its topology from `query.brep()`, as for
/// `project_boundary`). Vertex nodes never move; a curve node moves along its curve's tangent and
/// is projected back onto the curve; a surface node moves in its tangent plane and is projected
/// back onto the surface; an interior node moves freely. A move is kept only when it raises the
/// smallest scaled Jacobian of the hexes around the node. Throws Cancelled when the progress hook
/// asks to stop.
SmoothReport smooth_mesh(const BRepQuery& query, HexMesh& mesh, const SmoothOptions& options = {});

}  // namespace hexembed
