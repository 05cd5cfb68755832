#include "hexembed/embed/vertex_star_geometry.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace hexembed {

namespace {

/// A fan triangle (p, a, b) at the vertex point p, oriented out of the star's volume.
struct FanTri {
  Index a, b;
};

/// Angle at p of the triangle (p, a, b), radians in [0, pi].
double corner_angle(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 u = a - p, w = b - p;
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

/// The neighbour point of vertex v along curve end (c, at_start).
Index neighbour_point(const Curve& cu, bool at_start) {
  return at_start ? cu.points[1] : cu.points[cu.points.size() - 2];
}

/// The triangles of surface s at pool point p, as (a, b) with (p, a, b) oriented out of `vol`,
/// sorted by a (for lookup).
std::vector<FanTri> surface_fan(const BRep& brep, SurfaceId s, Index p, VolumeId vol) {
  const Surface& su = brep.surfaces[static_cast<std::size_t>(s)];
  const bool flip = su.inner != vol;  // the volume is the surface's outer side
  std::vector<FanTri> fan;
  for (const Triangle& t : su.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[static_cast<std::size_t>(k)] != p) continue;
      const Index a = t[static_cast<std::size_t>((k + 1) % 3)], b = t[static_cast<std::size_t>((k + 2) % 3)];
      if (a == p || b == p) continue;  // degenerate
      fan.push_back(flip ? FanTri{b, a} : FanTri{a, b});
    }
  }
  std::stable_sort(fan.begin(), fan.end(), [](const FanTri& x, const FanTri& y) { return x.a < y.a; });
  return fan;
}

}  // namespace

CurveEndGeometry curve_end_geometry(const BRep& brep, CurveId c, bool at_start, double distance) {
  if (c < 0 || c >= brep.num_curves()) throw InvalidInput(fmt::format("curve end geometry: no curve {}", c));
  const Curve& cu = brep.curves[static_cast<std::size_t>(c)];
  if (cu.points.size() < 2) throw InvalidInput(fmt::format("curve end geometry: curve {} has fewer than 2 points", c));
  // The polyline walked from the vertex end.
  std::vector<Index> pts = cu.points;
  if (!at_start) std::reverse(pts.begin(), pts.end());
  auto at = [&](std::size_t i) -> const Vec3& { return brep.points[static_cast<std::size_t>(pts[i])]; };

  CurveEndGeometry out;
  out.curve = c;
  out.at_start = at_start;
  // Step 1: V_G from the first non-degenerate facet segment.
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const Vec3 d = at(i) - at(0);
    if (d.norm() > 0.0) {
      out.direction = d.normalized();
      break;
    }
  }
  if (out.direction.isZero(0.0)) throw InvalidInput(fmt::format("curve end geometry: curve {} has zero length", c));
  // Step 2: P_G at arc length `distance`, clamped at the far end.
  const double target = std::max(distance, 0.0);
  double walked = 0.0;
  out.point = at(0);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double len = (at(i) - at(i - 1)).norm();
    if (walked + len >= target) {
      const double t = len > 0.0 ? (target - walked) / len : 0.0;
      out.point = at(i - 1) + t * (at(i) - at(i - 1));
      out.arc_length = target;
      return out;
    }
    walked += len;
    out.point = at(i);
  }
  out.arc_length = walked;
  return out;
}

StarGeometry star_geometry(const BRep& brep, VertexId v, const VertexStar& star, double distance) {
  if (v < 0 || v >= brep.num_vertices()) throw InvalidInput(fmt::format("star geometry: no vertex {}", v));
  const Index p = brep.vertices[static_cast<std::size_t>(v)].point;
  const Vec3& pp = brep.points[static_cast<std::size_t>(p)];
  const std::size_t n = star.curves.size();
  if (star.curve_at_start.size() != n || (n > 0 && star.surfaces.size() != n) || (n == 0 && star.surfaces.size() != 1)) {
    throw InvalidInput(fmt::format("star geometry: vertex {} has a star with inconsistent sizes", v));
  }
  StarGeometry out;
  out.volume = star.volume;

  // Step 1: the curve ends.
  for (std::size_t i = 0; i < n; ++i) {
    out.ends.push_back(curve_end_geometry(brep, star.curves[i], star.curve_at_start[i], distance));
  }

  // Step 2: each sector, walked inside its surface's fan from curve i's neighbour to curve i+1's.
  const std::size_t sectors = std::max<std::size_t>(n, 1);
  for (std::size_t i = 0; i < sectors; ++i) {
    const SurfaceId s = star.surfaces[i];
    if (s < 0 || s >= brep.num_surfaces()) throw InvalidInput(fmt::format("star geometry: vertex {}: no surface {}", v, s));
    const std::vector<FanTri> fan = surface_fan(brep, s, p, star.volume);
    if (fan.empty()) {
      throw TopologyError(fmt::format("star geometry: vertex {}: surface {} has no triangle at the vertex", v, s));
    }
    const Index q0 = n > 0 ? neighbour_point(brep.curves[static_cast<std::size_t>(star.curves[i])], star.curve_at_start[i])
                           : fan.front().a;
    const Index q1 = n > 0 ? neighbour_point(brep.curves[static_cast<std::size_t>(star.curves[(i + 1) % n])],
                                             star.curve_at_start[(i + 1) % n])
                           : fan.front().a;
    // The walk: triangles (p, a, b) in order, a of the first = q0, b of the last = q1.
    std::vector<FanTri> walk;
    for (Index cur = q0; walk.empty() || cur != q1;) {
      auto it = std::lower_bound(fan.begin(), fan.end(), cur, [](const FanTri& t, Index a) { return t.a < a; });
      if (it == fan.end() || it->a != cur || walk.size() >= fan.size()) {
        throw TopologyError(fmt::format(
            "star geometry: vertex {} at ({}, {}, {}): the triangles of surface {} do not form a fan between its curves", v,
            pp.x(), pp.y(), pp.z(), s));
      }
      walk.push_back(*it);
      cur = it->b;
    }
    SurfaceSectorGeometry g;
    g.surface = s;
    g.triangles = static_cast<Index>(walk.size());
    std::vector<double> angles;
    Vec3 normal = Vec3::Zero();
    for (const FanTri& t : walk) {
      const Vec3& a = brep.points[static_cast<std::size_t>(t.a)];
      const Vec3& b = brep.points[static_cast<std::size_t>(t.b)];
      const double ang = corner_angle(pp, a, b);
      angles.push_back(ang);
      g.theta += ang;
      const Vec3 nrm = (a - pp).cross(b - pp);
      if (nrm.norm() > 0.0) normal += ang * nrm.normalized();
    }
    g.normal = normal.norm() > 0.0 ? Vec3(normal.normalized()) : Vec3::Zero();
    // T_G: the direction at theta/2, interpolated (rotated) within the triangle holding it.
    const double half = 0.5 * g.theta;
    double acc = 0.0;
    for (std::size_t t = 0; t < walk.size(); ++t) {
      if (acc + angles[t] >= half || t + 1 == walk.size()) {
        const Vec3 u = (brep.points[static_cast<std::size_t>(walk[t].a)] - pp).normalized();
        Vec3 w = brep.points[static_cast<std::size_t>(walk[t].b)] - pp;
        w -= u * u.dot(w);
        const double phi = std::clamp(half - acc, 0.0, angles[t]);
        g.bisector = w.norm() > 0.0 ? Vec3(std::cos(phi) * u + std::sin(phi) * w.normalized()) : u;
        break;
      }
      acc += angles[t];
    }
    out.sectors.push_back(g);
  }
  return out;
}

std::vector<StarGeometry> vertex_star_geometry(const BRep& brep, VertexId v, double distance) {
  if (v < 0 || v >= brep.num_vertices()) throw InvalidInput(fmt::format("star geometry: no vertex {}", v));
  std::vector<StarGeometry> out;
  for (const VertexStar& s : brep.vertices[static_cast<std::size_t>(v)].stars) out.push_back(star_geometry(brep, v, s, distance));
  return out;
}

}  // namespace hexembed
