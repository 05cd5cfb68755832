#pragma once
/// @file resolution.hpp
/// The default cell size when the user gives none: small enough that the smallest feature spans
/// at least `cells_per_feature` cells (paper section 4: "cells approximately smaller than the
/// smallest feature size"), fine enough for a usable mesh, within a cell budget.

#include "hexembed/brep/measure.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace hexembed {

/// Options of `choose_resolution`.
struct ResolutionOptions {
  double cells_per_feature = 2.0;        ///< the smallest feature spans at least this many cells
  std::int64_t min_cells_longest = 20;   ///< at least this many cells along the longest side
  std::int64_t cell_budget = 4'000'000;  ///< at most this many cells in the model's bounding box
  /// The B-Rep vertices (model units, the grid's frame). When given, the size may shrink by up to
  /// `max_shrink` (and within the budget) to one that puts strictly more vertex coordinates on
  /// grid planes (see `commensurate_cell_size`): a 4 x 2 x 2 assembly with faces at y = 0.5 and
  /// 1.5 gets 1/6 instead of 1/5, and every vertex lands on a node.
  std::vector<Vec3> plane_points;
  double max_shrink = 0.8;  ///< smallest allowed ratio of the commensurate size to the feature size
};

/// The chosen size and why.
struct ResolutionChoice {
  double cell_size = 0.0;            ///< model units
  std::int64_t estimated_cells = 0;  ///< cells in the model's bounding box at that size
  bool limited_by_budget = false;    ///< the feature rule wanted smaller cells than the budget allows
  bool commensurate = false;         ///< shrunk so that more vertices lie on grid planes
  std::string reason;                ///< one sentence for the user
};

/// Chooses the cell size from the B-Rep's figures. Never throws for a valid `stats`.
ResolutionChoice choose_resolution(const BRepStats& stats, const ResolutionOptions& options = {});

}  // namespace hexembed
