/// @file surface_crossings.cpp
/// `check_surface_crossings`: the self-intersection check as the importers apply it.
#include "hexembed/cad/surface_crossings.hpp"

#include "hexembed/brep/self_intersect.hpp"
#include "hexembed/core/errors.hpp"

#include <cstdio>
#include <utility>

namespace hexembed {

namespace {

std::string point_str(const Vec3& p) {
  char buf[128];
  std::snprintf(buf, sizeof(buf), "(%.9g, %.9g, %.9g)", p.x(), p.y(), p.z());
  return buf;
}

/// Records `r` in `info` and applies the policy (see check_surface_crossings).
void report_crossings(const SelfIntersections& r, const std::function<std::string(Index)>& label,
                      const std::string& what, const std::string& source, const ImportOptions& options,
                      ImportInfo& info) {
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

}  // namespace

void check_surface_crossings(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles, double tolerance,
                             const std::function<std::string(Index)>& label, const std::string& what,
                             const std::string& source, const ImportOptions& options, ImportInfo& info) {
  SelfIntersectionOptions so;
  so.tolerance = tolerance;
  so.progress = options.progress;
  report_crossings(find_self_intersections(points, triangles, so), label, what, source, options, info);
}

CrossingCheckTask::CrossingCheckTask(std::vector<Vec3> points, std::vector<Triangle> triangles, double tolerance)
    : points_(std::move(points)), triangles_(std::move(triangles)) {
  group_.run([this, tolerance] {
    try {
      SelfIntersectionOptions so;
      so.tolerance = tolerance;
      result_ = find_self_intersections(points_, triangles_, so);
    } catch (...) {
      error_ = std::current_exception();
    }
  });
}

CrossingCheckTask::~CrossingCheckTask() { group_.wait(); }

void CrossingCheckTask::finish(const std::function<std::string(Index)>& label, const std::string& what,
                               const std::string& source, const ImportOptions& options, ImportInfo& info) {
  group_.wait();
  if (error_) std::rethrow_exception(error_);
  report_crossings(result_, label, what, source, options, info);
}

}  // namespace hexembed
