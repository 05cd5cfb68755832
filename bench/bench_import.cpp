// Benchmarks of the CAD import (read, imprint, tessellate, point pool, finalize):
//  - BM_ImportNistCtc01: ../shared/models/visible/nist_ctc_01_asme1_rd.stp (139 faces; goal < 3 s),
//    skipped with a message when the shared corpus is absent;
//  - BM_ImportGeneratedStep/<model>: a generated model written to a temporary STEP file, then imported;
//  - BM_GenerateModel/<model>: the generated model without the STEP round trip.
#include "hexembed/cad/generate.hpp"
#include "hexembed/cad/import.hpp"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

fs::path shared_model(const std::string& relative) {
  fs::path dir = HEXEMBED_SHARED_DIR;
  if (const char* env = std::getenv("HEXEMBED_SHARED_DIR")) dir = env;
  const fs::path p = dir / "models" / relative;
  return fs::exists(p) ? p : fs::path();
}

void add_counters(benchmark::State& state, const hexembed::BRep& b) {
  std::size_t tris = 0;
  for (const auto& s : b.surfaces) tris += s.triangles.size();
  state.counters["surfaces"] = static_cast<double>(b.num_surfaces());
  state.counters["triangles"] = static_cast<double>(tris);
  state.counters["points"] = static_cast<double>(b.points.size());
}

void BM_ImportNistCtc01(benchmark::State& state) {
  const fs::path file = shared_model("visible/nist_ctc_01_asme1_rd.stp");
  if (file.empty()) {
    state.SkipWithError("../shared/models/visible/nist_ctc_01_asme1_rd.stp is absent");
    return;
  }
  hexembed::BRep last;
  for (auto _ : state) {
    last = hexembed::import_cad(file);
    benchmark::DoNotOptimize(last.points.data());
  }
  add_counters(state, last);
}
BENCHMARK(BM_ImportNistCtc01)->Unit(benchmark::kMillisecond)->MinTime(2.0);

const std::vector<std::string> kModels = {"lbracket", "sphere", "two_boxes"};

void BM_ImportGeneratedStep(benchmark::State& state) {
  const std::string& name = kModels[static_cast<std::size_t>(state.range(0))];
  const fs::path file = fs::temp_directory_path() / ("hexembed_bench_" + std::to_string(::getpid()) + "_" + name + ".step");
  hexembed::write_generated_step(name, file);
  state.SetLabel(name);
  hexembed::BRep last;
  for (auto _ : state) {
    last = hexembed::import_cad(file);
    benchmark::DoNotOptimize(last.points.data());
  }
  add_counters(state, last);
  std::error_code ec;
  fs::remove(file, ec);
}
BENCHMARK(BM_ImportGeneratedStep)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

void BM_GenerateModel(benchmark::State& state) {
  const std::string& name = kModels[static_cast<std::size_t>(state.range(0))];
  state.SetLabel(name);
  hexembed::BRep last;
  for (auto _ : state) {
    last = hexembed::generate_model(name);
    benchmark::DoNotOptimize(last.points.data());
  }
  add_counters(state, last);
}
BENCHMARK(BM_GenerateModel)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
