// Benchmark: local enrichment (issue 14; docs/enrichment.md) against the uniform grid that captures
// the same features, on nist_ftc_06 and gmsh_918 of ../shared/models/visible (or the models named
// on the command line). Per model it runs `mesh_model` at the base stage on placement 0 twice:
//   - adaptive: the tool's own settings (no cell size: the planned adaptive grid, embed_enriched);
//   - uniform: a cell size at which a uniform grid of at most --uniform-cells cells fits (the grid
//     capturing the same features, at the adaptive grid's smallest cell, needs 10^7 to 10^10
//     cells: more than a laptop's memory for the larger parts). Its embedding time is measured at
//     that size and scaled by the cell ratio to the capturing grid (the embedding is linear in the
//     cells: every cell is classified and flooded), and the row says so.
// Prints a table: hexes of both, their ratio (target: the adaptive grid at least 20 times fewer),
// the embedding seconds of both, the adaptive grid's cell sizes and rounds, the verdicts. Skipped
// with a message when the corpus is absent.
// Usage: bench_enrich [--uniform-cells N] [model files...]
#include "hexembed/brep/measure.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/cad/import.hpp"
#include "hexembed/pipeline/mesh_model.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace hexembed;

namespace {

/// Wall seconds of the report's "embed" stages (every attempt's).
double embed_seconds(const MeshResult& r) {
  double s = 0.0;
  const nlohmann::json& data = r.report.data();
  if (!data.contains("stages")) return s;
  for (const auto& st : data["stages"])
    if (st.value("name", "") == "embed") s += st.value("seconds", 0.0);
  return s;
}

struct Row {
  std::string name;
  std::size_t adaptive_hexes = 0;
  double adaptive_embed_s = 0.0, base_cell = 0.0, smallest_cell = 0.0, capturing_cell = 0.0;
  int rounds = 0;
  bool adaptive_ok = false;
  double capturing_hexes = 0.0;
  std::size_t uniform_hexes = 0;
  double uniform_cell = 0.0, uniform_embed_s = 0.0, scaled_embed_s = 0.0;
  bool uniform_ok = false;
};

Row run_model(const fs::path& file, double uniform_cells) {
  Row row;
  row.name = file.filename().string();
  // The tool's own settings on placement 0.
  MeshOptions o;
  o.stage = MeshStage::Base;
  o.placement = 0;
  o.source = file;
  const BRep brep = import_model(file, import_options(o));
  const BRepStats stats = measure_brep(brep, BRepQuery(brep));
  const MeshResult a = mesh_model(brep, o);
  row.adaptive_hexes = a.mesh.hexes.size();
  row.adaptive_embed_s = embed_seconds(a);
  row.base_cell = a.grid.spacing();
  row.smallest_cell = a.smallest_cell;
  row.rounds = a.refinement_rounds;
  row.adaptive_ok = a.ok;
  // The uniform grid capturing the same features: the adaptive grid's smallest cell everywhere.
  row.capturing_cell = a.smallest_cell;
  row.capturing_hexes = stats.total_volume / std::pow(a.smallest_cell, 3.0);
  // A uniform grid that fits: the box at `uniform_cells` cells at most.
  const Vec3 box = stats.box.size();
  const double h = std::max(a.smallest_cell, std::cbrt(box.prod() / uniform_cells));
  MeshOptions u = o;
  u.cell_size = h;
  const MeshResult b = mesh_model(brep, u);
  row.uniform_cell = b.grid.spacing();
  row.uniform_hexes = b.mesh.hexes.size();
  row.uniform_embed_s = embed_seconds(b);
  row.uniform_ok = b.ok;
  const double cells_ratio = std::pow(row.uniform_cell / row.capturing_cell, 3.0);
  row.scaled_embed_s = row.uniform_embed_s * cells_ratio;
  return row;
}

}  // namespace

int main(int argc, char** argv) {
  fs::path shared = HEXEMBED_SHARED_DIR;
  if (const char* env = std::getenv("HEXEMBED_SHARED_DIR")) shared = env;
  double uniform_cells = 1e7;
  std::vector<fs::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--uniform-cells" && i + 1 < argc)
      uniform_cells = std::atof(argv[++i]);
    else
      files.emplace_back(arg);
  }
  if (files.empty())
    for (const char* name : {"nist_ftc_06_asme1_rd.stp", "gmsh_918_pump_carter_sup.stp"})
      files.push_back(shared / "models" / "visible" / name);
  std::vector<fs::path> present;
  for (const fs::path& f : files)
    if (fs::exists(f))
      present.push_back(f);
    else
      std::printf("bench_enrich: %s absent (skipped)\n", f.c_str());
  if (present.empty()) return 0;
  std::printf(
      "| model | adaptive hexes | cells (base .. smallest) | rounds | verified | uniform hexes at smallest | ratio | "
      "adaptive embed s | uniform embed s (measured at cell, hexes, verified) | uniform embed s at smallest (scaled) "
      "|\n");
  std::printf("|---|---:|---|---:|---|---:|---:|---:|---|---:|\n");
  for (const fs::path& f : present) {
    try {
      const Row r = run_model(f, uniform_cells);
      std::printf(
          "| %s | %zu | %.4g .. %.4g | %d | %s | %.3g | %.1f | %.1f | %.1f (%.4g, %zu, %s) | %.0f |\n", r.name.c_str(),
          r.adaptive_hexes, r.base_cell, r.smallest_cell, r.rounds, r.adaptive_ok ? "yes" : "no", r.capturing_hexes,
          r.capturing_hexes / static_cast<double>(std::max<std::size_t>(1, r.adaptive_hexes)), r.adaptive_embed_s,
          r.uniform_embed_s, r.uniform_cell, r.uniform_hexes, r.uniform_ok ? "yes" : "no", r.scaled_embed_s);
    } catch (const std::exception& e) {
      std::printf("| %s | error: %s |\n", f.filename().c_str(), e.what());
    }
    std::fflush(stdout);
  }
  return 0;
}
