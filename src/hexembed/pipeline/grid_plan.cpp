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

std::vector<Vec3> valence_points(const BRep& brep) {
  std::vector<Vec3> out;
  for (VertexId v = 0; v < brep.num_vertices(); ++v) {
    const Vertex& vx = brep.vertices[static_cast<std::size_t>(v)];
    bool boundary = false;
    for (CurveId c : vx.curves)
      for (SurfaceId s : brep.curves[static_cast<std::size_t>(c)].surfaces)
        boundary = boundary || brep.surfaces[static_cast<std::size_t>(s)].outer == kNone;
    const std::size_t volumes = vx.stars.size() + (boundary ? 1 : 0);
    if (vertex_valence(brep, v) > 6 || volumes > 8) out.push_back(brep.vertex_point(v));
  }
  return out;
}

bool wants_enrichment(const MeshOptions& o, const BRepStats& stats, const std::optional<ResolutionChoice>& resolution) {
  if (o.method != MeshMethod::Embed) return false;
  if (o.cell_size > 0 || o.cells > 0) return o.min_cell_size > 0;
  if (o.min_cell_size > 0 || o.max_cell_size > 0) return true;
  // A uniform resolution that resolves every feature within the cell budget is kept (today's mesh).
  if (resolution) return resolution->limited_by_budget;
  const double h = feature_cell(stats);
  return std::max(stats.total_volume, 0.0) / (h * h * h) > static_cast<double>(o.hex_budget);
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

namespace {

/// The base cells plan_adaptive_grid tries, finest first: the cell that puts a third of the budget
/// in the model and at most a budget of cells in its box, then coarser by a factor of sqrt(3) up to
/// 20 cells along the longest side (all within the feature rule). A cell size, cells or
/// max_cell_size of the options is the only candidate.
std::vector<double> base_cell_candidates(const BRepStats& stats, const MeshOptions& o) {
  const Vec3 box = stats.box.size();
  const double longest = box.maxCoeff();
  if (o.max_cell_size > 0) return {o.max_cell_size};
  if (o.cell_size > 0) return {o.cell_size};
  if (o.cells > 0) return {longest / static_cast<double>(o.cells)};
  const double volume = std::max(stats.total_volume, 1e-300);
  const double budget = static_cast<double>(o.hex_budget);
  const double coarsest = longest / 20.0;
  double h0 = std::max(std::cbrt(3.0 * volume / budget), std::cbrt(box.prod() / budget));
  h0 = std::clamp(h0, feature_cell(stats), coarsest);
  std::vector<double> out{h0};
  for (double h = h0 * std::sqrt(3.0); h < coarsest * (1.0 + 1e-9) && out.size() < 6; h *= std::sqrt(3.0))
    out.push_back(h);
  return out;
}

/// A base grid and how far its refinement gets within the budget.
struct Descent {
  double smallest_cell = 0.0;
  double estimated_hexes = 0.0;
};

/// From the base grid `base`, one level finer (a third) at a time towards `finest_wanted` while
/// the field wants it and the estimate stays within `budget`.
Descent descend(const BRepQuery& query, const Grid& base, const SizeField& field, double finest_wanted, double budget,
                const AdaptiveGridOptions& options) {
  Descent d;
  d.smallest_cell = base.spacing();
  d.estimated_hexes = estimated_hexes(query, base, {}, options);
  while (d.smallest_cell > finest_wanted * (1.0 + 1e-9)) {
    const double next = std::max(finest_wanted, d.smallest_cell / 3.0);
    const double hexes = estimated_hexes(query, base, requests_from_size_field(field, base, next), options);
    if (hexes > budget) break;
    d.smallest_cell = next;
    d.estimated_hexes = hexes;
  }
  return d;
}

}  // namespace

AdaptivePlan plan_adaptive_grid(const BRepQuery& query, const BRepStats& stats, const MeshOptions& o,
                                const GridInput& input, const GridOptions& first) {
  AdaptivePlan plan;
  const AdaptiveGridOptions grid_options = adaptive_grid_options(o, run_hook(o));
  const double volume = std::max(stats.total_volume, 1e-300);
  const double budget = static_cast<double>(o.hex_budget);
  // Step 1: the candidate base cells, finest first.
  const std::vector<double> candidates = base_cell_candidates(stats, o);
  // Step 2: the size field, from the coarsest candidate down to the deepest level below the finest.
  SizeFieldOptions so;
  so.min_size = std::max(o.min_cell_size, candidates.front() / std::pow(3.0, o.max_refinement_levels));
  so.max_size = candidates.back();
  so.progress = run_hook(o);
  plan.field = measure_size_field(query.brep(), query, so);
  plan.finest_wanted = std::max(so.min_size, summarize(plan.field).smallest);
  const bool user_resolution = (o.cell_size > 0 || o.cells > 0) && o.min_cell_size <= 0;
  if (user_resolution) plan.finest_wanted = candidates.front();  // pillows only
  // Step 3: each base cell descends as far as the budget allows; the one reaching the smallest cell
  // wins, the finer base on a tie. A base reaching what the field wants ends the search.
  bool chosen = false;
  for (const double h0 : candidates) {
    GridOptions go = first;
    go.cells = 0;
    go.cell_size = h0;
    const Grid base = make_grid(input.points, input.normals, go);
    const Descent d = descend(query, base, plan.field, plan.finest_wanted, budget, grid_options);
    if (!chosen || d.smallest_cell < plan.smallest_cell * (1.0 - 1e-9)) {
      plan.base_cell = base.spacing();
      plan.smallest_cell = d.smallest_cell;
      plan.estimated_hexes = d.estimated_hexes;
      chosen = true;
    }
    if (d.smallest_cell <= plan.finest_wanted * (1.0 + 1e-9)) break;
  }
  const double f = std::min(plan.finest_wanted, plan.base_cell);
  plan.uniform_hexes = volume / (f * f * f);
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
  // Step 3: enrichment, on the adaptive grid's base cell; valence enrichment alone keeps the
  // uniform resolution and refines nothing.
  const std::vector<Vec3> pillows = o.method == MeshMethod::Embed ? valence_points(brep) : std::vector<Vec3>{};
  if (!pillows.empty() && !plan.first.plane_points.empty()) {
    // Each such vertex weighs more than all the others together in the choice of the planes.
    std::vector<Vec3> weighted;
    for (const Vec3& p : pillows) weighted.insert(weighted.end(), brep.vertices.size() + 1, p);
    weighted.insert(weighted.end(), plan.first.plane_points.begin(), plan.first.plane_points.end());
    plan.first.plane_points = std::move(weighted);
  }
  if (wants_enrichment(o, stats, plan.uniform)) {
    plan.adaptive = plan_adaptive_grid(query, stats, o, input, plan.first);
  } else if (!pillows.empty()) {
    MeshOptions at_uniform = o;
    if (plan.uniform) at_uniform.cell_size = plan.uniform->cell_size;
    plan.adaptive = plan_adaptive_grid(query, stats, at_uniform, input, plan.first);
  }
  if (plan.adaptive) {
    plan.adaptive->pillow_points = pillows;
    plan.first.cells = 0;
    plan.first.cell_size = plan.adaptive->base_cell;
  }
  return plan;
}

}  // namespace hexembed
