#pragma once
/// @file surface_crossings.hpp
/// Internal to the cad module: the importers' use of the self-intersection check
/// (brep/self_intersect.hpp), so that triangle meshes and CAD tessellations report crossing
/// surfaces alike.

#include "hexembed/brep/brep.hpp"
#include "hexembed/cad/import.hpp"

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

}  // namespace hexembed
