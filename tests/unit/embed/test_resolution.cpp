#include "hexembed/embed/resolution.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace hexembed;

namespace {

BRepStats stats_of(const Vec3& size, double feature) {
  BRepStats s;
  s.box.lo = Vec3::Zero();
  s.box.hi = size;
  s.diagonal = size.norm();
  s.smallest_feature.size = feature;
  s.smallest_feature.kind = "thin wall";
  return s;
}

double cells_in_box(const Vec3& size, double h) {
  double n = 1;
  for (int a = 0; a < 3; ++a) n *= std::max(1.0, std::ceil(size[a] / h));
  return n;
}

}  // namespace

TEST(Resolution, SmallestFeatureSpansTwoCells) {
  const auto s = stats_of(Vec3(10, 6, 3), 0.6);
  const auto c = choose_resolution(s);
  EXPECT_DOUBLE_EQ(c.cell_size, 0.3);
  EXPECT_FALSE(c.limited_by_budget);
  EXPECT_NE(c.reason.find("smallest feature"), std::string::npos) << c.reason;
}

TEST(Resolution, AtLeastTheMinimumCellsAlongTheLongestSide) {
  const auto s = stats_of(Vec3(2, 1.5, 1), 1.0);  // a plain box: its smallest feature is its thickness
  const auto c = choose_resolution(s);
  EXPECT_DOUBLE_EQ(c.cell_size, 2.0 / 20.0);
  EXPECT_NE(c.reason.find("20 cells"), std::string::npos) << c.reason;
}

TEST(Resolution, BudgetCapsTheCellCount) {
  const auto s = stats_of(Vec3(100, 100, 100), 0.01);  // would want 1e12 cells
  ResolutionOptions o;
  o.cell_budget = 1'000'000;
  const auto c = choose_resolution(s, o);
  EXPECT_TRUE(c.limited_by_budget);
  EXPECT_LE(cells_in_box(s.box.size(), c.cell_size), 1'000'000.0);
  EXPECT_GT(cells_in_box(s.box.size(), c.cell_size * 0.98), 1'000'000.0) << "the budget is used, not wasted";
  EXPECT_EQ(c.estimated_cells, static_cast<std::int64_t>(cells_in_box(s.box.size(), c.cell_size)));
  EXPECT_NE(c.reason.find("budget"), std::string::npos) << c.reason;
}

TEST(Resolution, ShrinksToPutTheVerticesOnGridPlanes) {
  // two_boxes: 4 x 2 x 2 with faces at y = 0.5 and 1.5; 20 cells along x gives 0.2, where those
  // faces sit half way between grid planes; 1/6 puts every vertex on a node.
  const auto s = stats_of(Vec3(4, 2, 2), 0.5);
  ResolutionOptions o;
  for (double x : {0.0, 2.0, 4.0})
    for (double y : {0.0, 0.5, 1.5, 2.0})
      for (double z : {0.0, 2.0}) o.plane_points.emplace_back(x, y, z);
  const auto c = choose_resolution(s, o);
  EXPECT_NEAR(c.cell_size, 1.0 / 6, 1e-12);
  EXPECT_TRUE(c.commensurate);
  EXPECT_NE(c.reason.find("vertex coordinates"), std::string::npos) << c.reason;
  // Not below max_shrink of the feature size, and not when the budget already limits the size.
  o.max_shrink = 0.9;
  EXPECT_DOUBLE_EQ(choose_resolution(s, o).cell_size, 0.2);
  o.max_shrink = 0.8;
  o.cell_budget = 1000;
  const auto b = choose_resolution(s, o);
  EXPECT_TRUE(b.limited_by_budget);
  EXPECT_FALSE(b.commensurate);
}
