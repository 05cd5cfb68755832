// Benchmark: the feature embedding (paper section 4) against the inout-intersect baseline on the same
// grid. Model: ../shared/models/visible/nist_ctc_01_asme1_rd.stp at 200 cells along the longest side
// (skipped when absent), else the generated L-bracket. Prints seconds per run, the ratio embed /
// inout-intersect (target: 3x or less), cells and peak memory.
#include "hexembed/cad/generate.hpp"
#include "hexembed/cad/import.hpp"
#include "hexembed/core/memory.hpp"
#include "hexembed/embed/embed_features.hpp"
#include "hexembed/embed/inout.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

using namespace hexembed;

namespace {

constexpr std::int64_t kCells = 200;

struct Model {
  BRep brep;
  std::unique_ptr<BRepQuery> query;
  Grid grid;
  std::string name;
};

Model& model() {
  static Model m = [] {
    Model out;
    const std::filesystem::path p = std::filesystem::path(HEXEMBED_SHARED_DIR) / "models/visible/nist_ctc_01_asme1_rd.stp";
    ImportOptions io;
    io.cells = kCells;
    if (std::filesystem::exists(p)) {
      out.brep = import_model(p, io);
      out.name = p.filename().string();
    } else {
      out.brep = generate_model("lbracket", io);
      out.name = "generated lbracket (../shared absent)";
    }
    out.query = std::make_unique<BRepQuery>(out.brep);
    GridOptions go;
    go.cells = kCells;
    out.grid = make_grid(out.brep.points, {}, go);
    return out;
  }();
  return m;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void BM_InOutIntersect(benchmark::State& state) {
  Model& m = model();
  for (auto _ : state) {
    Embedding emb(m.grid);
    InOutOptions o;
    o.mode = InOutMode::InsideOrIntersected;
    benchmark::DoNotOptimize(embed_inout(*m.query, emb, o));
  }
  state.counters["cells"] = static_cast<double>(m.grid.num_cells());
}

void BM_EmbedFeatures(benchmark::State& state) {
  Model& m = model();
  std::size_t failures = 0;
  for (auto _ : state) {
    Embedding emb(m.grid);
    failures = embed_features(*m.query, emb).failures.size();
  }
  state.counters["cells"] = static_cast<double>(m.grid.num_cells());
  state.counters["failed_entities"] = static_cast<double>(failures);
}

BENCHMARK(BM_InOutIntersect)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_EmbedFeatures)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  // The ratio, measured once more outside the framework so it can be printed as one figure.
  Model& m = model();
  auto t0 = std::chrono::steady_clock::now();
  {
    Embedding emb(m.grid);
    InOutOptions o;
    o.mode = InOutMode::InsideOrIntersected;
    embed_inout(*m.query, emb, o);
  }
  const double base = seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  std::size_t failures = 0;
  {
    Embedding emb(m.grid);
    failures = embed_features(*m.query, emb).failures.size();
  }
  const double embed = seconds_since(t0);
  std::printf("model %s, grid %lldx%lldx%lld = %lld cells\n", m.name.c_str(), static_cast<long long>(m.grid.cells()[0]),
              static_cast<long long>(m.grid.cells()[1]), static_cast<long long>(m.grid.cells()[2]),
              static_cast<long long>(m.grid.num_cells()));
  std::printf("inout-intersect %.2f s, embed %.2f s (%zu entities not embedded), ratio %.2fx (target <= 3x)\n", base,
              embed, failures, embed / base);
  std::printf("peak memory %s (%.1f bytes per cell)\n", format_bytes(peak_memory_bytes()).c_str(),
              static_cast<double>(peak_memory_bytes()) / static_cast<double>(m.grid.num_cells()));
  return 0;
}
