#pragma once
/// @file faceted_models.hpp
/// Test helper: small triangle-mesh models generated in code and turned into a B-Rep by the
/// triangle-mesh pipeline (`brep_from_triangles`, feature angle 30 degrees). Header-only: include it
/// only from test executables that link hexembed::cad.

#include "hexembed/cad/import.hpp"

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace hexembed::test {

/// The closed polygon `profile` (u, v; counter-clockwise, convex, so that its end caps are fans from
/// its centroid) extruded along w from 0 to `length`, each point placed in model space by
/// `place(u, v, w)` (a rigid map, so that the triangles keep their orientation).
template <class Place>
BRep faceted_extrusion(const std::vector<std::array<double, 2>>& profile, double length, Place place,
                       const std::string& name) {
  const auto n = static_cast<Index>(profile.size());
  std::array<double, 2> centre{0.0, 0.0};
  for (const auto& p : profile) centre = {centre[0] + p[0] / n, centre[1] + p[1] / n};
  std::vector<Vec3> pts{place(centre[0], centre[1], 0.0), place(centre[0], centre[1], length)};
  for (const auto& p : profile) {
    pts.push_back(place(p[0], p[1], 0.0));
    pts.push_back(place(p[0], p[1], length));
  }
  std::vector<Triangle> tris;
  for (Index i = 0; i < n; ++i) {
    const Index a0 = 2 + 2 * i, a1 = a0 + 1, b0 = 2 + 2 * ((i + 1) % n), b1 = b0 + 1;
    tris.push_back({0, b0, a0});
    tris.push_back({1, a1, b1});
    tris.push_back({a0, b0, b1});
    tris.push_back({a0, b1, a1});
  }
  return brep_from_triangles(std::move(pts), std::move(tris), {}, name);
}

/// A faceted cylinder on the z axis (radius r, height ht, n facets around, its first ring point at
/// `phase` radians), then turned by `tilt` radians about the x axis: two closed curves without
/// vertices (its rims) between three surfaces.
inline BRep faceted_cylinder(double r, double ht, int n, double phase, double tilt = 0.0) {
  std::vector<std::array<double, 2>> ring;
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2.0 * M_PI * i / n;
    ring.push_back({r * std::cos(a), r * std::sin(a)});
  }
  const double c = std::cos(tilt), s = std::sin(tilt);
  return faceted_extrusion(
      ring, ht, [&](double u, double v, double w) { return Vec3(u, c * v - s * w, s * v + c * w); },
      "faceted cylinder");
}

/// A prism: the closed polygon `profile` (y, z; counter-clockwise, convex) extruded along x from 0
/// to `width`.
inline BRep faceted_prism(const std::vector<std::array<double, 2>>& profile, double width) {
  return faceted_extrusion(
      profile, width, [](double u, double v, double w) { return Vec3(w, u, v); }, "faceted prism");
}

/// The profile of a hinge leaf's end (the shape of netgen's hinge where it failed): a bottom line
/// from (0, 0) to the corner (3, 0), where an arc of radius 6 rises at 38 degrees; a vertical side
/// and the top line z = 5, which runs tangentially into a knuckle of radius 2.5 around (0, 2.5)
/// back to the bottom line, also tangentially. At the corner the curve along the bottom line and
/// round the knuckle is curved, but leaves the corner straight for 3 units.
inline std::vector<std::array<double, 2>> hinge_profile() {
  std::vector<std::array<double, 2>> p{{0.0, 0.0}, {3.0, 0.0}};
  const double t0 = 38.0 * M_PI / 180.0, r = 6.0;
  const std::array<double, 2> c{3.0 - r * std::sin(t0), r * std::cos(t0)};  // left of the arc's start
  for (int i = 1; i <= 8; ++i) {
    const double a = -M_PI / 2 + t0 + i * (5.0 * M_PI / 180.0);
    p.push_back({c[0] + r * std::cos(a), c[1] + r * std::sin(a)});
  }
  p.push_back({p.back()[0], 5.0});
  for (int i = 0; i < 18; ++i) {  // the knuckle: from the top (0, 5) round to the bottom, 10 degrees a facet
    const double a = M_PI / 2 + i * (10.0 * M_PI / 180.0);
    p.push_back({2.5 * std::cos(a), 2.5 + 2.5 * std::sin(a)});
  }
  return p;
}

}  // namespace hexembed::test
