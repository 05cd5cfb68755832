#pragma once
/// @file hex_checks.hpp
/// Test helpers for the adaptive grid tests: the trilinear hexahedron's volume and inverse map,
/// written here independently of the library's containment search.

#include "hexembed/core/types.hpp"

#include <Eigen/LU>

#include <array>
#include <cmath>

namespace hexembed::test {

/// Reference corners of the VTK hexahedron.
inline constexpr int kRefCorner[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                         {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

/// The trilinear map of hex `x` at reference point u and its Jacobian matrix.
inline Vec3 trilinear(const std::array<Vec3, 8>& x, const Vec3& u, Eigen::Matrix3d* jac = nullptr) {
  Vec3 p = Vec3::Zero();
  if (jac) jac->setZero();
  for (int i = 0; i < 8; ++i) {
    double w[3], dw[3];
    for (int a = 0; a < 3; ++a) {
      w[a] = kRefCorner[i][a] ? u[a] : 1.0 - u[a];
      dw[a] = kRefCorner[i][a] ? 1.0 : -1.0;
    }
    p += w[0] * w[1] * w[2] * x[i];
    if (jac) {
      jac->col(0) += dw[0] * w[1] * w[2] * x[i];
      jac->col(1) += w[0] * dw[1] * w[2] * x[i];
      jac->col(2) += w[0] * w[1] * dw[2] * x[i];
    }
  }
  return p;
}

/// Exact volume of the trilinear hex (2-point Gauss rule per axis: det J has degree <= 2 per axis).
inline double hex_volume(const std::array<Vec3, 8>& x) {
  const double g[2] = {0.5 - 0.5 / std::sqrt(3.0), 0.5 + 0.5 / std::sqrt(3.0)};
  double v = 0.0;
  for (double a : g)
    for (double b : g)
      for (double c : g) {
        Eigen::Matrix3d j;
        trilinear(x, Vec3(a, b, c), &j);
        v += j.determinant() / 8.0;
      }
  return v;
}

/// Reference coordinates of p in hex x (Newton from the centre); components outside [0, 1] mean p
/// lies outside.
inline Vec3 inverse_trilinear(const std::array<Vec3, 8>& x, const Vec3& p) {
  Vec3 u = Vec3::Constant(0.5);
  for (int it = 0; it < 60; ++it) {
    Eigen::Matrix3d j;
    const Vec3 r = trilinear(x, u, &j) - p;
    const Vec3 step = j.fullPivLu().solve(r);
    if (!step.allFinite()) break;
    u -= step;
    u = u.cwiseMax(-2.0).cwiseMin(3.0);
    if (step.norm() < 1e-13) break;
  }
  return u;
}

/// True when p lies in hex x up to `tol` in reference coordinates.
inline bool hex_contains(const std::array<Vec3, 8>& x, const Vec3& p, double tol = 1e-9) {
  const Vec3 u = inverse_trilinear(x, p);
  return (u.array() >= -tol).all() && (u.array() <= 1.0 + tol).all();
}

}  // namespace hexembed::test
