// Half-turn entities on facets: curve turning, facet normals and the smooth rim direction.

#include "hexembed/brep/half_turn.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hexembed {

bool curve_is_straight(const BRep& brep, const Curve& curve) {
  const Vec3 a = brep.points[static_cast<std::size_t>(curve.points.front())];
  const Vec3 b = brep.points[static_cast<std::size_t>(curve.points.back())];
  const double len = (b - a).norm();
  if (!(len > 0)) return false;
  const Vec3 u = (b - a) / len;
  for (Index p : curve.points) {
    const Vec3 d = brep.points[static_cast<std::size_t>(p)] - a;
    if ((d - d.dot(u) * u).norm() > 1e-6 * len) return false;
  }
  return true;
}

double curve_turning(const BRep& brep, const Curve& curve) {
  double turn = 0.0;
  std::size_t segs = 0;
  Vec3 prev = Vec3::Zero();
  for (std::size_t i = 1; i < curve.points.size(); ++i) {
    Vec3 d = brep.points[static_cast<std::size_t>(curve.points[i])] -
             brep.points[static_cast<std::size_t>(curve.points[i - 1])];
    if (!(d.norm() > 0)) continue;
    d.normalize();
    if (segs++ > 0) turn += std::acos(std::clamp(prev.dot(d), -1.0, 1.0));
    prev = d;
  }
  return segs > 1 ? turn * static_cast<double>(segs) / static_cast<double>(segs - 1) : 0.0;
}

double widest_normal_cosine(const std::vector<Vec3>& normals) {
  // Two farthest-point passes: from the first normal to the one facing most away from it, and
  // from that one to the one facing most away from it (exact for a cylindrical patch).
  auto farthest_from = [&](const Vec3& n) {
    std::size_t best = 0;
    double lowest = 2.0;
    for (std::size_t k = 0; k < normals.size(); ++k)
      if (!normals[k].isZero() && normals[k].dot(n) < lowest) lowest = normals[k].dot(n), best = k;
    return best;
  };
  const auto first = std::find_if(normals.begin(), normals.end(), [](const Vec3& n) { return !n.isZero(); });
  if (first == normals.end()) return 1.0;
  const std::size_t wa = farthest_from(*first), wb = farthest_from(normals[wa]);
  return normals[wa].dot(normals[wb]);
}

SurfaceFacets surface_facets(const BRep& brep, SurfaceId s) {
  const auto& tris = brep.surfaces[static_cast<std::size_t>(s)].triangles;
  auto pt = [&](Index p) -> const Vec3& { return brep.points[static_cast<std::size_t>(p)]; };
  SurfaceFacets f;
  f.normals.assign(tris.size(), Vec3::Zero());
  f.centroids.resize(tris.size());
  for (std::size_t k = 0; k < tris.size(); ++k) {
    const Vec3 &a = pt(tris[k][0]), &b = pt(tris[k][1]), &c = pt(tris[k][2]);
    const Vec3 n = (b - a).cross(c - a);
    if (n.norm() > 0) f.normals[k] = n.normalized();
    f.centroids[k] = (a + b + c) / 3.0;
  }
  // A surface whose normals span less than a quarter turn cannot face itself by half a turn: the
  // rest (neighbours, facet turn) is left empty.
  const double widest = widest_normal_cosine(f.normals);
  if (widest > 0.0) return f;
  for (std::size_t k = 0; k < tris.size(); ++k)
    for (Index p : tris[k]) f.at_point[p].push_back(k);
  // The facets' turn: the median over non-coplanar neighbours (robust to slivers' normals;
  // coplanar pairs such as a quad's two halves do not count).
  std::vector<double> turns;
  for (std::size_t k = 0; k < tris.size(); ++k)
    for (Index p : tris[k])
      for (std::size_t j : f.at_point[p])
        if (j > k && !f.normals[j].isZero() && !f.normals[k].isZero()) {
          const double t = std::acos(std::clamp(f.normals[j].dot(f.normals[k]), -1.0, 1.0));
          if (t > 1e-3) turns.push_back(t);
        }
  if (!turns.empty()) {
    std::nth_element(turns.begin(), turns.begin() + static_cast<std::ptrdiff_t>(turns.size() / 2), turns.end());
    f.facet_turn = turns[turns.size() / 2];
  }
  f.opposite = std::cos(std::max(0.0, kHalfTurn - f.facet_turn));
  f.half_turn = widest <= f.opposite;
  return f;
}

Vec3 rim_outward(const BRep& brep, const Surface& surface, const SurfaceFacets& facets, std::size_t k, Index pa,
                 Index pb) {
  auto pt = [&](Index p) -> const Vec3& { return brep.points[static_cast<std::size_t>(p)]; };
  const Triangle& t = surface.triangles[k];
  const Vec3& n = facets.normals[k];
  const Vec3 axis = (pt(pb) - pt(pa)).normalized();
  // The nearest facet at the triangle that is not coplanar with it: the turn from it to this one,
  // continued by half to the rim.
  double best_turn = std::numeric_limits<double>::infinity();
  Vec3 inner = n;
  for (Index p : t) {
    auto it = facets.at_point.find(p);
    if (it == facets.at_point.end()) continue;
    for (std::size_t j : it->second) {
      if (facets.normals[j].isZero()) continue;
      const double a = std::acos(std::clamp(facets.normals[j].dot(n), -1.0, 1.0));
      if (a > 1e-3 && a < best_turn) best_turn = a, inner = facets.normals[j];
    }
  }
  Vec3 n_rim = n;
  if (std::isfinite(best_turn)) {
    const double phi = (axis.dot(inner.cross(n)) >= 0 ? 0.5 : -0.5) * best_turn;
    n_rim = (n * std::cos(phi) + axis.cross(n) * std::sin(phi)).normalized();
  }
  Vec3 outward = axis.cross(n_rim);
  if (outward.dot(pt(pa) - facets.centroids[k]) < 0) outward = -outward;
  return outward;
}

}  // namespace hexembed
