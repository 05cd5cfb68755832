/// @file bench_brep_query.cpp
/// Timings of the B-Rep queries on a ~10^6-triangle faceted box (box_brep with 290 divisions:
/// 6 * 2 * 290^2 = 1,009,200 triangles): building the BVHs, locate() and the closest-point queries
/// per call. Runs in well under a minute.

#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/primitives.hpp"
#include "hexembed/brep/query.hpp"

#include <benchmark/benchmark.h>

#include <chrono>
#include <memory>
#include <random>
#include <vector>

namespace {

using hexembed::BRep;
using hexembed::BRepQuery;
using hexembed::Vec3;

constexpr int kDivisions = 290;

/// The shared model and its query structure, built once.
struct Model {
  BRep brep;
  std::unique_ptr<BRepQuery> query;
  std::vector<Vec3> points;  ///< random query points in the box's enlarged bounding box
  double build_seconds = 0.0;
};

Model& model() {
  static Model m = [] {
    Model x;
    x.brep = hexembed::box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), kDivisions);
    const auto t0 = std::chrono::steady_clock::now();
    x.query = std::make_unique<BRepQuery>(x.brep);
    x.build_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::mt19937 rng(42);
    std::uniform_real_distribution<double> u(-0.05, 1.05);  // ~75% inside
    x.points.resize(4096);
    for (Vec3& p : x.points) p = Vec3(u(rng), u(rng), u(rng));
    return x;
  }();
  return m;
}

std::size_t triangles(const BRep& b) {
  std::size_t n = 0;
  for (const auto& s : b.surfaces) n += s.triangles.size();
  return n;
}

void bm_box_brep_and_finalize(benchmark::State& state) {
  for (auto _ : state) {
    BRep b = hexembed::box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), kDivisions);
    benchmark::DoNotOptimize(b.points.data());
  }
  state.counters["triangles"] = static_cast<double>(triangles(model().brep));
}
BENCHMARK(bm_box_brep_and_finalize)->Unit(benchmark::kMillisecond)->Iterations(1);

void bm_build_query(benchmark::State& state) {
  const BRep& b = model().brep;
  for (auto _ : state) {
    BRepQuery q(b);
    benchmark::DoNotOptimize(&q);
  }
  state.counters["triangles"] = static_cast<double>(triangles(b));
}
BENCHMARK(bm_build_query)->Unit(benchmark::kMillisecond)->Iterations(2);

void bm_locate(benchmark::State& state) {
  Model& m = model();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.query->locate(m.points[i++ % m.points.size()]));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(bm_locate)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

void bm_closest_on_any_surface(benchmark::State& state) {
  Model& m = model();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.query->closest_on_any_surface(m.points[i++ % m.points.size()]));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(bm_closest_on_any_surface)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

void bm_closest_on_surface(benchmark::State& state) {
  Model& m = model();
  std::size_t i = 0;
  for (auto _ : state) {
    const auto s = static_cast<hexembed::SurfaceId>(i % 6);
    benchmark::DoNotOptimize(m.query->closest_on_surface(s, m.points[i++ % m.points.size()]));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(bm_closest_on_surface)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

void bm_closest_on_any_curve(benchmark::State& state) {
  Model& m = model();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(m.query->closest_on_any_curve(m.points[i++ % m.points.size()]));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(bm_closest_on_any_curve)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

void bm_ray_hits(benchmark::State& state) {
  Model& m = model();
  std::vector<hexembed::RayHit> hits;
  std::size_t i = 0;
  const Vec3 dir = Vec3(0.3, 0.5, 0.81).normalized();
  for (auto _ : state) {
    m.query->ray_hits(m.points[i++ % m.points.size()], dir, hits);
    benchmark::DoNotOptimize(hits.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(bm_ray_hits)->Unit(benchmark::kMicrosecond)->MinTime(0.5);

}  // namespace

BENCHMARK_MAIN();
