// Benchmarks of the CAD import (read, imprint, tessellate, point pool, finalize):
//  - BM_ImportNistCtc01: ../shared/models/visible/nist_ctc_01_asme1_rd.stp (139 faces; goal < 3 s),
//    skipped with a message when the shared corpus is absent;
//  - BM_ImportGeneratedStep/<model>: a generated model written to a temporary STEP file, then imported;
//  - BM_GenerateModel/<model>: the generated model without the STEP round trip;
//  - BM_SelfIntersectionShareTorus1M: a torus of 10^6 triangles as a binary STL, imported without
//    and with the self-intersection check (which runs on a second core during the import's serial
//    steps), and the check alone on the imported triangles; `share` = what the check adds to the
//    import's wall time, over the import without it (goal: at most 0.05 on 2 idle cores).
#include "hexembed/brep/self_intersect.hpp"
#include "hexembed/cad/generate.hpp"
#include "hexembed/cad/import.hpp"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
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

/// A binary STL of a torus (radii 2 and 0.7) over an n x m grid of its angles: 2 n m triangles.
void write_torus_stl(const fs::path& file, int n, int m) {
  auto point = [&](int i, int j) {
    const double u = 2.0 * std::numbers::pi * (i % n) / n, v = 2.0 * std::numbers::pi * (j % m) / m;
    return std::array<float, 3>{static_cast<float>((2.0 + 0.7 * std::cos(v)) * std::cos(u)),
                                static_cast<float>((2.0 + 0.7 * std::cos(v)) * std::sin(u)),
                                static_cast<float>(0.7 * std::sin(v))};
  };
  std::string bytes(80, '\0');
  const auto count = static_cast<std::uint32_t>(2 * n * m);
  bytes.append(reinterpret_cast<const char*>(&count), 4);
  auto facet = [&](const std::array<float, 3>& a, const std::array<float, 3>& b, const std::array<float, 3>& c) {
    const float normal[3] = {0, 0, 0};
    bytes.append(reinterpret_cast<const char*>(normal), 12);
    for (const auto* p : {&a, &b, &c}) bytes.append(reinterpret_cast<const char*>(p->data()), 12);
    bytes.append(2, '\0');
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < m; ++j) {
      facet(point(i, j), point(i + 1, j), point(i + 1, j + 1));
      facet(point(i, j), point(i + 1, j + 1), point(i, j + 1));
    }
  std::ofstream(file, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

void BM_SelfIntersectionShareTorus1M(benchmark::State& state) {
  const fs::path file = fs::temp_directory_path() / ("hexembed_bench_" + std::to_string(::getpid()) + "_torus.stl");
  write_torus_stl(file, 1000, 500);
  hexembed::ImportOptions without;
  without.self_intersections = hexembed::SelfIntersectionPolicy::Skip;
  double with_s = 0.0, without_s = 0.0, alone_s = 0.0;
  hexembed::BRep last;
  auto seconds = [](auto t0) { return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(); };
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    last = hexembed::import_model(file, without);
    without_s += seconds(t0);
    t0 = std::chrono::steady_clock::now();
    last = hexembed::import_model(file);
    with_s += seconds(t0);
    std::vector<hexembed::Triangle> tris;
    for (const auto& s : last.surfaces) tris.insert(tris.end(), s.triangles.begin(), s.triangles.end());
    t0 = std::chrono::steady_clock::now();
    const hexembed::SelfIntersections r = hexembed::find_self_intersections(last.points, tris);
    alone_s += seconds(t0);
    benchmark::DoNotOptimize(r.crossing_pairs);
  }
  add_counters(state, last);
  const auto n = static_cast<double>(state.iterations());
  state.counters["import_s"] = without_s / n;
  state.counters["import_checked_s"] = with_s / n;
  state.counters["check_alone_s"] = alone_s / n;
  state.counters["share"] = (with_s - without_s) / without_s;
  std::error_code ec;
  fs::remove(file, ec);
}
BENCHMARK(BM_SelfIntersectionShareTorus1M)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
