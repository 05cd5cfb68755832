#include "hexembed/embed/metrics.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/embed/node_star.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <set>

namespace hexembed {
namespace {

constexpr double kPi = std::numbers::pi;

/// The half-edge directions of a Cartesian node (+x, -x, +y, -y, +z, -z).
std::vector<Vec3> cartesian_directions() {
  std::vector<Vec3> d;
  for (const auto& he : NodeStar::octahedron().half_edges()) d.push_back(he.direction);
  return d;
}

TEST(Metrics, MuInRangeAndWeightsSumToOne) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec3 node(u(rng), u(rng), u(rng));
    const double h = 0.1 + std::abs(u(rng));
    const Vec3 dir(u(rng), u(rng), u(rng));
    const Vec3 pg = node + 0.5 * h * dir.normalized() + 0.2 * h * Vec3(u(rng), u(rng), u(rng));
    const auto mu = half_edge_mu(cartesian_directions(), node, h, dir, pg);
    double wsum = 0.0;
    for (int j = 0; j < 6; ++j) {
      EXPECT_GE(mu[j], -1.0);
      EXPECT_LE(mu[j], 1.0);
      // Independent eq. 1 for candidate j.
      const Vec3 vm = cartesian_directions()[static_cast<std::size_t>(j)];
      const Vec3 pm = node + 0.5 * h * vm;
      double denom = 0.0;
      for (int k = 0; k < 6; ++k)
        denom += 1.0 / (node + 0.5 * h * cartesian_directions()[static_cast<std::size_t>(k)] - pg).squaredNorm();
      const double w = (1.0 / (pm - pg).squaredNorm()) / denom;
      wsum += w;
      EXPECT_NEAR(mu[j], vm.dot(dir.normalized()) * w, 1e-12);
    }
    EXPECT_NEAR(wsum, 1.0, 1e-12);
  }
}

TEST(Metrics, MuEqualsWeightWhenAligned) {
  // A curve along +y from the node: mu(+y) = its weight, the largest; mu(-y) < 0; the others 0.
  const Vec3 node(1, 2, 3);
  const double h = 0.5;
  const Vec3 pg = node + Vec3(0, 0.5 * h, 0);  // exactly the +y midpoint: weight 1 (limit of eq. 1)
  auto mu = half_edge_mu(cartesian_directions(), node, h, Vec3(0, 2, 0), pg);
  EXPECT_DOUBLE_EQ(mu[2], 1.0);
  for (int j : {0, 1, 3, 4, 5}) EXPECT_DOUBLE_EQ(mu[j], 0.0);
  // Slightly off the midpoint: mu(+y) = its weight (direction dot = 1).
  const Vec3 pg2 = pg + Vec3(0.01, 0, 0);
  mu = half_edge_mu(cartesian_directions(), node, h, Vec3(0, 1, 0), pg2);
  std::vector<MuCandidate> c;
  for (int j = 0; j < 6; ++j) {
    const Vec3 d = cartesian_directions()[static_cast<std::size_t>(j)];
    c.push_back({d, Vec3(0, 1, 0), node + 0.5 * h * d, pg2});
  }
  const auto w = mu_weights(c);
  EXPECT_DOUBLE_EQ(mu[2], w[2]);
  EXPECT_EQ(std::max_element(mu.begin(), mu.end()) - mu.begin(), 2);
  EXPECT_LT(mu[3], 0.0);
  EXPECT_THROW((void)half_edge_mu(cartesian_directions(), node, 0.0, Vec3(0, 1, 0), pg), InvalidInput);
}

TEST(Metrics, GeneralFormPerCandidatePoints) {
  // 4.3-style use: each candidate has its own projection point; weights normalise over them.
  std::vector<MuCandidate> c{{Vec3(0, 0, 1), Vec3(0, 0, 1), Vec3(0, 0, 0), Vec3(0, 0, 1)},
                             {Vec3(1, 0, 0), Vec3(0, 0, 1), Vec3(0, 0, 0), Vec3(0, 0, 2)}};
  const auto mu = mu_metric(c);
  ASSERT_EQ(mu.size(), 2u);
  EXPECT_NEAR(mu[0], 1.0 / (1.0 + 0.25), 1e-15);  // weights 1 : 1/4
  EXPECT_NEAR(mu[1], 0.0, 1e-15);
  EXPECT_TRUE(mu_metric(std::vector<MuCandidate>{}).empty());
  EXPECT_EQ(mu_value(Vec3::Zero(), Vec3(1, 0, 0), 1.0), 0.0);
}

TEST(Metrics, IdealFaceCountBoundaries) {
  EXPECT_EQ(ideal_face_count(0.1), 1);
  EXPECT_EQ(ideal_face_count(kPi / 2), 1);
  EXPECT_EQ(ideal_face_count(0.75 * kPi), 1);  // the overlap of eq. 3's first two cases -> 1
  EXPECT_EQ(ideal_face_count(std::nextafter(0.75 * kPi, 10.0)), 2);
  EXPECT_EQ(ideal_face_count(kPi), 2);
  EXPECT_EQ(ideal_face_count(1.25 * kPi), 2);
  EXPECT_EQ(ideal_face_count(std::nextafter(1.25 * kPi, 10.0)), 3);
  EXPECT_EQ(ideal_face_count(1.5 * kPi), 3);
  EXPECT_EQ(ideal_face_count(2 * kPi), 3);
}

TEST(Metrics, PathMetricRangeAndMaximum) {
  const NodeStar st = NodeStar::octahedron();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    const Vec3 tg(u(rng), u(rng), u(rng));
    const Vec3 tp(u(rng), u(rng), u(rng));
    const int j = 1 + trial % 3, n = 1 + (trial / 3) % 5;
    const double m = path_metric(tg, tp, j, n);
    EXPECT_GE(m, 0.0);
    EXPECT_LE(m, 1.0);
    // Eq. 2 as printed, up to the constant 1.5.
    const double printed = (1.0 + 0.5 * tg.normalized().dot(tp.normalized())) / (1.0 + std::abs(j - n));
    EXPECT_NEAR(m * 1.5, printed, 1e-12);
  }
  // An aligned path of length J is maximal (m = 1) over every path from +x to +y.
  const Vec3 tg = Vec3(1, 1, 0).normalized();  // the bisector of a quarter disc
  double best = -1.0;
  std::size_t best_len = 0;
  for (const auto& p : st.simple_paths(0, 2)) {
    const auto f = st.path_faces(p);
    const double m = path_metric(tg, st.path_tangent(f), 1, static_cast<int>(f.size()));
    if (m > best) {
      best = m;
      best_len = f.size();
    }
  }
  EXPECT_DOUBLE_EQ(best, 1.0);
  EXPECT_EQ(best_len, 1u);
  // A half disc (J = 2) from +x to -x bisected by +y: best path +x,+y,-x.
  best = -1.0;
  std::vector<int> best_path;
  for (const auto& p : st.simple_paths(0, 1)) {
    const auto f = st.path_faces(p);
    const double m = path_metric(Vec3(0, 1, 0), st.path_tangent(f), 2, static_cast<int>(f.size()));
    if (m > best) {
      best = m;
      best_path = p;
    }
  }
  EXPECT_DOUBLE_EQ(best, 1.0);
  EXPECT_EQ(best_path, (std::vector<int>{0, 2, 1}));
}

TEST(Metrics, RankPairingsCountsAndOrder) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (std::size_t k = 0; k <= 6; ++k) {
    std::vector<std::vector<double>> mu(k, std::vector<double>(6));
    for (auto& row : mu)
      for (double& x : row) x = u(rng);
    const auto all = rank_pairings(mu, 10000);
    std::size_t expected = 1;
    for (std::size_t i = 0; i < k; ++i) expected *= 6 - i;  // 6!/(6-k)!
    EXPECT_EQ(all.size(), expected);
    std::set<std::vector<int>> distinct;
    for (std::size_t r = 0; r < all.size(); ++r) {
      const auto& p = all[r];
      ASSERT_EQ(p.half_edge.size(), k);
      EXPECT_EQ(std::set<int>(p.half_edge.begin(), p.half_edge.end()).size(), k);  // injective
      double s = 0.0;
      for (std::size_t i = 0; i < k; ++i) s += mu[i][p.half_edge[i]];
      EXPECT_NEAR(p.score, s, 1e-12);
      if (r > 0) {
        EXPECT_GE(all[r - 1].score, p.score - 1e-12);
      }
      distinct.insert(p.half_edge);
    }
    EXPECT_EQ(distinct.size(), expected);
    // Capped.
    EXPECT_EQ(rank_pairings(mu, 5).size(), std::min<std::size_t>(5, expected));
  }
  EXPECT_EQ(rank_pairings(std::vector<std::vector<double>>(6, std::vector<double>(6)), 10000).size(), 720u);
  EXPECT_THROW((void)rank_pairings(std::vector<std::vector<double>>(7, std::vector<double>(6)), 10), InvalidInput);
  // A node of valence 7 (a transition or enriched node): 7 ends pair in 7! ways.
  EXPECT_EQ(rank_pairings(std::vector<std::vector<double>>(7, std::vector<double>(7)), 10000).size(), 5040u);
  // Rows of different lengths are refused.
  EXPECT_THROW(
      (void)rank_pairings(std::vector<std::vector<double>>{std::vector<double>(6), std::vector<double>(7)}, 10),
      InvalidInput);
}

TEST(Metrics, RankPairingsTiesAndAllowed) {
  // All-equal mu: every pairing ties, so the order is lexicographic.
  std::vector<std::vector<double>> mu(3, std::vector<double>(6, 0.25));
  const auto all = rank_pairings(mu, 1000);
  ASSERT_EQ(all.size(), 120u);
  for (std::size_t r = 1; r < all.size(); ++r) EXPECT_LT(all[r - 1].half_edge, all[r].half_edge);
  EXPECT_EQ(all.front().half_edge, (std::vector<int>{0, 1, 2}));
  // Allowed masks: end 0 only on +z, end 1 on +x or -x.
  const std::vector<std::uint64_t> allowed{1u << 4, 0b11, 0x3F};
  const auto some = rank_pairings(mu, 1000, allowed);
  EXPECT_EQ(some.size(), 2u * 4u);
  for (const auto& p : some) {
    EXPECT_EQ(p.half_edge[0], 4);
    EXPECT_LT(p.half_edge[1], 2);
  }
  EXPECT_THROW((void)rank_pairings(mu, 10, std::vector<std::uint64_t>{1}), InvalidInput);
}

}  // namespace
}  // namespace hexembed
