// The pipeline of `hexembed mesh`: import -> grid -> per placement: base grid (embedding) -> hex mesh
// -> verify -> completion -> verify; then the diagnostics and the report. See mesh_model.hpp.
#include "hexembed/pipeline/mesh_model.hpp"

#include "hexembed/brep/query.hpp"
#include "hexembed/cad/import.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/embed/enrich.hpp"
#include "hexembed/pipeline/attempt.hpp"
#include "hexembed/pipeline/grid_plan.hpp"
#include "hexembed/pipeline/placements.hpp"
#include "hexembed/pipeline/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hexembed {

namespace {

/// The run's enrichment from the plan of grid_plan.hpp, and its note.
Enrichment enrichment_of(MeshRun& run, AdaptivePlan plan) {
  const MeshOptions& o = run.options();
  run.note(MeshNote::Kind::Resolution,
           fmt::format("adaptive grid: base cell {:.4g}, refined where the features want smaller cells down to {:.4g} "
                       "(the finest they ask for: {:.4g}), about {} hexes (budget {})",
                       plan.base_cell, plan.smallest_cell, plan.finest_wanted,
                       static_cast<std::int64_t>(plan.estimated_hexes), o.hex_budget) +
               (plan.pillow_points.empty()
                    ? std::string()
                    : fmt::format("; the nodes of {} vertices pillowed for their valence (more curves or volumes than "
                                  "a grid node holds)",
                                  plan.pillow_points.size())));
  Enrichment en;
  en.field = std::move(plan.field);
  en.min_size = plan.smallest_cell;
  en.grid = adaptive_grid_options(o, run.hook());
  en.pillow_points = std::move(plan.pillow_points);
  en.rounds = o.refinement_rounds;
  return en;
}

void check_placement(const MeshOptions& o, int count) {
  if (o.placement >= count)
    throw InvalidInput(fmt::format("--placement {}: only placements 0 to {} apply here", o.placement, count - 1));
}

/// The embedding's failures with the size to suggest: the smaller of the embedding's (half the
/// cell) and half the entity's own feature (two cells across it).
std::vector<EntityDiagnostic> suggested_diagnostics(const BRep& brep, const BRepStats& stats,
                                                    std::vector<EntityDiagnostic> diagnostics) {
  for (EntityDiagnostic& d : diagnostics) {
    const double f = feature_of(brep, stats, d.entity);
    if (d.suggested_cell_size > 0 && std::isfinite(f) && 0.5 * f < d.suggested_cell_size)
      d.suggested_cell_size = 0.5 * f;
  }
  return diagnostics;
}

std::vector<FeatureBelowCell> below_cell(const std::vector<FeatureSize>& small) {
  std::vector<FeatureBelowCell> out;
  out.reserve(small.size());
  for (const FeatureSize& f : small) out.push_back({f, 0.5 * f.size});
  return out;
}

std::vector<FarFromGeometry> far_from_geometry(const std::vector<FarEntity>& far, double spacing) {
  std::vector<FarFromGeometry> out;
  out.reserve(far.size());
  for (const FarEntity& f : far) out.push_back({f, 0.5 * spacing / std::max(1.0, f.mean_cells)});
  return out;
}

/// The result from the attempt chosen (moved out of it).
MeshResult result_of(const BRep& brep, const BRepStats& stats, PlacementAttempt&& at,
                     const std::vector<FeatureSize>& small) {
  MeshResult r;
  r.mesh = std::move(at.mesh);
  r.grid = at.grid;
  r.adaptive = std::move(at.adaptive);
  r.refinement_rounds = at.refinement_rounds;
  r.placement = at.placement;
  r.centred = at.centred;
  r.quality = std::move(at.quality);
  r.diagnostics = suggested_diagnostics(brep, stats, std::move(at.embedding.failures));
  r.verify = std::move(at.verify);
  r.completion = std::move(at.completion);
  r.features_below_cell = below_cell(small);
  r.far_entities = far_from_geometry(r.verify.far_entities, r.grid.spacing());
  r.overhangs = r.verify.overhangs;
  if (r.inverted()) r.inverted_regions = inverted_regions(r.mesh, r.quality.scaled_jacobian);
  r.ok = at.ok;
  return r;
}

/// Steps 2-6 on an imported model; `report` holds the import's time when there was one.
MeshResult mesh_imported(const BRep& brep, const MeshOptions& options, RunReport report) {
  const BRepQuery query(brep);
  MeshRun run(brep, query, options, report);

  // Step 2: the grid (resolution from the options, or chosen from the B-Rep's features).
  run.begin("grid");
  const BRepStats stats = measure_brep(brep, query);  // features: for the resolution and the warnings
  const GridInput input = grid_input(brep);           // once for all placements
  GridPlan plan = plan_grid(query, stats, options, input);
  std::optional<ResolutionChoice> resolution = plan.uniform;
  GridOptions first = plan.first;
  const bool enrich = plan.adaptive.has_value();
  if (resolution && !enrich) run.note(MeshNote::Kind::Resolution, resolution->reason);
  if (enrich) run.set_enrichment(enrichment_of(run, std::move(*plan.adaptive)));
  if (enrich && resolution) {
    resolution->cell_size = first.cell_size;
    resolution->reason = run.notes().back().text;
  }
  check_placement(options, placement_count(first, options.method));
  // The first placement's grid, made once: its attempt and the quarter-cell offset both use it.
  const Grid first_grid = make_grid(input.points, input.normals, first);
  const std::vector<GridOptions> placements = grid_placements(brep, first, first_grid, options.method);

  // Steps 3-6 per placement. They are compared by the entities off their geometry only where the
  // cell resolves every feature: below that such entities are expected (features_below_cell names
  // them), and another placement trades some for others. Every placement has the first one's
  // spacing, so its features below the cell are the result's (on an adaptive grid: those below its
  // smallest cell).
  const std::vector<FeatureSize> small =
      features_below(stats, enrich ? run.enrichment()->min_size : first_grid.spacing());
  const bool compare_geometry = !run.baseline() && small.empty();
  PlacementAttempt chosen = choose_placement(run, input, placements, first_grid, compare_geometry);

  MeshResult result = result_of(brep, stats, std::move(chosen), small);
  result.smallest_cell = enrich ? run.enrichment()->min_size : first_grid.spacing();
  result.resolution = resolution;
  result.notes = std::move(run.notes());
  result.report = std::move(report);
  result.report.data().update(report_figures(brep, options, result));
  return result;
}

}  // namespace

MeshResult mesh_model(const BRep& brep, const MeshOptions& options) {
  validate_mesh_options(options);
  return mesh_imported(brep, options, RunReport());
}

MeshResult mesh_model(const std::filesystem::path& path, const MeshOptions& options) {
  validate_mesh_options(options);
  MeshOptions with_source = options;
  with_source.source = path;
  RunReport report;
  // Step 1: import into a faceted B-Rep.
  check_cancel(with_source);
  report.begin("import");
  const BRep brep = import_model(path, import_options(with_source, run_hook(with_source)));
  return mesh_imported(brep, with_source, std::move(report));
}

WriteOptions result_write_options(const MeshResult& result, bool binary_msh) {
  auto finite = [](std::vector<double> v) {
    for (double& x : v)
      if (!std::isfinite(x)) x = 1e30;
    return v;
  };
  WriteOptions wo;
  wo.msh.binary = binary_msh;
  wo.vtu.hex_arrays = {{"scaled_jacobian", result.quality.scaled_jacobian},
                       {"condition", finite(result.quality.condition)},
                       {"edge_ratio", finite(result.quality.edge_ratio)}};
  return wo;
}

}  // namespace hexembed
