// Cells and faces at curve edges (paper 4.2, Fig. 9, eq. 3).
#include "hexembed/brep/primitives.hpp"
#include "hexembed/embed/curve_cells.hpp"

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

TEST(CurveCells, RunFacesBoundTheRun) {
  const Grid grid(Vec3::Zero(), 1.0, {4, 4, 4});
  const BaseGrid base(grid);
  const GridIndex e = Grid::edge_id(grid.node_id(1, 2, 2), 0);
  const EdgeRing faces = base.edge_faces(e);
  const auto rf = run_faces(base, e, {1, 2});  // cells 1 and 2
  EXPECT_EQ(rf[0], faces[1]);
  EXPECT_EQ(rf[1], faces[3]);
}
