#pragma once
/// @file optimize.hpp
/// Global untangling and quality optimisation of a hex mesh (paper section 5, "mesh optimization"):
/// all free nodes of the region that needs work move together, minimising an energy summed over
/// the 8 corner frames and the centre frame of every hex there, with L-BFGS (LBFGS++).
///
/// * Untangling: the elliptic barrier of Garanzha, Kaporin, Kudryavtseva, Protais, Ray, Sokolov,
///   "Foldover-free maps in 50 lines of code" (ACM TOG 40(4), 2021): per frame with Jacobian J
///   (its edge vectors over the hex's target size), (1 - theta) tr(J^T J) / chi(det J)^(2/3) +
///   theta (det J^2 + 1) / chi(det J), with chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2 the
///   regularised determinant; eps is lowered round by round as the mesh untangles, and the energy
///   tends to the barrier that is infinite on inverted frames.
/// * Quality: once no frame is inverted, the same energy with eps ~ 0 plus a high power of the
///   inverse scaled Jacobian of each frame, (target / SJ)^p, which raises the worst scaled
///   Jacobian rather than the mean (docs/completion.md says why this and not the others tried).
///
/// Vertex nodes are fixed. A surface node moves in its tangent plane and a curve node along its
/// tangent; after every round of L-BFGS iterations they are projected back onto their surface or
/// curve (the faceted geometry of the BRepQuery) and the frames are taken again there.
/// Multithreaded (oneTBB) with a fixed reduction order: the result does not depend on the thread
/// count.

#include "hexembed/brep/query.hpp"
#include "hexembed/core/progress.hpp"
#include "hexembed/mesh/hex_mesh.hpp"

#include <cstdint>
#include <functional>
#include <string_view>

namespace hexembed {

/// Where `optimize_mesh` is, for a terminal line: reported from the calling thread after every
/// batch of regions.
struct OptimizeStatus {
  std::string_view phase;     ///< "untangle" or "optimise quality"
  std::size_t done = 0;       ///< regions (independent parts of the work) finished in this pass
  std::size_t total = 0;      ///< regions in this pass
  std::int64_t inverted = 0;  ///< inverted hexes left in the finished regions
  double worst = 1.0;         ///< worst scaled Jacobian of the finished regions
  double energy = 0.0;        ///< their energy summed (the current phase's, at the end of each)
};
using OptimizeStatusFn = std::function<void(const OptimizeStatus&)>;

/// Options of `optimize_mesh`.
struct OptimizeOptions {
  /// The target: the quality phase stops when every hex has at least this scaled Jacobian
  /// (Verdict's, quality/metrics.hpp).
  double min_quality = 0.3;
  /// Hexes below `min_quality + margin` seed the region that is optimised (with `rings` rings of
  /// hexes around them, through shared nodes); every other node keeps its place.
  double margin = 0.3;
  int rings = 3;
  /// Weight of the volume term in the untangling energy (Garanzha et al.'s theta; 1/2 in 3D).
  double theta = 0.5;
  /// Most rounds per region and phase (a round: L-BFGS iterations, then the projection onto the
  /// geometry and, while untangling, a new eps). 0: no optimisation.
  int max_iterations = 40;
  /// L-BFGS iterations per round.
  int round_iterations = 60;
  /// The power p of the quality term (target / SJ)^p.
  double quality_power = 8.0;
  ProgressFn progress;
  OptimizeStatusFn status;
};

/// What `optimize_mesh` did.
struct OptimizeReport {
  double initial_min = 0.0;           ///< worst scaled Jacobian before
  double final_min = 0.0;             ///< worst scaled Jacobian after
  double final_mean = 0.0;            ///< mean scaled Jacobian after (all hexes)
  std::int64_t initial_inverted = 0;  ///< hexes with a scaled Jacobian <= 0 before
  std::int64_t final_inverted = 0;    ///< and after
  int untangle_rounds = 0;            ///< most rounds of one region in the untangling phase
  int quality_rounds = 0;             ///< most rounds of one region in the quality phase
  std::int64_t regions = 0;           ///< independent regions optimised, both phases
  std::int64_t iterations = 0;        ///< L-BFGS iterations, both phases
  std::int64_t evaluations = 0;       ///< energy and gradient evaluations, both phases
  Index free_nodes = 0;               ///< free nodes summed over the regions of both phases
  Index energy_hexes = 0;             ///< hexes in their energies, summed likewise
  double untangle_seconds = 0.0;      ///< wall time of the untangling phase
  double quality_seconds = 0.0;       ///< wall time of the quality phase
  bool reached = false;               ///< final_min >= min_quality
};

/// Optimises the node positions of `mesh` (its topology from `query.brep()`, as for
/// `project_boundary`): untangles it when hexes are inverted, then raises its worst scaled
/// Jacobian towards `options.min_quality`. A mesh whose hexes all reach min_quality + margin is
/// left as it is. The state with the fewest inverted hexes (then the highest worst value) seen at
/// the end of a round is what the mesh keeps. Deterministic for any thread count. Throws
/// Cancelled when the progress hook asks to stop.
OptimizeReport optimize_mesh(const BRepQuery& query, HexMesh& mesh, const OptimizeOptions& options = {});

}  // namespace hexembed
