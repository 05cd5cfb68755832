#include "hexembed/grid/grid.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <functional>
#include <utility>

namespace hexembed {

namespace {

constexpr double kPi = 3.14159265358979323846;

int other1(int a) { return (a + 1) % 3; }
int other2(int a) { return (a + 2) % 3; }

}  // namespace

Grid::Grid(const Vec3& origin, double h, const std::array<std::int64_t, 3>& cells, GridTransform transform)
    : origin_(origin), h_(h), n_(cells), transform_(transform) {
  if (!(h > 0.0) || !std::isfinite(h)) throw InvalidInput(fmt::format("grid: cell size {} is not positive", h));
  for (auto n : cells)
    if (n < 1) throw InvalidInput("grid: every dimension needs at least one cell");
}

std::array<GridIndex, 2> Grid::edge_nodes(GridIndex e) const {
  const GridIndex n = base_node(e);
  Int3 c = node_coord(n);
  c[axis_of(e)] += 1;
  return {n, node_id(c)};
}

std::array<GridIndex, 4> Grid::face_nodes(GridIndex f) const {
  const GridIndex n = base_node(f);
  const int a = axis_of(f), b = other1(a), d = other2(a);
  const Int3 c = node_coord(n);
  Int3 c1 = c, c2 = c, c3 = c;
  c1[b] += 1;
  c2[b] += 1;
  c2[d] += 1;
  c3[d] += 1;
  return {n, node_id(c1), node_id(c2), node_id(c3)};
}

std::array<GridIndex, 2> Grid::face_cells(GridIndex f) const {
  const int a = axis_of(f);
  Int3 c = node_coord(base_node(f));
  std::array<GridIndex, 2> out{kNoGrid, kNoGrid};
  if (cell_in_range(c)) out[1] = cell_id(c);
  c[a] -= 1;
  if (cell_in_range(c)) out[0] = cell_id(c);
  return out;
}

std::array<GridIndex, 4> Grid::edge_cells(GridIndex e) const {
  const int a = axis_of(e), b = other1(a), d = other2(a);
  const Int3 c = node_coord(base_node(e));
  // Quadrants about +a, counter-clockwise from (+b,+d): (+,+), (-,+), (-,-), (+,-).
  static constexpr int db[4] = {0, -1, -1, 0};
  static constexpr int dd[4] = {0, 0, -1, -1};
  std::array<GridIndex, 4> out{};
  for (int q = 0; q < 4; ++q) {
    Int3 x = c;
    x[b] += db[q];
    x[d] += dd[q];
    out[q] = cell_in_range(x) ? cell_id(x) : kNoGrid;
  }
  return out;
}

std::array<GridIndex, 8> Grid::cell_nodes(GridIndex c) const {
  const Int3 x = cell_coord(c);
  const GridIndex n0 = node_id(x);
  const GridIndex sx = 1, sy = n_[0] + 1, sz = (n_[0] + 1) * (n_[1] + 1);
  return {n0, n0 + sx, n0 + sx + sy, n0 + sy, n0 + sz, n0 + sx + sz, n0 + sx + sy + sz, n0 + sy + sz};
}

std::array<GridIndex, 6> Grid::cell_faces(GridIndex c) const {
  const Int3 x = cell_coord(c);
  const GridIndex n0 = node_id(x);
  const GridIndex sx = 1, sy = n_[0] + 1, sz = (n_[0] + 1) * (n_[1] + 1);
  return {face_id(n0, 0),      face_id(n0 + sx, 0), face_id(n0, 1),
          face_id(n0 + sy, 1), face_id(n0, 2),      face_id(n0 + sz, 2)};
}

Vec3 Grid::cell_center(GridIndex c) const { return node_position(cell_coord(c)) + Vec3::Constant(0.5 * h_); }

Vec3 Grid::edge_midpoint(GridIndex e) const {
  Vec3 p = node_position(base_node(e));
  p[axis_of(e)] += 0.5 * h_;
  return p;
}

Vec3 Grid::face_center(GridIndex f) const {
  Vec3 p = node_position(base_node(f));
  const int a = axis_of(f);
  p[other1(a)] += 0.5 * h_;
  p[other2(a)] += 0.5 * h_;
  return p;
}

Int3 Grid::nearest_node(const Vec3& p) const {
  Int3 out{};
  for (int a = 0; a < 3; ++a) {
    // Clamp in floating point first: casting a far-away (or NaN) coordinate to an integer is UB.
    double t = std::round((p[a] - origin_[a]) / h_);
    t = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, static_cast<double>(n_[a]));
    out[a] = static_cast<std::int64_t>(t);
  }
  return out;
}

Int3 Grid::containing_cell(const Vec3& p) const {
  Int3 out{};
  for (int a = 0; a < 3; ++a) {
    double t = std::floor((p[a] - origin_[a]) / h_);
    t = std::isnan(t) ? 0.0 : std::clamp(t, 0.0, static_cast<double>(n_[a] - 1));
    out[a] = static_cast<std::int64_t>(t);
  }
  return out;
}

namespace {

/// Volume of the box of `points` in the frame whose rows are `r` (model -> frame).
double box_volume(const std::vector<Vec3>& points, const Eigen::Matrix3d& r) {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : points) {
    const Vec3 q = r * p;
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vec3 s = hi - lo;
  return s[0] * s[1] * s[2];
}

/// A proper rotation whose third row is `z` (unit) and first row is `x` projected off z.
Eigen::Matrix3d frame_from(const Vec3& z, Vec3 x) {
  x -= z * z.dot(x);
  if (x.norm() < 1e-12) x = std::abs(z[0]) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  x -= z * z.dot(x);
  x.normalize();
  const Vec3 y = z.cross(x);
  Eigen::Matrix3d r;
  r.row(0) = x;
  r.row(1) = y;
  r.row(2) = z;
  return r;
}

/// Best rotation about the frame's z axis (min box volume), by a coarse scan then refinement.
Eigen::Matrix3d refine_about_z(const std::vector<Vec3>& points, const Eigen::Matrix3d& r0) {
  auto rot = [&](double t) {
    Eigen::Matrix3d rz = Eigen::AngleAxisd(t, Vec3::UnitZ()).toRotationMatrix().transpose();
    return Eigen::Matrix3d(rz * r0);
  };
  double best_t = 0.0, best_v = box_volume(points, r0);
  for (int i = 1; i < 90; ++i) {
    const double t = (kPi / 2.0) * i / 90.0;
    const double v = box_volume(points, rot(t));
    if (v < best_v * (1 - 1e-12)) best_v = v, best_t = t;
  }
  double step = (kPi / 2.0) / 90.0;
  for (int it = 0; it < 30; ++it) {
    step *= 0.5;
    for (double t : {best_t - step, best_t + step}) {
      const double v = box_volume(points, rot(t));
      if (v < best_v * (1 - 1e-12)) best_v = v, best_t = t;
    }
  }
  return rot(best_t);
}

}  // namespace

GridTransform aligning_transform(const std::vector<Vec3>& points, const std::vector<Vec3>& area_normals) {
  GridTransform out;
  if (points.size() < 4) return out;
  // Step 1: candidate z axes: the principal axes of the points, and the dominant facet normals
  // (area-weighted clusters of triangle normals: the planes of a machined part).
  std::vector<Vec3> candidates;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec3& p : points) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cov);
  for (int a = 0; a < 3; ++a) candidates.push_back(es.eigenvectors().col(a).normalized());
  {
    struct Cluster {
      Vec3 n;
      double area;
    };
    std::vector<Cluster> clusters;
    for (const Vec3& an : area_normals) {
      const double a = an.norm();
      if (!(a > 0)) continue;
      const Vec3 n = an / a;
      bool merged = false;
      for (auto& c : clusters) {
        if (std::abs(c.n.normalized().dot(n)) > std::cos(2.0 * kPi / 180.0)) {
          c.n += (c.n.dot(n) >= 0 ? 1.0 : -1.0) * an;
          c.area += a;
          merged = true;
          break;
        }
      }
      if (!merged && clusters.size() < 4096) clusters.push_back({an, a});
    }
    std::sort(clusters.begin(), clusters.end(), [](const Cluster& x, const Cluster& y) { return x.area > y.area; });
    for (std::size_t i = 0; i < clusters.size() && i < 6; ++i) candidates.push_back(clusters[i].n.normalized());
  }
  // Step 2: for each candidate, the best rotation about it; keep the smallest box.
  const double identity_volume = box_volume(points, Eigen::Matrix3d::Identity());
  double best_v = identity_volume;
  Eigen::Matrix3d best = Eigen::Matrix3d::Identity();
  for (const Vec3& z : candidates) {
    const Eigen::Matrix3d r = refine_about_z(points, frame_from(z, Vec3::UnitX()));
    const double v = box_volume(points, r);
    if (v < best_v) best_v = v, best = r;
  }
  // Keep the model as it is unless alignment gains at least 1% (an aligned model stays aligned).
  if (best_v > 0.99 * identity_volume) return out;
  // Step 3: snap the frame to the world axes it is closest to, so the result is not a needless
  // permutation (rows ordered by which world axis they follow most, signs positive).
  Eigen::Matrix3d snapped;
  std::array<bool, 3> used{false, false, false};
  for (int world = 0; world < 3; ++world) {
    int pick = -1;
    double best_dot = -1;
    for (int r = 0; r < 3; ++r) {
      if (used[r]) continue;
      const double d = std::abs(best(r, world));
      if (d > best_dot) best_dot = d, pick = r;
    }
    used[pick] = true;
    snapped.row(world) = best.row(pick) * (best(pick, world) < 0 ? -1.0 : 1.0);
  }
  if (snapped.determinant() < 0) snapped.row(2) *= -1.0;
  out.rotation = snapped;
  out.translation = -(snapped * mean);
  return out;
}

std::uint64_t estimate_grid_bytes(std::int64_t cells) {
  // Dense storage: 4 bytes of volume id per cell, plus 1 byte of classification scratch per cell.
  return static_cast<std::uint64_t>(cells) * 5ULL;
}

namespace {

/// The offset of grid planes `base + k h` shared by the most of `coords` (within 1e-6 h):
/// {how many, the shift in (-h/2, h/2]}; ties go to the smallest shift.
std::pair<std::size_t, double> best_plane_offset(const std::vector<double>& coords, double base, double h) {
  // Step 1: each coordinate's offset from the planes, as a fraction of a cell in [0, 1).
  const double tol = 1e-6;
  std::vector<double> frac;
  frac.reserve(coords.size());
  for (double x : coords) {
    double f = (x - base) / h;
    f -= std::floor(f);
    if (f >= 1.0) f = 0.0;
    frac.push_back(f);
  }
  std::sort(frac.begin(), frac.end());
  // Step 2: the offset shared by the most coordinates: windows of width 2 tol starting at each
  // fraction, over the fractions and their copies shifted by one (the window wraps 1 -> 0).
  const std::size_t n = frac.size();
  std::vector<double> wrapped(frac);
  for (double f : frac) wrapped.push_back(f + 1.0);
  std::size_t best_count = 0;
  double best_shift = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const auto end = std::upper_bound(wrapped.begin(), wrapped.end(), frac[i] + 2 * tol);
    const auto count = static_cast<std::size_t>(end - (wrapped.begin() + static_cast<std::ptrdiff_t>(i)));
    double shift = frac[i] * h;
    if (shift > 0.5 * h) shift -= h;
    if (count > best_count || (count == best_count && std::abs(shift) < std::abs(best_shift))) {
      best_count = count;
      best_shift = shift;
    }
  }
  return {best_count, best_shift};
}

}  // namespace

double plane_snap_shift(std::vector<double> coords, double base, double h) {
  if (coords.empty() || !(h > 0)) return 0.0;
  const auto [count, shift] = best_plane_offset(coords, base, h);
  // A single coordinate per offset: nothing to gain; keep the planes where they are.
  return count < 2 ? 0.0 : shift;
}

std::size_t points_on_planes(const std::vector<Vec3>& points, double h) {
  if (points.empty() || !(h > 0)) return 0;
  std::size_t total = 0;
  std::vector<double> coords(points.size());
  for (int a = 0; a < 3; ++a) {
    for (std::size_t i = 0; i < points.size(); ++i) coords[i] = points[i][a];
    total += best_plane_offset(coords, 0.0, h).first;
  }
  return total;
}

CommensurateSize commensurate_cell_size(const std::vector<Vec3>& points, double h_max, double h_min) {
  CommensurateSize out{h_max, points_on_planes(points, h_max)};
  if (points.empty() || !(h_max > 0) || !(h_min > 0) || h_min > h_max) return out;
  // Step 1: per axis, the distinct coordinates (points closer than 1e-6 h_max along the axis are
  // one), at most 64 of them, evenly picked.
  constexpr std::size_t kMaxDistinct = 64;
  constexpr std::size_t kMaxCandidates = 4000;
  std::vector<double> candidates;
  for (int a = 0; a < 3; ++a) {
    std::vector<double> c;
    c.reserve(points.size());
    for (const Vec3& p : points) c.push_back(p[a]);
    std::sort(c.begin(), c.end());
    std::vector<double> distinct;
    for (double x : c)
      if (distinct.empty() || x - distinct.back() > 1e-6 * h_max) distinct.push_back(x);
    if (distinct.size() > kMaxDistinct) {
      std::vector<double> picked;
      for (std::size_t i = 0; i < kMaxDistinct; ++i)
        picked.push_back(distinct[i * (distinct.size() - 1) / (kMaxDistinct - 1)]);
      distinct.swap(picked);
    }
    // Step 2: every gap between consecutive distinct coordinates divided into k cells, where that
    // cell size lies in [h_min, h_max]: the sizes that put both ends of the gap on planes.
    for (std::size_t i = 1; i < distinct.size() && candidates.size() < kMaxCandidates; ++i) {
      const double g = distinct[i] - distinct[i - 1];
      for (double k = std::max(1.0, std::ceil(g / h_max));
           k <= std::floor(g / h_min) && candidates.size() < kMaxCandidates; k += 1.0)
        candidates.push_back(g / k);
    }
  }
  // Step 3: the candidate that puts the most coordinates on planes; ties to the larger size (fewer
  // cells). Sorted and deduplicated first, so the result does not depend on the points' order.
  std::sort(candidates.begin(), candidates.end(), std::greater<>());
  candidates.erase(std::unique(candidates.begin(), candidates.end(),
                               [&](double x, double y) { return std::abs(x - y) <= 1e-9 * h_max; }),
                   candidates.end());
  for (double h : candidates) {
    if (h > h_max || h < h_min) continue;
    const std::size_t n = points_on_planes(points, h);
    if (n > out.on_planes) out = {h, n};
  }
  return out;
}

Grid make_grid(const std::vector<Vec3>& points, const std::vector<Vec3>& area_normals, const GridOptions& options) {
  if (points.empty()) throw InvalidInput("grid: the model has no points");
  for (const Vec3& p : points)
    if (!p.allFinite()) throw InvalidInput("grid: the model has a non-finite coordinate");
  if ((options.cell_size > 0) == (options.cells > 0))
    throw InvalidInput("grid: give exactly one of a cell size or a number of cells");
  if (options.cell_size < 0 || !std::isfinite(options.cell_size))
    throw InvalidInput(fmt::format("grid: cell size {} is not positive", options.cell_size));
  if (!(options.padding_cells >= 0) || !std::isfinite(options.padding_cells))
    throw InvalidInput(fmt::format("grid: padding of {} cells is not a non-negative number", options.padding_cells));
  // Step 1: the frame.
  const GridTransform transform = options.align ? aligning_transform(points, area_normals) : GridTransform{};
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const Vec3& p : points) {
    const Vec3 q = transform.to_grid(p);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  const Vec3 size = hi - lo;
  const double longest = size.maxCoeff();
  if (!(longest > 0)) throw InvalidInput("grid: the model has zero extent");
  // Step 2: the spacing.
  double h = options.cell_size;
  if (options.cells > 0) h = longest / static_cast<double>(options.cells);
  if (!(h > 0) || longest / h > 1e7)
    throw InvalidInput(
        fmt::format("grid: a cell size of {:g} gives {:.3g} cells along the longest side ({:g}); "
                    "that is not a usable resolution",
                    h, longest / h, longest));
  // Step 3: dimensions with padding, centred on the model's box.
  std::array<std::int64_t, 3> n{};
  Vec3 origin;
  long double total = 1;
  for (int a = 0; a < 3; ++a) {
    const double inner = std::max(1.0, std::ceil(size[a] / h - 1e-9));
    const auto pad = static_cast<std::int64_t>(std::ceil(options.padding_cells));
    n[a] = static_cast<std::int64_t>(inner) + 2 * pad;
    origin[a] = 0.5 * (lo[a] + hi[a]) - 0.5 * static_cast<double>(n[a]) * h;
    total *= static_cast<long double>(n[a]);
  }
  // Step 4: planes through the most feature points (a shift below half a cell; the padding of at
  // least one cell keeps the model inside).
  if (!options.plane_points.empty()) {
    const auto pad = static_cast<std::int64_t>(std::ceil(options.padding_cells));
    for (int a = 0; a < 3; ++a) {
      std::vector<double> coords;
      coords.reserve(options.plane_points.size());
      for (const Vec3& p : options.plane_points) coords.push_back(transform.to_grid(p)[a]);
      const double shift = plane_snap_shift(std::move(coords), origin[a], h);
      if (pad == 0 && shift != 0.0) {
        n[a] += 1;  // no padding: one more cell so that the shifted planes still cover the box
        origin[a] -= shift > 0 ? h - shift : -shift;
        continue;
      }
      origin[a] += shift;
    }
  }
  if (total > static_cast<long double>(options.max_cells))
    throw InvalidInput(fmt::format("grid: {}x{}x{} = {:.3g} cells is over the limit of {:.3g} cells", n[0], n[1], n[2],
                                   static_cast<double>(total), static_cast<double>(options.max_cells)));
  return Grid(origin, h, n, transform);
}

}  // namespace hexembed
