// Tests of quality/metrics.cpp: Verdict's hex metrics on known elements, as a table with
// tolerances (the values follow from the definitions by hand; see each row's comment).

#include "hexembed/quality/metrics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace hexembed {
namespace {

using Hex = std::array<Vec3, 8>;

/// An axis-parallel box with sides a, b, c (VTK order).
Hex box(double a, double b, double c) {
  return {Vec3(0, 0, 0), Vec3(a, 0, 0), Vec3(a, b, 0), Vec3(0, b, 0),
          Vec3(0, 0, c), Vec3(a, 0, c), Vec3(a, b, c), Vec3(0, b, c)};
}

/// The unit cube with its top face shifted by s along x (a shear).
Hex sheared(double s) {
  Hex h = box(1, 1, 1);
  for (int i = 4; i < 8; ++i) h[static_cast<std::size_t>(i)].x() += s;
  return h;
}

Hex transformed(const Hex& h, double scale, const Eigen::Matrix3d& r, const Vec3& t) {
  Hex out;
  for (std::size_t i = 0; i < 8; ++i) out[i] = scale * (r * h[i]) + t;
  return out;
}

struct Row {
  std::string name;
  Hex hex;
  double sj, condition, edge_ratio;  // expected; +inf allowed
  double tol;
};

const double kInf = std::numeric_limits<double>::infinity();

std::vector<Row> table() {
  Hex inverted = box(1, 1, 1);
  inverted[6] = Vec3(0.2, 0.2, 0.2);  // a corner pushed through the opposite one
  Hex collapsed = box(1, 1, 1);
  collapsed[1] = collapsed[0];  // a zero-length edge
  Hex mirrored = box(1, 1, 1);
  for (auto& p : mirrored) p.x() = -p.x();  // left-handed corner order: every Jacobian negative
  return {
      // The unit cube: every metric 1.
      {"unit cube", box(1, 1, 1), 1.0, 1.0, 1.0, 1e-12},
      // Right angles: SJ 1. Condition at every corner diag(2,1,1): sqrt(6) * 1.5 / 3. Edge ratio 2.
      {"box 2x1x1", box(2, 1, 1), 1.0, std::sqrt(6.0) * 1.5 / 3.0, 2.0, 1e-12},
      // Shear s = 1: the corners and the centre have unit edges (1,0,0), (0,1,0), (1,0,1)/sqrt2:
      // det = 1/sqrt(2). Condition of [[1,0,1],[0,1,0],[0,0,1]]: |A|_F = 2, |A^-1|_F = 2: 4/3.
      // Edges 1 and sqrt(2): ratio sqrt(2).
      {"shear 1", sheared(1.0), 1.0 / std::sqrt(2.0), 4.0 / 3.0, std::sqrt(2.0), 1e-12},
      // Shear 0.5: 1/sqrt(1.25). Condition of [[1,0,.5],[0,1,0],[0,0,1]]: |A|^2 = 3.25 = |A^-1|^2.
      {"shear 0.5", sheared(0.5), 1.0 / std::sqrt(1.25), 3.25 / 3.0, std::sqrt(1.25), 1e-12},
      // Inverted and degenerate elements: SJ <= 0, condition infinite.
      {"inverted corner", inverted, -kInf, kInf, -1, 0},
      {"collapsed edge", collapsed, -1.0, kInf, kInf, 1e-12},
      {"mirrored", mirrored, -1.0, kInf, 1.0, 1e-12},
  };
}

TEST(HexMetrics, TableOfKnownElements) {
  for (const Row& r : table()) {
    SCOPED_TRACE(r.name);
    const double sj = hex_scaled_jacobian(r.hex);
    if (r.sj == -kInf) EXPECT_LE(sj, 0.0);  // only the sign is known
    else EXPECT_NEAR(sj, r.sj, r.tol);
    const double c = hex_condition(r.hex);
    if (std::isinf(r.condition)) EXPECT_TRUE(std::isinf(c));
    else EXPECT_NEAR(c, r.condition, r.tol);
    if (r.edge_ratio > 0) {
      const double e = hex_edge_ratio(r.hex);
      if (std::isinf(r.edge_ratio)) EXPECT_TRUE(std::isinf(e));
      else EXPECT_NEAR(e, r.edge_ratio, r.tol);
    }
  }
}

TEST(HexMetrics, InvariantUnderRigidMotionAndScale) {
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (const Row& row : table()) {
    if (!(hex_scaled_jacobian(row.hex) > 0)) continue;
    SCOPED_TRACE(row.name);
    const Hex moved = transformed(row.hex, 3.5, r, Vec3(-4, 10, 2));
    EXPECT_NEAR(hex_scaled_jacobian(moved), hex_scaled_jacobian(row.hex), 1e-12);
    EXPECT_NEAR(hex_condition(moved), hex_condition(row.hex), 1e-9);
    EXPECT_NEAR(hex_edge_ratio(moved), hex_edge_ratio(row.hex), 1e-12);
  }
}

TEST(HexMetrics, CornerValuesOfAUnitCubeAndAShear) {
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(corner_scaled_jacobian(box(1, 1, 1), i), 1.0, 1e-12) << i;
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(corner_scaled_jacobian(sheared(1.0), i), 1.0 / std::sqrt(2.0), 1e-12) << i;
  // Moving one corner inwards lowers the value at that corner only among the corners not adjacent.
  Hex h = box(1, 1, 1);
  h[0] = Vec3(0.3, 0.3, 0.3);
  EXPECT_LT(corner_scaled_jacobian(h, 0), 1.0);
  EXPECT_NEAR(corner_scaled_jacobian(h, 6), 1.0, 1e-12);  // the opposite corner's edges are untouched
}

}  // namespace
}  // namespace hexembed
