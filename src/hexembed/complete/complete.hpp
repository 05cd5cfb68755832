#pragma once
/// @file complete.hpp
/// Mesh completion (paper section 5) as one call: boundary sheets, projection, then global
/// untangling and quality optimisation, in that order.

#include "hexembed/complete/diagnose.hpp"
#include "hexembed/complete/optimize.hpp"
#include "hexembed/complete/pillow.hpp"
#include "hexembed/complete/project.hpp"

#include <limits>

namespace hexembed {

/// Where boundary sheets go.
enum class PillowMode {
  None,      ///< no sheets: the base mesh's boundary hexes keep two faces on a surface at curves
  Surfaces,  ///< a sheet inside every volume along all its surfaces (pillow.hpp)
  Curves,    ///< Surfaces, then a sheet along the curves of every surface a quad of which folds on a curve
};

/// Options of `complete_mesh`.
struct CompleteOptions {
  PillowMode pillow = PillowMode::Curves;
  ProjectOptions project;
  /// Smoothing: the global untangling and quality optimisation (optimize.hpp).
  OptimizeOptions smooth;
  /// When hexes stay inverted after smoothing, complete once more from the sheets with the
  /// guarded interior relaxation (ProjectOptions::guard_volume_relax) and keep the attempt whose
  /// worst scaled Jacobian is higher. Meshes that complete at the first attempt are unchanged.
  bool retry_guarded = true;
  ProgressFn progress;  ///< passed to the stages that have none of their own
  /// Passed to the smoothing when it has none of its own (what it reached, for the terminal).
  OptimizeStatusFn status;
};

/// Wall times of the phases of `complete_mesh`, seconds (the guarded second attempt, when run, is
/// in `project` and `untangle`/`quality` too).
struct CompleteTimes {
  double pillow = 0.0;    ///< both kinds of sheets
  double project = 0.0;   ///< projection and relaxation
  double untangle = 0.0;  ///< the untangling phase of the smoothing
  double quality = 0.0;   ///< its quality phase
  double total = 0.0;
};

/// What `complete_mesh` did.
struct CompleteReport {
  PillowReport pillow;     ///< both kinds of sheets together
  Index curve_sheets = 0;  ///< surfaces that got a sheet along their curves
  ProjectReport project;
  OptimizeReport smooth;
  CompleteTimes seconds;
  /// Where hexes stay below `CompleteOptions::smooth.min_quality` and why (diagnose.hpp); empty
  /// when every hex reaches it.
  std::vector<LowQualityRegion> low_quality;
  /// Worst scaled Jacobian of the first (plain relaxation) attempt when the guarded one was run
  /// (NaN when it was not); `guarded` tells which attempt the mesh holds.
  double first_attempt_min = std::numeric_limits<double>::quiet_NaN();
  bool guarded = false;
};

/// Completes a base mesh made from `query.brep()` (see the stages' functions for what each
/// throws): sheets (`pillow_surfaces`, then `pillow_curves` for PillowMode::Curves), then
/// `project_boundary`, then `optimize_mesh`; when hexes stay inverted, projection and smoothing
/// once more with the guarded relaxation (`retry_guarded`), the better of the two kept; then the
/// hexes left below the target explained (`explain_low_quality`).
/// Deterministic for any thread count: every stage is.
CompleteReport complete_mesh(const BRepQuery& query, HexMesh& mesh, const CompleteOptions& options = {});

}  // namespace hexembed
