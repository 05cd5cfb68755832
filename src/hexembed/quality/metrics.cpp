#include "hexembed/quality/metrics.hpp"

#include "hexembed/mesh/hex_mesh.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexembed {

namespace {

double normalized_det(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double den = a.norm() * b.norm() * c.norm();
  return den > 0 ? a.dot(b.cross(c)) / den : -1.0;
}

/// The principal axes at the centre (Verdict's calc_hex_efg 1, 2, 3).
std::array<Vec3, 3> principal_axes(const std::array<Vec3, 8>& p) {
  return {(p[1] - p[0]) + (p[2] - p[3]) + (p[5] - p[4]) + (p[6] - p[7]),
          (p[3] - p[0]) + (p[2] - p[1]) + (p[7] - p[4]) + (p[6] - p[5]),
          (p[4] - p[0]) + (p[5] - p[1]) + (p[6] - p[2]) + (p[7] - p[3])};
}

/// |A|_F |A^-1|_F / 3 for the matrix with columns a, b, c; +inf when det <= 0.
double condition(const Vec3& a, const Vec3& b, const Vec3& c) {
  Eigen::Matrix3d m;
  m.col(0) = a;
  m.col(1) = b;
  m.col(2) = c;
  const double det = m.determinant();
  if (!(det > 0)) return std::numeric_limits<double>::infinity();
  return m.norm() * m.inverse().norm() / 3.0;
}

}  // namespace

double corner_scaled_jacobian(const std::array<Vec3, 8>& p, int corner) {
  const auto& c = kHexCorners[static_cast<std::size_t>(corner)];
  return normalized_det(p[static_cast<std::size_t>(c[1])] - p[static_cast<std::size_t>(c[0])],
                        p[static_cast<std::size_t>(c[2])] - p[static_cast<std::size_t>(c[0])],
                        p[static_cast<std::size_t>(c[3])] - p[static_cast<std::size_t>(c[0])]);
}

double hex_scaled_jacobian(const std::array<Vec3, 8>& p) {
  double out = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 8; ++i) out = std::min(out, corner_scaled_jacobian(p, i));
  const auto x = principal_axes(p);
  return std::min(out, normalized_det(x[0], x[1], x[2]));
}

double hex_condition(const std::array<Vec3, 8>& p) {
  double out = 0.0;
  for (const auto& c : kHexCorners) {
    const Vec3& o = p[static_cast<std::size_t>(c[0])];
    out = std::max(out, condition(p[static_cast<std::size_t>(c[1])] - o, p[static_cast<std::size_t>(c[2])] - o,
                                  p[static_cast<std::size_t>(c[3])] - o));
  }
  const auto x = principal_axes(p);
  return std::max(out, condition(x[0], x[1], x[2]));
}

double hex_edge_ratio(const std::array<Vec3, 8>& p) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const auto& e : kHexEdges) {
    const double l = (p[static_cast<std::size_t>(e[1])] - p[static_cast<std::size_t>(e[0])]).norm();
    lo = std::min(lo, l);
    hi = std::max(hi, l);
  }
  return lo > 0 ? hi / lo : std::numeric_limits<double>::infinity();
}

}  // namespace hexembed
