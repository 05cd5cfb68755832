#include "hexembed/embed/metrics.hpp"

#include "hexembed/core/errors.hpp"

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

std::vector<double> half_edge_mu(std::span<const Vec3> directions, const Vec3& node, double h, const Vec3& curve_dir,
                                 const Vec3& curve_point) {
  if (!(h > 0.0)) throw InvalidInput(fmt::format("half_edge_mu: cell size {} is not positive", h));
  std::vector<MuCandidate> c;
  c.reserve(directions.size());
  for (const Vec3& d : directions) c.push_back({d, curve_dir, node + 0.5 * h * d, curve_point});
  return mu_metric(c);
}

int ideal_face_count(double theta) {
  constexpr double pi = std::numbers::pi;
  if (theta <= 0.75 * pi) return 1;
  if (theta <= 1.25 * pi) return 2;
  return 3;
}

double path_metric(const Vec3& t_g, const Vec3& t_p, int j, int num_faces) {
  const double dot = mu_value(t_g, t_p, 1.0);
  return (1.0 + 0.5 * dot) / (1.5 * (1.0 + std::abs(static_cast<double>(j - num_faces))));
}

std::vector<Pairing> rank_pairings(std::span<const std::vector<double>> mu, std::size_t max_count,
                                   std::span<const std::uint64_t> allowed) {
  const std::size_t k = mu.size();
  const std::size_t m = k == 0 ? 0 : mu[0].size();
  for (const auto& row : mu)
    if (row.size() != m) throw InvalidInput("rank_pairings: rows of mu differ in length");
  if (k > m || m > 64) {
    throw InvalidInput(
        fmt::format("rank_pairings: {} curve ends cannot be paired with the {} edges of a grid node", k, m));
  }
  if (!allowed.empty() && allowed.size() != k) {
    throw InvalidInput(fmt::format("rank_pairings: {} allowed masks for {} curve ends", allowed.size(), k));
  }
  // Step 1: every injective assignment, depth first (so already in lexicographic order).
  std::vector<Pairing> all;
  std::vector<int> cur;
  cur.reserve(k);
  auto recurse = [&](auto&& self, std::uint64_t used, double score) -> void {
    const std::size_t i = cur.size();
    if (i == k) {
      all.push_back({cur, score});
      return;
    }
    for (std::size_t h = 0; h < m; ++h) {
      const std::uint64_t bit = std::uint64_t{1} << h;
      if (used & bit) continue;
      if (!allowed.empty() && !(allowed[i] & bit)) continue;
      cur.push_back(static_cast<int>(h));
      self(self, used | bit, score + mu[i][h]);
      cur.pop_back();
    }
  };
  recurse(recurse, std::uint64_t{0}, 0.0);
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
