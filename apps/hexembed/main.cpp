// hexembed: all-hexahedral meshing of CAD models by feature embedding in a Cartesian grid.
// The command line maps library exceptions to exit codes: 0 ok, 1 meshing or check failed (with
// per-entity diagnostics), 2 bad input or usage. Errors are one line on stderr.

#include "commands.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <new>
#include <thread>

namespace {

using namespace hexembed;
using namespace hexembed::cli;

/// Accepts a finite number > 0 ("must be a positive number" otherwise).
const CLI::Validator kPositive(
    [](std::string& input) -> std::string {
      try {
        std::size_t used = 0;
        const double v = std::stod(input, &used);
        if (used == input.size() && std::isfinite(v) && v > 0) return {};
      } catch (const std::exception&) {
      }
      return "must be a positive number, not '" + input + "'";
    },
    "POSITIVE");

/// --overlaps and --overlap-priority (CAD assemblies whose solids interfere).
void add_overlap_options(CLI::App& sub, std::string& overlaps, std::vector<std::string>& priority) {
  auto* o = sub.add_option("--overlaps", overlaps,
                           "CAD assemblies whose solids overlap: error, or subtract (the overlap stays with one "
                           "solid, the other is cut by it)")
                ->check(CLI::IsMember({"error", "subtract"}))
                ->capture_default_str();
  sub.add_option("--overlap-priority", priority,
                 "With --overlaps subtract: solid names that keep the overlaps, first first (default: file order)")
      ->delimiter(',')
      ->needs(o);
}

int error_line(const std::string& what, int code) {
  std::fputs(fmt::format("hexembed: error: {}\n", what).c_str(), stderr);
  return code;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"hexembed " HEXEMBED_VERSION
               ": all-hexahedral meshes of CAD models whose every vertex, curve, surface and volume owns its own\n"
               "mesh entities (feature embedding in a Cartesian grid). Exit codes: 0 ok, 1 meshing or check failed,\n"
               "2 bad input or usage.",
               "hexembed"};
  app.set_version_flag("--version", "hexembed " HEXEMBED_VERSION);
  app.require_subcommand(1);
  app.fallthrough();  // -q and --threads also after the subcommand
  CommonOptions common;
  app.add_flag("-q,--quiet", common.quiet, "No progress bar or informational lines");
  app.add_option("--threads", common.threads, "Worker threads (0 = all cores); the output does not depend on it")
      ->check(CLI::Range(0, 1024));

  // --- mesh ---------------------------------------------------------------------------------------
  MeshCommand mesh;
  auto* m = app.add_subcommand("mesh", "Mesh a model (STEP, IGES, BREP, STL, OBJ, OFF, PLY) into hexahedra");
  m->add_option("input", mesh.input, "The model file")->required();
  m->add_option("-o,--output", mesh.outputs, "Output mesh, format by extension (.msh, .vtu, .exo, .inp); may repeat")
      ->required();
  auto* cs = m->add_option("--cell-size", mesh.options.cell_size, "Cell edge length in model units")->check(kPositive);
  auto* cn = m->add_option("--cells", mesh.options.cells, "Cells along the longest side of the model's box")
                 ->check(CLI::Range(std::int64_t{1}, std::int64_t{100000}));
  cs->excludes(cn);
  m->add_option("--method", mesh.method,
                "embed: the paper's feature embedding; inout-inside: cells whose centre is inside (baseline); "
                "inout-intersect: inside plus cut cells (baseline)")
      ->check(CLI::IsMember({"embed", "inout-inside", "inout-intersect"}))
      ->capture_default_str();
  m->add_option("--stage", mesh.stage,
                "base: the embedded grid itself; final: boundary sheets, nodes projected onto the geometry, "
                "smoothed and untangled")
      ->check(CLI::IsMember({"base", "final"}))
      ->capture_default_str();
  m->add_option("--pillow", mesh.pillow,
                "final stage: surfaces: a sheet of hexes along every surface; curves: that and a sheet along the "
                "curves of every surface whose quads fold on a curve; none")
      ->check(CLI::IsMember({"curves", "surfaces", "none"}))
      ->capture_default_str();
  m->add_option("--min-quality", mesh.options.min_quality,
                "final stage: smoothing stops when every hex reaches this scaled Jacobian")
      ->check(CLI::Range(-1.0, 1.0))
      ->capture_default_str();
  m->add_option(
       "--max-iterations", mesh.options.max_iterations,
       "final stage: most optimisation rounds (L-BFGS runs, then projection onto the geometry) per region and phase")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  m->add_flag("--align", mesh.options.align, "Align the model's tightest bounding box with the grid first");
  m->add_option("--placement", mesh.options.placement,
                "Try only this grid placement: 0 through the vertices, 1 centred, 2 a quarter cell off the vertices, "
                "3 through the box's centre (default: each in turn until one gives a valid mesh)")
      ->check(CLI::Range(0, 3));
  m->add_flag("--centre-grid", mesh.options.centre_grid,
              "Centre the grid on the model's box (default: shift it by under half a cell so that grid planes pass "
              "through the most B-Rep vertices)");
  m->add_flag("--binary", mesh.binary, "Binary MSH instead of ASCII");
  m->add_option("--feature-angle", mesh.options.feature_angle_deg,
                "Triangle meshes: dihedral angle (degrees) of a feature edge")
      ->check(CLI::Range(0.0, 180.0))
      ->capture_default_str();
  m->add_option("--deflection", mesh.options.deflection,
                "CAD tessellation chordal deflection (model units; default: cell/10)")
      ->check(kPositive);
  m->add_option("--cell-budget", mesh.options.cell_budget, "Most cells the automatic resolution may choose")
      ->check(CLI::Range(std::int64_t{1000}, std::int64_t{2'000'000'000}))
      ->capture_default_str();
  m->add_option("--min-cell-size", mesh.options.min_cell_size,
                "Adaptive grid: smallest cell (model units; default: what the features want, within --hex-budget); "
                "with --cell-size it turns local refinement on")
      ->check(kPositive);
  m->add_option("--max-cell-size", mesh.options.max_cell_size,
                "Adaptive grid: largest (base) cell (model units; default: from --hex-budget)")
      ->check(kPositive);
  m->add_option("--hex-budget", mesh.options.hex_budget, "Adaptive grid: most hexes in the base mesh")
      ->check(CLI::Range(std::int64_t{1000}, std::int64_t{2'000'000'000}))
      ->capture_default_str();
  m->add_option("--report", mesh.report,
                "Write a report: R.json (stage times, counts, peak memory, diagnostics) or R.html (one page: a 3D "
                "view, the quality histogram, the entity table, the diagnostics marked)");
  m->add_flag("--write-failed", mesh.write_failed, "Write the mesh even when embedding failed (to inspect it)");
  add_overlap_options(*m, mesh.overlaps, mesh.overlap_priority);
  m->add_option("--time-limit", mesh.time_limit,
                "Stop after this many seconds: exit 1 naming the stage reached, nothing written (SIGINT and "
                "SIGTERM stop the run the same way, exit 130 and 143)")
      ->check(kPositive);

  // --- info ---------------------------------------------------------------------------------------
  InfoCommand info;
  auto* i = app.add_subcommand("info", "Describe a model: entity counts, box, smallest feature, largest valence");
  i->add_option("input", info.input, "The model file")->required();
  i->add_flag("--json", info.json, "Print JSON instead of text");
  i->add_option("--feature-angle", info.feature_angle, "Triangle meshes: feature angle in degrees")
      ->check(CLI::Range(0.0, 180.0));
  add_overlap_options(*i, info.overlaps, info.overlap_priority);

  // --- check --------------------------------------------------------------------------------------
  CheckCommand check;
  auto* c = app.add_subcommand("check", "Check that a hex mesh (MSH 4.1) is topologically equivalent to its B-Rep");
  c->add_option("mesh", check.mesh, "The mesh file (MSH 4.1 with $Entities)")->required();
  c->add_option("--cad", check.cad, "The model the mesh was made from: match entities by geometry");
  c->add_option("--min-sj", check.min_sj, "Fail below this minimum scaled Jacobian");
  c->add_option("--tol-cells", check.tol_cells, "Matching tolerance in median hex edge lengths")->capture_default_str();
  c->add_option("--max-dist-cells", check.max_dist_cells, "Fail when an owned node is farther from its entity");
  c->add_flag("--json", check.json, "Also print the figures as JSON");

  // A first word that is neither an option nor a subcommand ("hexembed mesch"): CLI11 would only say
  // that a subcommand is required.
  if (argc > 1 && argv[1][0] != '-' &&
      app.get_subcommands([&](const CLI::App* sub) { return sub->check_name(argv[1]); }).empty())
    return error_line(
        fmt::format("unknown subcommand '{}' (expected mesh, info or check; see hexembed --help)", argv[1]), 2);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return error_line(fmt::format("{} (see hexembed --help)", e.what()), 2);
  }

  const int threads =
      common.threads > 0 ? common.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  try {
    if (m->parsed()) return run_mesh(mesh, common);
    if (i->parsed()) return run_info(info, common);
    if (c->parsed()) return run_check(check, common);
  } catch (const InvalidInput& e) {
    return error_line(e.what(), 2);
  } catch (const IOError& e) {
    return error_line(e.what(), 2);
  } catch (const ResourceError& e) {
    return error_line(e.what(), 2);
  } catch (const TopologyError& e) {
    return error_line(e.what(), 1);
  } catch (const Cancelled&) {
    return error_line("cancelled", 130);
  } catch (const std::bad_alloc&) {
    return error_line("out of memory (try a larger --cell-size)", 2);
  } catch (const std::exception& e) {
    return error_line(fmt::format("internal error: {}", e.what()), 1);
  }
  return 2;
}
