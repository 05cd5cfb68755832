// `hexembed mesh`: the pipeline (pipeline/mesh_model.hpp) with a progress bar, then the outputs
// written (each atomically) and the result printed.

#include "commands.hpp"
#include "progress_bar.hpp"
#include "run_limits.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/io/write_mesh.hpp"
#include "hexembed/pipeline/html_report.hpp"
#include "hexembed/pipeline/mesh_model.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <system_error>
#include <vector>

namespace hexembed::cli {

namespace {

void say(const CommonOptions& common, const std::string& line) {
  if (!common.quiet) std::fputs((line + "\n").c_str(), stderr);
}

/// Always on stderr, even with --quiet (what a failure says).
void tell(const std::string& line) { std::fputs((line + "\n").c_str(), stderr); }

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

/// Step 0: refuse unusable outputs before any work (unknown format, missing folder, the HTML report's
/// libraries missing).
void check_outputs(const MeshCommand& cmd) {
  if (!cmd.report.empty() && is_html_report(cmd.report)) check_html_report_libraries();
  for (const auto& out : cmd.outputs) {
    check_mesh_extension(out);
    const auto dir = std::filesystem::path(out).parent_path();
    if (!dir.empty() && !std::filesystem::is_directory(dir))
      throw IOError(fmt::format("{}: folder {} does not exist", out, dir.string()));
  }
}

/// The library's options from the command line, notes printed as the run makes them.
MeshOptions mesh_options(const MeshCommand& cmd, const CommonOptions& common, ProgressBar& bar, RunLimits& limits) {
  MeshOptions o = cmd.options;
  o.method = parse_method(cmd.method);
  o.stage = parse_stage(cmd.stage);
  o.pillow = parse_pillow(cmd.pillow);
  o.overlaps = cmd.overlaps == "subtract" ? OverlapPolicy::Subtract : OverlapPolicy::Error;
  o.overlap_priority = cmd.overlap_priority;
  o.progress = limits.track(bar.hook());
  o.on_status = [&bar](const std::string& s) { bar.set_detail(s); };
  o.cancel = [&limits] { return limits.stop(); };
  o.on_note = [&common](const MeshNote& n) {
    say(common, (n.kind == MeshNote::Kind::Resolution ? "hexembed: " : "hexembed: note: ") + n.text);
  };
  return o;
}

std::string point_str(const Vec3& p) { return fmt::format("({:.4g}, {:.4g}, {:.4g})", p.x(), p.y(), p.z()); }

/// Per-entity diagnostics: always on stderr when meshing failed.
void print_diagnostics(const MeshResult& r) {
  for (const auto& d : r.diagnostics)
    tell(fmt::format(
        "hexembed: {} {}: {} at {}: {}{}", dim_name(d.entity.dim), d.entity.id, d.kind, point_str(d.where), d.reason,
        d.suggested_cell_size > 0 ? fmt::format(" (try --cell-size {:.3g})", d.suggested_cell_size) : std::string()));
}

/// Hexes that stayed inverted: the count, then region by region.
void print_inverted(const MeshResult& r) {
  const CompleteReport& cr = *r.completion;
  const bool retried = !std::isnan(cr.first_attempt_min);
  tell(fmt::format(
      "hexembed: meshing failed: {} hexes remain inverted after smoothing (worst scaled Jacobian "
      "{:.3f}{}); a finer --cell-size usually helps",
      r.quality.inverted, r.quality.min_scaled_jacobian,
      retried ? fmt::format(", after a second attempt with the guarded relaxation; the first ended at {:.3f}",
                            cr.first_attempt_min)
              : std::string()));
  constexpr std::size_t kShown = 8;
  const std::vector<InvertedRegion>& regions = r.inverted_regions;
  for (std::size_t i = 0; i < std::min(regions.size(), kShown); ++i) {
    const InvertedRegion& g = regions[i];
    tell(fmt::format("hexembed: volume {}: {} inverted hex{} around {}, at {} {} (worst scaled Jacobian {:.3f})",
                     g.volume, g.hexes, g.hexes == 1 ? "" : "es", point_str(g.centre), dim_name(g.at.dim), g.at.id,
                     g.worst));
  }
  if (regions.size() > kShown) tell(fmt::format("hexembed: {} more regions in the report", regions.size() - kShown));
}

void print_embedding_failed(const MeshResult& r) {
  const VerifyReport& vr = r.verify;
  tell(fmt::format("hexembed: meshing failed: {} entities could not be embedded, {} verifier findings{}",
                   r.diagnostics.size(), vr.failures.size(),
                   vr.failures.empty() ? std::string() : "; first: " + vr.failures.front()));
}

/// The completion's figures and notes (final stage).
void print_completion(const MeshResult& r, const MeshCommand& cmd, const CommonOptions& common) {
  const CompleteReport& cr = *r.completion;
  say(common,
      fmt::format("hexembed: completed in {:.1f} s (sheets {:.1f}, projection {:.1f}, untangling {:.1f}, quality "
                  "{:.1f}): {} sheet hexes; {} L-BFGS iterations, worst scaled Jacobian {:.3f} -> {:.3f} ({} the "
                  "target {})",
                  cr.seconds.total, cr.seconds.pillow, cr.seconds.project, cr.seconds.untangle, cr.seconds.quality,
                  cr.pillow.new_hexes, cr.smooth.iterations, cr.smooth.initial_min, r.quality.min_scaled_jacobian,
                  cr.smooth.reached ? "reached" : "below", cmd.options.min_quality));
  constexpr std::size_t kShown = 4;
  for (std::size_t i = 0; i < std::min(cr.low_quality.size(), kShown); ++i)
    say(common, fmt::format("hexembed: below {}: {} hex{} around {} (worst {:.3f}): {}", cmd.options.min_quality,
                            cr.low_quality[i].where.hexes, cr.low_quality[i].where.hexes == 1 ? "" : "es",
                            point_str(cr.low_quality[i].where.centre), cr.low_quality[i].where.worst,
                            cr.low_quality[i].reason));
  if (cr.low_quality.size() > kShown)
    say(common, fmt::format("hexembed: {} more regions below {} in the report", cr.low_quality.size() - kShown,
                            cmd.options.min_quality));
  if (!std::isnan(cr.first_attempt_min))
    say(common, fmt::format("hexembed: note: hexes stayed inverted (worst {:.3f}); completed again with the guarded "
                            "interior relaxation, {}",
                            cr.first_attempt_min, cr.guarded ? "which is kept" : "which did no better"));
  for (const auto& n : cr.project.notes) say(common, "hexembed: note: " + n);
}

/// The warnings of a valid mesh: features below the cell, entities far from or overhanging their geometry.
void print_warnings(const MeshResult& r, const CommonOptions& common) {
  if (!r.features_below_cell.empty()) {
    const std::string list = shown_list(r.features_below_cell, [&r](const FeatureBelowCell& s) {
      const FeatureSize& f = s.feature;
      return fmt::format("{} {} ({}, {:.3g}: {} {:.3g})", dim_name(f.a.dim), f.a.id, f.kind, f.size,
                         r.adaptive ? "--min-cell-size" : "--cell-size", s.suggested_cell_size);
    });
    if (r.adaptive)
      say(common, fmt::format("hexembed: warning: {} entities have features smaller than the adaptive grid's smallest "
                              "cell ({:.4g}, the hex budget's limit); their shape is not resolved: {}",
                              r.features_below_cell.size(), r.smallest_cell, list));
    else
      say(common, fmt::format("hexembed: warning: {} entities have features smaller than the cell ({:.4g}); their "
                              "shape is not resolved: {}",
                              r.features_below_cell.size(), r.grid.spacing(), list));
  }
  const std::size_t nf = r.far_entities.size(), no = r.overhangs.size();
  if (nf > 0) {
    const std::string list = shown_list(r.far_entities, [](const FarFromGeometry& s) {
      const FarEntity& f = s.entity;
      return fmt::format("{} {} ({:.2f} cells, farthest at {}: --cell-size {:.3g})", dim_name(f.dim), f.id,
                         f.mean_cells, point_str(f.where), s.suggested_cell_size);
    });
    say(common, fmt::format("hexembed: warning: {} {} more than a cell from {} geometry on average: {}", nf,
                            nf == 1 ? "entity lies" : "entities lie", nf == 1 ? "its" : "their", list));
  }
  if (no > 0) {
    const std::string list = shown_list(r.overhangs, [](const FarEntity& f) {
      return fmt::format("{} {} ({:.2f} cells, first at {})", dim_name(f.dim), f.id, f.mean_cells, point_str(f.where));
    });
    say(common, fmt::format("hexembed: warning: {} half-turn {} overhung past {} bounds, where a projection onto the "
                            "trimmed geometry can land on its far side (mean counting those nodes at the far side): {}",
                            no, no == 1 ? "entity is" : "entities are", no == 1 ? "its" : "their", list));
  }
}

/// A valid mesh: what was written, the completion, the warnings, the quality and the verdict.
int print_success(const MeshResult& r, const MeshCommand& cmd, const CommonOptions& common) {
  const Grid& grid = r.grid;
  const MeshQuality& q = r.quality;
  if (r.adaptive)
    say(common, fmt::format("hexembed: {} hexes, {} nodes on an adaptive grid of cells {:.4g} to {:.4g} ({} levels of "
                            "refinement over a {}x{}x{} grid, {} embedding round{}) -> {}",
                            r.mesh.num_hexes(), r.mesh.num_nodes(), grid.spacing(), r.adaptive->min_cell_size(),
                            r.adaptive->deepest_level(), grid.cells()[0], grid.cells()[1], grid.cells()[2],
                            r.refinement_rounds, r.refinement_rounds == 1 ? "" : "s", fmt::join(cmd.outputs, ", ")));
  else
    say(common, fmt::format("hexembed: {} hexes, {} nodes on a {}x{}x{} grid (cell {:.4g}) -> {}", r.mesh.num_hexes(),
                            r.mesh.num_nodes(), grid.cells()[0], grid.cells()[1], grid.cells()[2], grid.spacing(),
                            fmt::join(cmd.outputs, ", ")));
  if (r.completion) print_completion(r, cmd, common);
  print_warnings(r, common);
  say(common,
      fmt::format("hexembed: scaled Jacobian min {:.3f} mean {:.3f}; condition max {:.3g}; edge ratio max {:.3g}",
                  q.min_scaled_jacobian, q.mean_scaled_jacobian, q.max_condition, q.max_edge_ratio));
  if (!common.quiet) std::fputs(format_histogram(q.sj_histogram).c_str(), stderr);
  const VerifyReport& vr = r.verify;
  if (vr.ok()) {
    say(common, "hexembed: topologically equivalent to the B-Rep (verified)");
    return 0;
  }
  // A baseline makes no claim of equivalence: its failures are findings, not errors.
  const bool baseline = cmd.method != "embed";
  say(common, fmt::format("hexembed: {}: NOT topologically equivalent to the B-Rep ({} problems{}); first: {}",
                          baseline ? "warning" : "error", vr.failures.size(),
                          baseline ? ", as the paper predicts for in-out base grids" : "", vr.failures.front()));
  return baseline ? 0 : 1;
}

}  // namespace

int run_mesh(const MeshCommand& cmd, const CommonOptions& common) {
  check_outputs(cmd);
  ProgressBar bar(!common.quiet);
  // Signals and the time limit cancel the pipeline through its hook; they end the run here, with
  // nothing written (each output is written to a temporary name and renamed when complete).
  RunLimits limits(cmd.time_limit);
  const auto stopped = [&] {
    bar.finish();
    tell("hexembed: error: " + limits.message());
    return limits.exit_code();
  };
  std::optional<MeshResult> run;
  try {
    run.emplace(mesh_model(cmd.input, mesh_options(cmd, common, bar, limits)));
  } catch (const Cancelled&) {
    if (limits.stop()) return stopped();
    throw;
  }
  MeshResult& result = *run;
  bar.finish();

  // Every output (each atomically); a failed mesh is written only when asked. A signal or the
  // time limit while writing removes what this run wrote.
  result.report.begin("write");
  std::vector<std::filesystem::path> written;
  const auto write_all = [&] {
    if (result.ok || cmd.write_failed) {
      const WriteOptions wo = result_write_options(result, cmd.binary);
      for (const auto& out : cmd.outputs) {
        if (limits.stop()) return;
        write_mesh(result.mesh, out, wo);
        written.emplace_back(out);
      }
    }
    if (!cmd.report.empty() && !limits.stop()) {
      if (is_html_report(cmd.report))
        write_html_report(result, cmd.report);
      else
        result.report.write(cmd.report);
      written.emplace_back(cmd.report);
    }
  };
  write_all();
  if (limits.stop()) {
    std::error_code ec;
    for (const auto& f : written) std::filesystem::remove(f, ec);
    return stopped();
  }

  print_diagnostics(result);
  if (result.inverted()) {
    print_inverted(result);
    return 1;
  }
  if (!result.ok) {
    print_embedding_failed(result);
    return 1;
  }
  return print_success(result, cmd, common);
}

}  // namespace hexembed::cli
