#include "hexembed/embed/vertex_star_geometry.hpp"

#include "hexembed/brep/primitives.hpp"
#include "hexembed/core/errors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace hexembed {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(VertexStarGeometry, BoxCorners) {
  const Vec3 lo(-1.0, 0.0, 2.0), hi(2.0, 1.5, 3.0);
  const Vec3 centre = 0.5 * (lo + hi);
  for (int d : {1, 2, 3}) {
    const BRep b = box_brep(lo, hi, d);
    for (VertexId v = 0; v < b.num_vertices(); ++v) {
      const Vec3 p = b.vertex_point(v);
      ASSERT_EQ(b.vertices[v].stars.size(), 1u);
      const StarGeometry g = star_geometry(b, v, b.vertices[v].stars[0], 0.1);
      EXPECT_EQ(g.volume, 0);
      ASSERT_EQ(g.ends.size(), 3u);
      ASSERT_EQ(g.sectors.size(), 3u);
      // The outward diagonal of the corner (independent of the star code).
      Vec3 out;
      for (int a = 0; a < 3; ++a) out[a] = p[a] > centre[a] ? 1.0 : -1.0;
      for (std::size_t i = 0; i < 3; ++i) {
        const CurveEndGeometry& e = g.ends[i];
        // V_G along a box edge, pointing into the box from the corner.
        const Vec3 other = b.vertex_point(e.at_start ? b.curves[e.curve].end : b.curves[e.curve].start);
        EXPECT_NEAR((e.direction - (other - p).normalized()).norm(), 0.0, 1e-12);
        EXPECT_NEAR((e.point - (p + 0.1 * e.direction)).norm(), 0.0, 1e-12);
        EXPECT_DOUBLE_EQ(e.arc_length, 0.1);
        const SurfaceSectorGeometry& s = g.sectors[i];
        const CurveEndGeometry& e1 = g.ends[(i + 1) % 3];
        EXPECT_NEAR(s.theta, kPi / 2, 1e-12);
        // T_G: the face diagonal between the two curves.
        EXPECT_NEAR((s.bisector - (e.direction + e1.direction).normalized()).norm(), 0.0, 1e-12);
        // Normal: perpendicular to both curves, pointing away from the box.
        EXPECT_NEAR(std::abs(s.normal.dot(e.direction)), 0.0, 1e-12);
        EXPECT_NEAR(std::abs(s.normal.dot(e1.direction)), 0.0, 1e-12);
        EXPECT_NEAR(s.normal.norm(), 1.0, 1e-12);
        EXPECT_GT(s.normal.dot(out), 0.9);
        EXPECT_GE(s.triangles, 1);
        // Counter-clockwise about the outward direction.
        EXPECT_GT(e.direction.cross(e1.direction).dot(out), 0.0);
      }
      EXPECT_EQ(vertex_star_geometry(b, v, 0.1).size(), 1u);
    }
  }
}

TEST(VertexStarGeometry, CurvePointClampsAndFollowsPolyline) {
  // A bent polyline (no surfaces needed): (0,0,0) -> (1,0,0) -> (1,2,0).
  BRep b;
  b.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 2, 0)};
  Curve c;
  c.points = {0, 1, 2};
  b.curves.push_back(c);
  CurveEndGeometry g = curve_end_geometry(b, 0, true, 1.5);
  EXPECT_NEAR((g.direction - Vec3(1, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((g.point - Vec3(1, 0.5, 0)).norm(), 0.0, 1e-15);
  g = curve_end_geometry(b, 0, false, 0.5);
  EXPECT_NEAR((g.direction - Vec3(0, -1, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((g.point - Vec3(1, 1.5, 0)).norm(), 0.0, 1e-15);
  g = curve_end_geometry(b, 0, true, 10.0);  // clamped at the far end
  EXPECT_NEAR((g.point - Vec3(1, 2, 0)).norm(), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(g.arc_length, 3.0);
  EXPECT_THROW((void)curve_end_geometry(b, 1, true, 1.0), InvalidInput);
}

TEST(VertexStarGeometry, UnevenFanBisector) {
  // A corner of a box whose faces are split into d x d quads: the sector fans hold 1 or 2
  // triangles of different angles; theta and the bisector must still be exact.
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 3, 0.5), 4);
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    const StarGeometry g = star_geometry(b, v, b.vertices[v].stars[0], 0.05);
    for (std::size_t i = 0; i < 3; ++i) {
      EXPECT_NEAR(g.sectors[i].theta, kPi / 2, 1e-12);
      const Vec3 want = (g.ends[i].direction + g.ends[(i + 1) % 3].direction).normalized();
      EXPECT_NEAR((g.sectors[i].bisector - want).norm(), 0.0, 1e-12);
    }
  }
}

}  // namespace
}  // namespace hexembed
