#pragma once
/// @file surface_crossings.hpp
/// Internal to the cad module: the importers' use of the self-intersection check
/// (brep/self_intersect.hpp), so that triangle meshes and CAD tessellations report crossing
/// surfaces alike.

#include "hexembed/brep/brep.hpp"
#include "hexembed/brep/self_intersect.hpp"
#include "hexembed/cad/import.hpp"

#include <tbb/task_group.h>

#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace hexembed {

/// Looks for crossing pairs among `triangles` (indices into `points`, model units) with
/// `tolerance` (model units; 0 = the check's default, 1e-6 of the diagonal). `label(t)` names what
/// triangle t belongs to ("shell 0", "face 3 'lid'"). Records the figures in `info`
/// (`self_intersections`, `first_self_intersection`, `self_intersection_place`); then, when some
/// pair crosses and `options.self_intersections` is Error, throws InvalidInput
/// "<source>: self-intersecting <what>: N pair(s) of triangles cross, the first at (x, y, z) between
/// <label a> and <label b>" (or "where <label> crosses itself"). Cancelled from the progress hook.
void check_surface_crossings(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles, double tolerance,
                             const std::function<std::string(Index)>& label, const std::string& what,
                             const std::string& source, const ImportOptions& options, ImportInfo& info);

/// The same check started in a TBB task on copies of the points and triangles, so that it runs on
/// another core while the importer goes on with its serial steps (the triangle-mesh import otherwise
/// leaves a core idle: on a 10^6-triangle STL the check then adds little to the import's wall time).
/// Without a second thread (--threads 1) the task runs when `finish` waits. The task reports no
/// progress (the hook need not be thread-safe) and is not cancelled by it.
class CrossingCheckTask {
 public:
  CrossingCheckTask(std::vector<Vec3> points, std::vector<Triangle> triangles, double tolerance);
  ~CrossingCheckTask();  ///< waits for the task (its result is dropped when `finish` was not called)
  CrossingCheckTask(const CrossingCheckTask&) = delete;
  CrossingCheckTask& operator=(const CrossingCheckTask&) = delete;

  /// Waits for the task, then records and reports its result as `check_surface_crossings` does
  /// (`label(t)` for triangle t of the copies). Rethrows what the check threw.
  void finish(const std::function<std::string(Index)>& label, const std::string& what, const std::string& source,
              const ImportOptions& options, ImportInfo& info);

 private:
  std::vector<Vec3> points_;
  std::vector<Triangle> triangles_;
  SelfIntersections result_;
  std::exception_ptr error_;
  tbb::task_group group_;
};

}  // namespace hexembed
