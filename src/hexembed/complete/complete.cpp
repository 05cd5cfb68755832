#include "hexembed/complete/complete.hpp"

#include <optional>
#include <vector>

namespace hexembed {

CompleteReport complete_mesh(const BRepQuery& query, HexMesh& mesh, const CompleteOptions& options) {
  CompleteReport report;
  // Step 1: boundary sheets on the staircase mesh (zero thickness until the projection).
  PillowOptions po;
  po.progress = options.progress;
  if (options.pillow != PillowMode::None) report.pillow = pillow_surfaces(mesh, po);
  if (options.pillow == PillowMode::Curves) {
    const PillowReport pc = pillow_curves(mesh, po, &report.curve_sheets);
    report.pillow.new_nodes += pc.new_nodes;
    report.pillow.new_hexes += pc.new_hexes;
  }
  // The sheeted mesh's node positions, kept for a second attempt (projection and smoothing move
  // nodes only; the topology stays).
  std::optional<std::vector<Vec3>> sheeted;
  if (options.retry_guarded && !options.project.guard_volume_relax) sheeted = mesh.nodes;
  // Step 2: owned nodes onto their geometry, interior relaxed.
  report.project = project_boundary(query, mesh, with_progress(options.project, options.progress));
  // Step 3: untangle and raise the worst scaled Jacobian.
  report.smooth = smooth_mesh(query, mesh, with_progress(options.smooth, options.progress));
  // Step 4: hexes still inverted: steps 2 and 3 again from the sheets, with the guarded interior
  // relaxation (at a re-entrant curve the plain one pulls nodes into the notch); the better kept.
  if (sheeted && report.smooth.final_min <= 0.0) {
    ProjectOptions guarded = options.project;
    guarded.guard_volume_relax = true;
    std::vector<Vec3> first = std::move(mesh.nodes);
    mesh.nodes = std::move(*sheeted);
    const ProjectReport pr = project_boundary(query, mesh, with_progress(guarded, options.progress));
    const SmoothReport sr = smooth_mesh(query, mesh, with_progress(options.smooth, options.progress));
    report.first_attempt_min = report.smooth.final_min;
    if (sr.final_min > report.smooth.final_min) {
      report.project = pr;
      report.smooth = sr;
      report.guarded = true;
    } else {
      mesh.nodes = std::move(first);
    }
  }
  return report;
}

}  // namespace hexembed
