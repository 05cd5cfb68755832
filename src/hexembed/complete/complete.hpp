#pragma once
/// @file complete.hpp
/// Mesh completion (paper section 5) as one call: boundary sheets, projection, smoothing and
/// untangling, in that order.

#include "hexembed/complete/pillow.hpp"
#include "hexembed/complete/project.hpp"
#include "hexembed/complete/smooth.hpp"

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
  SmoothOptions smooth;
  /// When hexes stay inverted after smoothing, complete once more from the sheets with the
  /// guarded interior relaxation (ProjectOptions::guard_volume_relax) and keep the attempt whose
  /// worst scaled Jacobian is higher. Meshes that complete at the first attempt are unchanged.
  bool retry_guarded = true;
  ProgressFn progress;  ///< passed to the stages that have none of their own
};

/// What `complete_mesh` did.
struct CompleteReport {
  PillowReport pillow;         ///< both kinds of sheets together
  Index curve_sheets = 0;      ///< surfaces that got a sheet along their curves
  ProjectReport project;
  SmoothReport smooth;
  /// Worst scaled Jacobian of the first (plain relaxation) attempt when the guarded one was run
  /// (NaN when it was not); `guarded` tells which attempt the mesh holds.
  double first_attempt_min = std::numeric_limits<double>::quiet_NaN();
  bool guarded = false;
};

/// Completes a base mesh made from `query.brep()` (see the stages' functions for what each
/// throws): sheets (`pillow_surfaces`, then `pillow_curves` for PillowMode::Curves), then `project_boundary`, then
/// `smooth_mesh`; when hexes stay inverted, projection and smoothing once more with the guarded relaxation
/// (`retry_guarded`), the better of the two kept. Deterministic: both attempts are.
CompleteReport complete_mesh(const BRepQuery& query, HexMesh& mesh, const CompleteOptions& options = {});

}  // namespace hexembed
