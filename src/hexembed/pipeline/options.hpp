#pragma once
/// @file options.hpp
/// What `mesh_model` (mesh_model.hpp) is asked to do: every option of `hexembed mesh` that affects
/// the mesh (the output files and their formats are the caller's), the progress and cancel hooks,
/// and the notes the run makes on its way.

#include "hexembed/cad/import.hpp"
#include "hexembed/complete/complete.hpp"
#include "hexembed/core/progress.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace hexembed {

/// How the base grid is made.
enum class MeshMethod {
  Embed,           ///< the paper's feature embedding: vertices (4.1), curves (4.2), surfaces (4.3), volumes (4.4)
  InOutInside,     ///< baseline (paper Fig. 3): cells whose centre is inside
  InOutIntersect,  ///< baseline (paper Fig. 3): inside plus the cells the boundary passes through
};

/// Where the pipeline stops.
enum class MeshStage {
  Base,   ///< the embedded grid itself (paper section 4)
  Final,  ///< completed (paper section 5): boundary sheets, projection, smoothing and untangling
};

/// A message of the run for the user, in the order the run makes it: what a command line prints as
/// it goes (the warnings at the end are data of MeshResult instead).
struct MeshNote {
  enum class Kind {
    Resolution,    ///< the cell size chosen from the model (`text` is ResolutionChoice::reason)
    Tessellation,  ///< the finer CAD tessellation for projection had other entities; the first one is used
    Placement,     ///< a grid placement is not kept and the next one is tried (placements.hpp)
  };
  Kind kind = Kind::Resolution;
  std::string text;    ///< one sentence, without a prefix
  int placement = -1;  ///< Placement: the placement given up (0-3); -1 for the other kinds
};

/// Options of `mesh_model`. The defaults are those of `hexembed mesh`. Lengths in model units.
struct MeshOptions {
  /// Cell edge; 0 = from `cells` or, without that, chosen from the model (`choose_resolution`:
  /// the smallest feature spans two cells, within `cell_budget`). At most one of the two is set.
  double cell_size = 0.0;
  std::int64_t cells = 0;  ///< cells along the longest side of the model's box; 0 = see `cell_size`
  MeshMethod method = MeshMethod::Embed;
  MeshStage stage = MeshStage::Final;
  PillowMode pillow = PillowMode::Curves;  ///< final stage: the boundary sheets (complete.hpp)
  double min_quality = 0.3;                ///< final stage: smoothing stops when every hex has this scaled Jacobian
  int max_iterations = 40;  ///< final stage: most optimisation rounds per region and phase (OptimizeOptions)
  bool align = false;  ///< rotate the model to its tightest bounding box first (the grid does not move)
  /// Centre the grid on the model's box; by default grid planes pass through the most B-Rep vertices
  /// and the other placements are tried when that one fails (placements.hpp).
  bool centre_grid = false;
  int placement = -1;                    ///< try only this placement (0-3, see `placement_name`); -1 = each in turn
  double feature_angle_deg = 30.0;       ///< triangle meshes: dihedral angle (degrees) of a feature edge
  double deflection = 0.0;               ///< CAD tessellation chordal deflection; 0 = a tenth of a cell
  std::int64_t cell_budget = 4'000'000;  ///< most cells the automatic resolution may choose
  /// Local enrichment (docs/enrichment.md): an adaptive grid refined where the model's size field
  /// asks for smaller cells, and again where the embedding fails. Without a cell size or cells it is
  /// used when a uniform grid fine enough for every feature would put more than `hex_budget` hexes
  /// in the model; with one, when `min_cell_size` is set.
  /// The smallest cell an adaptive grid may have (model units); 0 = what the features ask for,
  /// within `hex_budget` and `max_refinement_levels`.
  double min_cell_size = 0.0;
  /// The largest cell (the adaptive grid's base cell, model units); 0 = chosen from `hex_budget`.
  double max_cell_size = 0.0;
  /// Most hexes an adaptive base mesh may have (estimated before the grid is built: the
  /// smallest cells are given up level by level until the estimate fits).
  std::int64_t hex_budget = 1'500'000;
  int max_refinement_levels = 6;  ///< levels of 3-refinement below the base cell (27 hexes each)
  int refinement_rounds = 3;      ///< refine-and-embed-again rounds where the embedding fails
  /// CAD assemblies whose solids overlap: an input error, or cut (cad/import.hpp: ImportOptions::overlaps).
  OverlapPolicy overlaps = OverlapPolicy::Error;
  std::vector<std::string> overlap_priority;  ///< solid names that keep the overlaps, first first
  /// The file the B-Rep was imported from (set by the `mesh_model` overload that takes a path). When
  /// it is a CAD file, the final stage re-tessellates it finer for the projection (with
  /// `import_options`); it also names the model in messages and is the report's "input".
  std::filesystem::path source;
  /// Called by every stage with its name and a fraction in [0, 1]; returning false cancels the run
  /// (Cancelled is thrown at the stage's next safe point). May be empty.
  ProgressFn progress;
  /// Asked between stages and at every progress report; returning true cancels the run (Cancelled).
  /// May be empty. Both hooks are called on the calling thread or on worker threads of a stage.
  std::function<bool()> cancel;
  /// Called with each note as the run makes it (they are also in MeshResult::notes). May be empty.
  std::function<void(const MeshNote&)> on_note;
  /// Called during long phases of the final stage (untangling, quality optimisation) with what
  /// they have reached so far, e.g. "12 inverted, worst SJ -0.021, energy 3.1e+04", on the
  /// calling thread. May be empty.
  std::function<void(const std::string&)> on_status;
};

/// "embed", "inout-inside", "inout-intersect" (the names `hexembed mesh --method` takes).
std::string_view method_name(MeshMethod method);
/// "base", "final".
std::string_view stage_name(MeshStage stage);
/// "curves", "surfaces", "none".
std::string_view pillow_name(PillowMode pillow);

/// The method, stage or sheet mode of a name above. Throw InvalidInput naming the value and the
/// names known.
MeshMethod parse_method(std::string_view name);
MeshStage parse_stage(std::string_view name);
PillowMode parse_pillow(std::string_view name);

/// Throws InvalidInput, naming the option as `hexembed mesh` spells it, for: a cell size or
/// deflection that is negative or not finite, cells or a cell budget below 1 when set, both a cell
/// size and cells, min_quality outside [-1, 1], max_iterations below 0, a placement outside -1..3,
/// a feature angle outside [0, 180] degrees, a negative or non-finite min/max cell size or a min
/// above the max, a hex budget below 1, refinement levels outside 0..12, negative refinement
/// rounds. `mesh_model` calls it first.
void validate_mesh_options(const MeshOptions& options);

/// The import options that go with `options` (cell size, cells, deflection, feature angle, overlaps), with
/// `progress` as their hook: what the `mesh_model` overload with a path imports with, and what the
/// finer tessellation for projection starts from.
ImportOptions import_options(const MeshOptions& options, ProgressFn progress = {});

/// One hook for the stages from `options.progress` and `options.cancel`: false (cancel) when
/// `cancel` says so or `progress` returns false. Empty when both are.
ProgressFn run_hook(const MeshOptions& options);

/// Throws Cancelled when `options.cancel` says so (between stages).
void check_cancel(const MeshOptions& options);

}  // namespace hexembed
