#pragma once
/// @file complete.hpp
/// Mesh completion (paper section 5) as one call: boundary sheets, projection, smoothing and
/// untangling, in that order.

#include "hexembed/complete/pillow.hpp"
#include "hexembed/complete/project.hpp"
#include "hexembed/complete/smooth.hpp"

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
  ProgressFn progress;  ///< passed to the stages that have none of their own
};

/// What `complete_mesh` did.
struct CompleteReport {
  PillowReport pillow;         ///< both kinds of sheets together
  Index curve_sheets = 0;      ///< surfaces that got a sheet along their curves
  ProjectReport project;
  SmoothReport smooth;
};

/// Completes a base mesh made from `query.brep()` (see the stages' functions for what each
/// throws): sheets (`pillow_surfaces`, then `pillow_curves` for PillowMode::Curves), then `project_boundary`, then `smooth_mesh`.
CompleteReport complete_mesh(const BRepQuery& query, HexMesh& mesh, const CompleteOptions& options = {});

}  // namespace hexembed
