// Facet measurements shared by measure.cpp and size_field.cpp.

#include "hexembed/brep/probes.hpp"

#include "hexembed/brep/query.hpp"

#include <algorithm>
#include <cmath>

namespace hexembed {

namespace {

/// Per surface, the sorted surfaces sharing a curve with it (its curve neighbourhood).
std::vector<std::vector<SurfaceId>> surface_neighbours(const BRep& brep) {
  std::vector<std::vector<SurfaceId>> nb(brep.surfaces.size());
  for (const Curve& c : brep.curves) {
    for (SurfaceId s : c.surfaces) {
      for (SurfaceId t : c.surfaces) {
        if (s != t) nb[s].push_back(t);
      }
    }
  }
  for (auto& v : nb) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  return nb;
}

}  // namespace

Vec3 curve_midpoint(const BRep& brep, CurveId c, double length) {
  const auto& p = brep.curves[c].points;
  double run = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    const Vec3 &a = brep.points[p[i]], &b = brep.points[p[i + 1]];
    const double seg = (b - a).norm();
    if (run + seg >= 0.5 * length && seg > 0.0) return a + (0.5 * length - run) / seg * (b - a);
    run += seg;
  }
  return brep.points[p.front()];
}

SurfaceAdjacency surface_adjacency(const BRep& brep, SurfaceId s) {
  const auto& tris = brep.surfaces[static_cast<std::size_t>(s)].triangles;
  SurfaceAdjacency adj;
  adj.across.assign(tris.size(), {kNone, kNone, kNone});
  // Every (edge, 3 * triangle + side), sorted by edge: the uses of one edge are consecutive.
  std::vector<std::pair<std::uint64_t, Index>> uses;
  uses.reserve(3 * tris.size());
  for (std::size_t k = 0; k < tris.size(); ++k)
    for (int j = 0; j < 3; ++j)
      uses.emplace_back(edge_key(tris[k][j], tris[k][(j + 1) % 3]), static_cast<Index>(3 * k) + j);
  std::sort(uses.begin(), uses.end());
  for (std::size_t i = 0; i < uses.size();) {
    std::size_t e = i;
    while (e < uses.size() && uses[e].first == uses[i].first) ++e;
    auto at = [&](std::size_t u) -> Index& { return adj.across[uses[u].second / 3][uses[u].second % 3]; };
    if (e - i == 1) {
      adj.rim.push_back(uses[i]);
      const Vec3& a = brep.points[static_cast<std::size_t>(edge_key_lo(uses[i].first))];
      const Vec3& b = brep.points[static_cast<std::size_t>(edge_key_hi(uses[i].first))];
      adj.perimeter += (a - b).norm();
    } else if (e - i == 2) {
      at(i) = uses[i + 1].second;
      at(i + 1) = uses[i].second;
    } else {
      for (std::size_t u = i; u < e; ++u) at(u) = kManyAcross;
    }
    i = e;
  }
  return adj;
}

double rectangle_width(double area, double perimeter) {
  const double half = 0.5 * perimeter;
  const double disc = half * half - 4.0 * area;
  return disc > 0 ? 0.5 * (half - std::sqrt(disc)) : 0.25 * perimeter;
}

FeatureRays::FeatureRays(const BRep& brep, const BRepQuery& query, double diagonal)
    : brep_(brep), query_(query), t_min_(1e-9 * diagonal), neighbours_(surface_neighbours(brep)) {
  offset_.assign(brep.surfaces.size() + 1, 0);
  for (std::size_t s = 0; s < brep.surfaces.size(); ++s)
    offset_[s + 1] = offset_[s] + brep.surfaces[s].triangles.size();
}

void FeatureRays::shoot(std::size_t ci, const std::function<void(const FeatureRay&)>& visit) const {
  const std::size_t end = std::min(offset_.back(), (ci + 1) * kChunk);
  std::size_t si =
      static_cast<std::size_t>(std::upper_bound(offset_.begin(), offset_.end(), ci * kChunk) - offset_.begin()) - 1;
  for (std::size_t g = ci * kChunk; g < end; ++g) {
    while (g >= offset_[si + 1]) ++si;
    const auto s = static_cast<SurfaceId>(si);
    const Surface& surf = brep_.surfaces[si];
    const Triangle& tri = surf.triangles[g - offset_[si]];
    const Vec3 &a = brep_.points[tri[0]], &b = brep_.points[tri[1]], &c = brep_.points[tri[2]];
    Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    if (!(len > 0.0)) continue;
    n /= len;
    const Vec3 centroid = (a + b + c) / 3.0;
    for (int side = 0; side < 2; ++side) {
      // side 0: -n enters `inner`; side 1: +n enters `outer` (or the outside: a gap).
      const double sign = side == 0 ? -1.0 : 1.0;
      if (side == 0 && surf.inner == kNone) continue;
      RayHit hit;
      if (!query_.first_hit(centroid, sign * n, t_min_, hit)) continue;
      const auto& neighbours = neighbours_[si];
      if (hit.surface != s && std::binary_search(neighbours.begin(), neighbours.end(), hit.surface)) continue;
      FeatureRay r;
      r.triangle = static_cast<Index>(g - offset_[si]);
      r.from = s;
      r.hit = hit.surface;
      r.origin = centroid;
      r.normal = n;
      r.sign = sign;
      r.length = hit.t;  // n is unit
      r.gap = side == 1 && surf.outer == kNone;
      visit(r);
    }
  }
}

}  // namespace hexembed
