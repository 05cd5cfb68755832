#pragma once
/// @file report.hpp
/// The figures of a meshing run as JSON: what `hexembed mesh --report` writes besides the stage
/// times and peak memory of RunReport.

#include "hexembed/brep/brep.hpp"
#include "hexembed/pipeline/mesh_model.hpp"
#include "hexembed/pipeline/options.hpp"

#include <nlohmann/json.hpp>

namespace hexembed {

/// The report's figures of `result`, meshed from `brep` with `options`: an object with "input"
/// (options.source), "method", "stage", "brep" (entity counts), "resolution" (when chosen: cell
/// size and reason), "grid" (cells, cell size, aligned, centred), "counts" (hexes, nodes, quads,
/// lines), "verify" (ok, failures, figures), "diagnostics", "features_below_cell",
/// "far_from_geometry", "overhanging_geometry" (entities named "curve 3" style, points as [x, y, z]
/// in model units, with their suggested cell sizes), "quality" (the summary and the scaled-Jacobian
/// histogram), "inverted_regions" and, when completed, "completion". `mesh_model` merges it into
/// MeshResult::report.
nlohmann::json report_figures(const BRep& brep, const MeshOptions& options, const MeshResult& result);

}  // namespace hexembed
