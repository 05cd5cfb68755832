#include "hexembed/pipeline/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

namespace hexembed {

namespace {

using nlohmann::json;

std::string entity_name(Dim dim, Index id) { return fmt::format("{} {}", dim_name(dim), id); }

json point(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

/// A JSON array of `item(x)` for every x of `items`.
template <class T, class F>
json array_of(const std::vector<T>& items, F item) {
  std::vector<json> out;
  out.reserve(items.size());
  for (const T& x : items) out.push_back(item(x));
  return out;
}

json grid_figures(const MeshResult& r) {
  const Grid& g = r.grid;
  return {{"cells", {g.cells()[0], g.cells()[1], g.cells()[2]}},
          {"cell_size", g.spacing()},
          {"aligned", !g.transform().is_identity()},
          {"centred", r.centred}};
}

json diagnostics(const MeshResult& r) {
  return array_of(r.diagnostics, [](const EntityDiagnostic& d) -> json {
    return {{"entity", entity_name(d.entity.dim, d.entity.id)},
            {"kind", d.kind},
            {"where", point(d.where)},
            {"reason", d.reason},
            {"suggested_cell_size", d.suggested_cell_size}};
  });
}

json features_below_cell(const MeshResult& r) {
  return array_of(r.features_below_cell, [](const FeatureBelowCell& s) -> json {
    const FeatureSize& f = s.feature;
    return {{"entity", entity_name(f.a.dim, f.a.id)},
            {"kind", f.kind},
            {"size", f.size},
            {"where", point(f.where)},
            {"suggested_cell_size", s.suggested_cell_size}};
  });
}

json far_from_geometry(const MeshResult& r) {
  return array_of(r.far_entities, [](const FarFromGeometry& s) -> json {
    const FarEntity& f = s.entity;
    return {{"entity", entity_name(f.dim, f.id)},
            {"mean_distance_cells", f.mean_cells},
            {"where", point(f.where)},
            {"suggested_cell_size", s.suggested_cell_size}};
  });
}

json overhangs(const MeshResult& r) {
  return array_of(r.overhangs, [](const FarEntity& f) -> json {
    return {{"entity", entity_name(f.dim, f.id)},
            {"pessimistic_mean_distance_cells", f.mean_cells},
            {"where", point(f.where)}};
  });
}

json quality(const MeshQuality& q) {
  return {{"min_scaled_jacobian", q.min_scaled_jacobian},
          {"mean_scaled_jacobian", q.mean_scaled_jacobian},
          {"max_condition", q.max_condition},
          {"max_edge_ratio", q.max_edge_ratio},
          {"inverted", q.inverted},
          {"sj_histogram", {{"edges", q.sj_histogram.edges}, {"counts", q.sj_histogram.counts}}}};
}

json inverted_regions(const MeshResult& r) {
  return array_of(r.inverted_regions, [](const InvertedRegion& g) -> json {
    return {{"volume", g.volume},
            {"hexes", g.hexes},
            {"worst_scaled_jacobian", g.worst},
            {"centre", point(g.centre)},
            {"at", entity_name(g.at.dim, g.at.id)}};
  });
}

json completion(const CompleteReport& c) {
  json j = {{"pillow_hexes", c.pillow.new_hexes},
            {"max_vertex_move", c.project.max_vertex_move},
            {"max_curve_move", c.project.max_curve_move},
            {"max_surface_move", c.project.max_surface_move},
            {"smoothing_sweeps", c.smooth.iterations},
            {"initial_min_scaled_jacobian", c.smooth.initial_min},
            {"reached_min_quality", c.smooth.reached},
            {"notes", c.project.notes},
            {"guarded_relaxation", c.guarded}};
  if (!std::isnan(c.first_attempt_min)) j["first_attempt_min_scaled_jacobian"] = c.first_attempt_min;
  return j;
}

}  // namespace

json report_figures(const BRep& brep, const MeshOptions& options, const MeshResult& result) {
  const HexMesh& mesh = result.mesh;
  const VerifyReport& vr = result.verify;
  json j;
  j["input"] = options.source.string();
  j["method"] = std::string(method_name(options.method));
  j["stage"] = std::string(stage_name(options.stage));
  j["brep"] = {{"vertices", brep.num_vertices()},
               {"curves", brep.num_curves()},
               {"surfaces", brep.num_surfaces()},
               {"volumes", brep.num_volumes()}};
  if (result.resolution)
    j["resolution"] = {{"cell_size", result.resolution->cell_size}, {"reason", result.resolution->reason}};
  j["grid"] = grid_figures(result);
  j["counts"] = {{"hexes", mesh.num_hexes()},
                 {"nodes", mesh.num_nodes()},
                 {"quads", mesh.quads.size()},
                 {"lines", mesh.lines.size()}};
  j["verify"] = {{"ok", vr.ok()}, {"failures", vr.failures}, {"figures", vr.figures}};
  j["diagnostics"] = diagnostics(result);
  j["features_below_cell"] = features_below_cell(result);
  j["far_from_geometry"] = far_from_geometry(result);
  j["overhanging_geometry"] = overhangs(result);
  j["quality"] = quality(result.quality);
  j["inverted_regions"] = inverted_regions(result);
  if (result.completion) j["completion"] = completion(*result.completion);
  return j;
}

}  // namespace hexembed
