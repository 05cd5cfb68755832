// Tests of quality/inverted_regions.cpp: inverted hexes grouped through shared nodes, each region
// named by its volume and the lowest-dimensional entity its nodes belong to, in a fixed order.

#include "hexembed/quality/inverted_regions.hpp"

#include "hexembed/mesh/structured.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace hexembed {
namespace {

TEST(InvertedRegions, GroupsNamesAndOrdersThem) {
  // A 4 x 4 x 4 box of unit hexes (hex i + 4 (j + 4 k) is cell (i, j, k)). Marked inverted:
  // cells (0,0,0) and (1,0,0) at the corner vertex 0 (one region of 2), cell (3,1,0) on the edge
  // x = 4, z = 0 (curve 5), and cell (2,2,2), whose nodes are all inside.
  const HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(4, 4, 4), {4, 4, 4});
  std::vector<double> sj(m.hexes.size(), 1.0);
  auto cell = [](int i, int j, int k) { return static_cast<std::size_t>(i + 4 * (j + 4 * k)); };
  sj[cell(0, 0, 0)] = -0.5;
  sj[cell(1, 0, 0)] = -0.1;
  sj[cell(3, 1, 0)] = 0.0;  // a zero Jacobian counts as inverted
  sj[cell(2, 2, 2)] = -0.9;
  const std::vector<InvertedRegion> r = inverted_regions(m, sj);
  ASSERT_EQ(r.size(), 3u);
  // Largest first, then by smallest hex: the corner pair, then cell (3,1,0) (hex 7), then hex 42.
  EXPECT_EQ(r[0].hexes, 2);
  EXPECT_DOUBLE_EQ(r[0].worst, -0.5);
  EXPECT_EQ(r[0].worst_hex, static_cast<Index>(cell(0, 0, 0)));
  EXPECT_EQ(r[0].at, (EntityRef{Dim::Vertex, 0}));
  EXPECT_NEAR((r[0].centre - Vec3(1.0, 0.5, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_EQ(r[1].hexes, 1);
  EXPECT_EQ(r[1].at, (EntityRef{Dim::Curve, 5}));
  EXPECT_DOUBLE_EQ(r[1].worst, 0.0);
  EXPECT_EQ(r[2].at, (EntityRef{Dim::Volume, 0}));
  EXPECT_NEAR((r[2].centre - Vec3(2.5, 2.5, 2.5)).norm(), 0.0, 1e-12);
  for (const auto& g : r) EXPECT_EQ(g.volume, 0);
}

TEST(InvertedRegions, HexesSharingOnlyANodeAreOneRegion) {
  // Cells (0,0,0) and (1,1,1) meet at grid node (1,1,1) only.
  const HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(3, 3, 3), {3, 3, 3});
  std::vector<double> sj(m.hexes.size(), 0.8);
  sj[0] = -0.2;
  sj[static_cast<std::size_t>(1 + 3 * (1 + 3 * 1))] = -0.3;
  const auto r = inverted_regions(m, sj);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].hexes, 2);
  EXPECT_DOUBLE_EQ(r[0].worst, -0.3);
}

TEST(InvertedRegions, NoneWhenNothingIsInvertedAndAWrongSizeThrows) {
  const HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), {2, 2, 2});
  EXPECT_TRUE(inverted_regions(m, std::vector<double>(m.hexes.size(), 0.5)).empty());
  EXPECT_THROW(inverted_regions(m, std::vector<double>(3, 0.5)), std::invalid_argument);
}

TEST(LowQualityRegions, HexesBelowTheThresholdAreGroupedTheSameWay) {
  // Hexes at 0.25 and 0.29 at the corner vertex 0 and one at 0.1 inside: below 0.3 they are two
  // regions (the one at the vertex first, being larger); 0.3 itself is not below, nor is 0.5.
  const HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(4, 4, 4), {4, 4, 4});
  std::vector<double> sj(m.hexes.size(), 0.9);
  auto cell = [](int i, int j, int k) { return static_cast<std::size_t>(i + 4 * (j + 4 * k)); };
  sj[cell(0, 0, 0)] = 0.25;
  sj[cell(1, 0, 0)] = 0.29;
  sj[cell(2, 2, 2)] = 0.1;
  sj[cell(3, 3, 3)] = 0.3;
  sj[cell(3, 0, 3)] = 0.5;
  const auto r = low_quality_regions(m, sj, 0.3);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].hexes, 2);
  EXPECT_DOUBLE_EQ(r[0].worst, 0.25);
  EXPECT_EQ(r[0].at, (EntityRef{Dim::Vertex, 0}));
  EXPECT_EQ(r[1].hexes, 1);
  EXPECT_EQ(r[1].at, (EntityRef{Dim::Volume, 0}));
  EXPECT_EQ(r[1].worst_hex, static_cast<Index>(cell(2, 2, 2)));
  EXPECT_TRUE(inverted_regions(m, sj).empty()) << "none of them is inverted";
  EXPECT_THROW(low_quality_regions(m, std::vector<double>(3, 0.5), 0.3), std::invalid_argument);
}

}  // namespace
}  // namespace hexembed
