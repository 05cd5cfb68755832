#pragma once
/// @file brep_checks.hpp
/// Independent structural checks of an imported B-Rep shared by the cad tests: watertightness of
/// the shared point pool, curve/surface incidence, orientation. They recompute everything from the
/// raw triangles and polylines instead of trusting the adjacency `finalize_brep` derived.

#include "hexembed/brep/brep.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace hexembed::test {

/// Undirected triangle edge -> (surface, +1/-1 direction relative to min->max) of every use.
inline std::map<std::pair<Index, Index>, std::vector<std::pair<SurfaceId, int>>> edge_uses(const BRep& b) {
  std::map<std::pair<Index, Index>, std::vector<std::pair<SurfaceId, int>>> uses;
  for (SurfaceId s = 0; s < b.num_surfaces(); ++s)
    for (const Triangle& t : b.surfaces[static_cast<std::size_t>(s)].triangles)
      for (int k = 0; k < 3; ++k) {
        const Index p = t[static_cast<std::size_t>(k)], q = t[static_cast<std::size_t>((k + 1) % 3)];
        uses[{std::min(p, q), std::max(p, q)}].push_back({s, p < q ? 1 : -1});
      }
  return uses;
}

/// Watertight and consistent:
///  - every curve segment is a triangle edge of exactly the curve's surfaces, once per surface;
///  - a triangle edge on no curve has exactly two uses, in one surface, in opposite directions;
///  - for each volume, every edge of its (oriented) surface uses is used an even number of times with
///    opposite directions balancing (closed, consistently oriented shell).
inline void expect_watertight(const BRep& b, const std::string& what) {
  const auto uses = edge_uses(b);
  std::set<std::pair<Index, Index>> on_curve;
  for (CurveId c = 0; c < b.num_curves(); ++c) {
    const Curve& curve = b.curves[static_cast<std::size_t>(c)];
    ASSERT_GE(curve.points.size(), 2u) << what << " curve " << c;
    std::set<SurfaceId> expected(curve.surfaces.begin(), curve.surfaces.end());
    for (std::size_t i = 0; i + 1 < curve.points.size(); ++i) {
      const Index p = curve.points[i], q = curve.points[i + 1];
      const std::pair<Index, Index> key{std::min(p, q), std::max(p, q)};
      on_curve.insert(key);
      auto it = uses.find(key);
      ASSERT_NE(it, uses.end()) << what << ": segment " << i << " of curve " << c << " is no triangle edge";
      std::map<SurfaceId, int> per_surface;
      for (const auto& [s, dir] : it->second) ++per_surface[s];
      std::set<SurfaceId> got;
      for (const auto& [s, n] : per_surface) {
        got.insert(s);
        EXPECT_EQ(n, 1) << what << ": segment " << i << " of curve " << c << " used " << n << " times by surface " << s;
      }
      EXPECT_EQ(got, expected) << what << ": segment " << i << " of curve " << c;
    }
  }
  for (const auto& [key, u] : uses) {
    if (on_curve.count(key)) continue;
    ASSERT_EQ(u.size(), 2u) << what << ": edge " << key.first << "-" << key.second << " on no curve has " << u.size()
                            << " uses";
    EXPECT_EQ(u[0].first, u[1].first) << what << ": edge on no curve between two surfaces";
    EXPECT_EQ(u[0].second + u[1].second, 0) << what << ": edge " << key.first << "-" << key.second
                                           << " used twice in the same direction";
  }
  // Per volume: the oriented shell is closed (directions balance on every edge).
  for (VolumeId v = 0; v < b.num_volumes(); ++v) {
    std::map<std::pair<Index, Index>, int> balance;
    for (const SurfaceUse& su : b.volumes[static_cast<std::size_t>(v)].surfaces)
      for (const Triangle& t : b.surfaces[static_cast<std::size_t>(su.surface)].triangles)
        for (int k = 0; k < 3; ++k) {
          Index p = t[static_cast<std::size_t>(k)], q = t[static_cast<std::size_t>((k + 1) % 3)];
          if (su.reversed) std::swap(p, q);
          balance[{std::min(p, q), std::max(p, q)}] += p < q ? 1 : -1;
        }
    for (const auto& [key, n] : balance)
      ASSERT_EQ(n, 0) << what << ": volume " << v << " shell open or misoriented at edge " << key.first << "-"
                      << key.second;
  }
}

/// Signed volume of volume v's oriented surface uses (recomputed here, not via finalize).
inline double shell_volume(const BRep& b, VolumeId v) {
  double vol = 0.0;
  for (const SurfaceUse& su : b.volumes[static_cast<std::size_t>(v)].surfaces)
    for (const Triangle& t : b.surfaces[static_cast<std::size_t>(su.surface)].triangles) {
      const Vec3& p = b.points[static_cast<std::size_t>(t[0])];
      const Vec3& q = b.points[static_cast<std::size_t>(t[1])];
      const Vec3& r = b.points[static_cast<std::size_t>(t[2])];
      vol += (su.reversed ? -1.0 : 1.0) * p.dot(q.cross(r)) / 6.0;
    }
  return vol;
}

/// Total triangle area of every surface.
inline double total_area(const BRep& b) {
  double a = 0.0;
  for (const Surface& s : b.surfaces)
    for (const Triangle& t : s.triangles) {
      const Vec3& p = b.points[static_cast<std::size_t>(t[0])];
      a += 0.5 * (b.points[static_cast<std::size_t>(t[1])] - p).cross(b.points[static_cast<std::size_t>(t[2])] - p).norm();
    }
  return a;
}

/// Number of curve ends at vertex v, from the curves' start/end (a closed curve counts twice).
inline int curve_ends_at(const BRep& b, VertexId v) {
  int n = 0;
  for (const Curve& c : b.curves) n += (c.start == v) + (c.end == v);
  return n;
}

}  // namespace hexembed::test
