#include "hexembed/cad/feature_split.hpp"

#include "hexembed/core/disjoint_sets.hpp"
#include "hexembed/core/errors.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

namespace hexembed {

namespace {

Index he_from(const std::vector<Triangle>& tris, Index h) { return tris[h / 3][h % 3]; }
Index he_to(const std::vector<Triangle>& tris, Index h) { return tris[h / 3][(h % 3 + 1) % 3]; }

/// Compressed rows: for each key in [0, n), the values given to it, in the order given.
struct Csr {
  std::vector<Index> begin;  // n + 1
  std::vector<Index> items;
  [[nodiscard]] Index size(Index k) const { return begin[k + 1] - begin[k]; }
};

}  // namespace

HalfEdgePairing pair_half_edges(const std::vector<Triangle>& triangles, Index num_points) {
  HalfEdgePairing out;
  const auto nh = static_cast<Index>(3 * triangles.size());
  out.mate.assign(nh, kNone);

  // 1. Bucket the half-edges by their smaller endpoint (counting sort: O(n), deterministic).
  std::vector<Index> begin(static_cast<std::size_t>(num_points) + 1, 0);
  for (Index h = 0; h < nh; ++h) {
    const Index a = he_from(triangles, h), b = he_to(triangles, h);
    if (a < 0 || a >= num_points || b < 0 || b >= num_points)
      throw InvalidInput("pair_half_edges: triangle " + std::to_string(h / 3) + " has a corner out of range");
    ++begin[std::min(a, b) + 1];
  }
  for (Index p = 0; p < num_points; ++p) begin[p + 1] += begin[p];
  std::vector<Index> order(nh);
  {
    std::vector<Index> fill(begin.begin(), begin.end() - 1);
    for (Index h = 0; h < nh; ++h) order[fill[std::min(he_from(triangles, h), he_to(triangles, h))]++] = h;
  }

  // 2. Within a bucket, runs of the same larger endpoint are one undirected edge.
  for (Index lo = 0; lo < num_points; ++lo) {
    const auto b = order.begin() + begin[lo], e = order.begin() + begin[lo + 1];
    auto hi_of = [&](Index h) { return std::max(he_from(triangles, h), he_to(triangles, h)); };
    std::sort(b, e, [&](Index x, Index y) {
      const Index hx = hi_of(x), hy = hi_of(y);
      return hx != hy ? hx < hy : x < y;
    });
    for (auto r = b; r != e;) {
      auto s = r;
      const Index hi = hi_of(*r);
      while (s != e && hi_of(*s) == hi) ++s;
      const auto n = s - r;
      if (n == 2) {
        out.mate[r[0]] = r[1];
        out.mate[r[1]] = r[0];
      } else if (n == 1) {
        if (out.open_edges++ == 0) out.first_open = {lo, hi};
      } else {
        if (out.nonmanifold_edges++ == 0) out.first_nonmanifold = {lo, hi};
      }
      r = s;
    }
  }
  return out;
}

std::vector<Index> nonmanifold_points(const std::vector<Triangle>& triangles, const std::vector<Index>& mate,
                                      Index num_points) {
  // Corners c = 3 t + k; two corners at the same point are in one fan when they are joined through
  // the triangles across the edges at that point.
  const auto nh = static_cast<Index>(3 * triangles.size());
  DisjointSets sets(static_cast<std::size_t>(nh));
  for (Index h = 0; h < nh; ++h) {
    const Index m = mate[h];
    if (m == kNone || m < h) continue;
    const Index t = h / 3, k = h % 3, u = m / 3, j = m % 3;
    const Index a = triangles[t][k];
    const Index ca = 3 * t + k, cb = 3 * t + (k + 1) % 3;  // corners of a and b in t
    const bool same = triangles[u][j] == a;                // m runs a -> b too
    const Index ua = same ? 3 * u + j : 3 * u + (j + 1) % 3;
    const Index ub = same ? 3 * u + (j + 1) % 3 : 3 * u + j;
    sets.unite(ca, ua);
    sets.unite(cb, ub);
  }
  std::vector<Index> first_root(static_cast<std::size_t>(num_points), kNone);
  std::vector<char> bad(static_cast<std::size_t>(num_points), 0);
  for (Index c = 0; c < nh; ++c) {
    const Index p = triangles[c / 3][c % 3];
    const Index r = sets.find(c);
    if (first_root[p] == kNone) {
      first_root[p] = r;
    } else if (first_root[p] != r) {
      bad[p] = 1;
    }
  }
  std::vector<Index> out;
  for (Index p = 0; p < num_points; ++p)
    if (bad[p]) out.push_back(p);
  return out;
}

FeatureSplit split_by_features(const std::vector<Vec3>& points, const std::vector<Triangle>& triangles,
                               const std::vector<Index>& mate, const std::vector<Index>& groups,
                               double feature_angle_deg) {
  const auto nt = static_cast<Index>(triangles.size());
  const Index nh = 3 * nt;
  const auto np = static_cast<Index>(points.size());
  if (static_cast<Index>(mate.size()) != nh) throw InvalidInput("split_by_features: one mate per half-edge needed");
  if (!groups.empty() && static_cast<Index>(groups.size()) != nt)
    throw InvalidInput("split_by_features: groups must be empty or one per triangle");
  if (!std::isfinite(feature_angle_deg)) throw InvalidInput("split_by_features: the feature angle is not finite");
  for (Index h = 0; h < nh; ++h) {
    const Index m = mate[h];
    if (m < 0 || m >= nh || mate[m] != h || he_from(triangles, m) != he_to(triangles, h) ||
        he_to(triangles, m) != he_from(triangles, h))
      throw InvalidInput("split_by_features: half-edge " + std::to_string(h) +
                         " has no opposite mate (the mesh must be closed and consistently oriented)");
  }
  FeatureSplit out;

  // 1. Unit normals (zero for a zero-area triangle: its edges have no angle).
  std::vector<Vec3> normal(static_cast<std::size_t>(nt));
  for (Index t = 0; t < nt; ++t) {
    const Vec3& a = points[triangles[t][0]];
    const Vec3 n = (points[triangles[t][1]] - a).cross(points[triangles[t][2]] - a);
    const double len = n.norm();
    const double scale =
        std::max({(points[triangles[t][1]] - a).squaredNorm(), (points[triangles[t][2]] - a).squaredNorm(),
                  (points[triangles[t][2]] - points[triangles[t][1]]).squaredNorm()});
    normal[t] = len > 1e-14 * scale && len > 0.0 ? Vec3(n / len) : Vec3::Zero();
  }

  // 2. Feature edges: angle between the normals above the threshold, or a change of group.
  const double cos_limit = std::cos(std::clamp(feature_angle_deg, 0.0, 180.0) * std::numbers::pi / 180.0);
  std::vector<char> feature(static_cast<std::size_t>(nh), 0);
  for (Index h = 0; h < nh; ++h) {
    const Index m = mate[h];
    if (m < h) continue;
    const Index t = h / 3, u = m / 3;
    bool f = !groups.empty() && groups[t] != groups[u];
    const Vec3 &n1 = normal[t], &n2 = normal[u];
    if (!f && !n1.isZero() && !n2.isZero()) f = n1.dot(n2) < cos_limit;
    feature[h] = feature[m] = f ? 1 : 0;
    out.feature_edges += f ? 1 : 0;
  }

  // 3. Surfaces: flood fill across non-feature edges, seeds in triangle order.
  out.triangle_surface.assign(static_cast<std::size_t>(nt), kNone);
  std::vector<Index> stack;
  for (Index seed = 0; seed < nt; ++seed) {
    if (out.triangle_surface[seed] != kNone) continue;
    const Index s = out.num_surfaces++;
    out.surface_group.push_back(groups.empty() ? kNone : groups[seed]);
    out.triangle_surface[seed] = s;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const Index t = stack.back();
      stack.pop_back();
      for (Index k = 0; k < 3; ++k) {
        const Index h = 3 * t + k;
        if (feature[h]) continue;
        const Index u = mate[h] / 3;
        if (out.triangle_surface[u] == kNone) {
          out.triangle_surface[u] = s;
          stack.push_back(u);
        }
      }
    }
  }

  // 4. Curve edges: feature edges between two different surfaces (the smaller half-edge stands for
  //    the edge), with the unordered pair of surfaces on their sides.
  std::vector<Index> edge_he;  // curve edge -> its smaller half-edge
  for (Index h = 0; h < nh; ++h) {
    if (!feature[h] || mate[h] < h) continue;
    if (out.triangle_surface[h / 3] == out.triangle_surface[mate[h] / 3]) {
      ++out.dropped_feature_edges;
      continue;
    }
    edge_he.push_back(h);
  }
  const auto ne = static_cast<Index>(edge_he.size());
  auto surface_pair = [&](Index e) {
    const Index a = out.triangle_surface[edge_he[e] / 3], b = out.triangle_surface[mate[edge_he[e]] / 3];
    return std::pair<Index, Index>(std::min(a, b), std::max(a, b));
  };

  // 5. Curve edges per point (CSR) and corners: not exactly 2 edges, or two edges between different
  //    surface pairs.
  Csr at;
  at.begin.assign(static_cast<std::size_t>(np) + 1, 0);
  for (Index e = 0; e < ne; ++e) {
    ++at.begin[he_from(triangles, edge_he[e]) + 1];
    ++at.begin[he_to(triangles, edge_he[e]) + 1];
  }
  for (Index p = 0; p < np; ++p) at.begin[p + 1] += at.begin[p];
  at.items.resize(static_cast<std::size_t>(2 * ne));
  {
    std::vector<Index> fill(at.begin.begin(), at.begin.end() - 1);
    for (Index e = 0; e < ne; ++e) {
      at.items[fill[he_from(triangles, edge_he[e])]++] = e;
      at.items[fill[he_to(triangles, edge_he[e])]++] = e;
    }
  }
  std::vector<Index> vertex_of(static_cast<std::size_t>(np), kNone);
  for (Index p = 0; p < np; ++p) {
    const Index d = at.size(p);
    if (d == 0) continue;
    const bool corner = d != 2 || surface_pair(at.items[at.begin[p]]) != surface_pair(at.items[at.begin[p] + 1]);
    if (corner) {
      vertex_of[p] = static_cast<Index>(out.vertex_points.size());
      out.vertex_points.push_back(p);
    }
  }

  // 6. Chains: from each corner along each unused edge until the next corner; then the closed chains
  //    without a corner, each started at its smallest edge and run along that edge's half-edge.
  std::vector<char> used(static_cast<std::size_t>(ne), 0);
  auto other_end = [&](Index e, Index p) {
    const Index a = he_from(triangles, edge_he[e]), b = he_to(triangles, edge_he[e]);
    return a == p ? b : a;
  };
  auto walk = [&](Index p, Index e, FeatureCurve& c) {
    c.points.assign(1, p);
    for (;;) {
      used[e] = 1;
      const Index q = other_end(e, p);
      c.points.push_back(q);
      if (vertex_of[q] != kNone || q == c.points.front()) return q;
      // q has exactly two curve edges: continue along the other one.
      const Index e0 = at.items[at.begin[q]], e1 = at.items[at.begin[q] + 1];
      const Index next = e0 == e ? e1 : e0;
      if (used[next]) return q;  // cannot happen on a valid split; stops instead of looping
      p = q;
      e = next;
    }
  };
  for (const Index p : out.vertex_points) {
    for (Index i = at.begin[p]; i < at.begin[p + 1]; ++i) {
      const Index e = at.items[i];
      if (used[e]) continue;
      FeatureCurve c;
      const Index q = walk(p, e, c);
      c.start = vertex_of[p];
      c.end = vertex_of[q];
      out.curves.push_back(std::move(c));
    }
  }
  for (Index e = 0; e < ne; ++e) {
    if (used[e]) continue;
    FeatureCurve c;
    walk(he_from(triangles, edge_he[e]), e, c);
    out.curves.push_back(std::move(c));
  }
  return out;
}

}  // namespace hexembed
