#pragma once
/// @file polylines.hpp
/// Test helper: bare B-Reps of polylines (the point pool and curves only: no vertices, surfaces or
/// volumes, and not finalized), for what reads curves alone; and points along circular arcs.
/// Header-only.

#include "hexembed/brep/brep.hpp"

#include <cmath>
#include <vector>

namespace hexembed::test {

/// One curve per list of points (curve i through its points in order, appended to the pool).
inline BRep polyline_brep(const std::vector<std::vector<Vec3>>& curves) {
  BRep b;
  for (const auto& pts : curves) {
    Curve c;
    for (const Vec3& p : pts) {
      c.points.push_back(static_cast<Index>(b.points.size()));
      b.points.push_back(p);
    }
    b.curves.push_back(c);
  }
  return b;
}

/// n + 1 points of an arc of radius r in the plane z = 0 about the origin, from angle 0 to `span`.
inline std::vector<Vec3> arc_points(double r, double span, int n) {
  std::vector<Vec3> p;
  for (int i = 0; i <= n; ++i) p.emplace_back(r * std::cos(span * i / n), r * std::sin(span * i / n), 0.0);
  return p;
}

}  // namespace hexembed::test
