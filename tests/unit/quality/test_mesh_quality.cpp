// Tests of quality/mesh_quality.cpp: the per-hex arrays, the summary and the histogram.

#include "hexembed/quality/mesh_quality.hpp"
#include "hexembed/quality/metrics.hpp"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <numeric>

namespace hexembed {
namespace {

/// n x 1 x 1 unit cubes in a row; hex i's top face sheared by shear[i].
HexMesh row_of_hexes(const std::vector<double>& shear) {
  HexMesh m;
  for (std::size_t i = 0; i < shear.size(); ++i) {
    const auto base = static_cast<Index>(m.nodes.size());
    const double x = 2.0 * static_cast<double>(i);
    const double s = shear[i];
    for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1, 0), Vec3(0, 1, 0), Vec3(s, 0, 1), Vec3(1 + s, 0, 1),
                          Vec3(1 + s, 1, 1), Vec3(s, 1, 1)})
      m.nodes.push_back(p + Vec3(x, 0, 0));
    std::array<Index, 8> h{};
    for (Index k = 0; k < 8; ++k) h[static_cast<std::size_t>(k)] = base + k;
    m.hexes.push_back(h);
    m.hex_volume.push_back(0);
  }
  m.node_owner.assign(m.nodes.size(), EntityRef{Dim::Volume, 0});
  return m;
}

TEST(MeshQuality, SummaryAndHistogram) {
  // Shears 0 (SJ 1), 1 (0.707), 0.5 (0.894) and -3 (1/sqrt(10) = 0.316).
  const HexMesh m = row_of_hexes({0.0, 1.0, 0.5, -3.0});
  const MeshQuality q = measure_quality(m);
  ASSERT_EQ(q.scaled_jacobian.size(), 4u);
  EXPECT_NEAR(q.scaled_jacobian[0], 1.0, 1e-12);
  EXPECT_NEAR(q.scaled_jacobian[3], 1.0 / std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(q.min_scaled_jacobian, 1.0 / std::sqrt(10.0), 1e-12);
  EXPECT_NEAR(q.mean_scaled_jacobian, (1.0 + 1 / std::sqrt(2.0) + 1 / std::sqrt(1.25) + 1 / std::sqrt(10.0)) / 4, 1e-12);
  EXPECT_EQ(q.inverted, 0);
  EXPECT_NEAR(q.max_edge_ratio, std::sqrt(10.0), 1e-12);
  // Bins: [0.3,0.4) one, [0.7,0.8) one, [0.8,0.9) one, [1,1] one.
  const auto& c = q.sj_histogram.counts;
  ASSERT_EQ(c.size(), 12u);
  EXPECT_EQ(std::accumulate(c.begin(), c.end(), std::int64_t{0}), 4);
  EXPECT_EQ(c[4], 1);   // [0.3, 0.4)
  EXPECT_EQ(c[8], 1);   // [0.7, 0.8)
  EXPECT_EQ(c[9], 1);   // [0.8, 0.9)
  EXPECT_EQ(c[11], 1);  // exactly 1
  const std::string text = format_histogram(q.sj_histogram);
  EXPECT_NE(text.find("[ 0.30,  0.40)"), std::string::npos) << text;
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 4);  // empty bins are not printed
}

TEST(MeshQuality, InvertedCountedAndEmptyMeshNeutral) {
  HexMesh m = row_of_hexes({0.0, 0.0});
  std::swap(m.hexes[1][0], m.hexes[1][1]);  // a reflected corner order: negative Jacobians
  std::swap(m.hexes[1][3], m.hexes[1][2]);
  std::swap(m.hexes[1][4], m.hexes[1][5]);
  std::swap(m.hexes[1][7], m.hexes[1][6]);
  const MeshQuality q = measure_quality(m);
  EXPECT_EQ(q.inverted, 1);
  EXPECT_LE(q.min_scaled_jacobian, 0.0);
  EXPECT_EQ(q.sj_histogram.counts[0], 1);
  const MeshQuality e = measure_quality(HexMesh{});
  EXPECT_TRUE(e.scaled_jacobian.empty());
  EXPECT_EQ(e.inverted, 0);
}

TEST(MeshQuality, SameResultWithOneThread) {
  std::vector<double> shear;
  for (int i = 0; i < 5000; ++i) shear.push_back(std::sin(0.37 * i));
  const HexMesh m = row_of_hexes(shear);
  const MeshQuality many = measure_quality(m);
  tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
  const MeshQuality single = measure_quality(m);
  EXPECT_EQ(many.scaled_jacobian, single.scaled_jacobian);
  EXPECT_EQ(many.mean_scaled_jacobian, single.mean_scaled_jacobian);
  EXPECT_EQ(many.sj_histogram.counts, single.sj_histogram.counts);
}

}  // namespace
}  // namespace hexembed
