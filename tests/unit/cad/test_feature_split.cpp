#include "hexembed/cad/feature_split.hpp"

#include "hexembed/core/errors.hpp"
#include "mesh_fixtures.hpp"

#include <gtest/gtest.h>

#include <set>

namespace hexembed {
namespace {

using test::TestMesh;

Index from(const TestMesh& m, Index h) { return m.triangles[h / 3][h % 3]; }
Index to(const TestMesh& m, Index h) { return m.triangles[h / 3][(h % 3 + 1) % 3]; }

FeatureSplit split(const TestMesh& m, double angle) {
  const HalfEdgePairing p = pair_half_edges(m.triangles, static_cast<Index>(m.points.size()));
  EXPECT_EQ(p.open_edges, 0);
  EXPECT_EQ(p.nonmanifold_edges, 0);
  return split_by_features(m.points, m.triangles, p.mate, m.groups, angle);
}

TEST(PairHalfEdges, CubeHasEighteenEdgesAllPaired) {
  const TestMesh m = test::cube();
  const HalfEdgePairing p = pair_half_edges(m.triangles, 8);
  ASSERT_EQ(p.mate.size(), 36u);
  std::set<std::pair<Index, Index>> edges;
  for (Index h = 0; h < 36; ++h) {
    const Index g = p.mate[h];
    ASSERT_NE(g, kNone);
    EXPECT_EQ(p.mate[g], h);
    EXPECT_NE(g / 3, h / 3);
    EXPECT_EQ(from(m, g), to(m, h));  // the cube is consistently oriented
    EXPECT_EQ(to(m, g), from(m, h));
    edges.insert(std::minmax(from(m, h), to(m, h)));
  }
  EXPECT_EQ(edges.size(), 18u);  // 12 cube edges + 6 face diagonals
  EXPECT_EQ(p.open_edges, 0);
  EXPECT_EQ(p.nonmanifold_edges, 0);
}

TEST(PairHalfEdges, CountsOpenAndNonManifoldEdges) {
  TestMesh open = test::cube();
  const Triangle removed = open.triangles.front();
  open.triangles.erase(open.triangles.begin());
  const HalfEdgePairing p = pair_half_edges(open.triangles, 8);
  EXPECT_EQ(p.open_edges, 3);  // the edges of the removed triangle
  EXPECT_EQ(p.nonmanifold_edges, 0);
  const auto e = std::minmax({removed[0], removed[1], removed[2]});
  EXPECT_EQ(p.first_open[0], e.first);  // the smallest edge of the removed triangle
  Index mates = 0;
  for (const Index g : p.mate) mates += g != kNone;
  EXPECT_EQ(mates, 33 - 3);

  // Two cubes sharing the edge x = 1, y = 1 (points shared): that edge is on four triangles.
  TestMesh two = test::cube();
  TestMesh other = test::cube(Vec3(1, 1, 0));
  const auto off = static_cast<Index>(two.points.size());
  test::append(two, other);
  for (Triangle& t : two.triangles)
    for (Index& i : t) {
      if (i >= off && two.points[i] == Vec3(1, 1, 0)) i = 3;
      if (i >= off && two.points[i] == Vec3(1, 1, 1)) i = 7;
    }
  const HalfEdgePairing q = pair_half_edges(two.triangles, static_cast<Index>(two.points.size()));
  EXPECT_EQ(q.nonmanifold_edges, 1);
  EXPECT_EQ(q.first_nonmanifold, (std::array<Index, 2>{3, 7}));
  EXPECT_EQ(q.open_edges, 0);
}

TEST(PairHalfEdges, RejectsIndexOutOfRange) {
  EXPECT_THROW(pair_half_edges({{0, 1, 5}}, 3), InvalidInput);
}

TEST(NonmanifoldPoints, FindsTheCornerTwoCubesShare) {
  TestMesh two = test::cube();
  test::append(two, test::cube(Vec3(1, 1, 1)));
  for (Triangle& t : two.triangles)
    for (Index& i : t)
      if (i >= 8 && two.points[i] == Vec3(1, 1, 1)) i = 7;
  const HalfEdgePairing p = pair_half_edges(two.triangles, static_cast<Index>(two.points.size()));
  ASSERT_EQ(p.open_edges + p.nonmanifold_edges, 0);
  EXPECT_EQ(nonmanifold_points(two.triangles, p.mate, static_cast<Index>(two.points.size())), std::vector<Index>{7});
  const TestMesh one = test::cube();
  EXPECT_TRUE(nonmanifold_points(one.triangles, pair_half_edges(one.triangles, 8).mate, 8).empty());
}

TEST(SplitByFeatures, CubeGivesSixFacesTwelveEdgesEightCorners) {
  const TestMesh m = test::cube();
  const FeatureSplit s = split(m, 30.0);
  EXPECT_EQ(s.num_surfaces, 6);
  EXPECT_EQ(s.feature_edges, 12);
  EXPECT_EQ(s.dropped_feature_edges, 0);
  ASSERT_EQ(s.curves.size(), 12u);
  EXPECT_EQ(s.vertex_points, (std::vector<Index>{0, 1, 2, 3, 4, 5, 6, 7}));
  // The two triangles of each quad (consecutive in the fixture) share a surface; quads do not.
  std::set<Index> seen;
  for (Index q = 0; q < 6; ++q) {
    EXPECT_EQ(s.triangle_surface[2 * q], s.triangle_surface[2 * q + 1]);
    seen.insert(s.triangle_surface[2 * q]);
  }
  EXPECT_EQ(seen.size(), 6u);
  // Each curve is one cube edge (axis-parallel, length 1) between two distinct vertices.
  std::set<std::pair<Index, Index>> ends;
  for (const FeatureCurve& c : s.curves) {
    ASSERT_EQ(c.points.size(), 2u);
    ASSERT_NE(c.start, kNone);
    ASSERT_NE(c.end, kNone);
    EXPECT_EQ(s.vertex_points[c.start], c.points.front());
    EXPECT_EQ(s.vertex_points[c.end], c.points.back());
    EXPECT_DOUBLE_EQ((m.points[c.points[0]] - m.points[c.points[1]]).norm(), 1.0);
    ends.insert(std::minmax(c.start, c.end));
  }
  EXPECT_EQ(ends.size(), 12u);
}

TEST(SplitByFeatures, AngleAboveTheDihedralMergesEverything) {
  const FeatureSplit s = split(test::cube(), 95.0);
  EXPECT_EQ(s.num_surfaces, 1);
  EXPECT_TRUE(s.curves.empty());
  EXPECT_TRUE(s.vertex_points.empty());
}

TEST(SplitByFeatures, PrismGivesThreeSurfacesAndTwoClosedCurves) {
  const int n = 24;  // sides meet at 15 degrees
  const TestMesh m = test::prism(n);
  const FeatureSplit s = split(m, 30.0);
  EXPECT_EQ(s.num_surfaces, 3);
  EXPECT_TRUE(s.vertex_points.empty());
  ASSERT_EQ(s.curves.size(), 2u);
  for (const FeatureCurve& c : s.curves) {
    EXPECT_EQ(c.start, kNone);
    EXPECT_EQ(c.end, kNone);
    ASSERT_EQ(c.points.size(), static_cast<std::size_t>(n + 1));
    EXPECT_EQ(c.points.front(), c.points.back());
    const double z = m.points[c.points.front()].z();
    for (const Index p : c.points) EXPECT_EQ(m.points[p].z(), z);  // a cap rim
  }
  EXPECT_NE(m.points[s.curves[0].points[0]].z(), m.points[s.curves[1].points[0]].z());
  // With a feature angle below 15 degrees every side is its own surface: n + 2 surfaces; each of the
  // 2 n rim points ends three curves (two rim segments and a vertical edge).
  const FeatureSplit fine = split(m, 10.0);
  EXPECT_EQ(fine.num_surfaces, n + 2);
  EXPECT_EQ(fine.vertex_points.size(), static_cast<std::size_t>(2 * n));
  EXPECT_EQ(fine.curves.size(), static_cast<std::size_t>(3 * n));
}

TEST(SplitByFeatures, GroupsSplitASmoothSphere) {
  TestMesh m = test::icosphere(2);
  EXPECT_EQ(split(m, 30.0).num_surfaces, 1);
  EXPECT_TRUE(split(m, 30.0).curves.empty());
  // Group by the side of a tilted plane the centroid is on.
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Triangle& tr = m.triangles[t];
    const Vec3 c = (m.points[tr[0]] + m.points[tr[1]] + m.points[tr[2]]) / 3.0;
    m.groups.push_back(c.dot(Vec3(0.123, 0.057, 1.0)) > 0.031 ? 1 : 0);
  }
  const FeatureSplit s = split(m, 30.0);
  EXPECT_EQ(s.num_surfaces, 2);
  ASSERT_EQ(s.surface_group.size(), 2u);
  EXPECT_NE(s.surface_group[0], s.surface_group[1]);
  ASSERT_EQ(s.curves.size(), 1u);  // the seam between the hemispheres: closed, no corner
  EXPECT_EQ(s.curves[0].start, kNone);
  EXPECT_EQ(s.curves[0].points.front(), s.curves[0].points.back());
  EXPECT_TRUE(s.vertex_points.empty());
}

TEST(SplitByFeatures, CreaseFadingOutMakesNoCurve) {
  // The ridge turns by 60 degrees, the hips by 30.4, the base edges by 150 and 175: with 45 degrees the
  // roof is one surface around the ridge, which has the roof on both sides.
  const TestMesh m = test::hip_roof();
  const FeatureSplit s = split(m, 45.0);
  EXPECT_EQ(s.num_surfaces, 2);
  EXPECT_EQ(s.feature_edges, 5);
  EXPECT_EQ(s.dropped_feature_edges, 1);
  ASSERT_EQ(s.curves.size(), 1u);  // the base rectangle
  EXPECT_EQ(s.curves[0].points.size(), 5u);
  EXPECT_EQ(s.curves[0].start, kNone);
  EXPECT_TRUE(s.vertex_points.empty());
  // Below 30.4 degrees the hips are features too: 5 surfaces, the ridge ends are corners.
  const FeatureSplit t = split(m, 20.0);
  EXPECT_EQ(t.num_surfaces, 5);
  EXPECT_EQ(t.dropped_feature_edges, 0);
  EXPECT_EQ(t.vertex_points.size(), 6u);
  EXPECT_EQ(t.curves.size(), 9u);
}

TEST(SplitByFeatures, RejectsInconsistentOrientation) {
  TestMesh m = test::cube();
  std::swap(m.triangles[0][1], m.triangles[0][2]);
  const HalfEdgePairing p = pair_half_edges(m.triangles, 8);
  EXPECT_THROW(split_by_features(m.points, m.triangles, p.mate, {}, 30.0), InvalidInput);
}

}  // namespace
}  // namespace hexembed
