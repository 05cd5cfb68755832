/// @file surface_crossings.cpp
/// `check_surface_crossings`: the self-intersection check as the importers apply it.
#include "hexembed/cad/surface_crossings.hpp"

#include "hexembed/brep/self_intersect.hpp"
#include "hexembed/core/errors.hpp"

#include <cstdio>

namespace hexembed {

namespace {

std::string point_str(const Vec3& p) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "(%.9g, %.9g, %.9g)", p.x(), p.y(), p.z());
  return buf;
}

}  // namespace

void check_surface_crossings(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles, double tolerance,
                             const std::function<std::string(Index)>& label, const std::string& what,
                             const std::string& source, const ImportOptions& options, ImportInfo& info) {
  SelfIntersectionOptions so;
  so.tolerance = tolerance;
  so.progress = options.progress;
  const SelfIntersections r = find_self_intersections(points, triangles, so);
  info.self_intersections = r.crossing_pairs;
  if (r.crossing_pairs == 0) return;
  info.first_self_intersection = r.first_point;
  const std::string a = label(r.first_a), b = label(r.first_b);
  info.self_intersection_place = a == b ? "where " + a + " crosses itself" : "between " + a + " and " + b;
  if (options.self_intersections == SelfIntersectionPolicy::Report) return;
  throw InvalidInput(source + ": self-intersecting " + what + ": " + std::to_string(r.crossing_pairs) +
                     (r.crossing_pairs == 1 ? " pair" : " pairs") + " of triangles cross, the first at " +
                     point_str(r.first_point) + " " + info.self_intersection_place);
}

}  // namespace hexembed
