#include "hexembed/embed/metrics.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/embed/node_graph.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hexembed {

std::vector<double> mu_weights(std::span<const MuCandidate> candidates) {
  const std::size_t n = candidates.size();
  std::vector<double> w(n, 0.0);
  if (n == 0) return w;
  // The limit of eq. 1 when a distance is zero: those candidates share the whole weight.
  std::size_t zeros = 0;
  for (const MuCandidate& c : candidates) {
    if ((c.p_m - c.p_g).squaredNorm() == 0.0) ++zeros;
  }
  if (zeros > 0) {
    for (std::size_t j = 0; j < n; ++j) {
      if ((candidates[j].p_m - candidates[j].p_g).squaredNorm() == 0.0) w[j] = 1.0 / static_cast<double>(zeros);
    }
    return w;
  }
  double sum = 0.0;
  for (std::size_t j = 0; j < n; ++j) {
    w[j] = 1.0 / (candidates[j].p_m - candidates[j].p_g).squaredNorm();
    sum += w[j];
  }
  for (double& x : w) x /= sum;
  return w;
}

double mu_value(const Vec3& v_m, const Vec3& v_g, double weight) {
  const double nm = v_m.norm(), ng = v_g.norm();
  if (nm == 0.0 || ng == 0.0) return 0.0;
  const double dot = std::clamp(v_m.dot(v_g) / (nm * ng), -1.0, 1.0);
  return dot * weight;
}

std::vector<double> mu_metric(std::span<const MuCandidate> candidates) {
  std::vector<double> w = mu_weights(candidates);
  for (std::size_t j = 0; j < w.size(); ++j) w[j] = mu_value(candidates[j].v_m, candidates[j].v_g, w[j]);
  return w;
}

std::array<double, 6> half_edge_mu(const Vec3& node, double h, const Vec3& curve_dir, const Vec3& curve_point) {
  if (!(h > 0.0)) throw InvalidInput(fmt::format("half_edge_mu: cell size {} is not positive", h));
  std::array<MuCandidate, 6> c;
  for (int j = 0; j < 6; ++j) {
    const Vec3 d = nodegraph::half_edge_direction(j);
    c[static_cast<std::size_t>(j)] = {d, curve_dir, node + 0.5 * h * d, curve_point};
  }
  const std::vector<double> mu = mu_metric(c);
  std::array<double, 6> out{};
  std::copy(mu.begin(), mu.end(), out.begin());
  return out;
}

int ideal_face_count(double theta) {
  constexpr double pi = std::numbers::pi;
  if (theta <= 0.75 * pi) return 1;
  if (theta <= 1.25 * pi) return 2;
  return 3;
}

Vec3 path_tangent(std::span<const int> faces) {
  Vec3 sum = Vec3::Zero();
  for (int q : faces) sum += nodegraph::quarter_face_tangent(q);
  const double n = sum.norm();
  // Cancelling tangents (|sum| tiny against the face count) have no direction.
  if (faces.empty() || n <= 1e-12 * static_cast<double>(faces.size())) return Vec3::Zero();
  return sum / n;
}

double path_metric(const Vec3& t_g, const Vec3& t_p, int j, int num_faces) {
  const double dot = mu_value(t_g, t_p, 1.0);
  return (1.0 + 0.5 * dot) / (1.5 * (1.0 + std::abs(static_cast<double>(j - num_faces))));
}

std::vector<Pairing> rank_pairings(std::span<const std::array<double, 6>> mu, std::size_t max_count,
                                   std::span<const std::uint8_t> allowed) {
  const std::size_t k = mu.size();
  if (k > 6) {
    throw InvalidInput(fmt::format("rank_pairings: {} curve ends cannot be paired with the 6 edges of a grid node", k));
  }
  if (!allowed.empty() && allowed.size() != k) {
    throw InvalidInput(fmt::format("rank_pairings: {} allowed masks for {} curve ends", allowed.size(), k));
  }
  // Step 1: every injective assignment, depth first (so already in lexicographic order).
  std::vector<Pairing> all;
  std::vector<int> cur;
  cur.reserve(k);
  auto recurse = [&](auto&& self, unsigned used, double score) -> void {
    const std::size_t i = cur.size();
    if (i == k) {
      all.push_back({cur, score});
      return;
    }
    for (int h = 0; h < 6; ++h) {
      if (used & (1u << h)) continue;
      if (!allowed.empty() && !(allowed[i] & (1u << h))) continue;
      cur.push_back(h);
      self(self, used | (1u << h), score + mu[i][static_cast<std::size_t>(h)]);
      cur.pop_back();
    }
  };
  recurse(recurse, 0u, 0.0);
  // Step 2: best first; sums quantised to 1e-12 so that near-equal sums (rounding noise of the
  // summation order) count as ties, broken by the sequence (a transitive, deterministic order).
  auto key = [](double s) { return std::llround(s * 1e12); };
  std::stable_sort(all.begin(), all.end(), [&](const Pairing& a, const Pairing& b) {
    const long long ka = key(a.score), kb = key(b.score);
    if (ka != kb) return ka > kb;
    return a.half_edge < b.half_edge;
  });
  if (all.size() > max_count) all.resize(max_count);
  return all;
}

}  // namespace hexembed
