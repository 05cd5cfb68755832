#include "hexembed/pipeline/grid_plan.hpp"

#include "hexembed/embed/enrich.hpp"
#include "hexembed/grid/refinement_tree.hpp"

#include <algorithm>
#include <cmath>

namespace hexembed {

namespace {

/// The uniform feature rule's cell: two cells across the smallest feature, at least 20 along the
/// longest side (as choose_resolution).
double feature_cell(const BRepStats& stats) {
  const double longest = stats.box.size().maxCoeff();
  const double feature = stats.smallest_feature.size > 0 ? 0.5 * stats.smallest_feature.size : longest;
  return std::min(feature, longest / 20.0);
}

std::vector<Vec3> vertex_points(const BRep& brep) {
  std::vector<Vec3> out;
  out.reserve(brep.vertices.size());
  for (VertexId v = 0; v < brep.num_vertices(); ++v) out.push_back(brep.vertex_point(v));
  return out;
}

}  // namespace

bool wants_enrichment(const MeshOptions& o, const BRepStats& stats, const std::optional<ResolutionChoice>& resolution) {
  if (o.method != MeshMethod::Embed) return false;
  if (o.cell_size > 0 || o.cells > 0) return o.min_cell_size > 0;
  const double h = feature_cell(stats);
  const bool over_budget = std::max(stats.total_volume, 0.0) / (h * h * h) > static_cast<double>(o.hex_budget);
  return over_budget || (resolution && resolution->limited_by_budget) || o.min_cell_size > 0 || o.max_cell_size > 0;
}

AdaptiveGridOptions adaptive_grid_options(const MeshOptions& options, const ProgressFn& hook) {
  AdaptiveGridOptions o;
  o.max_level = options.max_refinement_levels;
  o.progress = hook;
  return o;
}

double estimated_hexes(const BRepQuery& query, const Grid& base, const std::vector<RefineRequest>& requests,
                       const AdaptiveGridOptions& options) {
  const RefinementTree tree = RefinementTree::build(base, requests, options);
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
    for (std::int32_t t : leaves) level_hexes += template_hex_count(tree.pattern(t));
    hexes += level_hexes * static_cast<double>(inside) / static_cast<double>(sampled);
  }
  return hexes;
}

AdaptivePlan plan_adaptive_grid(const BRepQuery& query, const BRepStats& stats, const MeshOptions& o,
                                const GridInput& input, const GridOptions& first) {
  AdaptivePlan plan;
  const AdaptiveGridOptions grid_options = adaptive_grid_options(o, run_hook(o));
  // Step 1: the base cell.
  const Vec3 box = stats.box.size();
  const double longest = box.maxCoeff();
  const double volume = std::max(stats.total_volume, 1e-300);
  const double budget = static_cast<double>(o.hex_budget);
  double h0 = std::max(std::cbrt(3.0 * volume / budget), std::cbrt(box.prod() / budget));
  h0 = std::clamp(h0, feature_cell(stats), longest / 20.0);
  if (o.cell_size > 0) h0 = o.cell_size;
  if (o.cells > 0) h0 = longest / static_cast<double>(o.cells);
  if (o.max_cell_size > 0) h0 = o.max_cell_size;
  GridOptions go = first;
  go.cells = 0;
  go.cell_size = h0;
  const Grid base = make_grid(input.points, input.normals, go);
  plan.base_cell = base.spacing();
  // Step 2: the size field, down to the deepest level below the base cell.
  SizeFieldOptions so;
  so.min_size = std::max(o.min_cell_size, h0 / std::pow(3.0, o.max_refinement_levels));
  so.max_size = h0;
  so.progress = run_hook(o);
  plan.field = measure_size_field(query.brep(), query, so);
  plan.finest_wanted = std::max(so.min_size, summarize(plan.field).smallest);
  const double f = std::min(plan.finest_wanted, h0);
  plan.uniform_hexes = volume / (f * f * f);
  // Step 3: one level finer at a time while the features want it and the estimate fits.
  plan.smallest_cell = h0;
  plan.estimated_hexes = estimated_hexes(query, base, {}, grid_options);
  while (plan.smallest_cell > plan.finest_wanted * (1.0 + 1e-9)) {
    const double next = std::max(plan.finest_wanted, plan.smallest_cell / 3.0);
    const double hexes = estimated_hexes(query, base, requests_from_size_field(plan.field, base, next), grid_options);
    if (hexes > budget) break;
    plan.smallest_cell = next;
    plan.estimated_hexes = hexes;
  }
  return plan;
}

GridPlan plan_grid(const BRepQuery& query, const BRepStats& stats, const MeshOptions& o, const GridInput& input) {
  const BRep& brep = query.brep();
  GridPlan plan;
  // Step 1: the uniform resolution (given, or chosen from the features).
  if (o.cell_size <= 0 && o.cells <= 0) {
    ResolutionOptions ro;
    ro.cell_budget = o.cell_budget;
    if (!o.align && !o.centre_grid) ro.plane_points = vertex_points(brep);  // the model frame is the grid's
    plan.uniform = choose_resolution(stats, ro);
  }
  // Step 2: placement 0 (planes through the vertices unless centred) at that resolution.
  plan.first.align = o.align;
  if (!o.centre_grid) plan.first.plane_points = vertex_points(brep);
  plan.first.cell_size = plan.uniform ? plan.uniform->cell_size : o.cell_size;
  plan.first.cells = o.cells;
  // Step 3: enrichment, on the adaptive grid's base cell.
  if (wants_enrichment(o, stats, plan.uniform)) {
    plan.adaptive = plan_adaptive_grid(query, stats, o, input, plan.first);
    plan.first.cells = 0;
    plan.first.cell_size = plan.adaptive->base_cell;
  }
  return plan;
}

}  // namespace hexembed
