#include "hexembed/embed/enrich.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexembed {

std::vector<RefineRequest> requests_from_size_field(const SizeField& field, const Grid& base, double min_size) {
  std::vector<RefineRequest> out;
  const GridTransform& xf = base.transform();
  for (const SizeSource& s : field.sources) {
    if (!(s.size < base.spacing() * (1.0 - 1e-9))) continue;  // the base cell is small enough
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int c = 0; c < 8; ++c) {
      const Vec3 corner((c & 1) ? s.box.hi.x() : s.box.lo.x(), (c & 2) ? s.box.hi.y() : s.box.lo.y(),
                        (c & 4) ? s.box.hi.z() : s.box.lo.z());
      const Vec3 g = xf.to_grid(corner);
      lo = lo.cwiseMin(g);
      hi = hi.cwiseMax(g);
    }
    out.push_back({lo, hi, std::max(s.size, min_size)});
  }
  return out;
}

std::vector<RefineRequest> requests_from_failures(const EmbedReport& report, const BaseGrid& grid, double min_size,
                                                  double refine_factor, double reach_cells) {
  std::vector<RefineRequest> out;
  for (const EntityDiagnostic& d : report.failures) {
    const Vec3 p = grid.transform().to_grid(d.where);
    if (!p.allFinite()) continue;
    const double h = grid.cell_size(grid.containing_cell(p));
    if (h <= min_size * (1.0 + 1e-9)) continue;  // as fine as allowed already
    const double want = std::max(min_size, h / refine_factor);
    const Vec3 reach = Vec3::Constant(reach_cells * h);
    out.push_back({p - reach, p + reach, want});
  }
  return out;
}

EnrichedEmbedding embed_enriched(const BRepQuery& query, const Grid& base, std::vector<RefineRequest> requests,
                                 const EnrichOptions& options) {
  EnrichedEmbedding out;
  const AdaptiveGridOptions grid_options = with_progress(options.grid, options.progress);
  const FeatureOptions features = with_progress(options.features, options.progress);
  const double min_size = base.spacing() / std::pow(3.0, grid_options.max_level);
  for (int round = 0;; ++round) {
    // Step 1: the grid of this round and the embedding on it (from scratch: a finer grid changes
    // every stage's choices near the refined places).
    out.grid = std::make_shared<const AdaptiveGrid>(AdaptiveGrid::build(base, requests, grid_options));
    const BaseGrid grid(out.grid);
    out.embedding = Embedding(grid);
    out.report = embed_features(query, out.embedding, features);
    out.requests = requests;
    out.rounds = round + 1;
    out.failures_per_round.push_back(out.report.failures.size());
    if (out.report.ok() || round >= options.max_rounds) break;
    // Step 2: refine around every failure that can still be refined; none left: stop.
    const std::vector<RefineRequest> more =
        requests_from_failures(out.report, grid, min_size, options.refine_factor, options.reach_cells);
    if (more.empty()) break;
    requests.insert(requests.end(), more.begin(), more.end());
  }
  return out;
}

}  // namespace hexembed
