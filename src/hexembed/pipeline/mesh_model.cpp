// The pipeline of `hexembed mesh`: import -> grid -> per placement: base grid (embedding) -> hex mesh
// -> verify -> completion -> verify; then the diagnostics and the report. See mesh_model.hpp.
#include "hexembed/pipeline/mesh_model.hpp"

#include "hexembed/brep/query.hpp"
#include "hexembed/cad/import.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/embed/enrich.hpp"
#include "hexembed/grid/refinement_tree.hpp"
#include "hexembed/pipeline/attempt.hpp"
#include "hexembed/pipeline/placements.hpp"
#include "hexembed/pipeline/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hexembed {

namespace {

std::vector<Vec3> vertex_points(const BRep& brep) {
  std::vector<Vec3> out;
  out.reserve(brep.vertices.size());
  for (VertexId v = 0; v < brep.num_vertices(); ++v) out.push_back(brep.vertex_point(v));
  return out;
}

/// The cell size chosen from the model's features when the options give none (its note is the
/// caller's: enrichment may change it).
std::optional<ResolutionChoice> default_resolution(const MeshRun& run, const BRepStats& stats) {
  const MeshOptions& o = run.options();
  if (o.cell_size > 0 || o.cells > 0) return std::nullopt;
  ResolutionOptions ro;
  ro.cell_budget = o.cell_budget;
  if (!o.align && !o.centre_grid) ro.plane_points = vertex_points(run.brep());  // the model frame is the grid's
  return choose_resolution(stats, ro);
}

/// The hexes an adaptive grid over `base` refined by `requests` would put in the model, estimated
/// before the grid is built: the tree's leaves (RefinementTree) by level, each level's leaves
/// counted with their template's hexes, times the share of that level's leaves whose centre lies
/// in the model (up to 400 leaves sampled evenly per level with BRepQuery::locate).
double estimated_hexes(const BRepQuery& query, const Grid& base, const std::vector<RefineRequest>& requests,
                       const AdaptiveGridOptions& o) {
  const RefinementTree tree = RefinementTree::build(base, requests, o);
  std::vector<std::vector<std::int32_t>> by_level(static_cast<std::size_t>(tree.deepest_level() + 1));
  for (std::int32_t t : tree.leaves_in_order()) by_level[static_cast<std::size_t>(tree.level(t))].push_back(t);
  double hexes = 0.0;
  for (std::size_t level = 0; level < by_level.size(); ++level) {
    const auto& leaves = by_level[level];
    if (leaves.empty()) continue;
    const double h = tree.edge(static_cast<int>(level));
    const std::size_t step = std::max<std::size_t>(1, leaves.size() / 400);
    std::size_t sampled = 0, inside = 0;
    for (std::size_t i = 0; i < leaves.size(); i += step) {
      const Int3& c = tree.coord(leaves[i]);
      const Vec3 centre = base.origin() + h * Vec3(static_cast<double>(c[0]) + 0.5, static_cast<double>(c[1]) + 0.5,
                                                   static_cast<double>(c[2]) + 0.5);
      ++sampled;
      inside += query.locate(base.transform().to_model(centre)) != kNone ? 1 : 0;
    }
    double level_hexes = 0.0;
    for (std::int32_t t : leaves) level_hexes += template_hex_count(tree.pattern(t).kind);
    hexes += level_hexes * static_cast<double>(inside) / static_cast<double>(sampled);
  }
  return hexes;
}

/// Local enrichment (docs/enrichment.md), decided before the grid is made: with an explicit cell
/// size only when `min_cell_size` asks for it; else when a uniform grid fine enough for the
/// smallest feature would hold more than `hex_budget` hexes (the model's volume over the cell's)
/// or the cell budget bounds the resolution (or a min/max cell size is given).
bool wants_enrichment(const MeshOptions& o, const BRepStats& stats, const std::optional<ResolutionChoice>& resolution) {
  if (o.method != MeshMethod::Embed) return false;
  if (o.cell_size > 0 || o.cells > 0) return o.min_cell_size > 0;
  const double longest = stats.box.size().maxCoeff();
  const double h_feature =
      std::min(stats.smallest_feature.size > 0 ? 0.5 * stats.smallest_feature.size : longest, longest / 20.0);
  const double volume = std::max(stats.total_volume, 0.0);
  const bool over_budget = volume / (h_feature * h_feature * h_feature) > static_cast<double>(o.hex_budget);
  return over_budget || resolution->limited_by_budget || o.min_cell_size > 0 || o.max_cell_size > 0;
}

/// The run's enrichment: the size field, the base cell and the smallest cell. The automatic base
/// cell puts a third of the budget in the model (`max_cell_size`, `cell_size` or `cells` when
/// given), within 20 cells along the longest side and the feature rule, and at most a hex budget
/// of cells in the model's box (every cell of an adaptive grid is stored: its memory goes with the
/// box, not the model); the smallest cell then
/// descends a level at a time (a third of the cell) towards the finest the features ask for while
/// the estimated hexes stay within the budget. A note says what was chosen. `first` gets the base
/// cell.
Enrichment plan_enrichment(MeshRun& run, const BRepStats& stats, const GridInput& input, GridOptions& first) {
  const MeshOptions& o = run.options();
  Enrichment en;
  en.rounds = o.refinement_rounds;
  en.grid.max_level = o.max_refinement_levels;
  en.grid.progress = run.hook();
  // Step 1: the base cell.
  const double longest = stats.box.size().maxCoeff();
  const double volume = std::max(stats.total_volume, 1e-300);
  const double feature = stats.smallest_feature.size > 0 ? 0.5 * stats.smallest_feature.size : longest / 20.0;
  const Vec3 box = stats.box.size();
  const double budget = static_cast<double>(o.hex_budget);
  double h0 = std::max(std::cbrt(3.0 * volume / budget), std::cbrt(box.prod() / budget));
  h0 = std::clamp(h0, std::min(feature, longest / 20.0), longest / 20.0);
  if (o.cell_size > 0) h0 = o.cell_size;
  if (o.cells > 0) h0 = longest / static_cast<double>(o.cells);
  if (o.max_cell_size > 0) h0 = o.max_cell_size;
  first.cells = 0;
  first.cell_size = h0;
  const Grid base = make_grid(input.points, input.normals, first);
  // Step 2: the size field, down to the deepest level.
  SizeFieldOptions so;
  so.min_size = std::max(o.min_cell_size, h0 / std::pow(3.0, o.max_refinement_levels));
  so.max_size = h0;
  so.progress = run.hook();
  en.field = measure_size_field(run.brep(), run.query(), so);
  const double finest = std::max(so.min_size, summarize(en.field).smallest);
  // Step 3: one level finer at a time while the features want it and the estimate fits.
  en.min_size = h0;
  double hexes = estimated_hexes(run.query(), base, {}, en.grid);
  while (en.min_size > finest * (1.0 + 1e-9)) {
    const double next = std::max(finest, en.min_size / 3.0);
    const double h = estimated_hexes(run.query(), base, requests_from_size_field(en.field, base, next), en.grid);
    if (h > static_cast<double>(o.hex_budget)) break;
    en.min_size = next;
    hexes = h;
  }
  run.note(MeshNote::Kind::Resolution,
           fmt::format("adaptive grid: base cell {:.4g}, refined where the features want smaller cells down to {:.4g} "
                       "(the finest they ask for: {:.4g}), about {} hexes (budget {})",
                       h0, en.min_size, finest, static_cast<std::int64_t>(hexes), o.hex_budget));
  return en;
}

/// Placement 0: planes through the vertices (unless centred), at the given or chosen resolution.
GridOptions first_grid_options(const BRep& brep, const MeshOptions& o, const std::optional<ResolutionChoice>& chosen) {
  GridOptions go;
  go.align = o.align;
  if (!o.centre_grid) go.plane_points = vertex_points(brep);
  go.cell_size = chosen ? chosen->cell_size : o.cell_size;
  go.cells = o.cells;
  return go;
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
  std::optional<ResolutionChoice> resolution = default_resolution(run, stats);
  GridOptions first = first_grid_options(brep, options, resolution);
  const GridInput input = grid_input(brep);  // once for all placements
  const bool enrich = wants_enrichment(options, stats, resolution);
  if (resolution && !enrich) run.note(MeshNote::Kind::Resolution, resolution->reason);
  if (enrich) run.set_enrichment(plan_enrichment(run, stats, input, first));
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
