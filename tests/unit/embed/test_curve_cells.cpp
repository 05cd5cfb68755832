// Cells and faces at curve edges (paper 4.2, Fig. 9, eq. 3).
#include "hexembed/brep/primitives.hpp"
#include "hexembed/embed/curve_cells.hpp"
#include "hexembed/embed/edge_star.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace hexembed;

namespace {
constexpr double kPi = 3.14159265358979323846;

DihedralFrame frame_about_x(double theta, double bisector_angle) {
  DihedralFrame f;
  f.tangent = Vec3::UnitX();
  f.theta = theta;
  f.bisector = Vec3(0, std::cos(bisector_angle), std::sin(bisector_angle));
  f.into_a = Vec3(0, std::cos(bisector_angle - theta / 2), std::sin(bisector_angle - theta / 2));
  f.into_b = Vec3(0, std::cos(bisector_angle + theta / 2), std::sin(bisector_angle + theta / 2));
  return f;
}
}  // namespace

TEST(CurveCells, DihedralFrameOfABoxEdgeIsARightAngleWithAnInwardBisector) {
  const BRep box = box_brep(Vec3(0, 0, 0), Vec3(2, 1, 1), 2);
  const BRepQuery query(box);
  const CurveSides sides(box);
  for (CurveId c = 0; c < box.num_curves(); ++c) {
    const Curve& cv = box.curves[static_cast<std::size_t>(c)];
    const Vec3 mid = 0.5 * (box.points[static_cast<std::size_t>(cv.points.front())] +
                            box.points[static_cast<std::size_t>(cv.points.back())]);
    const DihedralFrame f = sides.frame(query, c, 0, mid);
    EXPECT_NEAR(f.theta, kPi / 2, 1e-9) << "curve " << c;
    // The bisector points into the box: a point just along it from the edge is inside.
    const Vec3 probe = mid + 0.01 * f.bisector;
    EXPECT_EQ(query.locate(probe), 0) << "curve " << c;
    EXPECT_NEAR(f.bisector.dot(f.tangent), 0.0, 1e-9);
    EXPECT_NEAR(f.into_a.dot(f.into_b), 0.0, 1e-9);
  }
}

TEST(CurveCells, IdealRunHasJCellsCentredOnTheBisector) {
  // eq. 3: theta <= 3pi/4 -> 1 cell, up to 5pi/4 -> 2, above -> 3.
  struct Case {
    double theta, bisector;
    int count, first;
  };
  const Case cases[] = {
      {kPi / 2, kPi / 4, 1, 0},            // convex 90 degrees, bisector in quadrant 0 (+y+z)
      {kPi / 2, 5 * kPi / 4, 1, 2},        // the same edge seen from the opposite quadrant
      {kPi, kPi / 2, 2, 0},                // flat: two cells either side of the +z face
      {3 * kPi / 2, kPi / 4 + kPi, 3, 1},  // concave 270 degrees: three cells centred on quadrant 2
  };
  for (const Case& c : cases) {
    const CellRun run = ideal_run(frame_about_x(c.theta, c.bisector), 0);
    EXPECT_EQ(run.count, c.count) << c.theta;
    EXPECT_EQ(run.first, c.first) << c.theta;
  }
}

TEST(CurveCells, RankedRunsAreAllTwelveDistinctRunsIdealFirst) {
  const auto runs = ranked_runs(frame_about_x(kPi / 2, kPi / 4), 0);
  std::set<std::pair<int, int>> seen;
  for (const CellRun& r : runs) seen.insert({r.first, r.count});
  EXPECT_EQ(seen.size(), 12u);
  EXPECT_EQ(runs[0].count, 1);
  EXPECT_EQ(runs[1].count, 1) << "other single cells come before runs of the wrong length";
}

TEST(CurveCells, RunFacesBoundTheRun) {
  const Grid grid(Vec3::Zero(), 1.0, {4, 4, 4});
  const GridIndex e = Grid::edge_id(grid.node_id(1, 2, 2), 0);
  const auto faces = edge_faces(grid, e);
  const auto rf = run_faces(grid, e, {1, 2});  // quadrants 1 and 2
  EXPECT_EQ(rf[0], faces[1]);
  EXPECT_EQ(rf[1], faces[3]);
}
