#include "hexembed/embed/inout.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <mutex>
#include <utility>

namespace hexembed {

namespace {

constexpr std::int64_t kColumnChunk = 64;   // columns per task (fixed: no thread-count dependence)
constexpr std::int64_t kTriangleChunk = 256;
constexpr std::int64_t kQueryChunk = 64;    // closest-point queries per task

/// Perpendicular ray offsets, in cells, per ray axis and per the two other axes (b = a+1, d = a+2):
/// tiny irrational-ish fractions, all distinct, so no ray runs along a lattice plane, through a
/// lattice line or along a triangle edge placed on one (diagonals of lattice-aligned squares
/// included, since the two offsets of a ray differ).
constexpr double kRayOffset[3][2] = {{0.41421356237e-6, 0.61803398875e-6},
                                     {0.73205080757e-6, 0.14159265359e-6},
                                     {0.27182818285e-6, 0.69314718056e-6}};

int other1(int a) { return (a + 1) % 3; }
int other2(int a) { return (a + 2) % 3; }

/// Runs `body(begin, end)` over [0, n) in tasks of `chunk` (fixed ranges: the split does not depend
/// on the thread count), in up to 32 sequential batches with a progress report (on the calling
/// thread, so the hook needs no locking) after each.
template <class Body>
void batched_parallel_for(std::int64_t n, std::int64_t chunk, const ProgressFn& progress, std::string_view stage,
                          double f0, double f1, const Body& body) {
  const std::int64_t batch = std::max<std::int64_t>(chunk, (n + 31) / 32);
  for (std::int64_t b0 = 0; b0 < n; b0 += batch) {
    const std::int64_t b1 = std::min(n, b0 + batch);
    tbb::parallel_for(
        tbb::blocked_range<std::int64_t>(b0, b1, chunk),
        [&](const tbb::blocked_range<std::int64_t>& r) { body(r.begin(), r.end()); }, tbb::simple_partitioner());
    report_progress(progress, stage, f0 + (f1 - f0) * static_cast<double>(b1) / static_cast<double>(n));
  }
}

/// The model's box in grid space (box of the transformed corners of the model-space box).
bool grid_space_box(const BRep& brep, const Grid& grid, Vec3& lo, Vec3& hi) {
  const Box3 box = bounding_box(brep);
  if (box.empty()) return false;
  lo = Vec3::Constant(std::numeric_limits<double>::max());
  hi = -lo;
  for (int corner = 0; corner < 8; ++corner) {
    const Vec3 p((corner & 1) ? box.hi[0] : box.lo[0], (corner & 2) ? box.hi[1] : box.lo[1],
                 (corner & 4) ? box.hi[2] : box.lo[2]);
    const Vec3 q = grid.transform().to_grid(p);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  return true;
}

/// One pass of `classify_cells`: a ray per column along `axis`; `visit(cell, label)` per cell.
template <class Visit>
void ray_pass(const BRepQuery& query, const Grid& grid, int axis, double start, const ProgressFn& progress,
              double f0, double f1, const Visit& visit) {
  const int b = other1(axis), d = other2(axis);
  const auto& n = grid.cells();
  const double h = grid.spacing();
  const Vec3& o = grid.origin();
  const std::int64_t columns = n[b] * n[d];
  Vec3 dir_grid = Vec3::Zero();
  dir_grid[axis] = 1.0;
  const Vec3 dir = grid.transform().vector_to_model(dir_grid);
  const double tol = 1e-9 * h;
  batched_parallel_for(columns, kColumnChunk, progress, "in-out: classify", f0, f1,
                       [&](std::int64_t c0, std::int64_t c1) {
    std::vector<RayHit> hits;
    for (std::int64_t col = c0; col < c1; ++col) {
      const std::int64_t ib = col % n[b], id = col / n[b];
      // Step 1: the ray, from outside the model's box, through the (offset) cell centres.
      Vec3 p;
      p[axis] = start;
      p[b] = o[b] + h * (static_cast<double>(ib) + 0.5 + kRayOffset[axis][0]);
      p[d] = o[d] + h * (static_cast<double>(id) + 0.5 + kRayOffset[axis][1]);
      query.ray_hits(grid.transform().to_model(p), dir, hits);
      // Step 2: walk the hits in order; each cell centre gets the volume the ray is in there.
      // Hits at one point (within `tol`) are one crossing: taken when they agree on the volume
      // after it, skipped otherwise (a graze of an edge or a vertex: the ray stays where it was).
      std::size_t next = 0;
      VolumeId current = kNone;
      Int3 cell{};
      cell[b] = ib;
      cell[d] = id;
      for (std::int64_t ia = 0; ia < n[axis]; ++ia) {
        const double t = o[axis] + h * (static_cast<double>(ia) + 0.5) - start;
        while (next < hits.size() && hits[next].t < t) {
          const VolumeId after = query.volume_after(hits[next]);
          bool agree = true;
          std::size_t j = next + 1;
          for (; j < hits.size() && hits[j].t - hits[next].t <= tol; ++j) agree = agree && query.volume_after(hits[j]) == after;
          if (agree) current = after;
          next = j;
        }
        cell[axis] = ia;
        visit(grid.cell_id(cell), current);
      }
    }
  });
}

/// Exact test: does the closed triangle (lattice coordinates) meet the open unit cell with minimum
/// corner `c`? Separating-axis test (13 axes) with touching counted as separated.
bool triangle_meets_open_cell(const std::array<Vec3, 3>& tri, const Int3& c) {
  const Vec3 centre(static_cast<double>(c[0]) + 0.5, static_cast<double>(c[1]) + 0.5, static_cast<double>(c[2]) + 0.5);
  const Vec3 v[3] = {tri[0] - centre, tri[1] - centre, tri[2] - centre};
  constexpr double hs = 0.5;
  // Box normals.
  for (int a = 0; a < 3; ++a) {
    const double mn = std::min({v[0][a], v[1][a], v[2][a]}), mx = std::max({v[0][a], v[1][a], v[2][a]});
    if (mn >= hs || mx <= -hs) return false;
  }
  // Triangle normal.
  const Vec3 e[3] = {v[1] - v[0], v[2] - v[1], v[0] - v[2]};
  const Vec3 nrm = e[0].cross(e[1]);
  if (nrm.squaredNorm() > 0) {
    const double dist = nrm.dot(v[0]);
    const double r = hs * nrm.cwiseAbs().sum();
    if (dist >= r || dist <= -r) return false;
  }
  // Edge x box-axis cross products.
  for (const Vec3& edge : e) {
    for (int a = 0; a < 3; ++a) {
      Vec3 unit = Vec3::Zero();
      unit[a] = 1.0;
      const Vec3 axis = unit.cross(edge);
      if (axis.squaredNorm() == 0) continue;
      const double p0 = axis.dot(v[0]), p1 = axis.dot(v[1]), p2 = axis.dot(v[2]);
      const double r = hs * axis.cwiseAbs().sum();
      if (std::min({p0, p1, p2}) >= r || std::max({p0, p1, p2}) <= -r) return false;
    }
  }
  return true;
}

/// Unordered volume pair with kNone (outside) allowed, normalised (smaller first).
using VolumePair = std::pair<VolumeId, VolumeId>;
VolumePair make_pair_sorted(VolumeId a, VolumeId b) { return a < b ? VolumePair{a, b} : VolumePair{b, a}; }

/// Nearest node of `candidates` (sorted grid node ids) to grid-space point `p` accepted by `ok`,
/// searched in growing lattice shells around p; ties go to the lower id. kNoGrid when none.
template <class Accept>
GridIndex nearest_candidate_node(const Grid& grid, const std::vector<GridIndex>& candidates, const Vec3& p,
                                 const Accept& ok) {
  if (candidates.empty()) return kNoGrid;
  const auto& n = grid.cells();
  const double h = grid.spacing();
  const Vec3 u = (p - grid.origin()) / h;  // lattice coordinates
  const Int3 q = grid.nearest_node(p);
  GridIndex best = kNoGrid;
  double best_d2 = std::numeric_limits<double>::infinity();
  std::size_t visited = 0;
  auto consider = [&](std::int64_t i, std::int64_t j, std::int64_t k) {
    ++visited;
    const GridIndex id = grid.node_id(i, j, k);
    if (!std::binary_search(candidates.begin(), candidates.end(), id) || !ok(id)) return;
    const double d2 = (Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k)) - u).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && id < best)) best_d2 = d2, best = id;
  };
  const std::int64_t max_r = std::max({n[0], n[1], n[2]}) + 1;
  for (std::int64_t r = 0; r <= max_r; ++r) {
    // Step 1: the shell of Chebyshev radius r about q (clamped to the grid).
    Int3 lo{}, hi{};
    for (int a = 0; a < 3; ++a) lo[a] = std::max<std::int64_t>(0, q[a] - r), hi[a] = std::min(n[a], q[a] + r);
    for (std::int64_t i = lo[0]; i <= hi[0]; ++i)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j) {
        const bool rim = std::abs(i - q[0]) == r || std::abs(j - q[1]) == r;
        if (rim) {
          for (std::int64_t k = lo[2]; k <= hi[2]; ++k) consider(i, j, k);
        } else {
          if (q[2] - r >= 0) consider(i, j, q[2] - r);
          if (r > 0 && q[2] + r <= n[2]) consider(i, j, q[2] + r);
        }
      }
    // Step 2: stop when nothing outside the scanned cube can be nearer.
    double bound = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (q[a] - r - 1 >= 0) bound = std::min(bound, u[a] - static_cast<double>(q[a] - r - 1));
      if (q[a] + r + 1 <= n[a]) bound = std::min(bound, static_cast<double>(q[a] + r + 1) - u[a]);
    }
    if (bound == std::numeric_limits<double>::infinity()) break;  // the cube covers the grid
    if (best != kNoGrid && bound > 0 && best_d2 <= bound * bound) break;
    // Far from every candidate (shells cost more than a scan): scan them all, in id order.
    if (visited > candidates.size()) {
      best = kNoGrid;
      best_d2 = std::numeric_limits<double>::infinity();
      for (GridIndex id : candidates) {
        if (!ok(id)) continue;
        const Int3 x = grid.node_coord(id);
        const double d2 =
            (Vec3(static_cast<double>(x[0]), static_cast<double>(x[1]), static_cast<double>(x[2])) - u).squaredNorm();
        if (d2 < best_d2) best_d2 = d2, best = id;
      }
      break;
    }
  }
  return best;
}

}  // namespace

void classify_cells(const BRepQuery& query, const Grid& grid, std::vector<VolumeId>& out, const ProgressFn& progress) {
  out.assign(static_cast<std::size_t>(grid.num_cells()), kNone);
  Vec3 lo, hi;
  if (!grid_space_box(query.brep(), grid, lo, hi)) return;
  // Rays start one cell before the lower of the grid's and the model's box along their axis.
  auto start = [&](int a) { return std::min(grid.origin()[a], lo[a]) - grid.spacing(); };

  // Pass 1 (z rays): the z label of every cell, written into `out`.
  ray_pass(query, grid, 2, start(2), progress, 0.0, 1.0 / 3.0,
           [&](GridIndex c, VolumeId label) { out[static_cast<std::size_t>(c)] = label; });

  // Pass 2 (x rays): only the cells whose x label differs from the z label (few: near grazing
  // rays), as sorted (cell, x label) pairs.
  // Collected per thread; the sort fixes the order.
  tbb::enumerable_thread_specific<std::vector<std::pair<GridIndex, VolumeId>>> per_thread;
  ray_pass(query, grid, 0, start(0), progress, 1.0 / 3.0, 2.0 / 3.0, [&](GridIndex c, VolumeId label) {
    if (out[static_cast<std::size_t>(c)] != label) per_thread.local().emplace_back(c, label);
  });
  std::vector<std::pair<GridIndex, VolumeId>> disagree;
  for (const auto& v : per_thread) disagree.insert(disagree.end(), v.begin(), v.end());
  per_thread.clear();
  std::sort(disagree.begin(), disagree.end());

  // Pass 3 (y rays): the majority of the three labels. The z label stands unless the x and y
  // labels agree with each other against it; when all three differ (possible with several
  // volumes only) the z label is kept.
  ray_pass(query, grid, 1, start(1), progress, 2.0 / 3.0, 1.0, [&](GridIndex c, VolumeId label) {
    VolumeId& z = out[static_cast<std::size_t>(c)];
    if (label == z) return;
    auto it = std::lower_bound(disagree.begin(), disagree.end(), std::make_pair(c, std::numeric_limits<VolumeId>::min()));
    if (it != disagree.end() && it->first == c && it->second == label) z = label;
  });
}

void classify_cells(const BRepQuery& query, const BaseGrid& grid, std::vector<VolumeId>& out,
                    const ProgressFn& progress) {
  const AdaptiveGrid* a = grid.refined();
  if (!a) {
    classify_cells(query, grid.uniform(), out, progress);
    return;
  }
  // Step 1: the base grid's cells by columns; a cell of level 0 is one of them.
  std::vector<VolumeId> base;
  classify_cells(query, grid.uniform(), base, progress);
  const GridTransform& xf = grid.transform();
  out.assign(static_cast<std::size_t>(grid.num_cells()), kNone);
  // Step 2: the refined cells (level 1 and up, and the transition templates' hexes) one by one.
  batched_parallel_for(
      grid.num_cells(), kQueryChunk, progress, "in-out: refined cells", 0.0, 1.0,
      [&](std::int64_t c0, std::int64_t c1) {
        for (std::int64_t c = c0; c < c1; ++c) {
          const Vec3 centre = grid.cell_center(c);
          out[static_cast<std::size_t>(c)] =
              a->cell_level(c) == 0 && a->cell_kind(c) == AdaptiveGrid::CellKind::Regular
                  ? base[static_cast<std::size_t>(grid.uniform().cell_id(grid.uniform().containing_cell(centre)))]
                  : query.locate(xf.to_model(centre));
        }
      });
}

void mark_intersected_cells(const BRep& brep, const Grid& grid, std::vector<std::uint8_t>& out,
                            const ProgressFn& progress) {
  out.assign(static_cast<std::size_t>(grid.num_cells()), 0);
  // Step 1: one flat list of (surface, triangle) so the work splits evenly.
  std::vector<std::pair<Index, Index>> tris;
  for (std::size_t s = 0; s < brep.surfaces.size(); ++s)
    for (std::size_t t = 0; t < brep.surfaces[s].triangles.size(); ++t)
      tris.emplace_back(static_cast<Index>(s), static_cast<Index>(t));
  const auto& n = grid.cells();
  const double h = grid.spacing();
  // Step 2: per triangle, in lattice coordinates: the cell columns along its dominant normal axis
  // that its box covers, the cells of each column its plane crosses, then the exact SAT test.
  batched_parallel_for(static_cast<std::int64_t>(tris.size()), kTriangleChunk, progress, "in-out: intersect", 0.0,
                       1.0, [&](std::int64_t t0, std::int64_t t1) {
    for (std::int64_t t = t0; t < t1; ++t) {
      const auto [s, ti] = tris[static_cast<std::size_t>(t)];
      const Triangle& tr = brep.surfaces[static_cast<std::size_t>(s)].triangles[static_cast<std::size_t>(ti)];
      std::array<Vec3, 3> v;
      for (int i = 0; i < 3; ++i)
        v[i] = (grid.transform().to_grid(brep.points[static_cast<std::size_t>(tr[i])]) - grid.origin()) / h;
      const Vec3 nrm = (v[1] - v[0]).cross(v[2] - v[0]);
      if (!(nrm.squaredNorm() > 0)) continue;
      Int3 lo{}, hi{};
      bool outside = false;
      for (int a = 0; a < 3; ++a) {
        const double mn = std::min({v[0][a], v[1][a], v[2][a]}), mx = std::max({v[0][a], v[1][a], v[2][a]});
        if (mx <= 0 || mn >= static_cast<double>(n[a])) outside = true;
        lo[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(mn)), 0, n[a] - 1);
        hi[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(mx)), 0, n[a] - 1);
      }
      if (outside) continue;
      int w = 0;
      for (int a = 1; a < 3; ++a)
        if (std::abs(nrm[a]) > std::abs(nrm[w])) w = a;
      const int u = other1(w), z = other2(w);
      const double plane = nrm.dot(v[0]);
      Int3 c{};
      for (c[u] = lo[u]; c[u] <= hi[u]; ++c[u])
        for (c[z] = lo[z]; c[z] <= hi[z]; ++c[z]) {
          // The plane's w range over the column's closed rectangle.
          double wmin = std::numeric_limits<double>::max(), wmax = -wmin;
          for (int corner = 0; corner < 4; ++corner) {
            const double xu = static_cast<double>(c[u] + (corner & 1)), xz = static_cast<double>(c[z] + (corner >> 1));
            const double xw = (plane - nrm[u] * xu - nrm[z] * xz) / nrm[w];
            wmin = std::min(wmin, xw);
            wmax = std::max(wmax, xw);
          }
          const std::int64_t k0 = std::max(lo[w], static_cast<std::int64_t>(std::floor(wmin)));
          const std::int64_t k1 = std::min(hi[w], static_cast<std::int64_t>(std::floor(wmax)));
          for (c[w] = k0; c[w] <= k1; ++c[w])
            if (triangle_meets_open_cell(v, c))
              std::atomic_ref<std::uint8_t>(out[static_cast<std::size_t>(grid.cell_id(c))]).store(1, std::memory_order_relaxed);
        }
    }
  });
}

EmbedReport embed_inout(const BRepQuery& query, Embedding& embedding, const InOutOptions& options) {
  const BRep& brep = query.brep();
  const Grid& grid = embedding.grid().uniform();
  const GridTransform& xf = grid.transform();
  const ProgressFn& progress = options.progress;
  const auto& cells0 = embedding.cell_owners();
  if (std::any_of(cells0.begin(), cells0.end(), [](VolumeId v) { return v != kNone; }) ||
      !embedding.node_owners().empty() || !embedding.edge_owners().empty() || !embedding.face_owners().empty())
    throw InvalidInput("embed_inout: the embedding already has owners (it needs a fresh one)");
  EmbedReport report;
  std::vector<VolumeId>& owner = embedding.cell_owners();
  const auto& n = grid.cells();

  // Step 1: cells whose centre is inside a volume.
  classify_cells(query, grid, owner, progress);
  const GridIndex inside = embedding.count_owned_cells();
  report.notes.push_back(fmt::format("in-out: {} of {} cells have their centre inside", inside, grid.num_cells()));

  // Step 2 (InsideOrIntersected): plus every cell a surface triangle passes through, owned by the
  // inner volume of the surface nearest its centre (else by a face-neighbour's volume).
  if (options.mode == InOutMode::InsideOrIntersected) {
    std::vector<std::uint8_t> hit;
    mark_intersected_cells(brep, grid, hit, progress);
    std::vector<GridIndex> extra;
    for (GridIndex c = 0; c < grid.num_cells(); ++c)
      if (hit[static_cast<std::size_t>(c)] && owner[static_cast<std::size_t>(c)] == kNone) extra.push_back(c);
    hit = {};
    std::vector<VolumeId> extra_owner(extra.size(), kNone);
    batched_parallel_for(static_cast<std::int64_t>(extra.size()), kQueryChunk, progress, "in-out: intersected cells",
                         0.0, 1.0, [&](std::int64_t i0, std::int64_t i1) {
      for (std::int64_t i = i0; i < i1; ++i) {
        const GridIndex c = extra[static_cast<std::size_t>(i)];
        const SurfacePoint sp = query.closest_on_any_surface(xf.to_model(grid.cell_center(c)));
        VolumeId v = kNone;
        if (sp.surface != kNone) {
          const Surface& s = brep.surfaces[static_cast<std::size_t>(sp.surface)];
          v = s.inner != kNone ? s.inner : s.outer;
        }
        if (v == kNone) {
          const Int3 x = grid.cell_coord(c);
          for (int a = 0; a < 3; ++a)
            for (int step : {-1, 1}) {
              Int3 y = x;
              y[a] += step;
              if (!grid.cell_in_range(y)) continue;
              const VolumeId w = owner[static_cast<std::size_t>(grid.cell_id(y))];
              if (w != kNone && (v == kNone || w < v)) v = w;
            }
        }
        extra_owner[static_cast<std::size_t>(i)] = v;
      }
    });
    for (std::size_t i = 0; i < extra.size(); ++i) owner[static_cast<std::size_t>(extra[i])] = extra_owner[i];
    report.notes.push_back(fmt::format("in-out: {} intersected cells added", embedding.count_owned_cells() - inside));
  }

  // Step 3: the boundary faces of the kept cells: kept vs not kept (or off the grid), or between two
  // volumes (taken once, from the lower cell id). Scanned row by row of cells (neighbours by
  // stride), collected per task, then sorted.
  std::vector<GridIndex> faces;
  {
    const std::int64_t nx = n[0], ny = n[1], nz = n[2];
    const std::int64_t sy = nx, sz = nx * ny;               // cell strides
    const std::int64_t ny1 = (nx + 1), nz1 = (nx + 1) * (ny + 1);  // node strides
    std::mutex mutex;
    batched_parallel_for(ny * nz, 16, progress, "in-out: boundary", 0.0, 1.0, [&](std::int64_t r0, std::int64_t r1) {
      std::vector<GridIndex> local;
      for (std::int64_t row = r0; row < r1; ++row) {
        const std::int64_t j = row % ny, k = row / ny;
        const GridIndex c_row = sz * k + sy * j;
        const GridIndex n_row = nz1 * k + ny1 * j;
        for (std::int64_t i = 0; i < nx; ++i) {
          const GridIndex c = c_row + i;
          const VolumeId v = owner[static_cast<std::size_t>(c)];
          if (v == kNone) continue;
          const GridIndex node = n_row + i;
          // (neighbour or kNoGrid, face id) for -x, +x, -y, +y, -z, +z.
          const std::array<std::pair<GridIndex, GridIndex>, 6> sides{{
              {i > 0 ? c - 1 : kNoGrid, Grid::face_id(node, 0)},
              {i + 1 < nx ? c + 1 : kNoGrid, Grid::face_id(node + 1, 0)},
              {j > 0 ? c - sy : kNoGrid, Grid::face_id(node, 1)},
              {j + 1 < ny ? c + sy : kNoGrid, Grid::face_id(node + ny1, 1)},
              {k > 0 ? c - sz : kNoGrid, Grid::face_id(node, 2)},
              {k + 1 < nz ? c + sz : kNoGrid, Grid::face_id(node + nz1, 2)}}};
          for (const auto& [nb, f] : sides) {
            const VolumeId w = nb == kNoGrid ? kNone : owner[static_cast<std::size_t>(nb)];
            if (w == v || (w != kNone && nb < c)) continue;
            local.push_back(f);
          }
        }
      }
      if (local.empty()) return;
      std::lock_guard<std::mutex> lock(mutex);
      faces.insert(faces.end(), local.begin(), local.end());
    });
    std::sort(faces.begin(), faces.end());
  }
  auto face_volumes = [&](GridIndex f) {
    const auto fc = grid.face_cells(f);
    const VolumeId a = fc[0] == kNoGrid ? kNone : owner[static_cast<std::size_t>(fc[0])];
    const VolumeId b = fc[1] == kNoGrid ? kNone : owner[static_cast<std::size_t>(fc[1])];
    return make_pair_sorted(a, b);
  };

  // Step 4: each boundary face -> the nearest surface, preferring the surfaces between the face's
  // two volumes when the nearest one is not (only when there are few: an exhaustive search).
  std::map<VolumePair, std::vector<SurfaceId>> pair_surfaces;
  for (SurfaceId s = 0; s < brep.num_surfaces(); ++s) {
    const Surface& su = brep.surfaces[static_cast<std::size_t>(s)];
    pair_surfaces[make_pair_sorted(su.inner, su.outer)].push_back(s);
  }
  std::vector<SurfaceId> face_surface(faces.size(), kNone);
  batched_parallel_for(static_cast<std::int64_t>(faces.size()), kQueryChunk, progress, "in-out: surfaces", 0.0, 1.0,
                       [&](std::int64_t i0, std::int64_t i1) {
    for (std::int64_t i = i0; i < i1; ++i) {
      const GridIndex f = faces[static_cast<std::size_t>(i)];
      const Vec3 p = xf.to_model(grid.face_center(f));
      const SurfacePoint sp = query.closest_on_any_surface(p);
      SurfaceId pick = sp.surface;
      const VolumePair want = face_volumes(f);
      if (pick != kNone) {
        const Surface& su = brep.surfaces[static_cast<std::size_t>(pick)];
        if (make_pair_sorted(su.inner, su.outer) != want) {
          auto it = pair_surfaces.find(want);
          if (it != pair_surfaces.end() && it->second.size() <= 64) {
            double best = std::numeric_limits<double>::infinity();
            for (SurfaceId s : it->second) {
              const double dist = query.closest_on_surface(s, p).distance;
              if (dist < best) best = dist, pick = s;
            }
          }
        }
      }
      face_surface[static_cast<std::size_t>(i)] = pick;
    }
  });
  Index owned_faces = 0;
  for (std::size_t i = 0; i < faces.size(); ++i)
    if (face_surface[i] != kNone && embedding.claim_face(faces[i], face_surface[i])) ++owned_faces;
  report.notes.push_back(fmt::format("in-out: {} boundary faces owned by surfaces", owned_faces));

  // Step 5: each B-Rep vertex -> the nearest free node of the boundary faces (in vertex order; a
  // vertex whose nearest node is taken gets the next nearest free one and a diagnostic).
  std::vector<GridIndex> boundary_nodes;
  boundary_nodes.reserve(4 * faces.size());
  for (GridIndex f : faces)
    for (GridIndex m : grid.face_nodes(f)) boundary_nodes.push_back(m);
  std::sort(boundary_nodes.begin(), boundary_nodes.end());
  boundary_nodes.erase(std::unique(boundary_nodes.begin(), boundary_nodes.end()), boundary_nodes.end());
  for (VertexId v = 0; v < brep.num_vertices(); ++v) {
    const Vec3 pm = brep.vertex_point(v);
    const Vec3 p = xf.to_grid(pm);
    const GridIndex nearest = nearest_candidate_node(grid, boundary_nodes, p, [](GridIndex) { return true; });
    if (nearest == kNoGrid) {
      report.failures.push_back({{Dim::Vertex, v}, "no boundary", pm,
                                 fmt::format("vertex {}: the base grid has no boundary node to map it to", v), 0.0});
      continue;
    }
    GridIndex pick = nearest;
    if (embedding.node_owner(nearest) != kNone) {
      pick = nearest_candidate_node(grid, boundary_nodes, p,
                                    [&](GridIndex m) { return embedding.node_owner(m) == kNone; });
      report.failures.push_back(
          {{Dim::Vertex, v}, "collision", pm,
           fmt::format("vertex {}: its nearest boundary node is taken by vertex {}{}", v,
                       embedding.node_owner(nearest), pick == kNoGrid ? " and no free node is left" : "; took the next nearest free node"),
           0.0});
      if (pick == kNoGrid) continue;
    }
    embedding.claim_node(pick, v);
  }
  report_progress(progress, "in-out: vertices", 1.0);

  // Step 6: each boundary edge between faces of two different surfaces -> the nearest curve,
  // preferring curves that bound two of those surfaces when the nearest one does not.
  if (brep.num_curves() > 0) {
    std::vector<std::vector<CurveId>> surface_curves(static_cast<std::size_t>(brep.num_surfaces()));
    for (CurveId c = 0; c < brep.num_curves(); ++c)
      for (SurfaceId s : brep.curves[static_cast<std::size_t>(c)].surfaces)
        if (s >= 0 && s < brep.num_surfaces()) surface_curves[static_cast<std::size_t>(s)].push_back(c);
    for (auto& list : surface_curves) {
      std::sort(list.begin(), list.end());
      list.erase(std::unique(list.begin(), list.end()), list.end());
    }
    // (edge, surface) of every owned face's edges, grouped by edge.
    std::vector<std::pair<GridIndex, SurfaceId>> edge_surface;
    edge_surface.reserve(4 * faces.size());
    for (std::size_t i = 0; i < faces.size(); ++i)
      if (face_surface[i] != kNone)
        for (GridIndex e : embedding.grid().face_edges(faces[i])) edge_surface.emplace_back(e, face_surface[i]);
    std::sort(edge_surface.begin(), edge_surface.end());
    edge_surface.erase(std::unique(edge_surface.begin(), edge_surface.end()), edge_surface.end());
    struct FeatureEdge {
      GridIndex edge;
      std::size_t first, last;  // range in edge_surface (distinct surfaces)
    };
    std::vector<FeatureEdge> feature_edges;
    for (std::size_t i = 0; i < edge_surface.size();) {
      std::size_t j = i;
      while (j < edge_surface.size() && edge_surface[j].first == edge_surface[i].first) ++j;
      if (j - i >= 2) feature_edges.push_back({edge_surface[i].first, i, j});
      i = j;
    }
    std::vector<CurveId> edge_curve(feature_edges.size(), kNone);
    batched_parallel_for(static_cast<std::int64_t>(feature_edges.size()), kQueryChunk, progress, "in-out: curves", 0.0,
                         1.0, [&](std::int64_t i0, std::int64_t i1) {
      for (std::int64_t i = i0; i < i1; ++i) {
        const FeatureEdge& fe = feature_edges[static_cast<std::size_t>(i)];
        const Vec3 p = xf.to_model(grid.edge_midpoint(fe.edge));
        const CurvePoint cp = query.closest_on_any_curve(p);
        CurveId pick = cp.curve;
        auto bounds_two = [&](CurveId c) {
          int count = 0;
          for (std::size_t k = fe.first; k < fe.last; ++k) {
            const auto& list = surface_curves[static_cast<std::size_t>(edge_surface[k].second)];
            if (std::binary_search(list.begin(), list.end(), c)) ++count;
          }
          return count >= 2;
        };
        if (pick != kNone && !bounds_two(pick)) {
          std::vector<CurveId> cands;
          for (std::size_t k = fe.first; k < fe.last; ++k)
            for (CurveId c : surface_curves[static_cast<std::size_t>(edge_surface[k].second)]) cands.push_back(c);
          std::sort(cands.begin(), cands.end());
          cands.erase(std::unique(cands.begin(), cands.end()), cands.end());
          double best = std::numeric_limits<double>::infinity();
          if (cands.size() <= 256)
            for (CurveId c : cands) {
              if (!bounds_two(c)) continue;
              const double dist = query.closest_on_curve(c, p).distance;
              if (dist < best) best = dist, pick = c;
            }
        }
        edge_curve[static_cast<std::size_t>(i)] = pick;
      }
    });
    Index owned_edges = 0;
    for (std::size_t i = 0; i < feature_edges.size(); ++i)
      if (edge_curve[i] != kNone && embedding.claim_edge(feature_edges[i].edge, edge_curve[i])) ++owned_edges;
    report.notes.push_back(fmt::format("in-out: {} boundary edges owned by curves", owned_edges));
  }

  // Step 7: every cell is decided: the ones not kept are outside.
  std::replace(owner.begin(), owner.end(), kNone, kExcluded);
  return report;
}

}  // namespace hexembed
