#include "hexembed/complete/complete.hpp"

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
  // Step 2: owned nodes onto their geometry, interior relaxed.
  report.project = project_boundary(query, mesh, with_progress(options.project, options.progress));
  // Step 3: untangle and raise the worst scaled Jacobian.
  report.smooth = smooth_mesh(query, mesh, with_progress(options.smooth, options.progress));
  return report;
}

}  // namespace hexembed
