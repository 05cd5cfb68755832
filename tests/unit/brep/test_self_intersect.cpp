// The self-intersection check: crossing pairs found on overlapping shells and folded meshes, none on
// closed meshes and on triangles that only touch (neighbours, a corner or an edge on a face, coplanar
// contact); the pair test itself on hand-made configurations; the count independent of the thread
// count and of the triangles' order (checked against a brute-force count over all pairs).
#include "hexembed/brep/self_intersect.hpp"

#include "../cad/mesh_fixtures.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <numeric>
#include <random>

namespace hexembed {
namespace {

using test::TestMesh;

SelfIntersections check(const TestMesh& m, double tol = 0.0) {
  SelfIntersectionOptions o;
  o.tolerance = tol;
  return find_self_intersections(m.points, m.triangles, o);
}

/// Every pair tested: the reference count.
Index brute_force_pairs(const TestMesh& m, double tol) {
  Index n = 0;
  auto corners = [&](const Triangle& t) { return std::array<Vec3, 3>{m.points[t[0]], m.points[t[1]], m.points[t[2]]}; };
  for (std::size_t i = 0; i < m.triangles.size(); ++i)
    for (std::size_t j = i + 1; j < m.triangles.size(); ++j) {
      Vec3 w;
      n += triangles_cross(corners(m.triangles[i]), corners(m.triangles[j]), tol, w) ? 1 : 0;
    }
  return n;
}

std::array<Vec3, 3> tri(Vec3 a, Vec3 b, Vec3 c) { return {a, b, c}; }

TEST(TrianglesCross, PiercingTrianglesCrossAtTheirCommonSegment) {
  const auto a = tri({0, 0, 0}, {2, 0, 0}, {0, 2, 0});
  const auto b = tri({0.5, 0.5, -1}, {0.5, 0.5, 1}, {1.5, -0.5, 0.0});  // through a's plane at z = 0
  Vec3 w;
  ASSERT_TRUE(triangles_cross(a, b, 1e-9, w));
  EXPECT_NEAR(w.z(), 0.0, 1e-12);  // on a's plane
  EXPECT_GE(w.x(), 0.0);
  EXPECT_GE(w.y(), 0.0);
  EXPECT_LE(w.x() + w.y(), 2.0 + 1e-12);  // inside a
}

TEST(TrianglesCross, TouchingIsNotCrossing) {
  const auto a = tri({0, 0, 0}, {2, 0, 0}, {0, 2, 0});
  Vec3 w;
  // A corner resting on a's face, the triangle standing above it.
  EXPECT_FALSE(triangles_cross(a, tri({0.5, 0.5, 0}, {0.5, 0.5, 1}, {1, 0, 1}), 1e-9, w));
  // An edge lying in a's face.
  EXPECT_FALSE(triangles_cross(a, tri({0.2, 0.2, 0}, {1, 0.2, 0}, {0.5, 0.5, 1}), 1e-9, w));
  // Coplanar and overlapping (contact, no crossing).
  EXPECT_FALSE(triangles_cross(a, tri({0.5, 0.5, 0}, {3, 0.5, 0}, {0.5, 3, 0}), 1e-9, w));
  // A shared edge at a sharp angle.
  EXPECT_FALSE(triangles_cross(a, tri({0, 0, 0}, {2, 0, 0}, {1, 0.1, 0.01}), 1e-9, w));
  // Planes crossing, but the triangles beside each other.
  EXPECT_FALSE(triangles_cross(a, tri({3, 3, -1}, {3, 3, 1}, {4, 2, 0}), 1e-9, w));
  // Edges crossing like an X, each triangle's cut ending where the other's starts (a point).
  EXPECT_FALSE(
      triangles_cross(tri({0, 0, 0}, {1, 0, 0}, {0, 1, 0}), tri({0.5, 0, -1}, {0.5, 0, 1}, {0.5, -1, 0}), 1e-9, w));
  // A degenerate triangle (collinear corners) has no plane.
  EXPECT_FALSE(triangles_cross(a, tri({0.5, 0.5, -1}, {0.5, 0.5, 0}, {0.5, 0.5, 1}), 1e-9, w));
}

TEST(TrianglesCross, SharedCornerCrossesOnlyWhenFoldedThrough) {
  const auto a = tri({0, 0, 0}, {2, 0, 0}, {0, 2, 0});
  Vec3 w;
  // Sharing corner (0,0,0) and dipping through a: crosses along a segment from the corner.
  EXPECT_TRUE(triangles_cross(a, tri({0, 0, 0}, {1, 1, 1}, {1, 1, -1}), 1e-9, w));
  // Sharing the corner, on one side of a: a neighbour in a fan.
  EXPECT_FALSE(triangles_cross(a, tri({0, 0, 0}, {1, 1, 1}, {1, -1, 1}), 1e-9, w));
}

TEST(TrianglesCross, ToleranceIgnoresShallowCrossings) {
  const auto a = tri({0, 0, 0}, {2, 0, 0}, {0, 2, 0});
  const auto b = tri({0.5, 0.5, -1e-7}, {0.5, 0.5, 1}, {1.0, 0.2, 1});  // pokes 1e-7 below a
  Vec3 w;
  EXPECT_TRUE(triangles_cross(a, b, 1e-9, w));
  EXPECT_FALSE(triangles_cross(a, b, 1e-6, w));
}

TEST(SelfIntersections, ClosedMeshesHaveNone) {
  for (const TestMesh& m : {test::cube(), test::icosphere(4), test::prism(7), test::hip_roof()}) {
    const SelfIntersections r = check(m);
    EXPECT_EQ(r.crossing_pairs, 0);
    EXPECT_EQ(r.first_a, kNone);
  }
}

TEST(SelfIntersections, TouchingShellsAreNotReported) {
  // Face to face (coplanar contact, different triangulations), along an edge, at a corner.
  for (const Vec3& offset : {Vec3(1, 0.25, 0.25), Vec3(1, 1, 0), Vec3(1, 1, 1)}) {
    TestMesh m = test::cube();
    test::append(m, test::cube(offset, offset == Vec3(1, 0.25, 0.25) ? 0.5 : 1.0));
    EXPECT_EQ(check(m).crossing_pairs, 0) << offset.transpose();
  }
}

TEST(SelfIntersections, OverlappingShellsCrossWhereTheirSurfacesMeet) {
  TestMesh m = test::cube();
  test::append(m, test::cube(Vec3(0.5, 0.3, 0.2)));
  const SelfIntersections r = check(m);
  EXPECT_GT(r.crossing_pairs, 0);
  EXPECT_EQ(r.crossing_pairs, brute_force_pairs(m, 1e-6 * std::sqrt(3.0 * 1.5 * 1.5)));
  ASSERT_NE(r.first_a, kNone);
  EXPECT_LT(r.first_a, r.first_b);
  EXPECT_LT(r.first_a, 12);  // one triangle of each cube
  EXPECT_GE(r.first_b, 12);
  // The point is on both cubes' boundaries: on a face of each.
  auto on_cube_boundary = [](const Vec3& p, const Vec3& lo) {
    const Vec3 q = p - lo;
    const bool inside = (q.array() >= -1e-9).all() && (q.array() <= 1 + 1e-9).all();
    const bool on_face = (q.array().abs() < 1e-9).any() || ((q.array() - 1).abs() < 1e-9).any();
    return inside && on_face;
  };
  EXPECT_TRUE(on_cube_boundary(r.first_point, Vec3::Zero())) << r.first_point.transpose();
  EXPECT_TRUE(on_cube_boundary(r.first_point, Vec3(0.5, 0.3, 0.2))) << r.first_point.transpose();
}

TEST(SelfIntersections, SameCountForAnyThreadCountAndTriangleOrder) {
  TestMesh m = test::icosphere(3);
  test::append(m, test::icosphere(3, Vec3(0.7, 0.2, 0.1)));
  const Index reference = brute_force_pairs(m, 1e-6 * 2.0 * std::sqrt(3.0));  // box about 1.7 x 2 x 2
  const SelfIntersections all = check(m, 1e-6 * 2.0 * std::sqrt(3.0));
  EXPECT_GT(reference, 0);
  EXPECT_EQ(all.crossing_pairs, reference);
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    const SelfIntersections serial = check(m, 1e-6 * 2.0 * std::sqrt(3.0));
    EXPECT_EQ(serial.crossing_pairs, all.crossing_pairs);
    EXPECT_EQ(serial.first_a, all.first_a);
    EXPECT_EQ(serial.first_b, all.first_b);
    EXPECT_EQ(serial.first_point, all.first_point);
  }
  std::vector<std::size_t> order(m.triangles.size());
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), std::mt19937(5));
  TestMesh shuffled = m;
  for (std::size_t i = 0; i < order.size(); ++i) shuffled.triangles[i] = m.triangles[order[i]];
  EXPECT_EQ(check(shuffled, 1e-6 * 2.0 * std::sqrt(3.0)).crossing_pairs, reference);
}

TEST(SelfIntersections, AFoldedFanIsFound) {
  TestMesh m;
  m.points = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0.5, 0.5, -0.5}, {0.5, 0.5, 0.5}};
  // A closed double pyramid over a square (fans to points 5 and 4), then point 5 moved below and
  // beside point 4: its fan folds through the other one (pairs sharing a corner among them).
  m.triangles = {{0, 1, 5}, {1, 2, 5}, {2, 3, 5}, {3, 0, 5}, {1, 0, 4}, {2, 1, 4}, {3, 2, 4}, {0, 3, 4}};
  EXPECT_EQ(check(m).crossing_pairs, 0);
  m.points[5] = {0.9, 0.5, -0.8};  // the upper fan now passes through the lower one
  const SelfIntersections r = check(m);
  EXPECT_GT(r.crossing_pairs, 0);
  EXPECT_EQ(r.crossing_pairs, brute_force_pairs(m, 1e-6 * (Vec3(1, 1, 0.8).norm())));
}

TEST(SelfIntersections, FewerThanTwoTrianglesHaveNone) {
  TestMesh m = test::cube();
  m.triangles.resize(1);
  EXPECT_EQ(check(m).crossing_pairs, 0);
}

}  // namespace
}  // namespace hexembed
