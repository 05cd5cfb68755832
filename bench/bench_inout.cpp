/// @file bench_inout.cpp
/// Timings of the in-out base grid (paper section 3) on a 200^3 grid (8 * 10^6 cells): cell
/// classification (3 * 200^2 rays), intersected cells, the whole `embed_inout` with ownership, and
/// the conversion to a hex mesh. Models: a faceted cube of ~10^4 triangles (box_brep, 29 divisions:
/// 6 * 2 * 29^2 = 10,092 triangles, slightly rotated so no face is on a lattice plane: a ~200^3
/// grid) and, when
/// ../shared is present, the fandisk (12,946 triangles) and the paper's C shape (STEP) read with
/// import_model (skipped with a message when absent).
///
/// Counters: cells/s (cells of the grid per second of the timed call), triangles, peak resident
/// bytes per cell of the process so far (hexembed/core/memory.hpp).

#include "hexembed/brep/primitives.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/cad/import.hpp"
#include "hexembed/core/memory.hpp"
#include "hexembed/embed/inout.hpp"
#include "hexembed/mesh/from_embedding.hpp"

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include <filesystem>
#include <memory>
#include <string>

namespace {

using namespace hexembed;

constexpr std::int64_t kCells = 200;  // along the longest side, padding included

struct Model {
  BRep brep;
  std::unique_ptr<BRepQuery> query;
  Grid grid;
  std::string skip;  ///< why the model is missing (empty: present)
};

std::size_t triangles(const BRep& b) {
  std::size_t n = 0;
  for (const auto& s : b.surfaces) n += s.triangles.size();
  return n;
}

void finish(Model& m) {
  m.query = std::make_unique<BRepQuery>(m.brep);
  GridOptions o;
  o.cells = kCells - 4;  // 2 padding cells on each side: 200 cells along the longest side
  o.padding_cells = 2;
  m.grid = make_grid(m.brep.points, {}, o);
}

Model& box_model() {
  static Model m = [] {
    Model x;
    x.brep = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 29);
    const Eigen::Matrix3d r = Eigen::AngleAxisd(0.05, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    for (Vec3& p : x.brep.points) p = r * p;  // rigid: the B-Rep stays valid
    finish(x);
    return x;
  }();
  return m;
}

/// A model of ../shared/models read with import_model (skipped with a message when absent).
Model shared_model(const std::string& relative) {
  Model x;
  const std::filesystem::path p = std::filesystem::path(HEXEMBED_SHARED_DIR) / "models" / relative;
  if (!std::filesystem::exists(p)) {
    x.skip = "no " + p.string() + " (../shared absent)";
    return x;
  }
  try {
    x.brep = import_model(p);
  } catch (const std::exception& e) {
    x.skip = std::string("import failed: ") + e.what();
    return x;
  }
  finish(x);
  return x;
}

Model& fandisk_model() {
  static Model m = shared_model("visible/c3d_fandisk.obj");
  return m;
}

Model& cshape_model() {
  static Model m = shared_model("paper/cshape.step");
  return m;
}

Model* pick(benchmark::State& state) {
  static const char* const names[] = {"box", "fandisk", "cshape.step"};
  const auto which = state.range(0);
  Model& m = which == 0 ? box_model() : which == 1 ? fandisk_model() : cshape_model();
  if (!m.skip.empty()) {
    state.SkipWithError(m.skip.c_str());
    return nullptr;
  }
  state.SetLabel(names[which]);
  return &m;
}

void counters(benchmark::State& state, const Model& m) {
  const double cells = static_cast<double>(m.grid.num_cells());
  state.counters["cells/s"] = benchmark::Counter(cells, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["cells"] = cells;
  state.counters["triangles"] = static_cast<double>(triangles(m.brep));
  state.counters["peak_B/cell"] = static_cast<double>(peak_memory_bytes()) / cells;
}

void BM_ClassifyCells(benchmark::State& state) {
  Model* m = pick(state);
  if (!m) return;
  std::vector<VolumeId> out;
  for (auto _ : state) {
    classify_cells(*m->query, m->grid, out);
    benchmark::DoNotOptimize(out.data());
  }
  counters(state, *m);
}

void BM_MarkIntersectedCells(benchmark::State& state) {
  Model* m = pick(state);
  if (!m) return;
  std::vector<std::uint8_t> out;
  for (auto _ : state) {
    mark_intersected_cells(m->brep, m->grid, out);
    benchmark::DoNotOptimize(out.data());
  }
  counters(state, *m);
}

void BM_EmbedInout(benchmark::State& state) {
  Model* m = pick(state);
  if (!m) return;
  InOutOptions o;
  o.mode = state.range(1) == 0 ? InOutMode::Inside : InOutMode::InsideOrIntersected;
  GridIndex kept = 0;
  std::size_t faces = 0;
  for (auto _ : state) {
    Embedding e(m->grid);
    embed_inout(*m->query, e, o);
    kept = e.count_owned_cells();
    faces = e.face_owners().size();
  }
  counters(state, *m);
  state.counters["kept_cells"] = static_cast<double>(kept);
  state.counters["owned_faces"] = static_cast<double>(faces);
}

void BM_MeshFromEmbedding(benchmark::State& state) {
  Model* m = pick(state);
  if (!m) return;
  Embedding e(m->grid);
  embed_inout(*m->query, e, {});
  Index nodes = 0, hexes = 0;
  for (auto _ : state) {
    const HexMesh mesh = mesh_from_embedding(m->brep, e);
    nodes = mesh.num_nodes();
    hexes = mesh.num_hexes();
  }
  counters(state, *m);
  state.counters["hexes"] = hexes;
  state.counters["nodes"] = nodes;
  state.counters["hexes/s"] = benchmark::Counter(hexes, benchmark::Counter::kIsIterationInvariantRate);
}

BENCHMARK(BM_ClassifyCells)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MarkIntersectedCells)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_EmbedInout)->Args({0, 0})->Args({0, 1})->Args({1, 0})->Args({1, 1})->Args({2, 1})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_MeshFromEmbedding)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
