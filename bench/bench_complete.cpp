// Benchmark: mesh completion (paper section 5: sheets, projection, smoothing and untangling) of a
// base mesh of about one million hexes (target: under 60 s on 2 cores). Model: the generated
// cylinder (a closed curve pair, a curved surface, two planes) on a grid sized so that its base mesh
// has about 1M hexes. Prints the hex counts, seconds per stage, the worst and mean scaled Jacobian
// reached and peak memory.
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

const Base& base() {
  static const Base b = [] {
    Base out;
    ImportOptions io;
    io.cells = 128;
    out.brep = generate_model("cylinder", io);
    const BRepQuery q(out.brep);
    GridOptions go;
    go.cells = 128;  // about 1.0M hexes inside the cylinder
    Embedding emb(make_grid(out.brep.points, {}, go));
    embed_features(q, emb);
    out.mesh = mesh_from_embedding(out.brep, emb);
    return out;
  }();
  return b;
}

void BM_Complete(benchmark::State& state) {
  const Base& b = base();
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
  state.counters["sweeps"] = r.smooth.iterations;
  std::printf("completion of %d base hexes -> %d hexes: %.1f s (target < 60 s); scaled Jacobian min %.3f mean %.3f; "
              "%d smoothing sweeps; peak memory %.0f MB\n",
              b.mesh.num_hexes(), hexes, seconds, mq.min_scaled_jacobian, mq.mean_scaled_jacobian, r.smooth.iterations,
              static_cast<double>(peak_memory_bytes()) / 1e6);
}
BENCHMARK(BM_Complete)->Unit(benchmark::kSecond)->UseManualTime()->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
