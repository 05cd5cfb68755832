// Benchmark: mesh completion (paper section 5: sheets, projection, untangling and quality
// optimisation) of three visible CAD parts at the default resolution, whose base meshes have
// 0.5 to 2 million hexes: gmsh_mambo_s34 (0.53M), gmsh_Angled (0.97M), nist_ftc_09 (1.76M).
// Target (issue 15): under 60 s per million hexes on 2 cores. The base mesh is made by the
// library's pipeline as `hexembed mesh --stage base` makes it (the automatic cell size, the grid
// placement it chooses) and projected onto a tessellation of 0.02 cells, as the final stage does. Prints per
// part the hex counts, the wall time per phase, the time per million final hexes, the CPU time
// (the machine may be shared: wall time alone says little then), the worst and mean scaled
// Jacobian and the peak memory. Skips a part whose model is absent (../shared/models/visible).
#include "hexembed/cad/import.hpp"
#include "hexembed/complete/complete.hpp"
#include "hexembed/core/memory.hpp"
#include "hexembed/pipeline/mesh_model.hpp"
#include "hexembed/quality/mesh_quality.hpp"

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>

using namespace hexembed;

namespace {

/// User + system CPU seconds of this process so far.
double cpu_seconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec);
}

/// The base mesh of `hexembed mesh --stage base` (the library's pipeline), and the B-Rep to project onto.
struct Part {
  BRep fine;  ///< re-tessellated at 0.02 cells (the projection's)
  HexMesh base;
};

Part make_part(const std::filesystem::path& model) {
  Part out;
  MeshOptions o;
  o.stage = MeshStage::Base;
  MeshResult r = mesh_model(model, o);
  out.base = std::move(r.mesh);
  ImportOptions fo = import_options(o);
  fo.deflection = 0.02 * r.grid.spacing();
  out.fine = import_model(model, fo);
  return out;
}

void run(benchmark::State& state, const char* file) {
  const std::filesystem::path model = std::filesystem::path(HEXEMBED_SHARED_DIR) / "models" / "visible" / file;
  if (!std::filesystem::exists(model)) {
    state.SkipWithError((model.string() + " absent").c_str());
    return;
  }
  const Part part = make_part(model);
  const BRepQuery q(part.fine);
  CompleteReport r;
  MeshQuality mq;
  Index hexes = 0;
  double seconds = 0, cpu = 0;
  for (auto _ : state) {
    HexMesh m = part.base;
    const double c0 = cpu_seconds();
    const auto t0 = std::chrono::steady_clock::now();
    r = complete_mesh(q, m);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    cpu = cpu_seconds() - c0;
    state.SetIterationTime(seconds);
    mq = measure_quality(m);
    hexes = m.num_hexes();
  }
  const double per_million = seconds / (static_cast<double>(hexes) / 1e6);
  state.counters["base_hexes"] = static_cast<double>(part.base.num_hexes());
  state.counters["final_hexes"] = static_cast<double>(hexes);
  state.counters["s_per_Mhex"] = per_million;
  state.counters["min_sj"] = mq.min_scaled_jacobian;
  std::printf(
      "%s: completion of %d base hexes -> %d hexes: %.1f s = %.1f s per million hexes (target < 60); CPU %.1f s "
      "(%.1f s per million)\n  phases: sheets %.1f s, projection %.1f s, untangling %.1f s, quality %.1f s; "
      "%lld regions, %lld L-BFGS iterations\n  scaled Jacobian min %.3f mean %.3f, %lld inverted; peak "
      "memory %.0f MB\n",
      file, part.base.num_hexes(), hexes, seconds, per_million, cpu, cpu / (static_cast<double>(hexes) / 1e6),
      r.seconds.pillow, r.seconds.project, r.seconds.untangle, r.seconds.quality,
      static_cast<long long>(r.smooth.regions), static_cast<long long>(r.smooth.iterations), mq.min_scaled_jacobian,
      mq.mean_scaled_jacobian, static_cast<long long>(mq.inverted), static_cast<double>(peak_memory_bytes()) / 1e6);
  std::fflush(stdout);
}

void BM_CompleteMambo(benchmark::State& state) { run(state, "gmsh_mambo_s34.step"); }
void BM_CompleteAngled(benchmark::State& state) { run(state, "gmsh_Angled.step"); }
void BM_CompleteFtc09(benchmark::State& state) { run(state, "nist_ftc_09_asme1_rd.stp"); }
BENCHMARK(BM_CompleteMambo)->Unit(benchmark::kSecond)->UseManualTime()->Iterations(1);
BENCHMARK(BM_CompleteAngled)->Unit(benchmark::kSecond)->UseManualTime()->Iterations(1);
BENCHMARK(BM_CompleteFtc09)->Unit(benchmark::kSecond)->UseManualTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
