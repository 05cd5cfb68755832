/// @file self_intersect.cpp
/// `find_self_intersections`: a bounding-volume hierarchy over the triangles' float boxes (Morton
/// order of their centres, nodes split where the codes' highest differing bit changes, as in a linear
/// BVH), collided with itself by a simultaneous descent of two nodes; per pair of overlapping leaf
/// boxes, a quick reject by the precomputed planes, then `triangles_cross`.
///
/// Tried and not kept: Embree's rtcCollide over a user geometry. Its build of the user-geometry BVH
/// and its callback per candidate pair (about 13 per triangle, nearly all neighbours) took as long as
/// the whole import of a 10^6-triangle STL; the descent here costs a few percent of it
/// (bench_import, BM_SelfIntersectionShareTorus1M).
#include "hexembed/brep/self_intersect.hpp"

#include "hexembed/core/errors.hpp"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <utility>

namespace hexembed {

namespace {

constexpr const char* kStage = "self-intersections";
constexpr std::uint32_t kLeafSize = 8;  ///< most triangles in a leaf
constexpr int kParallelDepth = 12;      ///< descents above this depth become tasks

/// The segment a plane cuts from a triangle whose corners are at signed distances `d` from it, with
/// corners on both sides (d >= 0 counts as the positive side): the two points where the sign changes.
std::array<Vec3, 2> plane_cut(const std::array<Vec3, 3>& t, const std::array<double, 3>& d) {
  std::array<Vec3, 2> out{Vec3::Zero(), Vec3::Zero()};
  std::size_t n = 0;
  for (std::size_t i = 0; i < 3 && n < 2; ++i) {
    const std::size_t j = (i + 1) % 3;
    if ((d[i] >= 0.0) == (d[j] >= 0.0)) continue;
    const double s = d[i] / (d[i] - d[j]);  // d[i] and d[j] differ in sign: the denominator is not 0
    out[n++] = t[i] + s * (t[j] - t[i]);
  }
  return out;
}

/// The unit normal of a triangle, or false when it is degenerate (area below 1e-12 of its longest
/// edge squared: no plane to speak of).
bool unit_normal(const std::array<Vec3, 3>& t, Vec3& n) {
  n = (t[1] - t[0]).cross(t[2] - t[0]);
  const double longest2 =
      std::max({(t[1] - t[0]).squaredNorm(), (t[2] - t[1]).squaredNorm(), (t[0] - t[2]).squaredNorm()});
  const double len = n.norm();
  if (!(len > 1e-12 * longest2)) return false;
  n /= len;
  return true;
}

/// Both sides of a plane by more than `tol`.
bool straddles(const std::array<double, 3>& d, double tol) {
  return std::max({d[0], d[1], d[2]}) > tol && std::min({d[0], d[1], d[2]}) < -tol;
}

/// A float box (about the model's centre, padded outward).
struct FBox {
  std::array<float, 3> lo{}, hi{};
  [[nodiscard]] bool overlaps(const FBox& o) const {
    return lo[0] <= o.hi[0] && o.lo[0] <= hi[0] && lo[1] <= o.hi[1] && o.lo[1] <= hi[1] && lo[2] <= o.hi[2] &&
           o.lo[2] <= hi[2];
  }
  void extend(const FBox& o) {
    for (std::size_t k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], o.lo[k]);
      hi[k] = std::max(hi[k], o.hi[k]);
    }
  }
};

/// Spreads the low 10 bits of x to every third bit (for a 30-bit Morton code).
std::uint32_t spread_bits(std::uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x030000ffu;
  x = (x | (x << 8)) & 0x0300f00fu;
  x = (x | (x << 4)) & 0x030c30c3u;
  x = (x | (x << 2)) & 0x09249249u;
  return x;
}

/// The hierarchy and the data the descent reads, in Morton order of the triangles.
struct Hierarchy {
  struct Node {
    FBox box;
    std::uint32_t first = 0, count = 0;  ///< leaf: its triangles (positions in the sorted order)
    std::uint32_t left = 0, right = 0;   ///< inner node (count == 0): its children
  };
  /// A triangle at its sorted position: its box and corners.
  struct Item {
    FBox box;
    Triangle corners{};
    std::uint32_t index = 0;  ///< in the input
  };
  std::vector<Node> nodes;          ///< nodes[0] is the root
  std::vector<Item> items;          ///< per sorted position
  std::vector<std::uint64_t> keys;  ///< sorted (Morton code << 32 | input index)

  [[nodiscard]] std::uint32_t code(std::uint32_t i) const { return static_cast<std::uint32_t>(keys[i] >> 32); }

  /// Builds the subtree over sorted positions [b, e); returns its node index.
  std::uint32_t build(std::uint32_t b, std::uint32_t e) {
    const auto id = static_cast<std::uint32_t>(nodes.size());
    nodes.emplace_back();
    if (e - b <= kLeafSize) {
      Node& n = nodes[id];
      n.first = b;
      n.count = e - b;
      n.box = items[b].box;
      for (std::uint32_t i = b + 1; i < e; ++i) n.box.extend(items[i].box);
      return id;
    }
    // Split where the highest bit in which the range's first and last codes differ turns to 1
    // (in the middle when they are equal).
    std::uint32_t split = b + (e - b) / 2;
    const std::uint32_t diff = code(b) ^ code(e - 1);
    if (diff != 0) {
      const std::uint64_t bit = std::uint64_t{1} << (63 - std::countl_zero(std::uint64_t{diff} << 32));
      split = static_cast<std::uint32_t>(
          std::partition_point(keys.begin() + b, keys.begin() + e, [&](std::uint64_t k) { return (k & bit) == 0; }) -
          keys.begin());
    }
    const std::uint32_t left = build(b, split), right = build(split, e);
    Node& n = nodes[id];
    n.left = left;
    n.right = right;
    n.box = nodes[left].box;
    n.box.extend(nodes[right].box);
    return id;
  }
};

/// The simultaneous descent and its findings (per thread, merged at the end).
struct Descent {
  const Hierarchy& h;
  const std::vector<Vec3>& points;
  double tol;
  tbb::enumerable_thread_specific<std::vector<std::pair<std::pair<Index, Index>, Vec3>>> found;

  /// Sorted positions i and j: report the pair when the triangles cross.
  void test_pair(std::uint32_t i, std::uint32_t j) {
    const Hierarchy::Item &x = h.items[i], &y = h.items[j];
    if (!x.box.overlaps(y.box)) return;
    const Triangle &ta = x.corners, &tb = y.corners;
    int shared = 0;
    for (const Index p : ta) shared += (p == tb[0] || p == tb[1] || p == tb[2]) ? 1 : 0;
    if (shared >= 2) return;  // neighbours across an edge: both planes hold it, neither can straddle
    // Quick reject: the corners of each on both sides of the other's plane (unit normals: a
    // degenerate triangle's normal is not finite or zero, and nothing straddles it).
    auto pt = [&](Index p) -> const Vec3& { return points[static_cast<std::size_t>(p)]; };
    const Vec3 &a0 = pt(ta[0]), &a1 = pt(ta[1]), &a2 = pt(ta[2]), &b0 = pt(tb[0]), &b1 = pt(tb[1]), &b2 = pt(tb[2]);
    const Vec3 nb = (b1 - b0).cross(b2 - b0).normalized();
    const std::array<double, 3> da{nb.dot(a0 - b0), nb.dot(a1 - b0), nb.dot(a2 - b0)};
    if (!straddles(da, tol)) return;
    const Vec3 na = (a1 - a0).cross(a2 - a0).normalized();
    const std::array<double, 3> db{na.dot(b0 - a0), na.dot(b1 - a0), na.dot(b2 - a0)};
    if (!straddles(db, tol)) return;
    Vec3 where;
    if (!triangles_cross({a0, a1, a2}, {b0, b1, b2}, tol, where)) return;
    auto a = static_cast<Index>(x.index), b = static_cast<Index>(y.index);
    if (a > b) std::swap(a, b);
    found.local().push_back({{a, b}, where});
  }

  void leaf_pairs(const Hierarchy::Node& x, const Hierarchy::Node& y) {
    for (std::uint32_t i = x.first; i < x.first + x.count; ++i)
      for (std::uint32_t j = y.first; j < y.first + y.count; ++j) test_pair(i, j);
  }

  /// Pairs with one triangle under node x and the other under node y (x != y).
  void collide(std::uint32_t x, std::uint32_t y, int depth) {
    const Hierarchy::Node &nx = h.nodes[x], &ny = h.nodes[y];
    if (!nx.box.overlaps(ny.box)) return;
    if (nx.count > 0 && ny.count > 0) return leaf_pairs(nx, ny);
    // Descend the inner node (the one with the larger box when both are inner).
    auto extent = [](const FBox& b) { return (b.hi[0] - b.lo[0]) + (b.hi[1] - b.lo[1]) + (b.hi[2] - b.lo[2]); };
    const bool split_x = ny.count > 0 || (nx.count == 0 && extent(nx.box) >= extent(ny.box));
    const Hierarchy::Node& n = split_x ? nx : ny;
    const std::uint32_t other = split_x ? y : x;
    if (depth < kParallelDepth) {
      tbb::task_group g;
      g.run([&] { collide(n.left, other, depth + 1); });
      collide(n.right, other, depth + 1);
      g.wait();
    } else {
      collide(n.left, other, depth + 1);
      collide(n.right, other, depth + 1);
    }
  }

  /// Pairs with both triangles under node x.
  void self(std::uint32_t x, int depth) {
    const Hierarchy::Node& n = h.nodes[x];
    if (n.count > 0) {
      for (std::uint32_t i = n.first; i < n.first + n.count; ++i)
        for (std::uint32_t j = i + 1; j < n.first + n.count; ++j) test_pair(i, j);
      return;
    }
    if (depth < kParallelDepth) {
      tbb::task_group g;
      g.run([&] { self(n.left, depth + 1); });
      g.run([&] { self(n.right, depth + 1); });
      collide(n.left, n.right, depth + 1);
      g.wait();
    } else {
      self(n.left, depth + 1);
      self(n.right, depth + 1);
      collide(n.left, n.right, depth + 1);
    }
  }
};

/// Step 1 of `find_self_intersections`: boxes and Morton codes, sorted, and the hierarchy.
Hierarchy build_hierarchy(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles, const Box3& box) {
  const std::size_t n = triangles.size();
  const Vec3 shift = 0.5 * (box.lo + box.hi), size = box.size();
  const double scale = std::max(size.maxCoeff(), 1e-300);
  // Float rounding about the centre is ~6e-8 of the box: the padding covers it.
  const double pad = 4e-7 * scale;
  auto item_of = [&](std::size_t t, std::uint32_t* code) {
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const Index p : triangles[t]) {
      const Vec3& q = points[static_cast<std::size_t>(p)];
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    Hierarchy::Item it;
    it.corners = triangles[t];
    it.index = static_cast<std::uint32_t>(t);
    std::uint32_t c = 0;
    for (int k = 0; k < 3; ++k) {
      it.box.lo[static_cast<std::size_t>(k)] = static_cast<float>(lo[k] - shift[k] - pad);
      it.box.hi[static_cast<std::size_t>(k)] = static_cast<float>(hi[k] - shift[k] + pad);
      const double u = size[k] > 0.0 ? (0.5 * (lo[k] + hi[k]) - box.lo[k]) / size[k] : 0.0;
      c |= spread_bits(static_cast<std::uint32_t>(std::clamp(u * 1024.0, 0.0, 1023.0))) << k;
    }
    if (code) *code = c;
    return it;
  };
  // Keys (code, index), radix-sorted on the code (three stable passes of 10 bits: equal codes keep
  // the input order).
  Hierarchy h;
  h.keys.resize(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t t) {
    std::uint32_t c = 0;
    (void)item_of(t, &c);
    h.keys[t] = (std::uint64_t{c} << 32) | t;
  });
  {
    std::vector<std::uint64_t> tmp(n);
    std::vector<std::uint32_t> count(1025);
    for (int bits = 32; bits < 62; bits += 10) {
      std::fill(count.begin(), count.end(), 0u);
      for (const std::uint64_t k : h.keys) ++count[((k >> bits) & 0x3ffu) + 1];
      for (std::size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
      for (const std::uint64_t k : h.keys) tmp[count[(k >> bits) & 0x3ffu]++] = k;
      h.keys.swap(tmp);
    }
  }
  h.items.resize(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t i) { h.items[i] = item_of(h.keys[i] & 0xffffffffu, nullptr); });
  h.nodes.reserve(2 * (n / kLeafSize + 1));
  h.build(0, static_cast<std::uint32_t>(n));
  return h;
}

}  // namespace

bool triangles_cross(const std::array<Vec3, 3>& a_in, const std::array<Vec3, 3>& b_in, double tol, Vec3& where) {
  // Relative to a corner of `a`, so that the arithmetic does not lose digits to a far origin.
  const Vec3 origin = a_in[0];
  std::array<Vec3, 3> a, b;
  for (std::size_t k = 0; k < 3; ++k) {
    a[k] = a_in[k] - origin;
    b[k] = b_in[k] - origin;
  }
  Vec3 na, nb;
  if (!unit_normal(a, na) || !unit_normal(b, nb)) return false;
  std::array<double, 3> da, db;  // corners of a from b's plane, corners of b from a's plane
  for (std::size_t k = 0; k < 3; ++k) {
    da[k] = nb.dot(a[k] - b[0]);
    db[k] = na.dot(b[k] - a[0]);
  }
  if (!straddles(da, tol) || !straddles(db, tol)) return false;
  // Both segments lie on the planes' common line: compare them along the longer one's direction.
  const std::array<Vec3, 2> sa = plane_cut(a, da), sb = plane_cut(b, db);
  const Vec3 la = sa[1] - sa[0], lb = sb[1] - sb[0];
  const Vec3 dir = (la.squaredNorm() >= lb.squaredNorm() ? la : lb).normalized();
  if (!dir.allFinite()) return false;
  const double t0 = dir.dot(sa[0]), t1 = dir.dot(sa[1]), u0 = dir.dot(sb[0]), u1 = dir.dot(sb[1]);
  const double lo = std::max(std::min(t0, t1), std::min(u0, u1)), hi = std::min(std::max(t0, t1), std::max(u0, u1));
  if (!(hi - lo > tol)) return false;
  // The middle of the common part, on a's segment.
  const double mid = 0.5 * (lo + hi);
  const double s = t1 != t0 ? (mid - t0) / (t1 - t0) : 0.5;
  where = origin + sa[0] + s * (sa[1] - sa[0]);
  return true;
}

SelfIntersections find_self_intersections(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                                          const SelfIntersectionOptions& options) {
  report_progress(options.progress, kStage, 0.0);
  SelfIntersections out;
  if (triangles.size() < 2) return out;
  if (triangles.size() >= (std::size_t{1} << 31))
    throw InvalidInput("too many triangles for the self-intersection check");
  Box3 box;
  for (const Triangle& t : triangles)
    for (const Index p : t) box.extend(points[static_cast<std::size_t>(p)]);
  const double diag = box.size().norm();
  const double tol = options.tolerance > 0.0 ? options.tolerance : 1e-6 * (diag > 0.0 ? diag : 1.0);

  // Step 1: the hierarchy.
  const Hierarchy h = build_hierarchy(points, triangles, box);
  report_progress(options.progress, kStage, 0.3);

  // Step 2: every pair of triangles in overlapping leaves, through the descent.
  Descent d{h, points, tol, {}};
  d.self(0, 0);
  report_progress(options.progress, kStage, 0.9);

  // Step 3: the pairs in a fixed order (the threads found them in any order).
  std::vector<std::pair<std::pair<Index, Index>, Vec3>> found;
  for (auto& local : d.found) found.insert(found.end(), local.begin(), local.end());
  std::sort(found.begin(), found.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  out.crossing_pairs = static_cast<Index>(found.size());
  if (!found.empty()) {
    out.first_a = found.front().first.first;
    out.first_b = found.front().first.second;
    out.first_point = found.front().second;
  }
  report_progress(options.progress, kStage, 1.0);
  return out;
}

}  // namespace hexembed
