/// @file bench_adaptive_grid.cpp
/// The adaptive base grid (issue 14, grid/adaptive_grid.hpp): build time and memory of the complex
/// on a 100^3 base grid refined around three spheres, two to level 3 (cells h0/27) and one to level 4
/// (h0/81). Each sphere's surface is covered by small request boxes of half-width w = twice the
/// requested size, w apart, as a size field's requests along a curved surface would be (a shell about
/// ten of the finest cells thick).
///
/// Counters: hexes, nodes, faces, edges, the hexes of a uniform grid at the smallest cell, the bytes
/// of the complex per hex (AdaptiveGrid::memory_bytes) and the process's peak resident bytes per hex;
/// BM_CountAdaptiveCells times the tree alone (count_adaptive_cells).

#include "hexembed/core/memory.hpp"
#include "hexembed/grid/adaptive_grid.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

namespace {

using namespace hexembed;

const Grid kBase(Vec3::Zero(), 1.0, {100, 100, 100});

struct Sphere {
  Vec3 centre;
  double radius;
  int level;
};

const std::vector<Sphere> kSpheres = {
    {Vec3(30, 30, 30), 1.2, 3}, {Vec3(65, 60, 50), 0.8, 3}, {Vec3(50, 75, 70), 0.4, 4}};

std::vector<RefineRequest> requests() {
  std::vector<RefineRequest> out;
  for (const Sphere& s : kSpheres) {
    // A Fibonacci lattice on the sphere, about w apart.
    const double size = 1.0 / std::pow(3.0, s.level), w = 2.0 * size;
    const int n = static_cast<int>(std::ceil(4.0 * M_PI * s.radius * s.radius / (w * w)));
    const double golden = M_PI * (3.0 - std::sqrt(5.0));
    for (int i = 0; i < n; ++i) {
      const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
      const Vec3 p = s.centre + s.radius * Vec3(r * std::cos(phi), r * std::sin(phi), z);
      out.push_back({p - Vec3::Constant(w), p + Vec3::Constant(w), size});
    }
  }
  return out;
}

void BM_BuildAdaptiveGrid(benchmark::State& state) {
  const std::vector<RefineRequest> rs = requests();
  AdaptiveGrid g;
  for (auto _ : state) {
    g = AdaptiveGrid();
    g = AdaptiveGrid::build(kBase, rs, {});
    benchmark::DoNotOptimize(g.num_cells());
  }
  const auto cells = static_cast<double>(g.num_cells());
  const double finest = kBase.cells()[0] / g.min_cell_size();
  state.counters["requests"] = static_cast<double>(rs.size());
  state.counters["hexes"] = cells;
  state.counters["nodes"] = static_cast<double>(g.num_nodes());
  state.counters["faces"] = static_cast<double>(g.num_faces());
  state.counters["edges"] = static_cast<double>(g.num_edges());
  state.counters["deepest_level"] = g.deepest_level();
  state.counters["uniform_hexes_at_smallest"] = finest * finest * finest;
  state.counters["bytes_per_hex"] = static_cast<double>(g.memory_bytes()) / cells;
  state.counters["peak_rss_per_hex"] = static_cast<double>(peak_memory_bytes()) / cells;
  state.counters["hexes_per_s"] = benchmark::Counter(cells, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_CountAdaptiveCells(benchmark::State& state) {
  const std::vector<RefineRequest> rs = requests();
  std::int64_t n = 0;
  for (auto _ : state) n = count_adaptive_cells(kBase, rs, {});
  state.counters["hexes"] = static_cast<double>(n);
}

BENCHMARK(BM_CountAdaptiveCells)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_BuildAdaptiveGrid)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
