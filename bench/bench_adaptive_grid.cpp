/// @file bench_adaptive_grid.cpp
/// The adaptive base grid (issue 14, grid/adaptive_grid.hpp): build time and memory of the complex
/// on a 100^3 base grid refined around three spheres, two to level 3 (cells h0/27) and one to level 4
/// (h0/81). Each sphere's surface is covered by small request boxes of half-width w = twice the
/// requested size, w apart, as a size field's requests along a curved surface would be (a shell about
/// ten of the finest cells thick).
///
/// Counters: hexes, nodes, faces, edges, the hexes of a uniform grid at the smallest cell, the bytes
/// of the complex per hex (AdaptiveGrid::memory_bytes) and the process's peak resident bytes per hex;
/// BM_CountAdaptiveCells times the tree alone (count_adaptive_cells). BM_Shell is one such shell
/// (radius 1.5 h0, level 3) in a 12^3 grid, with its leaves at the finest level against those the
/// requests alone ask for (27 per cell of the level above whose box meets a request dilated by the
/// grading), the shell's area times ten cells and its bounding box at that level; BM_DiagonalBand
/// a slanted line of request boxes (level 2), counted the same way.

#include "hexembed/core/memory.hpp"
#include "hexembed/grid/adaptive_grid.hpp"

#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <unordered_set>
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

/// Request boxes over a sphere: a Fibonacci lattice on it, about w apart, half-width w.
void add_sphere(const Sphere& s, std::vector<RefineRequest>& out) {
  const double size = 1.0 / std::pow(3.0, s.level), w = 2.0 * size;
  const int n = static_cast<int>(std::ceil(4.0 * M_PI * s.radius * s.radius / (w * w)));
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), phi = golden * i;
    const Vec3 p = s.centre + s.radius * Vec3(r * std::cos(phi), r * std::sin(phi), z);
    out.push_back({p - Vec3::Constant(w), p + Vec3::Constant(w), size});
  }
}

std::vector<RefineRequest> requests() {
  std::vector<RefineRequest> out;
  for (const Sphere& s : kSpheres) add_sphere(s, out);
  return out;
}

/// The cells of level - 1 that the request rule itself refines (their closed box meets a request box
/// dilated by the default grading times their edge), as packed coordinates: the leaves of `level`
/// the requests ask for are 27 per such cell, before balance and convexification.
std::int64_t requested_parents(const Grid& base, std::span<const RefineRequest> rs, int level) {
  const double scale = std::pow(3.0, level - 1) / base.spacing(), g = AdaptiveGridOptions{}.grading_cells;
  std::unordered_set<std::int64_t> cells;
  const std::int64_t n = base.cells()[0] * static_cast<std::int64_t>(std::pow(3.0, level - 1));
  for (const RefineRequest& r : rs) {
    std::array<std::int64_t, 3> lo{}, hi{};
    for (int a = 0; a < 3; ++a) {
      lo[a] =
          std::max<std::int64_t>(0, static_cast<std::int64_t>(std::ceil((r.lo[a] - base.origin()[a]) * scale - g)) - 1);
      hi[a] = std::min<std::int64_t>(n - 1,
                                     static_cast<std::int64_t>(std::floor((r.hi[a] - base.origin()[a]) * scale + g)));
    }
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i) cells.insert((k * n + j) * n + i);
  }
  return static_cast<std::int64_t>(cells.size());
}

/// Leaves of `level` in the tree against those the requests alone ask for, and the cells of that
/// level in the requests' bounding box.
void level_counters(benchmark::State& state, const RefinementTree& t, int level, std::span<const RefineRequest> rs) {
  std::int64_t leaves = 0;
  for (std::int32_t c = 0; c < t.num_tree_cells(); ++c) leaves += t.is_leaf(c) && t.level(c) == level;
  Vec3 lo = rs[0].lo, hi = rs[0].hi;
  for (const RefineRequest& r : rs) {
    lo = lo.cwiseMin(r.lo);
    hi = hi.cwiseMax(r.hi);
  }
  const Vec3 cells = (hi - lo) * std::pow(3.0, level) / t.base().spacing();
  state.counters["leaves_at_finest"] = static_cast<double>(leaves);
  state.counters["requested_at_finest"] = 27.0 * static_cast<double>(requested_parents(t.base(), rs, level));
  state.counters["bbox_cells_at_finest"] = cells[0] * cells[1] * cells[2];
  state.counters["leaves"] = static_cast<double>(t.num_leaves());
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

void BM_Shell(benchmark::State& state) {
  const Grid base(Vec3::Zero(), 1.0, {12, 12, 12});
  const Sphere s{Vec3::Constant(6.1), 1.5, 3};
  std::vector<RefineRequest> rs;
  add_sphere(s, rs);
  AdaptiveGrid g;
  for (auto _ : state) {
    g = AdaptiveGrid();
    g = AdaptiveGrid::build(base, rs, {});
    benchmark::DoNotOptimize(g.num_cells());
  }
  level_counters(state, RefinementTree::build(base, rs, {}), s.level, rs);
  // The shell alone as docs/enrichment.md first estimated it: its area in finest cell faces times ten
  // cells of thickness (the request boxes and the grading make it about twice that thick).
  state.counters["shell_area_x10"] = 4.0 * M_PI * s.radius * s.radius * std::pow(27.0, 2) * 10.0;
  state.counters["hexes"] = static_cast<double>(g.num_cells());
  std::array<double, 5> kind{};
  for (GridIndex c = 0; c < g.num_cells(); ++c) kind[static_cast<int>(g.cell_kind(c))] += 1.0;
  state.counters["corner_hexes"] = kind[static_cast<int>(AdaptiveGrid::CellKind::CornerTemplate)];
  state.counters["composite_hexes"] = kind[static_cast<int>(AdaptiveGrid::CellKind::CompositeTemplate)];
  state.counters["bytes_per_hex"] = static_cast<double>(g.memory_bytes()) / static_cast<double>(g.num_cells());
}

void BM_DiagonalBand(benchmark::State& state) {
  // Boxes of half-width 0.1 every 0.1 along the segment (2, 2, 2) -> (10, 8, 6), level 2.
  const Grid base(Vec3::Zero(), 1.0, {12, 12, 12});
  std::vector<RefineRequest> rs;
  const Vec3 a(2, 2, 2), b(10, 8, 6);
  const int n = static_cast<int>((b - a).norm() / 0.1);
  for (int i = 0; i <= n; ++i) {
    const Vec3 p = a + (b - a) * (static_cast<double>(i) / n);
    rs.push_back({p - Vec3::Constant(0.1), p + Vec3::Constant(0.1), 1.0 / 9.0});
  }
  std::int64_t hexes = 0;
  for (auto _ : state) hexes = count_adaptive_cells(base, rs, {});
  level_counters(state, RefinementTree::build(base, rs, {}), 2, rs);
  state.counters["hexes"] = static_cast<double>(hexes);
}

BENCHMARK(BM_CountAdaptiveCells)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_BuildAdaptiveGrid)->Unit(benchmark::kMillisecond)->Iterations(2);
BENCHMARK(BM_Shell)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK(BM_DiagonalBand)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
