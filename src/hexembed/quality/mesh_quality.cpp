#include "hexembed/quality/mesh_quality.hpp"

#include "hexembed/quality/metrics.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace hexembed {

MeshQuality measure_quality(const HexMesh& mesh) {
  MeshQuality q;
  const auto n = static_cast<std::size_t>(mesh.num_hexes());
  q.scaled_jacobian.resize(n);
  q.condition.resize(n);
  q.edge_ratio.resize(n);
  // Step 1: the metrics per hex (independent: any thread order gives the same arrays).
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) {
    std::array<Vec3, 8> p;
    for (int k = 0; k < 8; ++k) p[static_cast<std::size_t>(k)] = mesh.nodes[static_cast<std::size_t>(mesh.hexes[i][static_cast<std::size_t>(k)])];
    q.scaled_jacobian[i] = hex_scaled_jacobian(p);
    q.condition[i] = hex_condition(p);
    q.edge_ratio[i] = hex_edge_ratio(p);
  });
  // Step 2: the summary, in index order (a fixed summation order: deterministic).
  q.sj_histogram.edges = {-1.0, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0 - 1e-9, 1.0};
  q.sj_histogram.counts.assign(q.sj_histogram.edges.size() - 1, 0);
  if (n == 0) return q;
  double sum = 0.0;
  q.min_scaled_jacobian = 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double s = q.scaled_jacobian[i];
    sum += s;
    q.min_scaled_jacobian = std::min(q.min_scaled_jacobian, s);
    q.max_condition = std::max(q.max_condition, q.condition[i]);
    q.max_edge_ratio = std::max(q.max_edge_ratio, q.edge_ratio[i]);
    q.inverted += s <= 0.0 ? 1 : 0;
    const auto& e = q.sj_histogram.edges;
    auto bin = static_cast<std::size_t>(std::upper_bound(e.begin(), e.end(), s) - e.begin());
    bin = std::clamp<std::size_t>(bin, 1, e.size() - 1) - 1;
    ++q.sj_histogram.counts[bin];
  }
  q.mean_scaled_jacobian = sum / static_cast<double>(n);
  return q;
}

std::string format_histogram(const Histogram& h, int bar_width) {
  std::string out;
  const std::int64_t top = h.counts.empty() ? 0 : *std::max_element(h.counts.begin(), h.counts.end());
  for (std::size_t i = 0; i < h.counts.size(); ++i) {
    if (h.counts[i] == 0) continue;
    const bool last = i + 1 == h.counts.size();
    const auto bar = static_cast<int>(std::ceil(static_cast<double>(bar_width) * static_cast<double>(h.counts[i]) /
                                                static_cast<double>(std::max<std::int64_t>(top, 1))));
    out += fmt::format("  [{:5.2f}, {:5.2f}{} {:>10}  {}\n", h.edges[i], h.edges[i + 1], last ? "]" : ")", h.counts[i],
                       std::string(static_cast<std::size_t>(bar), '#'));
  }
  return out;
}

}  // namespace hexembed
