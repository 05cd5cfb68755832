// `hexembed mesh`: import -> grid -> base grid (embedding) -> hex mesh -> completion -> verify -> write.

#include "commands.hpp"
#include "progress_bar.hpp"
#include "run_report.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/measure.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/cad/import.hpp"
#include "hexembed/complete/complete.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/core/memory.hpp"
#include "hexembed/embed/embed_features.hpp"
#include "hexembed/embed/inout.hpp"
#include "hexembed/embed/resolution.hpp"
#include "hexembed/grid/grid.hpp"
#include "hexembed/io/write_mesh.hpp"
#include "hexembed/mesh/from_embedding.hpp"
#include "hexembed/quality/inverted_regions.hpp"
#include "hexembed/quality/mesh_quality.hpp"
#include "hexembed/verify/verify.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace hexembed::cli {

namespace {

void say(const CommonOptions& common, const std::string& line) {
  if (!common.quiet) std::fputs((line + "\n").c_str(), stderr);
}

/// Area-weighted triangle normals of every surface (for grid alignment).
std::vector<Vec3> area_normals(const BRep& brep) {
  std::vector<Vec3> out;
  for (const Surface& s : brep.surfaces) {
    for (const Triangle& t : s.triangles) {
      const Vec3& a = brep.points[t[0]];
      out.push_back(0.5 * (brep.points[t[1]] - a).cross(brep.points[t[2]] - a));
    }
  }
  return out;
}

/// Points actually used by the B-Rep's triangles (the pool may hold unused ones).
std::vector<Vec3> used_points(const BRep& brep) {
  std::vector<char> used(brep.points.size(), 0);
  for (const Surface& s : brep.surfaces)
    for (const Triangle& t : s.triangles)
      for (Index p : t) used[static_cast<std::size_t>(p)] = 1;
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < used.size(); ++i)
    if (used[i]) out.push_back(brep.points[i]);
  return out;
}

/// True for the formats OpenCASCADE reads (which can be re-tessellated).
/// The first 6 of `items`, each as `item` writes it, joined by "; ", and how many more the report
/// holds (the warnings' entity lists).
template <class T, class F>
std::string shown_list(const std::vector<T>& items, F item) {
  constexpr std::size_t kShown = 6;
  std::string list;
  for (std::size_t i = 0; i < std::min(items.size(), kShown); ++i) list += (i ? "; " : "") + item(items[i]);
  if (items.size() > kShown) list += fmt::format("; {} more in the report", items.size() - kShown);
  return list;
}

bool is_cad_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& ch : ext) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return ext == ".step" || ext == ".stp" || ext == ".iges" || ext == ".igs" || ext == ".brep" || ext == ".brp";
}

/// The verifier's options for meshes from the embedding: mesh entity i is B-Rep entity i.
VerifyOptions base_verify_options() {
  VerifyOptions vo;
  vo.match_by_geometry = false;
  return vo;
}

/// One run of steps 3-6 on one grid placement.
struct Attempt {
  std::optional<Grid> grid;
  EmbedReport er;
  HexMesh mesh;
  VerifyReport vr;
  std::optional<CompleteReport> cr;
  MeshQuality quality;
  bool centred = false;
  bool ok = false;  ///< embedded (or a baseline), equivalent and, when completed, no inverted hex
  /// Entities the mesh follows at more than a cell or overhangs (VerifyReport::far_entities and
  /// ::overhangs): a valid mesh with none lies on its geometry everywhere.
  [[nodiscard]] std::size_t off_geometry() const { return vr.far_entities.size() + vr.overhangs.size(); }
};

Attempt run_base(const MeshCommand& cmd, const BRep& brep, const BRepQuery& query, Grid grid_in, bool centred,
                 bool baseline, ProgressBar& bar, RunReport& report) {
  Attempt at;
  at.centred = centred;
  at.grid = std::move(grid_in);
  const Grid& grid = *at.grid;
  require_memory(estimate_grid_bytes(grid.num_cells()),
                 fmt::format("a grid of {}x{}x{} cells", grid.cells()[0], grid.cells()[1], grid.cells()[2]));

  // Step 3: the base grid with ownership.
  report.begin("embed");
  Embedding embedding(grid);
  if (baseline) {
    InOutOptions opt;
    opt.mode = cmd.method == "inout-intersect" ? InOutMode::InsideOrIntersected : InOutMode::Inside;
    opt.progress = bar.hook();
    at.er = embed_inout(query, embedding, opt);
  } else {
    FeatureOptions fo;
    fo.progress = bar.hook();
    at.er = embed_features(query, embedding, fo);
  }

  // Step 4: the hex mesh.
  report.begin("mesh");
  MeshFromEmbeddingOptions mo;
  mo.progress = bar.hook();
  at.mesh = mesh_from_embedding(brep, embedding, mo);
  if (at.mesh.num_hexes() == 0)
    throw TopologyError(fmt::format("{}: no cell of the grid lies in the model at cell size {:.4g}; use smaller cells",
                                    cmd.input, grid.spacing()));

  // Step 5: verify topological equivalence of the base mesh, independently of how it was made.
  report.begin("verify");
  at.vr = verify_against_brep(at.mesh, brep, query, base_verify_options());
  at.quality = measure_quality(at.mesh);
  at.ok = baseline || (at.er.ok() && at.vr.ok());
  return at;
}

/// Step 6: completion (final stage) of a valid base mesh: sheets, projection onto a tessellation
/// fine enough for it (re-tessellated once when the first was coarse), smoothing and untangling;
/// the result verified again. `at.ok` then also asks for no inverted hex.
void complete_attempt(Attempt& at, const MeshCommand& cmd, const CommonOptions& common, const BRep& brep,
                      const BRepQuery& query, const ImportOptions& io, bool baseline, ProgressBar& bar,
                      RunReport& report, std::optional<BRep>& fine, bool& fine_tried) {
  report.begin("complete");
  const double want = 0.02 * at.grid->spacing();
  if (!fine_tried && is_cad_file(cmd.input) && cmd.deflection <= 0 && brep.info.tessellation_deflection > want) {
    fine_tried = true;
    ImportOptions fo = io;
    fo.deflection = want;
    fine = import_model(cmd.input, fo);
    if (fine->num_vertices() != brep.num_vertices() || fine->num_curves() != brep.num_curves() ||
        fine->num_surfaces() != brep.num_surfaces()) {
      say(common, "hexembed: note: the finer tessellation has other entities; projecting onto the first one");
      fine.reset();
    }
  }
  const BRep& target = fine ? *fine : brep;
  const BRepQuery target_query(target);
  CompleteOptions co;
  co.pillow = cmd.pillow == "none"       ? PillowMode::None
              : cmd.pillow == "surfaces" ? PillowMode::Surfaces
                                         : PillowMode::Curves;
  co.smooth.min_quality = cmd.min_quality;
  co.smooth.max_iterations = cmd.max_iterations;
  co.progress = bar.hook();
  at.cr = complete_mesh(target_query, at.mesh, co);
  at.vr = verify_against_brep(at.mesh, brep, query, base_verify_options());
  at.quality = measure_quality(at.mesh);
  at.ok = (baseline || (at.er.ok() && at.vr.ok())) && at.quality.inverted == 0;
}

}  // namespace

int run_mesh(const MeshCommand& cmd, const CommonOptions& common) {
  // Step 0: refuse unusable outputs before any work (unknown format, missing folder).
  for (const auto& out : cmd.outputs) {
    check_mesh_extension(out);
    const auto dir = std::filesystem::path(out).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir))
      throw IOError(fmt::format("{}: folder {} does not exist", out, dir.string()));
  }
  ProgressBar bar(!common.quiet);
  RunReport report;
  report.data()["input"] = cmd.input;
  report.data()["method"] = cmd.method;
  report.data()["stage"] = cmd.stage;

  // Step 1: import into a faceted B-Rep.
  report.begin("import");
  ImportOptions io;
  io.cell_size = cmd.cell_size;
  io.cells = cmd.cells;
  io.deflection = cmd.deflection;
  io.feature_angle_deg = cmd.feature_angle;
  io.progress = bar.hook();
  const BRep brep = import_model(cmd.input, io);
  const BRepQuery query(brep);
  report.data()["brep"] = {{"vertices", brep.num_vertices()},
                           {"curves", brep.num_curves()},
                           {"surfaces", brep.num_surfaces()},
                           {"volumes", brep.num_volumes()}};

  // Step 2: the grid (resolution from the user, or chosen from the B-Rep's features).
  report.begin("grid");
  GridOptions go;
  go.align = cmd.align;
  if (!cmd.centre_grid)
    for (VertexId v = 0; v < brep.num_vertices(); ++v) go.plane_points.push_back(brep.vertex_point(v));
  go.cell_size = cmd.cell_size;
  go.cells = cmd.cells;
  const BRepStats stats = measure_brep(brep, query);  // features: for the resolution and the warnings
  if (go.cell_size <= 0 && go.cells <= 0) {
    ResolutionOptions ro;
    ro.cell_budget = cmd.cell_budget;
    if (!cmd.align && !cmd.centre_grid) ro.plane_points = go.plane_points;  // the model frame is the grid's
    const ResolutionChoice choice = choose_resolution(stats, ro);
    go.cell_size = choice.cell_size;
    say(common, "hexembed: " + choice.reason);
    report.data()["resolution"] = {{"cell_size", choice.cell_size}, {"reason", choice.reason}};
  }
  // Steps 3-6 per grid placement: the planes through the most vertices first, then the centred
  // grid, then planes a quarter cell off the vertices, then planes through the box's centre, each
  // when the one before fails (an embedding
  // failure or hexes that stay inverted); the grid offset is a free choice, and another one often
  // avoids a configuration the first cannot complete.
  std::vector<GridOptions> placements{go};
  if (!go.plane_points.empty() && cmd.method == "embed") {
    GridOptions centred = go;
    centred.plane_points.clear();
    placements.push_back(centred);
    // Third: the first placement moved by a quarter cell along each axis, so that no vertex (and
    // no face through vertices) lies on a grid plane or half way between two, where cell centres
    // sit on the face and the in-out decision is a tie (the shift is set once the spacing is known).
    placements.push_back(go);
    // Fourth: grid planes through the centre of the model's box.
    GridOptions through_centre = go;
    Vec3 lo = brep.points.front(), hi = brep.points.front();
    for (const Vec3& p : brep.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    through_centre.plane_points = {0.5 * (lo + hi), 0.5 * (lo + hi)};
    placements.push_back(through_centre);
  }
  const bool baseline = cmd.method != "embed";
  const std::vector<Vec3> grid_points = used_points(brep),
                          grid_normals = area_normals(brep);  // once for all placements
  std::optional<BRep> fine;                                   // the finer tessellation for projection, made once
  bool fine_tried = false;
  std::optional<Attempt> chosen;
  if (cmd.placement >= static_cast<int>(placements.size()))
    throw InvalidInput(
        fmt::format("--placement {}: only placements 0 to {} apply here", cmd.placement, placements.size() - 1));
  // The first placement's grid, made once: its attempt and the quarter-cell offset both use it.
  const Grid first_grid = make_grid(grid_points, grid_normals, placements[0]);
  if (placements.size() > 2)
    for (Vec3& p : placements[2].plane_points)
      p += first_grid.transform().vector_to_model(Vec3::Constant(0.25 * first_grid.spacing()));
  // A is better than B: valid beats invalid, an embedding beats a failed one, and among valid
  // meshes fewer entities off their geometry (ties: the earlier placement).
  auto better = [](const Attempt& a, const Attempt& b) {
    if (a.ok != b.ok) return a.ok;
    if (a.er.ok() != b.er.ok()) return a.er.ok();
    return a.ok && a.off_geometry() < b.off_geometry();
  };
  static constexpr const char* kPlacement[] = {"through the vertices", "centred on the box",
                                               "a quarter cell off the vertices", "through the box's centre"};
  // Placements are compared by the entities off their geometry only where the cell resolves every
  // feature: below that such entities are expected (the features-below-cell warning names them),
  // and another placement trades some for others.
  // (Every placement has the first one's spacing, so its features below the cell are the ones
  // named after the scan.)
  const std::vector<FeatureSize> small = features_below(stats, first_grid.spacing());
  const bool compare_geometry = !baseline && small.empty();
  std::vector<Attempt> valid;  // valid base meshes not completed yet, in placement order
  std::optional<Attempt> best_failure;
  auto keep_failure = [&](Attempt&& at) {
    if (!best_failure || better(at, *best_failure)) best_failure = std::move(at);
  };
  for (std::size_t pi = 0; pi < placements.size() && !chosen; ++pi) {
    if (cmd.placement >= 0 && static_cast<int>(pi) != cmd.placement) continue;
    const bool last = pi + 1 == placements.size() || cmd.placement >= 0;
    Attempt at = run_base(cmd, brep, query, pi == 0 ? first_grid : make_grid(grid_points, grid_normals, placements[pi]),
                          placements[pi].plane_points.empty(), baseline, bar, report);
    // A vertex of valence above 6 fails on every placement: no point in trying others.
    const bool hopeless = std::any_of(at.er.failures.begin(), at.er.failures.end(),
                                      [](const EntityDiagnostic& d) { return d.kind == "valence"; });
    const bool clean = at.ok && (at.off_geometry() == 0 || !compare_geometry);
    if (!last && !hopeless && !clean)
      say(common, at.ok ? fmt::format("hexembed: note: on the grid {} {} entities lie off their geometry (far from "
                                      "it or overhanging a half-turn arc or surface); trying the grid {}",
                                      kPlacement[pi], at.off_geometry(), kPlacement[pi + 1])
                        : fmt::format("hexembed: note: the grid {} did not give a valid mesh; trying the grid {}",
                                      kPlacement[pi], kPlacement[pi + 1]));
    if (at.ok)
      valid.push_back(std::move(at));
    else
      keep_failure(std::move(at));
    if (hopeless) break;
    if (!clean && !last) continue;
    // The valid base meshes so far, least off their geometry first: completed (final stage) until
    // one has no inverted hex, else the scan goes on with the next placement.
    if (compare_geometry)
      std::stable_sort(valid.begin(), valid.end(),
                       [](const Attempt& x, const Attempt& y) { return x.off_geometry() < y.off_geometry(); });
    for (Attempt& v : valid) {
      if (cmd.stage == "final" && v.er.ok() && v.vr.ok())
        complete_attempt(v, cmd, common, brep, query, io, baseline, bar, report, fine, fine_tried);
      if (v.ok) {
        chosen = std::move(v);
        break;
      }
      if (!last) say(common, "hexembed: note: hexes stayed inverted after completion on that grid; trying another");
      keep_failure(std::move(v));
    }
    valid.clear();
  }
  if (!chosen) chosen = std::move(best_failure);
  bar.finish();
  const Grid& grid = *chosen->grid;
  const EmbedReport& er = chosen->er;
  // The diagnostics with the size to suggest: the smaller of the embedding's (half the cell) and
  // half the entity's own feature (two cells across it).
  std::vector<EntityDiagnostic> diagnostics = er.failures;
  for (EntityDiagnostic& d : diagnostics) {
    const double f = feature_of(brep, stats, d.entity);
    if (d.suggested_cell_size > 0 && std::isfinite(f) && 0.5 * f < d.suggested_cell_size)
      d.suggested_cell_size = 0.5 * f;
  }
  const HexMesh& mesh = chosen->mesh;
  const VerifyReport& vr = chosen->vr;
  const std::optional<CompleteReport>& cr = chosen->cr;
  const MeshQuality& quality = chosen->quality;
  report.data()["grid"] = {{"cells", {grid.cells()[0], grid.cells()[1], grid.cells()[2]}},
                           {"cell_size", grid.spacing()},
                           {"aligned", !grid.transform().is_identity()},
                           {"centred", chosen->centred}};

  // Step 7: write every output (each atomically); a failed embedding writes nothing unless asked.
  const bool inverted = cr && quality.inverted > 0;
  const bool failed = !chosen->ok;
  report.begin("write");
  WriteOptions wo;
  wo.msh.binary = cmd.binary;
  {
    // Quality arrays for ParaView; an inverted hex's infinite condition number is written as 1e30.
    auto finite = [](std::vector<double> v) {
      for (double& x : v)
        if (!std::isfinite(x)) x = 1e30;
      return v;
    };
    wo.vtu.hex_arrays = {{"scaled_jacobian", quality.scaled_jacobian},
                         {"condition", finite(quality.condition)},
                         {"edge_ratio", finite(quality.edge_ratio)}};
  }
  if (!failed || cmd.write_failed)
    for (const auto& out : cmd.outputs) write_mesh(mesh, out, wo);

  report.data()["counts"] = {{"hexes", mesh.num_hexes()},
                             {"nodes", mesh.num_nodes()},
                             {"quads", mesh.quads.size()},
                             {"lines", mesh.lines.size()}};
  report.data()["verify"] = {{"ok", vr.ok()}, {"failures", vr.failures}, {"figures", vr.figures}};
  std::vector<nlohmann::json> diags;
  diags.reserve(diagnostics.size());
  for (const auto& d : diagnostics)
    diags.push_back({{"entity", fmt::format("{} {}", dim_name(d.entity.dim), d.entity.id)},
                     {"kind", d.kind},
                     {"where", {d.where.x(), d.where.y(), d.where.z()}},
                     {"reason", d.reason},
                     {"suggested_cell_size", d.suggested_cell_size}});
  report.data()["diagnostics"] = diags;
  // Features smaller than a cell (a cell budget or a user's size above the feature rule): the
  // embedding keeps the topology where it succeeds, but such an entity may be one or two grid
  // entities wide, or fall onto the nodes of its neighbour. Named, with the size that would capture
  // them (two cells across, as the default resolution wants).
  {
    std::vector<nlohmann::json> js;
    js.reserve(small.size());
    for (const FeatureSize& f : small)
      js.push_back({{"entity", fmt::format("{} {}", dim_name(f.a.dim), f.a.id)},
                    {"kind", f.kind},
                    {"size", f.size},
                    {"where", {f.where.x(), f.where.y(), f.where.z()}},
                    {"suggested_cell_size", 0.5 * f.size}});
    report.data()["features_below_cell"] = js;
  }
  // Entities the mesh follows at more than a cell on average (a chain a cell beside its curve, a
  // patch beside its surface): the topology holds, but a matching by geometry, as hexcheck does,
  // would not find them. Named, with a size that would halve their distance in cells at least.
  const std::vector<FarEntity>& far = vr.far_entities;
  auto far_size = [&](const FarEntity& f) { return 0.5 * grid.spacing() / std::max(1.0, f.mean_cells); };
  {
    std::vector<nlohmann::json> js;
    js.reserve(far.size());
    for (const FarEntity& f : far)
      js.push_back({{"entity", fmt::format("{} {}", dim_name(f.dim), f.id)},
                    {"mean_distance_cells", f.mean_cells},
                    {"where", {f.where.x(), f.where.y(), f.where.z()}},
                    {"suggested_cell_size", far_size(f)}});
    report.data()["far_from_geometry"] = js;
    js.clear();
    js.reserve(vr.overhangs.size());
    for (const FarEntity& f : vr.overhangs)
      js.push_back({{"entity", fmt::format("{} {}", dim_name(f.dim), f.id)},
                    {"pessimistic_mean_distance_cells", f.mean_cells},
                    {"where", {f.where.x(), f.where.y(), f.where.z()}}});
    report.data()["overhanging_geometry"] = js;
  }
  report.data()["quality"] = {
      {"min_scaled_jacobian", quality.min_scaled_jacobian},
      {"mean_scaled_jacobian", quality.mean_scaled_jacobian},
      {"max_condition", quality.max_condition},
      {"max_edge_ratio", quality.max_edge_ratio},
      {"inverted", quality.inverted},
      {"sj_histogram", {{"edges", quality.sj_histogram.edges}, {"counts", quality.sj_histogram.counts}}}};
  // Where the hexes that stay inverted are, region by region (named by volume and B-Rep entity).
  const std::vector<InvertedRegion> regions =
      inverted ? inverted_regions(mesh, quality.scaled_jacobian) : std::vector<InvertedRegion>{};
  {
    std::vector<nlohmann::json> js;
    js.reserve(regions.size());
    for (const InvertedRegion& g : regions)
      js.push_back({{"volume", g.volume},
                    {"hexes", g.hexes},
                    {"worst_scaled_jacobian", g.worst},
                    {"centre", {g.centre.x(), g.centre.y(), g.centre.z()}},
                    {"at", fmt::format("{} {}", dim_name(g.at.dim), g.at.id)}});
    report.data()["inverted_regions"] = js;
  }
  if (cr) {
    report.data()["completion"] = {{"pillow_hexes", cr->pillow.new_hexes},
                                   {"max_vertex_move", cr->project.max_vertex_move},
                                   {"max_curve_move", cr->project.max_curve_move},
                                   {"max_surface_move", cr->project.max_surface_move},
                                   {"smoothing_sweeps", cr->smooth.iterations},
                                   {"initial_min_scaled_jacobian", cr->smooth.initial_min},
                                   {"reached_min_quality", cr->smooth.reached},
                                   {"notes", cr->project.notes},
                                   {"guarded_relaxation", cr->guarded}};
    if (!std::isnan(cr->first_attempt_min))
      report.data()["completion"]["first_attempt_min_scaled_jacobian"] = cr->first_attempt_min;
  }
  if (!cmd.report.empty()) report.write(cmd.report);

  // Per-entity diagnostics: always on stderr (even with --quiet) when meshing failed.
  for (const auto& d : diagnostics) {
    std::fputs(fmt::format("hexembed: {} {}: {} at ({:.4g}, {:.4g}, {:.4g}): {}{}\n", dim_name(d.entity.dim),
                           d.entity.id, d.kind, d.where.x(), d.where.y(), d.where.z(), d.reason,
                           d.suggested_cell_size > 0 ? fmt::format(" (try --cell-size {:.3g})", d.suggested_cell_size)
                                                     : std::string())
                   .c_str(),
               stderr);
  }
  if (inverted) {
    const bool retried = cr && !std::isnan(cr->first_attempt_min);
    std::fputs(fmt::format("hexembed: meshing failed: {} hexes remain inverted after smoothing (worst scaled Jacobian "
                           "{:.3f}{}); a finer --cell-size usually helps\n",
                           quality.inverted, quality.min_scaled_jacobian,
                           retried ? fmt::format(", after a second attempt with the guarded relaxation; the first "
                                                 "ended at {:.3f}",
                                                 cr->first_attempt_min)
                                   : std::string())
                   .c_str(),
               stderr);
    constexpr std::size_t kShown = 8;
    for (std::size_t i = 0; i < std::min(regions.size(), kShown); ++i) {
      const InvertedRegion& g = regions[i];
      std::fputs(fmt::format("hexembed: volume {}: {} inverted hex{} around ({:.4g}, {:.4g}, {:.4g}), at {} {} (worst "
                             "scaled Jacobian {:.3f})\n",
                             g.volume, g.hexes, g.hexes == 1 ? "" : "es", g.centre.x(), g.centre.y(), g.centre.z(),
                             dim_name(g.at.dim), g.at.id, g.worst)
                     .c_str(),
                 stderr);
    }
    if (regions.size() > kShown)
      std::fputs(fmt::format("hexembed: {} more regions in the report\n", regions.size() - kShown).c_str(), stderr);
    return 1;
  }
  if (failed) {
    std::fputs(fmt::format("hexembed: meshing failed: {} entities could not be embedded, {} verifier findings{}\n",
                           er.failures.size(), vr.failures.size(),
                           vr.failures.empty() ? std::string() : "; first: " + vr.failures.front())
                   .c_str(),
               stderr);
    return 1;
  }
  say(common, fmt::format("hexembed: {} hexes, {} nodes on a {}x{}x{} grid (cell {:.4g}) -> {}", mesh.num_hexes(),
                          mesh.num_nodes(), grid.cells()[0], grid.cells()[1], grid.cells()[2], grid.spacing(),
                          fmt::join(cmd.outputs, ", ")));
  if (cr) {
    say(common, fmt::format("hexembed: completed: {} sheet hexes; smoothing {} sweeps, worst scaled Jacobian {:.3f} -> "
                            "{:.3f} ({} the target {})",
                            cr->pillow.new_hexes, cr->smooth.iterations, cr->smooth.initial_min,
                            quality.min_scaled_jacobian, cr->smooth.reached ? "reached" : "below", cmd.min_quality));
    if (!std::isnan(cr->first_attempt_min))
      say(common, fmt::format("hexembed: note: hexes stayed inverted (worst {:.3f}); completed again with the guarded "
                              "interior relaxation, {}",
                              cr->first_attempt_min, cr->guarded ? "which is kept" : "which did no better"));
    for (const auto& n : cr->project.notes) say(common, "hexembed: note: " + n);
  }
  if (!small.empty()) {
    const std::string list = shown_list(small, [](const FeatureSize& f) {
      return fmt::format("{} {} ({}, {:.3g}: --cell-size {:.3g})", dim_name(f.a.dim), f.a.id, f.kind, f.size,
                         0.5 * f.size);
    });
    say(common, fmt::format("hexembed: warning: {} entities have features smaller than the cell ({:.4g}); their shape "
                            "is not resolved: {}",
                            small.size(), grid.spacing(), list));
  }
  if (!far.empty()) {
    const std::string list = shown_list(far, [&](const FarEntity& f) {
      return fmt::format("{} {} ({:.2f} cells, farthest at ({:.4g}, {:.4g}, {:.4g}): --cell-size {:.3g})",
                         dim_name(f.dim), f.id, f.mean_cells, f.where.x(), f.where.y(), f.where.z(), far_size(f));
    });
    say(common, fmt::format("hexembed: warning: {} {} more than a cell from {} geometry on average: {}", far.size(),
                            far.size() == 1 ? "entity lies" : "entities lie", far.size() == 1 ? "its" : "their", list));
  }
  if (!vr.overhangs.empty()) {
    const std::string list = shown_list(vr.overhangs, [](const FarEntity& f) {
      return fmt::format("{} {} ({:.2f} cells, first at ({:.4g}, {:.4g}, {:.4g}))", dim_name(f.dim), f.id, f.mean_cells,
                         f.where.x(), f.where.y(), f.where.z());
    });
    say(common, fmt::format("hexembed: warning: {} half-turn {} overhung past {} bounds, where a projection onto the "
                            "trimmed geometry can land on its far side (mean counting those nodes at the far side): {}",
                            vr.overhangs.size(), vr.overhangs.size() == 1 ? "entity is" : "entities are",
                            vr.overhangs.size() == 1 ? "its" : "their", list));
  }
  say(common,
      fmt::format("hexembed: scaled Jacobian min {:.3f} mean {:.3f}; condition max {:.3g}; edge ratio max {:.3g}",
                  quality.min_scaled_jacobian, quality.mean_scaled_jacobian, quality.max_condition,
                  quality.max_edge_ratio));
  if (!common.quiet) std::fputs(format_histogram(quality.sj_histogram).c_str(), stderr);
  if (vr.ok()) {
    say(common, "hexembed: topologically equivalent to the B-Rep (verified)");
    return 0;
  }
  // A baseline makes no claim of equivalence: its failures are findings, not errors.
  say(common, fmt::format("hexembed: {}: NOT topologically equivalent to the B-Rep ({} problems{}); first: {}",
                          baseline ? "warning" : "error", vr.failures.size(),
                          baseline ? ", as the paper predicts for in-out base grids" : "", vr.failures.front()));
  return baseline ? 0 : 1;
}

}  // namespace hexembed::cli
