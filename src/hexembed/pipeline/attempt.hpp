#pragma once
/// @file attempt.hpp
/// One attempt of the pipeline on one grid placement: the base grid (embedding or an in-out
/// baseline), its hex mesh and the verifier's verdict, then, for the final stage, the completion
/// and the verdict again. `mesh_model` (mesh_model.hpp) runs attempts on the placements of
/// placements.hpp and keeps the best.

#include "hexembed/brep/query.hpp"
#include "hexembed/brep/size_field.hpp"
#include "hexembed/complete/complete.hpp"
#include "hexembed/embed/embedding.hpp"
#include "hexembed/grid/adaptive_grid.hpp"
#include "hexembed/grid/grid.hpp"
#include "hexembed/mesh/hex_mesh.hpp"
#include "hexembed/pipeline/options.hpp"
#include "hexembed/pipeline/run_report.hpp"
#include "hexembed/quality/mesh_quality.hpp"
#include "hexembed/verify/verify.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace hexembed {

/// Local enrichment of a run (docs/enrichment.md): every attempt's grid is refined where the
/// model's size field asks for cells smaller than its base cell (down to `min_size`), and again
/// around the embedding's failures.
struct Enrichment {
  SizeField field;           ///< the model's size field (model units)
  double min_size = 0.0;     ///< no cell smaller than this (model units)
  AdaptiveGridOptions grid;  ///< levels, grading, hex limit
  /// Valence enrichment: vertices (model units) whose nodes the grid pillows (grid_plan.hpp).
  std::vector<Vec3> pillow_points;
  int rounds = 3;  ///< refine-and-embed-again rounds
};

/// What the attempts of one `mesh_model` call share: the model, its query, the options, one hook
/// for every stage (`run_hook`), the run's report (stage times) and notes, and the finer CAD
/// tessellation for projection, made at most once per run. Nothing in it outlives the call.
class MeshRun {
 public:
  /// `brep`, `query` (built on `brep`), `options` and `report` must outlive the run.
  MeshRun(const BRep& brep, const BRepQuery& query, const MeshOptions& options, RunReport& report);

  /// The model being meshed (model units) and its query.
  [[nodiscard]] const BRep& brep() const { return brep_; }
  [[nodiscard]] const BRepQuery& query() const { return query_; }
  /// The run's options.
  [[nodiscard]] const MeshOptions& options() const { return options_; }
  /// The hook every stage gets (`run_hook` of the options; empty when they have none).
  [[nodiscard]] const ProgressFn& hook() const { return hook_; }
  /// The method is an in-out baseline (no claim of equivalence: its verifier findings are not failures).
  [[nodiscard]] bool baseline() const { return options_.method != MeshMethod::Embed; }
  /// Ends the current report stage and starts `stage`; throws Cancelled first when the cancel hook says so.
  void begin(const std::string& stage);
  /// Turns local enrichment on for the attempts that follow.
  void set_enrichment(Enrichment enrichment) { enrichment_ = std::move(enrichment); }
  /// The run's enrichment, nullptr for uniform grids.
  [[nodiscard]] const Enrichment* enrichment() const { return enrichment_ ? &*enrichment_ : nullptr; }
  /// Records a note and passes it to `options.on_note`.
  void note(MeshNote::Kind kind, std::string text, int placement = -1);
  /// The notes so far, in order.
  [[nodiscard]] std::vector<MeshNote>& notes() { return notes_; }
  /// The B-Rep to project a mesh on grid spacing `spacing` onto: the model re-tessellated with a
  /// chordal deflection of 0.02 `spacing` when `options.source` is a CAD file, no deflection was
  /// asked for and the model's own tessellation is coarser (made on the first call that wants it;
  /// a note and the model itself when the finer one has other entity counts); else the model.
  /// Throws what `import_model` throws.
  const BRep& projection_target(double spacing);

 private:
  const BRep& brep_;
  const BRepQuery& query_;
  const MeshOptions& options_;
  RunReport& report_;
  ProgressFn hook_;
  std::vector<MeshNote> notes_;
  std::optional<BRep> fine_;
  bool fine_tried_ = false;
  std::optional<Enrichment> enrichment_;
};

/// One grid placement's result.
struct PlacementAttempt {
  int placement = 0;                             ///< which placement (placements.hpp)
  Grid grid;                                     ///< the placement's grid (the base grid of an adaptive one)
  std::shared_ptr<const AdaptiveGrid> adaptive;  ///< the adaptive grid the mesh was made on (enrichment), else null
  int refinement_rounds = 0;                     ///< embeddings run on adaptive grids (0: uniform)
  bool centred = false;                          ///< the grid is centred on the model's box (no plane points)
  EmbedReport embedding;                         ///< the base grid's per-entity failures (none for a baseline)
  HexMesh mesh;                                  ///< the base mesh, or the completed one once completed
  VerifyReport verify;                       ///< the verifier's findings on `mesh` (mesh entity i is B-Rep entity i)
  std::optional<CompleteReport> completion;  ///< set once completed (final stage)
  MeshQuality quality;                       ///< the quality of `mesh`
  /// Embedded (or a baseline), verified equivalent (embedding only) and, once completed, no inverted hex.
  bool ok = false;
  /// Entities the mesh follows at more than a cell or overhangs (VerifyReport::far_entities and
  /// ::overhangs): a valid mesh with none lies on its geometry everywhere.
  [[nodiscard]] std::size_t off_geometry() const { return verify.far_entities.size() + verify.overhangs.size(); }
  /// The embedding failed because a vertex has more than 6 curves (paper 4.1): no placement can help.
  [[nodiscard]] bool hopeless() const;
};

/// The base mesh on `grid` (report stages "embed", "mesh", "verify"): the feature embedding or the
/// in-out baseline of `run.options().method`, its hex mesh, the verifier (mesh entity i is B-Rep
/// entity i) and the quality. With `run.enrichment()` the embedding runs on `grid` refined where
/// the size field asks and around its failures (embed/enrich.hpp: `embed_enriched`). Throws ResourceError when the
/// grid's cells do not fit in memory (before allocating), TopologyError naming the model when no cell lies in it,
/// Cancelled.
PlacementAttempt run_base(MeshRun& run, int placement, const Grid& grid, bool centred);

/// Completes a valid base mesh (report stage "complete"; paper section 5): sheets, projection onto
/// `run.projection_target`, smoothing and untangling with `run.options()`'s settings, then verifies
/// and measures it again; `ok` then also asks for no inverted hex. Throws Cancelled.
void complete_attempt(MeshRun& run, PlacementAttempt& attempt);

/// A is better than B: valid beats invalid, an embedding that succeeded beats one that failed, and
/// among valid meshes fewer entities off their geometry (a tie is not better: the earlier placement stays).
bool better_attempt(const PlacementAttempt& a, const PlacementAttempt& b);

}  // namespace hexembed
