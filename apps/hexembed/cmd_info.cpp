// `hexembed info`: what the importer made of a model, in the units of the model.

#include "commands.hpp"

#include "hexembed/pipeline/model_info.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

namespace hexembed::cli {

namespace {

std::string point_str(const Vec3& p) { return fmt::format("({:.4g}, {:.4g}, {:.4g})", p.x(), p.y(), p.z()); }

nlohmann::json point_json(const Vec3& p) { return {p.x(), p.y(), p.z()}; }

std::string entity_str(const EntityRef& e) {
  return e.valid() ? fmt::format("{} {}", dim_name(e.dim), e.id) : std::string("-");
}

/// The size field's summary and the planned grid (JSON).
nlohmann::json grid_json(const ModelInfo& info) {
  const SizeFieldSummary& sf = info.size_field;
  std::vector<nlohmann::json> smallest;
  for (const SizeSource& s : sf.smallest_sources)
    smallest.push_back({{"size", s.size},
                        {"kind", s.feature.kind},
                        {"entity", entity_str(s.feature.a)},
                        {"feature", s.feature.size},
                        {"where", point_json(s.feature.where)}});
  nlohmann::json j = {
      {"size_field",
       {{"smallest", sf.smallest}, {"largest", sf.largest}, {"sources", sf.sources}, {"smallest_sources", smallest}}}};
  if (info.grid.adaptive) {
    const AdaptivePlan& a = *info.grid.adaptive;
    j["adaptive"] = {{"base_cell", a.base_cell},
                     {"smallest_cell", a.smallest_cell},
                     {"finest_wanted", a.finest_wanted},
                     {"estimated_hexes", a.estimated_hexes},
                     {"uniform_hexes", a.uniform_hexes}};
  } else if (info.grid.uniform) {
    j["uniform"] = {{"cell_size", info.grid.uniform->cell_size}, {"reason", info.grid.uniform->reason}};
  }
  return j;
}

/// The description as JSON (what `--json` prints).
nlohmann::json info_json(const std::string& input, const ModelInfo& info) {
  const ImportInfo& in = info.import;
  const BRepStats& stats = info.stats;
  const FeatureSize& small = stats.smallest_feature;
  nlohmann::json j;
  j["file"] = input;
  j["format"] = in.format;
  j["length_unit"] = in.length_unit;
  j["entities"] = {
      {"vertices", info.vertices}, {"curves", info.curves}, {"surfaces", info.surfaces}, {"volumes", info.volumes}};
  if (info.cad()) {
    j["kernel"] = {{"vertices", in.kernel_vertices}, {"edges", in.kernel_edges}, {"faces", in.kernel_faces},
                   {"solids", in.kernel_solids}, {"seam_edges", in.seam_edges},
                   {"degenerate_edges", in.degenerate_edges}, {"seam_only_vertices", in.seam_only_vertices}};
  }
  j["box"] = {{"min", point_json(stats.box.lo)}, {"max", point_json(stats.box.hi)}, {"diagonal", stats.diagonal}};
  j["triangles"] = stats.triangles;
  j["volume"] = stats.total_volume;
  j["smallest_feature"] = {{"size", small.size},
                           {"kind", small.kind},
                           {"where", point_json(small.where)},
                           {"between", {entity_str(small.a), entity_str(small.b)}}};
  j["largest_vertex_valence"] = {{"valence", stats.max_vertex_valence}, {"vertex", stats.max_valence_vertex}};
  if (in.self_intersections >= 0) {
    j["self_intersections"] = {{"crossing_pairs", in.self_intersections}};
    if (in.self_intersections > 0)
      j["self_intersections"].update(
          {{"first", point_json(in.first_self_intersection)}, {"where", in.self_intersection_place}});
  }
  std::vector<nlohmann::json> resolved;
  for (const ResolvedOverlap& r : in.resolved_overlaps)
    resolved.push_back({{"kept", r.kept}, {"cut", r.cut}, {"volume", r.volume}, {"where", point_json(r.where)}});
  if (!resolved.empty()) j["resolved_overlaps"] = resolved;
  j["warnings"] = in.warnings;
  std::vector<nlohmann::json> predicted;
  for (const PredictedProblem& p : info.predicted) {
    nlohmann::json e = {{"entity", entity_str(p.entity)}, {"kind", p.kind}, {"reason", p.reason}};
    if (p.where) e["where"] = point_json(*p.where);
    predicted.push_back(e);
  }
  j["predicted"] = predicted;
  j["grid"] = grid_json(info);
  return j;
}

/// The size field's summary and the planned grid (text).
std::string grid_text(const ModelInfo& info) {
  const SizeFieldSummary& sf = info.size_field;
  std::string out;
  if (sf.sources > 0) {
    out += fmt::format("size field        cells of {:.4g} to {:.4g} wanted ({} places); the smallest:\n", sf.smallest,
                       sf.largest, sf.sources);
    for (const SizeSource& s : sf.smallest_sources)
      out += fmt::format("                  {:.4g} at {}: {} {} of {:.4g}\n", s.size, point_str(s.feature.where),
                         entity_str(s.feature.a), s.feature.kind, s.feature.size);
  }
  if (info.grid.adaptive) {
    const AdaptivePlan& a = *info.grid.adaptive;
    out += fmt::format(
        "grid              adaptive: cells of {:.4g} (base) to {:.4g}, about {:.3g} hexes; a uniform grid capturing "
        "the same "
        "features ({:.4g}) would take about {:.3g} hexes ({:.3g} times as many)\n",
        a.base_cell, a.smallest_cell, a.estimated_hexes, a.finest_wanted, a.uniform_hexes,
        a.uniform_hexes / std::max(1.0, a.estimated_hexes));
    if (a.smallest_cell > a.finest_wanted * (1 + 1e-9))
      out += fmt::format(
          "                  cells below {:.4g} would exceed the hex budget: the features that want them "
          "are not resolved (hexembed mesh names them)\n",
          a.smallest_cell);
  } else if (info.grid.uniform) {
    out += fmt::format("grid              uniform: {}\n", info.grid.uniform->reason);
  }
  return out;
}

/// The description as text.
std::string info_text(const std::string& input, const ModelInfo& info) {
  const ImportInfo& in = info.import;
  const BRepStats& stats = info.stats;
  std::string out;
  out += fmt::format("model             {} ({}{})\n", input, in.format,
                     in.length_unit.empty() ? "" : ", unit " + in.length_unit);
  out += fmt::format("entities          {} vertices, {} curves, {} surfaces, {} volumes\n", info.vertices, info.curves,
                     info.surfaces, info.volumes);
  if (info.cad()) {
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
                       point_str(info.max_valence_point),
                       stats.max_vertex_valence > 6 ? ": above 6, a Cartesian grid node cannot capture it" : "");
  } else {
    out += "largest valence   - (no vertices)\n";
  }
  if (in.self_intersections == 0) out += "self-intersection none (no two triangles cross)\n";
  if (in.self_intersections > 0)
    out += fmt::format("self-intersection {} pairs of triangles cross, the first at {} {} (hexembed mesh refuses it)\n",
                       in.self_intersections, point_str(in.first_self_intersection), in.self_intersection_place);
  for (const auto& w : in.warnings) out += fmt::format("warning           {}\n", w);
  for (const PredictedProblem& p : info.predicted)
    out += fmt::format("predicted         {}: {}\n", entity_str(p.entity), p.reason);
  out += grid_text(info);
  return out;
}

}  // namespace

int run_info(const InfoCommand& cmd, const CommonOptions& /*common*/) {
  ImportOptions io;
  io.feature_angle_deg = cmd.feature_angle;
  io.self_intersections = SelfIntersectionPolicy::Report;
  io.overlaps = cmd.overlaps == "subtract" ? OverlapPolicy::Subtract : OverlapPolicy::Error;
  io.overlap_priority = cmd.overlap_priority;
  const ModelInfo info = model_info(cmd.input, io);
  if (cmd.json)
    std::puts(info_json(cmd.input, info).dump(2).c_str());
  else
    std::fputs(info_text(cmd.input, info).c_str(), stdout);
  return 0;
}

}  // namespace hexembed::cli
