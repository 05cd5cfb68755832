#pragma once
/// @file grid_plan.hpp
/// Which grid a run takes: the uniform one of `choose_resolution`, or an adaptive grid (local
/// enrichment, docs/enrichment.md) with its base cell, smallest cell and the size field that refines
/// it. `mesh_model` follows the plan; `hexembed info` prints it before any meshing.

#include "hexembed/brep/measure.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/brep/size_field.hpp"
#include "hexembed/embed/resolution.hpp"
#include "hexembed/grid/adaptive_grid.hpp"
#include "hexembed/grid/grid.hpp"
#include "hexembed/pipeline/options.hpp"
#include "hexembed/pipeline/placements.hpp"

#include <optional>

namespace hexembed {

/// Whether the run uses local enrichment: with a cell size or cells only when `min_cell_size` is
/// set; else when a min/max cell size is given; else, with the uniform choice `resolution` (set
/// unless the options give a cell size or cells), when the cell budget bounds it (the feature rule
/// wants smaller cells than the budget allows); without one, when a uniform grid fine enough for
/// the smallest feature (two cells across it, at least 20 along the longest side) would put more
/// than `hex_budget` hexes in the model. Never for an in-out baseline.
bool wants_enrichment(const MeshOptions& options, const BRepStats& stats,
                      const std::optional<ResolutionChoice>& resolution);

/// The adaptive grid planned for a run.
struct AdaptivePlan {
  double base_cell = 0.0;        ///< the base grid's cell, the largest (model units)
  double smallest_cell = 0.0;    ///< no refinement below (model units)
  double finest_wanted = 0.0;    ///< the finest cell the size field asks for (within the deepest level)
  double estimated_hexes = 0.0;  ///< hexes in the model at the smallest cell (`estimated_hexes`)
  /// Hexes of a uniform grid capturing the same features: the model's volume over the finest cell's.
  double uniform_hexes = 0.0;
  SizeField field;  ///< the size field (model units), clamped to [deepest level, base cell]
  /// Valence enrichment: the vertices (model units) whose node the grid pillows (`valence_points`).
  std::vector<Vec3> pillow_points;
};

/// The vertices whose node needs valence enrichment (docs/enrichment.md, "Valence enrichment"):
/// more than 6 curve ends (a grid node has 6 edges) or more volumes than a node's 8 octants hold (8,
/// or 7 and the outside). Model units, vertex order.
std::vector<Vec3> valence_points(const BRep& brep);

/// The options of the adaptive grids of a run (`max_refinement_levels`, the hook).
AdaptiveGridOptions adaptive_grid_options(const MeshOptions& options, const ProgressFn& hook = {});

/// The hexes an adaptive grid over `base` refined by `requests` would put in the model, estimated
/// before the grid is built: the tree's leaves (RefinementTree) level by level, each counted with
/// its template's hexes, times the share of that level's leaves whose centre lies in the model (up
/// to 400 leaves sampled evenly per level with BRepQuery::locate). Throws what
/// RefinementTree::build throws.
double estimated_hexes(const BRepQuery& query, const Grid& base, const std::vector<RefineRequest>& requests,
                       const AdaptiveGridOptions& options);

/// Plans the adaptive grid (`pillow_points` set by the caller). With a user cell size or cells and
/// no `min_cell_size` nothing is refined (the grid only pillows). Otherwise the candidate base cells start at the one
/// that puts a third of the budget in the model and at most a budget of cells in the model's box (every cell of an
/// adaptive grid is stored, outside ones too), within the feature rule, and grow by sqrt(3) up to 20 cells along the
/// longest side; `cell_size`, `cells` or `max_cell_size` set the only candidate. The size field is measured once, down
/// to the deepest level below the finest candidate (and `min_cell_size`). From each base cell, finest first, the
/// smallest cell descends a level (a third) at a time towards the finest the field asks for while the estimate stays
/// within `hex_budget`; the base whose smallest cell is smallest wins (the finer base on a tie), and the search ends at
/// the first base that reaches what the field asks for. `first` is placement 0's grid options (its cell size is
/// ignored), `input` the model's grid input. Deterministic. Throws InvalidInput, Cancelled.
AdaptivePlan plan_adaptive_grid(const BRepQuery& query, const BRepStats& stats, const MeshOptions& options,
                                const GridInput& input, const GridOptions& first);

/// The grid a run takes, planned before any grid is made.
struct GridPlan {
  /// Placement 0's grid options (placements.hpp) with the cell size set: the uniform cell, or the
  /// adaptive grid's base cell.
  GridOptions first;
  /// The uniform resolution `choose_resolution` gives when the options set no cell size or cells.
  std::optional<ResolutionChoice> uniform;
  std::optional<AdaptivePlan> adaptive;  ///< set when the run uses local enrichment
};

/// The plan for `options` on the model of `query` (`stats` its `measure_brep`, `input` its
/// `grid_input`): the uniform resolution, `wants_enrichment`, and then `plan_adaptive_grid`. A
/// model with `valence_points` always takes the adaptive grid (with the embedding method), on the
/// uniform resolution's cell when only the valence asks for it; placement 0's planes then pass
/// through those vertices first (so that each lies on the node its leaves pillow).
/// Throws what plan_adaptive_grid throws.
GridPlan plan_grid(const BRepQuery& query, const BRepStats& stats, const MeshOptions& options, const GridInput& input);

}  // namespace hexembed
