// Benchmark: mesh completion (paper section 5: sheets, projection, untangling and quality) of a
// base mesh of a million hexes or more (target: under 60 s on 2 cores). Models: the generated
// cylinder (closed curves, a curved surface, two planes; 128 cells along its longest side: 1.6M
// base hexes) and the generated L-bracket of the quick start (a hole, a fillet, concave curves;
// 180 cells: about 1M base hexes) and the 4-valent pyramid (230 cells, about 1M base hexes; its
// base corners keep the quality phase busy below the 0.3 target). Prints the hex counts, seconds, the
// worst and mean scaled Jacobian reached, L-BFGS iterations and peak memory. The CAD parts are in
// bench_complete_parts.cpp.
#include "hexembed/cad/generate.hpp"
#include "hexembed/complete/complete.hpp"
#include "hexembed/core/memory.hpp"
#include "hexembed/embed/embed_features.hpp"
#include "hexembed/mesh/from_embedding.hpp"
#include "hexembed/quality/mesh_quality.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>

using namespace hexembed;

namespace {

struct Base {
  BRep brep;
  HexMesh mesh;
};

Base make_base(const char* name, std::int64_t cells) {
  Base out;
  ImportOptions io;
  io.cells = cells;
  out.brep = generate_model(name, io);
  const BRepQuery q(out.brep);
  GridOptions go;
  go.cells = cells;
  Embedding emb(make_grid(out.brep.points, {}, go));
  embed_features(q, emb);
  out.mesh = mesh_from_embedding(out.brep, emb);
  return out;
}

void run(benchmark::State& state, const char* name, std::int64_t cells) {
  const Base b = make_base(name, cells);
  const BRepQuery q(b.brep);
  CompleteReport r;
  MeshQuality mq;
  Index hexes = 0;
  double seconds = 0;
  for (auto _ : state) {
    HexMesh m = b.mesh;
    const auto t0 = std::chrono::steady_clock::now();
    r = complete_mesh(q, m);
    seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime(seconds);
    mq = measure_quality(m);
    hexes = m.num_hexes();
  }
  state.counters["base_hexes"] = static_cast<double>(b.mesh.num_hexes());
  state.counters["final_hexes"] = static_cast<double>(hexes);
  state.counters["min_sj"] = mq.min_scaled_jacobian;
  state.counters["mean_sj"] = mq.mean_scaled_jacobian;
  state.counters["iterations"] = static_cast<double>(r.smooth.iterations);
  std::printf(
      "%s: completion of %d base hexes -> %d hexes: %.1f s (target < 60 s; sheets %.1f, projection %.1f, "
      "untangling %.1f, quality %.1f); scaled Jacobian min %.3f mean %.3f; %lld L-BFGS iterations; peak memory "
      "%.0f MB\n",
      name, b.mesh.num_hexes(), hexes, seconds, r.seconds.pillow, r.seconds.project, r.seconds.untangle,
      r.seconds.quality, mq.min_scaled_jacobian, mq.mean_scaled_jacobian, static_cast<long long>(r.smooth.iterations),
      static_cast<double>(peak_memory_bytes()) / 1e6);
}

void BM_CompleteCylinder(benchmark::State& state) { run(state, "cylinder", 128); }
void BM_CompleteLBracket(benchmark::State& state) { run(state, "lbracket", 180); }
void BM_CompletePyramid4(benchmark::State& state) { run(state, "pyramid4", 230); }
BENCHMARK(BM_CompleteCylinder)->Unit(benchmark::kSecond)->UseManualTime()->Iterations(1);
BENCHMARK(BM_CompleteLBracket)->Unit(benchmark::kSecond)->UseManualTime()->Iterations(1);
BENCHMARK(BM_CompletePyramid4)->Unit(benchmark::kSecond)->UseManualTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
