#include "hexembed/pipeline/attempt.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/core/memory.hpp"
#include "hexembed/embed/embed_features.hpp"
#include "hexembed/embed/inout.hpp"
#include "hexembed/mesh/from_embedding.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace hexembed {

namespace {

/// The verifier's options for meshes from the embedding: mesh entity i is B-Rep entity i.
VerifyOptions own_mesh_verify_options() {
  VerifyOptions vo;
  vo.match_by_geometry = false;
  return vo;
}

/// The model's name in messages: its file, or "the model" when it came from memory.
std::string model_name(const MeshOptions& options) {
  return options.source.empty() ? std::string("the model") : options.source.string();
}

/// Step 3: the base grid with ownership, by the feature embedding or an in-out baseline.
EmbedReport embed_base(const MeshRun& run, Embedding& embedding) {
  if (run.baseline()) {
    InOutOptions opt;
    opt.mode = run.options().method == MeshMethod::InOutIntersect ? InOutMode::InsideOrIntersected : InOutMode::Inside;
    opt.progress = run.hook();
    return embed_inout(run.query(), embedding, opt);
  }
  FeatureOptions fo;
  fo.progress = run.hook();
  return embed_features(run.query(), embedding, fo);
}

/// The verifier's verdict and the quality of the attempt's mesh as it is now.
void verify_and_measure(const MeshRun& run, PlacementAttempt& at) {
  at.verify = verify_against_brep(at.mesh, run.brep(), run.query(), own_mesh_verify_options());
  at.quality = measure_quality(at.mesh);
}

/// The settings of the completion from the run's options.
CompleteOptions completion_options(const MeshRun& run) {
  CompleteOptions co;
  co.pillow = run.options().pillow;
  co.smooth.min_quality = run.options().min_quality;
  co.smooth.max_iterations = run.options().max_iterations;
  co.progress = run.hook();
  return co;
}

bool same_entity_counts(const BRep& a, const BRep& b) {
  return a.num_vertices() == b.num_vertices() && a.num_curves() == b.num_curves() &&
         a.num_surfaces() == b.num_surfaces();
}

}  // namespace

MeshRun::MeshRun(const BRep& brep, const BRepQuery& query, const MeshOptions& options, RunReport& report)
    : brep_(brep), query_(query), options_(options), report_(report), hook_(run_hook(options)) {}

void MeshRun::begin(const std::string& stage) {
  check_cancel(options_);
  report_.begin(stage);
}

void MeshRun::note(MeshNote::Kind kind, std::string text, int placement) {
  notes_.push_back({kind, std::move(text), placement});
  if (options_.on_note) options_.on_note(notes_.back());
}

const BRep& MeshRun::projection_target(double spacing) {
  const double want = 0.02 * spacing;
  if (!fine_tried_ && is_cad_model(options_.source) && options_.deflection <= 0 &&
      brep_.info.tessellation_deflection > want) {
    fine_tried_ = true;
    ImportOptions fo = import_options(options_, hook_);
    fo.deflection = want;
    fine_ = import_model(options_.source, fo);
    if (!same_entity_counts(*fine_, brep_)) {
      note(MeshNote::Kind::Tessellation, "the finer tessellation has other entities; projecting onto the first one");
      fine_.reset();
    }
  }
  return fine_ ? *fine_ : brep_;
}

bool PlacementAttempt::hopeless() const {
  return std::any_of(embedding.failures.begin(), embedding.failures.end(),
                     [](const EntityDiagnostic& d) { return d.kind == "valence"; });
}

PlacementAttempt run_base(MeshRun& run, int placement, const Grid& grid, bool centred) {
  PlacementAttempt at;
  at.placement = placement;
  at.centred = centred;
  at.grid = grid;
  require_memory(estimate_grid_bytes(grid.num_cells()),
                 fmt::format("a grid of {}x{}x{} cells", grid.cells()[0], grid.cells()[1], grid.cells()[2]));

  // Step 3: the base grid with ownership.
  run.begin("embed");
  Embedding embedding(grid);
  at.embedding = embed_base(run, embedding);

  // Step 4: the hex mesh.
  run.begin("mesh");
  MeshFromEmbeddingOptions mo;
  mo.progress = run.hook();
  at.mesh = mesh_from_embedding(run.brep(), embedding, mo);
  if (at.mesh.num_hexes() == 0)
    throw TopologyError(fmt::format("{}: no cell of the grid lies in the model at cell size {:.4g}; use smaller cells",
                                    model_name(run.options()), grid.spacing()));

  // Step 5: verify topological equivalence of the base mesh, independently of how it was made.
  run.begin("verify");
  verify_and_measure(run, at);
  at.ok = run.baseline() || (at.embedding.ok() && at.verify.ok());
  return at;
}

void complete_attempt(MeshRun& run, PlacementAttempt& at) {
  run.begin("complete");
  const BRep& target = run.projection_target(at.grid.spacing());
  const BRepQuery target_query(target);
  at.completion = complete_mesh(target_query, at.mesh, completion_options(run));
  verify_and_measure(run, at);
  at.ok = (run.baseline() || (at.embedding.ok() && at.verify.ok())) && at.quality.inverted == 0;
}

bool better_attempt(const PlacementAttempt& a, const PlacementAttempt& b) {
  if (a.ok != b.ok) return a.ok;
  if (a.embedding.ok() != b.embedding.ok()) return a.embedding.ok();
  return a.ok && a.off_geometry() < b.off_geometry();
}

}  // namespace hexembed
