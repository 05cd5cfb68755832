// `hexembed info`: what the importer made of a model, in the units of the model.

#include "commands.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/measure.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/cad/import.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <cstdio>

namespace hexembed::cli {

namespace {

std::string point_str(const Vec3& p) { return fmt::format("({:.4g}, {:.4g}, {:.4g})", p.x(), p.y(), p.z()); }

std::string entity_str(const EntityRef& e) {
  return e.valid() ? fmt::format("{} {}", dim_name(e.dim), e.id) : std::string("-");
}

}  // namespace

int run_info(const InfoCommand& cmd, const CommonOptions& /*common*/) {
  ImportOptions io;
  io.feature_angle_deg = cmd.feature_angle;
  io.self_intersections = SelfIntersectionPolicy::Report;
  io.overlaps = cmd.overlaps == "subtract" ? OverlapPolicy::Subtract : OverlapPolicy::Error;
  io.overlap_priority = cmd.overlap_priority;
  const BRep brep = import_model(cmd.input, io);
  const BRepQuery query(brep);
  const BRepStats stats = measure_brep(brep, query);
  const ImportInfo& in = brep.info;
  const bool cad = in.kernel_faces > 0;

  nlohmann::json j;
  j["file"] = cmd.input;
  j["format"] = in.format;
  j["length_unit"] = in.length_unit;
  j["entities"] = {{"vertices", brep.num_vertices()}, {"curves", brep.num_curves()},
                   {"surfaces", brep.num_surfaces()}, {"volumes", brep.num_volumes()}};
  if (cad) {
    j["kernel"] = {{"vertices", in.kernel_vertices}, {"edges", in.kernel_edges}, {"faces", in.kernel_faces},
                   {"solids", in.kernel_solids}, {"seam_edges", in.seam_edges},
                   {"degenerate_edges", in.degenerate_edges}, {"seam_only_vertices", in.seam_only_vertices}};
  }
  j["box"] = {{"min", {stats.box.lo.x(), stats.box.lo.y(), stats.box.lo.z()}},
              {"max", {stats.box.hi.x(), stats.box.hi.y(), stats.box.hi.z()}},
              {"diagonal", stats.diagonal}};
  j["triangles"] = stats.triangles;
  j["volume"] = stats.total_volume;
  j["smallest_feature"] = {{"size", stats.smallest_feature.size}, {"kind", stats.smallest_feature.kind},
                           {"where", {stats.smallest_feature.where.x(), stats.smallest_feature.where.y(),
                                      stats.smallest_feature.where.z()}},
                           {"between", {entity_str(stats.smallest_feature.a), entity_str(stats.smallest_feature.b)}}};
  j["largest_vertex_valence"] = {{"valence", stats.max_vertex_valence}, {"vertex", stats.max_valence_vertex}};
  if (in.self_intersections >= 0) {
    const Vec3& p = in.first_self_intersection;
    j["self_intersections"] = {{"crossing_pairs", in.self_intersections}};
    if (in.self_intersections > 0)
      j["self_intersections"].update({{"first", {p.x(), p.y(), p.z()}}, {"where", in.self_intersection_place}});
  }
  std::vector<nlohmann::json> resolved;
  for (const ResolvedOverlap& r : in.resolved_overlaps)
    resolved.push_back(
        {{"kept", r.kept}, {"cut", r.cut}, {"volume", r.volume}, {"where", {r.where.x(), r.where.y(), r.where.z()}}});
  if (!resolved.empty()) j["resolved_overlaps"] = resolved;
  j["warnings"] = in.warnings;
  // Predicted embedding problems (paper section 4.1: a grid node has 6 edges; section 4: cells should
  // be smaller than the smallest feature).
  std::vector<nlohmann::json> predicted;
  for (VertexId v = 0; v < brep.num_vertices(); ++v) {
    const Index k = vertex_valence(brep, v);
    if (k > 6) {
      const Vec3& p = brep.vertex_point(v);
      predicted.push_back({{"entity", fmt::format("vertex {}", v)}, {"kind", "valence"},
                           {"where", {p.x(), p.y(), p.z()}},
                           {"reason", fmt::format("{} curves meet here; a Cartesian grid node has only 6 edges", k)}});
    }
  }
  if (stats.smallest_feature.size > 0) {
    predicted.push_back({{"entity", entity_str(stats.smallest_feature.a)}, {"kind", "resolution"},
                         {"reason", fmt::format("the smallest feature ({}, {:.4g}) needs a cell size of at most {:.4g}",
                                                stats.smallest_feature.kind, stats.smallest_feature.size,
                                                0.5 * stats.smallest_feature.size)}});
  }
  j["predicted"] = predicted;

  if (cmd.json) {
    std::puts(j.dump(2).c_str());
    return 0;
  }
  std::string out;
  out += fmt::format("model             {} ({}{})\n", cmd.input, in.format,
                     in.length_unit.empty() ? "" : ", unit " + in.length_unit);
  out += fmt::format("entities          {} vertices, {} curves, {} surfaces, {} volumes\n", brep.num_vertices(),
                     brep.num_curves(), brep.num_surfaces(), brep.num_volumes());
  if (cad) {
    out += fmt::format(
        "CAD kernel        {} vertices, {} edges, {} faces, {} solids; excluded: {} seam edges, {} degenerate edges, "
        "{} vertices on seams/degenerate edges only\n",
        in.kernel_vertices, in.kernel_edges, in.kernel_faces, in.kernel_solids, in.seam_edges, in.degenerate_edges,
        in.seam_only_vertices);
  } else if (in.feature_angle_deg > 0) {
    out += fmt::format("features          split by a feature angle of {:g} degrees\n", in.feature_angle_deg);
  }
  const Vec3 size = stats.box.size();
  out += fmt::format("box               {} to {}, size {:.4g} x {:.4g} x {:.4g}, diagonal {:.4g}\n",
                     point_str(stats.box.lo), point_str(stats.box.hi), size.x(), size.y(), size.z(), stats.diagonal);
  out += fmt::format("tessellation      {} triangles{}\n", stats.triangles,
                     in.tessellation_deflection > 0 ? fmt::format(", deflection {:.3g}", in.tessellation_deflection)
                                                    : std::string());
  out += fmt::format("volume            {:.6g}\n", stats.total_volume);
  if (stats.smallest_feature.size > 0) {
    out += fmt::format("smallest feature  {:.4g} ({}, {} / {}, at {})\n", stats.smallest_feature.size,
                       stats.smallest_feature.kind, entity_str(stats.smallest_feature.a),
                       entity_str(stats.smallest_feature.b), point_str(stats.smallest_feature.where));
  }
  if (stats.max_valence_vertex != kNone) {
    out += fmt::format("largest valence   {} (vertex {} at {}){}\n", stats.max_vertex_valence, stats.max_valence_vertex,
                       point_str(brep.vertex_point(stats.max_valence_vertex)),
                       stats.max_vertex_valence > 6 ? ": above 6, a Cartesian grid node cannot capture it" : "");
  } else {
    out += "largest valence   - (no vertices)\n";
  }
  if (in.self_intersections == 0) out += "self-intersection none (no two triangles cross)\n";
  if (in.self_intersections > 0)
    out += fmt::format("self-intersection {} pairs of triangles cross, the first at {} {} (hexembed mesh refuses it)\n",
                       in.self_intersections, point_str(in.first_self_intersection), in.self_intersection_place);
  for (const auto& w : in.warnings) out += fmt::format("warning           {}\n", w);
  for (const auto& p : predicted) {
    out += fmt::format("predicted         {}: {}\n", p["entity"].get<std::string>(), p["reason"].get<std::string>());
  }
  std::fputs(out.c_str(), stdout);
  return 0;
}

}  // namespace hexembed::cli
