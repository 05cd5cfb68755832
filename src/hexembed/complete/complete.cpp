#include "hexembed/complete/complete.hpp"

#include "hexembed/complete/adjacency.hpp"
#include "hexembed/quality/metrics.hpp"

#include <tbb/parallel_for.h>

#include <chrono>
#include <optional>
#include <vector>

namespace hexembed {

namespace {

/// Seconds since `start`, and `start` moved to now.
double lap(std::chrono::steady_clock::time_point& start) {
  const auto now = std::chrono::steady_clock::now();
  const double s = std::chrono::duration<double>(now - start).count();
  start = now;
  return s;
}

}  // namespace

CompleteReport complete_mesh(const BRepQuery& query, HexMesh& mesh, const CompleteOptions& options) {
  CompleteReport report;
  const auto start = std::chrono::steady_clock::now();
  auto t = start;
  OptimizeOptions smooth = with_progress(options.smooth, options.progress);
  if (!smooth.status) smooth.status = options.status;
  // Step 1: boundary sheets on the staircase mesh (zero thickness until the projection).
  PillowOptions po;
  po.progress = options.progress;
  if (options.pillow != PillowMode::None) report.pillow = pillow_surfaces(mesh, po);
  if (options.pillow == PillowMode::Curves) {
    const PillowReport pc = pillow_curves(mesh, po, &report.curve_sheets);
    report.pillow.new_nodes += pc.new_nodes;
    report.pillow.new_hexes += pc.new_hexes;
  }
  report.seconds.pillow = lap(t);
  // The sheeted mesh's node positions, kept for a second attempt (projection and smoothing move
  // nodes only; the topology stays).
  std::optional<std::vector<Vec3>> sheeted;
  if (options.retry_guarded && !options.project.guard_volume_relax) sheeted = mesh.nodes;
  // Step 2: owned nodes onto their geometry, interior relaxed.
  report.project = project_boundary(query, mesh, with_progress(options.project, options.progress));
  report.seconds.project = lap(t);
  // Step 3: untangle and raise the worst scaled Jacobian.
  report.smooth = optimize_mesh(query, mesh, smooth);
  report.seconds.untangle = report.smooth.untangle_seconds;
  report.seconds.quality = report.smooth.quality_seconds;
  lap(t);
  // Step 4: hexes still inverted: steps 2 and 3 again from the sheets, with the guarded interior
  // relaxation (at a re-entrant curve the plain one pulls nodes into the notch); the better kept.
  if (sheeted && report.smooth.final_inverted > 0) {
    ProjectOptions guarded = options.project;
    guarded.guard_volume_relax = true;
    std::vector<Vec3> first = std::move(mesh.nodes);
    mesh.nodes = std::move(*sheeted);
    const ProjectReport pr = project_boundary(query, mesh, with_progress(guarded, options.progress));
    report.seconds.project += lap(t);
    const OptimizeReport sr = optimize_mesh(query, mesh, smooth);
    report.seconds.untangle += sr.untangle_seconds;
    report.seconds.quality += sr.quality_seconds;
    report.first_attempt_min = report.smooth.final_min;
    const bool better = sr.final_inverted < report.smooth.final_inverted ||
                        (sr.final_inverted == report.smooth.final_inverted && sr.final_min > report.smooth.final_min);
    if (better) {
      report.project = pr;
      report.smooth = sr;
      report.guarded = true;
    } else {
      mesh.nodes = std::move(first);
    }
  }
  // Step 5: what stays below the target, and why.
  if (report.smooth.final_min < options.smooth.min_quality) {
    std::vector<double> sj(mesh.hexes.size());
    tbb::parallel_for(std::size_t{0}, sj.size(),
                      [&](std::size_t h) { sj[h] = hex_scaled_jacobian(hex_points(mesh, static_cast<Index>(h))); });
    report.low_quality = explain_low_quality(query, mesh, sj, options.smooth.min_quality);
  }
  report.seconds.total = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace hexembed
