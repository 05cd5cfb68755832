// Tests of brep/half_turn.cpp: the turning of arcs on their polylines, which tessellated cylinder
// patches face each other by half a turn, and the smooth rim direction of a faceted half cylinder.

#include "hexembed/brep/half_turn.hpp"

#include "polylines.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace hexembed {
namespace {

/// A cylinder patch (axis z, radius r, height 1) over angles [a0, a0 + span] in n facets, each a quad
/// split in two triangles; surface 0 of the B-Rep. Points 2i (z = 0) and 2i + 1 (z = 1) at angle i.
BRep cylinder_patch(double r, double a0, double span, int n) {
  BRep b;
  for (int i = 0; i <= n; ++i) {
    const double a = a0 + span * i / n;
    b.points.emplace_back(r * std::cos(a), r * std::sin(a), 0.0);
    b.points.emplace_back(r * std::cos(a), r * std::sin(a), 1.0);
  }
  Surface s;
  for (Index i = 0; i < n; ++i) {
    const Index p0 = 2 * i, p1 = 2 * i + 1, q0 = 2 * i + 2, q1 = 2 * i + 3;
    s.triangles.push_back({p0, q0, q1});  // normals outward (away from the axis)
    s.triangles.push_back({p0, q1, p1});
  }
  b.surfaces.push_back(s);
  return b;
}

TEST(HalfTurn, CurveTurningOfInscribedArcs) {
  // Within 1e-12: a polyline of n segments inscribed in an arc turns by (n-1)/n of the arc, and the
  // n/(n-1) scaling gives back the arc's own angle; a straight polyline turns by nothing.
  for (const int n : {2, 6, 12, 40})
    for (const double span : {0.5 * M_PI, M_PI, 1.5 * M_PI}) {
      const BRep b = test::polyline_brep({test::arc_points(2.0, span, n)});
      EXPECT_NEAR(curve_turning(b, b.curves[0]), span, 1e-12) << n << " segments, span " << span;
    }
  const BRep line = test::polyline_brep({{Vec3(0, 0, 0), Vec3(1, 1, 0), Vec3(3, 3, 0)}});
  EXPECT_NEAR(curve_turning(line, line.curves[0]), 0.0, 1e-6);  // acos near 1 is good to 1e-8
  const BRep one = test::polyline_brep({{Vec3(0, 0, 0), Vec3(1, 0, 0)}});
  EXPECT_EQ(curve_turning(one, one.curves[0]), 0.0);
}

TEST(HalfTurn, WhichCylinderPatchesFaceThemselvesByHalfATurn) {
  // The facets' turn is one facet's angle; a half cylinder's extreme facets face each other by
  // pi less that, which counts; 174 degrees (nist_ftc_10's), 120 and 80 do not. Below a quarter
  // turn between the widest normals the facets' turn is not measured (0).
  struct Row {
    double span_deg;
    int facets;
    bool half_turn;
  };
  for (const Row& row : {Row{180, 12, true}, Row{180, 5, true}, Row{200, 10, true}, Row{174, 12, false},
                         Row{120, 6, false}, Row{80, 4, false}}) {
    const double span = row.span_deg * M_PI / 180.0;
    const BRep b = cylinder_patch(3.0, -0.5 * span, span, row.facets);
    const SurfaceFacets f = surface_facets(b, 0);
    EXPECT_NEAR(f.facet_turn, row.span_deg > 90 ? span / row.facets : 0.0, 1e-9) << row.span_deg << " degrees";
    EXPECT_EQ(f.half_turn, row.half_turn) << row.span_deg << " degrees in " << row.facets;
    EXPECT_EQ(f.normals.size(), b.surfaces[0].triangles.size());
    for (const Vec3& n : f.normals) EXPECT_NEAR(n.norm(), 1.0, 1e-12);
  }
}

TEST(HalfTurn, RimOutwardIsTheSmoothSurfacesTangentPastTheRim) {
  // A half cylinder over angles [-90, 90] degrees in 6 facets of 30 degrees. At the rim at +90
  // degrees (the line x = 0, y = 3) the smooth cylinder continues towards -x: that is the
  // direction past the rim. The facet's own in-plane direction is 15 degrees off it.
  const BRep b = cylinder_patch(3.0, -0.5 * M_PI, M_PI, 6);
  const SurfaceFacets f = surface_facets(b, 0);
  const std::size_t last = b.surfaces[0].triangles.size() - 2;  // the last quad's first triangle
  const Index pa = 12, pb = 13;                                 // the rim at +90 degrees
  const Vec3 out = rim_outward(b, b.surfaces[0], f, last, pa, pb);
  EXPECT_NEAR(out.norm(), 1.0, 1e-12);
  EXPECT_NEAR(out.dot(Vec3(-1, 0, 0)), 1.0, 1e-9) << out.transpose();
  // The same at the rim at -90 degrees (points 0, 1), from the first triangle: towards -x too.
  const Vec3 out0 = rim_outward(b, b.surfaces[0], f, 0, 0, 1);
  EXPECT_NEAR(out0.dot(Vec3(-1, 0, 0)), 1.0, 1e-9) << out0.transpose();
}

}  // namespace
}  // namespace hexembed
