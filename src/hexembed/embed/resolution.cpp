#include "hexembed/embed/resolution.hpp"

#include "hexembed/grid/grid.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace hexembed {

ResolutionChoice choose_resolution(const BRepStats& stats, const ResolutionOptions& options) {
  ResolutionChoice out;
  const Vec3 size = stats.box.size();
  const double longest = size.maxCoeff();
  auto cells_at = [&](double h) {
    double n = 1;
    for (int a = 0; a < 3; ++a) n *= std::max(1.0, std::ceil(size[a] / h));
    return n;
  };
  // Step 1: the feature rule and the minimum resolution.
  const double feature = stats.smallest_feature.size;
  const double h_feature = feature > 0 ? feature / options.cells_per_feature : longest;
  const double h_min_res = longest / static_cast<double>(std::max<std::int64_t>(1, options.min_cells_longest));
  double h = std::min(h_feature, h_min_res);
  std::string why = h_feature <= h_min_res
                        ? fmt::format("the smallest feature ({}, {:.4g}) spans {:g} cells",
                                      stats.smallest_feature.kind.empty() ? "feature" : stats.smallest_feature.kind,
                                      feature, options.cells_per_feature)
                        : fmt::format("{} cells along the longest side ({:.4g})", options.min_cells_longest, longest);
  // Step 2: the budget (bisection on h: cells_at is monotone).
  if (cells_at(h) > static_cast<double>(options.cell_budget)) {
    double lo = h, hi = longest;
    for (int it = 0; it < 100; ++it) {
      const double mid = 0.5 * (lo + hi);
      (cells_at(mid) > static_cast<double>(options.cell_budget) ? lo : hi) = mid;
    }
    out.limited_by_budget = true;
    why = fmt::format("the cell budget of {} cells (the smallest feature, {:.4g}, would want {:.4g})",
                      options.cell_budget, feature, h);
    h = hi;
  }
  // Step 3: a slightly smaller size that puts more vertices on grid planes (never past the budget).
  if (!options.plane_points.empty() && !out.limited_by_budget) {
    const CommensurateSize c = commensurate_cell_size(options.plane_points, h, options.max_shrink * h);
    if (c.cell_size < h && cells_at(c.cell_size) <= static_cast<double>(options.cell_budget)) {
      why += fmt::format(
          " ({:.4g}), shrunk so that grid planes pass through {} of the {} vertex coordinates ({} at {:.4g})", h,
          c.on_planes, 3 * options.plane_points.size(), points_on_planes(options.plane_points, h), h);
      h = c.cell_size;
      out.commensurate = true;
    }
  }
  out.cell_size = h;
  out.estimated_cells = static_cast<std::int64_t>(cells_at(h));
  out.reason = fmt::format("cell size {:.4g} chosen from {}", h, why);
  return out;
}

}  // namespace hexembed
