#include "hexembed/brep/query.hpp"

#include "hexembed/core/errors.hpp"

#include <embree3/rtcore.h>
#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace hexembed {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Exact (double) geometry
// ---------------------------------------------------------------------------------------------

/// Closest point to p on triangle (a, b, c) (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double v = d1 / (d1 - d3);
    return a + v * ab;
  }
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double w = d2 / (d2 - d6);
    return a + w * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return b + w * (c - b);
  }
  const double denom = 1.0 / (va + vb + vc);
  const double v = vb * denom, w = vc * denom;
  return a + ab * v + ac * w;
}

/// Parameter in [0, 1] of the closest point to p on segment (a, b).
double closest_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  if (len2 <= 0.0) return 0.0;
  return std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
}

/// Watertight ray-triangle intersection in double (Woop, Benthin, Wald, JCGT 2013): edges shared
/// by two triangles are evaluated identically, so a ray through an edge hits at least one of them.
/// Returns t (the ray parameter) or NaN when the ray misses or lies in the triangle's plane.
struct RayPrep {
  Vec3 org, dir;
  int kx = 0, ky = 1, kz = 2;
  double sx = 0.0, sy = 0.0, sz = 0.0;
  RayPrep(const Vec3& o, const Vec3& d) : org(o), dir(d) {
    Vec3 ad = d.cwiseAbs();
    kz = ad.x() > ad.y() ? (ad.x() > ad.z() ? 0 : 2) : (ad.y() > ad.z() ? 1 : 2);
    kx = (kz + 1) % 3;
    ky = (kx + 1) % 3;
    if (d[kz] < 0.0) std::swap(kx, ky);
    sx = d[kx] / d[kz];
    sy = d[ky] / d[kz];
    sz = 1.0 / d[kz];
  }
  [[nodiscard]] double intersect(const Vec3& a, const Vec3& b, const Vec3& c) const {
    const Vec3 ra = a - org, rb = b - org, rc = c - org;
    const double ax = ra[kx] - sx * ra[kz], ay = ra[ky] - sy * ra[kz];
    const double bx = rb[kx] - sx * rb[kz], by = rb[ky] - sy * rb[kz];
    const double cx = rc[kx] - sx * rc[kz], cy = rc[ky] - sy * rc[kz];
    const double u = cx * by - cy * bx;
    const double v = ax * cy - ay * cx;
    const double w = bx * ay - by * ax;
    if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return std::nan("");
    const double det = u + v + w;
    if (det == 0.0) return std::nan("");
    const double t = u * (sz * ra[kz]) + v * (sz * rb[kz]) + w * (sz * rc[kz]);
    return t / det;
  }
};

/// float lower/upper bound of a double, rounded outward.
float round_down(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) > x) f = std::nextafter(f, -std::numeric_limits<float>::infinity());
  return f;
}
float round_up(double x) {
  float f = static_cast<float>(x);
  if (static_cast<double>(f) < x) f = std::nextafter(f, std::numeric_limits<float>::infinity());
  return f;
}

/// The five fixed walk directions of `locate` (see query.hpp): near the octant diagonals, perturbed
/// by irrational offsets.
const std::array<Vec3, 5>& walk_directions() {
  static const std::array<Vec3, 5> dirs = [] {
    std::array<Vec3, 5> d{
        Vec3(1.0 + std::sqrt(2.0) / 7.0, 1.0 + std::sqrt(3.0) / 11.0, 1.0 + std::sqrt(5.0) / 13.0),
        Vec3(1.0 + std::sqrt(7.0) / 17.0, -(1.0 + std::sqrt(11.0) / 19.0), -(1.0 + std::sqrt(13.0) / 23.0)),
        Vec3(-(1.0 + std::sqrt(17.0) / 29.0), 1.0 + std::sqrt(19.0) / 31.0, -(1.0 + std::sqrt(23.0) / 37.0)),
        Vec3(-(1.0 + std::sqrt(29.0) / 41.0), -(1.0 + std::sqrt(31.0) / 43.0), 1.0 + std::sqrt(37.0) / 47.0),
        Vec3(1.0 + std::sqrt(41.0) / 53.0, -(1.0 + std::sqrt(43.0) / 59.0), 1.0 + std::sqrt(47.0) / 61.0)};
    for (Vec3& v : d) v.normalize();
    return d;
  }();
  return dirs;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Impl: Embree device and scenes, and the callbacks
// ---------------------------------------------------------------------------------------------

struct BRepQuery::Impl {
  /// User data of one Embree user geometry: one surface or curve (`id`), or all of them (kNone:
  /// primitive ids index `tri_table` / `seg_table`).
  struct GeomData {
    const Impl* impl = nullptr;
    Index id = kNone;
  };
  using Item = std::pair<Index, Index>;  ///< (surface, triangle) or (curve, segment)
  /// Surfaces and curves with at most this many primitives get no scene of their own: their
  /// closest-point queries test every primitive (cheaper than a BVH walk, and Embree scenes cost
  /// kilobytes each).
  static constexpr std::size_t kBruteForce = 48;

  /// Intersection context: Embree's context first, so the callbacks can cast back.
  struct RayContext {
    RTCIntersectContext ctx;
    const Impl* impl = nullptr;
    const RayPrep* ray = nullptr;
    double t_min = 0.0, t_max = kInf;
    bool nearest_only = false;  ///< first_hit: keep the nearest, shrink the ray
    double t_offset = 0.0;      ///< float ray parameter = t - t_offset (the float ray starts there)
    std::vector<RayHit>* hits = nullptr;
    RayHit best;
    bool found = false;
  };

  struct SurfaceQueryData {
    const Impl* impl = nullptr;
    Vec3 p;
    SurfaceId fixed = kNone;  ///< the surface of a per-surface scene (no instance on the stack)
    SurfacePoint best;
  };
  struct CurveQueryData {
    const Impl* impl = nullptr;
    Vec3 p;
    CurveId fixed = kNone;
    const std::vector<CurveId>* skip = nullptr;  ///< sorted curves not to take (closest_on_other_curve)
    CurvePoint best;
  };

  const BRep& brep;
  RTCDevice device = nullptr;
  std::vector<RTCScene> surface_scenes, curve_scenes;
  RTCScene all_surfaces = nullptr, all_curves = nullptr;
  std::vector<GeomData> surface_data, curve_data;
  GeomData all_surface_data, all_curve_data;
  std::vector<Item> tri_table, seg_table;  ///< global primitive id -> (entity, local id)
  std::vector<std::vector<double>> arc;    ///< per curve, cumulative length at each point
  Box3 box;
  double diag = 0.0;
  Vec3 shift = Vec3::Zero();  ///< Embree (float) space = model space - shift (the box centre)
  double scale = 0.0;         ///< the bounding-box diagonal (1 for an empty or point-like model)
  double pad = 0.0;           ///< outward padding of every float box, model units

  explicit Impl(const BRep& b) : brep(b) {}
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  ~Impl() {
    if (all_surfaces) rtcReleaseScene(all_surfaces);
    if (all_curves) rtcReleaseScene(all_curves);
    for (RTCScene s : surface_scenes) {
      if (s) rtcReleaseScene(s);
    }
    for (RTCScene s : curve_scenes) {
      if (s) rtcReleaseScene(s);
    }
    if (device) rtcReleaseDevice(device);
  }

  [[nodiscard]] const Vec3& pt(Index i) const { return brep.points[i]; }

  /// (surface, triangle) of primitive `prim` of the scene of surface `s` (kNone: the global scene).
  [[nodiscard]] Item triangle_of(Index s, unsigned prim) const {
    return s == kNone ? tri_table[prim] : Item(s, static_cast<Index>(prim));
  }
  /// (curve, segment) of primitive `prim` of the scene of curve `c` (kNone: the global scene).
  [[nodiscard]] Item segment_of(Index c, unsigned prim) const {
    return c == kNone ? seg_table[prim] : Item(c, static_cast<Index>(prim));
  }

  void set_bounds(RTCBounds* o, const Vec3& lo, const Vec3& hi) const {
    o->lower_x = round_down(lo.x() - shift.x() - pad);
    o->lower_y = round_down(lo.y() - shift.y() - pad);
    o->lower_z = round_down(lo.z() - shift.z() - pad);
    o->upper_x = round_up(hi.x() - shift.x() + pad);
    o->upper_y = round_up(hi.y() - shift.y() + pad);
    o->upper_z = round_up(hi.z() - shift.z() + pad);
  }

  // ---- callbacks: surfaces -------------------------------------------------------------------

  static void triangle_bounds(const RTCBoundsFunctionArguments* args) {
    const auto* g = static_cast<const GeomData*>(args->geometryUserPtr);
    const auto [s, i] = g->impl->triangle_of(g->id, args->primID);
    const Triangle& t = g->impl->brep.surfaces[s].triangles[i];
    const Vec3 &a = g->impl->pt(t[0]), &b = g->impl->pt(t[1]), &c = g->impl->pt(t[2]);
    g->impl->set_bounds(args->bounds_o, a.cwiseMin(b).cwiseMin(c), a.cwiseMax(b).cwiseMax(c));
  }

  static void triangle_intersect(const RTCIntersectFunctionNArguments* args) {
    if (!args->valid[0]) return;
    const auto* g = static_cast<const GeomData*>(args->geometryUserPtr);
    auto* rc = reinterpret_cast<RayContext*>(args->context);
    const Impl& im = *g->impl;
    const auto [s, i] = im.triangle_of(g->id, args->primID);
    const Triangle& tri = im.brep.surfaces[s].triangles[i];
    const Vec3 &a = im.pt(tri[0]), &b = im.pt(tri[1]), &c = im.pt(tri[2]);
    const double t = rc->ray->intersect(a, b, c);
    if (!(t > rc->t_min && t < rc->t_max)) return;  // also rejects NaN
    RayHit h;
    h.t = t;
    h.surface = s;
    h.triangle = i;
    const Vec3 n = (b - a).cross(c - a);
    h.along_normal = n.dot(rc->ray->dir) > 0.0;
    if (!rc->nearest_only) {
      rc->hits->push_back(h);
      return;  // never accept: the traversal goes on and reports every crossing
    }
    const bool better =
        !rc->found || t < rc->best.t ||
        (t == rc->best.t && std::pair(h.surface, h.triangle) < std::pair(rc->best.surface, rc->best.triangle));
    if (!better) return;
    rc->best = h;
    rc->found = true;
    // Shrink the float ray (conservatively: a little beyond the exact hit) so the BVH walk stops.
    RTCRayN* ray = RTCRayHitN_RayN(args->rayhit, args->N);
    const float tf = round_up((t - rc->t_offset) * (1.0 + 1e-6) + im.pad * 4.0 / rc->ray->dir.norm());
    RTCRayN_tfar(ray, args->N, 0) = std::min(RTCRayN_tfar(ray, args->N, 0), tf);
  }

  static void no_occlusion(const RTCOccludedFunctionNArguments*) {}

  /// Offers triangle `tri_id` of surface `s` to a closest-point query; true if it became the best.
  bool consider_triangle(SurfaceQueryData& q, SurfaceId s, Index tri_id) const {
    const Triangle& tri = brep.surfaces[s].triangles[tri_id];
    const Vec3 &a = pt(tri[0]), &b = pt(tri[1]), &c = pt(tri[2]);
    const Vec3 x = closest_on_triangle(q.p, a, b, c);
    const double d = (x - q.p).norm();
    SurfacePoint& best = q.best;
    const bool better =
        d < best.distance || (d == best.distance && std::pair(s, tri_id) < std::pair(best.surface, best.triangle));
    if (!better) return false;
    best.point = x;
    best.distance = d;
    best.surface = s;
    best.triangle = tri_id;
    const Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    best.normal = len > 0.0 ? Vec3(n / len) : Vec3::Zero();
    return true;
  }

  static bool triangle_point_query(RTCPointQueryFunctionArguments* args) {
    auto* q = static_cast<SurfaceQueryData*>(args->userPtr);
    const Impl& im = *q->impl;
    const auto [s, tri_id] = im.triangle_of(q->fixed, args->primID);
    return im.consider_triangle(*q, s, tri_id) && im.shrink(args->query, q->best.distance);
  }

  /// Shrinks the float query radius to (a little more than) d. Returns true if it changed.
  bool shrink(RTCPointQuery* query, double d) const {
    const float r = round_up(d * (1.0 + 1e-6) + 2.0 * pad);
    if (r < query->radius) {
      query->radius = r;
      return true;
    }
    return false;
  }

  // ---- callbacks: curves ---------------------------------------------------------------------

  static void segment_bounds(const RTCBoundsFunctionArguments* args) {
    const auto* g = static_cast<const GeomData*>(args->geometryUserPtr);
    const auto [c, i] = g->impl->segment_of(g->id, args->primID);
    const auto& pts = g->impl->brep.curves[c].points;
    const Vec3 &a = g->impl->pt(pts[i]), &b = g->impl->pt(pts[i + 1]);
    g->impl->set_bounds(args->bounds_o, a.cwiseMin(b), a.cwiseMax(b));
  }

  static void no_intersect(const RTCIntersectFunctionNArguments*) {}

  /// Offers segment `seg` of curve `c` to a closest-point query; true if it became the best.
  bool consider_segment(CurveQueryData& q, CurveId c, Index seg) const {
    const auto& pts = brep.curves[c].points;
    const Vec3 &a = pt(pts[seg]), &b = pt(pts[seg + 1]);
    const double u = closest_on_segment(q.p, a, b);
    const Vec3 x = a + u * (b - a);
    const double d = (x - q.p).norm();
    CurvePoint& best = q.best;
    const bool better =
        d < best.distance || (d == best.distance && std::pair(c, seg) < std::pair(best.curve, best.segment));
    if (!better) return false;
    best.point = x;
    best.distance = d;
    best.curve = c;
    best.segment = seg;
    const Vec3 ab = b - a;
    const double len = ab.norm();
    best.tangent = len > 0.0 ? Vec3(ab / len) : Vec3::Zero();
    best.arc_length = arc[c][seg] + u * len;
    return true;
  }

  static bool segment_point_query(RTCPointQueryFunctionArguments* args) {
    auto* q = static_cast<CurveQueryData*>(args->userPtr);
    const Impl& im = *q->impl;
    const auto [c, seg] = im.segment_of(q->fixed, args->primID);
    if (q->skip && std::binary_search(q->skip->begin(), q->skip->end(), c)) return false;
    return im.consider_segment(*q, c, seg) && im.shrink(args->query, q->best.distance);
  }

  // ---- building --------------------------------------------------------------------------------

  void check_device() const {
    const RTCError e = rtcGetDeviceError(device);
    if (e != RTC_ERROR_NONE)
      throw std::runtime_error(fmt::format("Embree error {} while building the B-Rep BVHs", static_cast<int>(e)));
  }

  /// A scene with one user geometry of `count` primitives.
  RTCScene make_leaf_scene(GeomData* data, unsigned count, RTCBoundsFunction bounds,
                           RTCIntersectFunctionN isect) const {
    RTCScene scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, RTC_SCENE_FLAG_ROBUST);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_USER);
    rtcSetGeometryUserPrimitiveCount(g, count);
    rtcSetGeometryUserData(g, data);
    rtcSetGeometryBoundsFunction(g, bounds, nullptr);
    rtcSetGeometryIntersectFunction(g, isect);
    rtcSetGeometryOccludedFunction(g, no_occlusion);
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene, g);
    rtcReleaseGeometry(g);
    return scene;
  }

  void build() {
    device = rtcNewDevice(nullptr);
    if (!device) throw std::runtime_error("cannot create an Embree device");
    box = bounding_box(brep);
    diag = box.size().norm();
    scale = diag > 0.0 ? diag : 1.0;
    if (!box.empty()) shift = 0.5 * (box.lo + box.hi);
    // Float coordinates are relative to the box centre, so their rounding is ~6e-8 of the diagonal;
    // the padding (~60 such roundings) covers the float traversal of boxes, points and rays.
    pad = 4e-6 * scale;

    // Per-surface and per-curve scenes (committed in parallel), then the two instance scenes.
    const auto ns = static_cast<std::size_t>(brep.num_surfaces()), nc = static_cast<std::size_t>(brep.num_curves());
    surface_data.resize(ns);
    curve_data.resize(nc);
    surface_scenes.resize(ns, nullptr);
    curve_scenes.resize(nc, nullptr);
    for (std::size_t s = 0; s < ns; ++s) {
      surface_data[s] = {this, static_cast<Index>(s)};
      const std::size_t n = brep.surfaces[s].triangles.size();
      if (n > kBruteForce) {
        surface_scenes[s] =
            make_leaf_scene(&surface_data[s], static_cast<unsigned>(n), triangle_bounds, triangle_intersect);
      }
    }
    arc.resize(nc);
    for (std::size_t c = 0; c < nc; ++c) {
      const auto& pts = brep.curves[c].points;
      curve_data[c] = {this, static_cast<Index>(c)};
      if (pts.size() > kBruteForce + 1) {
        curve_scenes[c] =
            make_leaf_scene(&curve_data[c], static_cast<unsigned>(pts.size() - 1), segment_bounds, no_intersect);
      }
      arc[c].assign(pts.size(), 0.0);
      for (std::size_t i = 1; i < pts.size(); ++i) arc[c][i] = arc[c][i - 1] + (pt(pts[i]) - pt(pts[i - 1])).norm();
    }
    // The global scenes: every triangle (segment) in one geometry, so rays and "any" queries walk
    // one BVH however many surfaces there are.
    for (std::size_t s = 0; s < ns; ++s) {
      for (std::size_t t = 0; t < brep.surfaces[s].triangles.size(); ++t) {
        tri_table.emplace_back(static_cast<Index>(s), static_cast<Index>(t));
      }
    }
    for (std::size_t c = 0; c < nc; ++c) {
      for (std::size_t i = 0; i + 1 < brep.curves[c].points.size(); ++i) {
        seg_table.emplace_back(static_cast<Index>(c), static_cast<Index>(i));
      }
    }
    all_surface_data = {this, kNone};
    all_curve_data = {this, kNone};
    all_surfaces = make_leaf_scene(&all_surface_data, static_cast<unsigned>(tri_table.size()), triangle_bounds,
                                   triangle_intersect);
    all_curves =
        make_leaf_scene(&all_curve_data, static_cast<unsigned>(seg_table.size()), segment_bounds, no_intersect);
    std::vector<RTCScene> all{all_surfaces, all_curves};
    for (RTCScene sc : surface_scenes) {
      if (sc) all.push_back(sc);
    }
    for (RTCScene sc : curve_scenes) {
      if (sc) all.push_back(sc);
    }
    tbb::parallel_for(std::size_t{0}, all.size(), [&](std::size_t i) { rtcCommitScene(all[i]); });
    check_device();
  }

  // ---- queries ---------------------------------------------------------------------------------


  /// An unbounded Embree point query at p (in the BVH's shifted float frame) with `callback`, which
  /// does the exact double-precision work on `data`.
  void run_point_query(RTCScene scene, const Vec3& p, RTCPointQueryFunction callback, void* data) const {
    RTCPointQuery query;
    query.x = static_cast<float>(p.x() - shift.x());
    query.y = static_cast<float>(p.y() - shift.y());
    query.z = static_cast<float>(p.z() - shift.z());
    query.time = 0.0f;
    query.radius = std::numeric_limits<float>::infinity();
    RTCPointQueryContext ctx;
    rtcInitPointQueryContext(&ctx);
    rtcPointQuery(scene, &query, &ctx, callback, data);
  }
  SurfacePoint closest_surface(RTCScene scene, SurfaceId fixed, const Vec3& p) const {
    SurfaceQueryData q;
    q.impl = this;
    q.p = p;
    q.fixed = fixed;
    q.best.distance = kInf;
    if (!p.allFinite()) return q.best;
    if (scene == nullptr) {  // a small surface: every triangle, exactly
      const auto n = static_cast<Index>(brep.surfaces[fixed].triangles.size());
      for (Index i = 0; i < n; ++i) consider_triangle(q, fixed, i);
      return q.best;
    }
    run_point_query(scene, p, triangle_point_query, &q);
    return q.best;
  }

  CurvePoint closest_curve(RTCScene scene, CurveId fixed, const Vec3& p,
                           const std::vector<CurveId>* skip = nullptr) const {
    CurveQueryData q;
    q.impl = this;
    q.p = p;
    q.fixed = fixed;
    q.skip = skip;
    q.best.distance = kInf;
    if (!p.allFinite()) return q.best;
    if (scene == nullptr) {  // a small curve: every segment, exactly
      const auto n = static_cast<Index>(brep.curves[fixed].points.size()) - 1;
      for (Index i = 0; i < n; ++i) consider_segment(q, fixed, i);
      return q.best;
    }
    run_point_query(scene, p, segment_point_query, &q);
    return q.best;
  }

  /// Runs the BVH walk of the ray origin + t*dir over t in (t_min, t_max), in double in the
  /// callbacks; the float ray starts where the ray enters the padded model box.
  void trace(RayContext& rc, const Vec3& origin, const Vec3& dir) const {
    if (box.empty()) return;
    // Clip to the padded box in double.
    double t0 = rc.t_min, t1 = rc.t_max;
    const double margin = 16.0 * pad;
    for (int a = 0; a < 3; ++a) {
      const double lo = box.lo[a] - margin, hi = box.hi[a] + margin;
      if (dir[a] == 0.0) {
        if (origin[a] < lo || origin[a] > hi) return;
        continue;
      }
      double ta = (lo - origin[a]) / dir[a], tb = (hi - origin[a]) / dir[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1) return;
    const double dn = dir.norm();
    const double back = margin / dn;         // start the float ray a little before the entry point
    rc.t_offset = std::max(0.0, t0 - back);  // t0 >= t_min; hits below t_min are dropped in double
    const Vec3 o = origin + rc.t_offset * dir - shift;
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(o.x());
    rh.ray.org_y = static_cast<float>(o.y());
    rh.ray.org_z = static_cast<float>(o.z());
    rh.ray.dir_x = static_cast<float>(dir.x());
    rh.ray.dir_y = static_cast<float>(dir.y());
    rh.ray.dir_z = static_cast<float>(dir.z());
    rh.ray.tnear = 0.0f;
    rh.ray.tfar = std::isfinite(t1) ? round_up((t1 - rc.t_offset) * (1.0 + 1e-6) + 2.0 * back)
                                    : std::numeric_limits<float>::infinity();
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xffffffffu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.primID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(all_surfaces, &rc.ctx, &rh);
  }

  /// Tolerance on t under which two hits are one point: 1e-12 relative to the ray's extent.
  [[nodiscard]] double t_tolerance(const Vec3& origin, const Vec3& dir, double t) const {
    return 1e-12 * (std::abs(t) + ((origin - shift).cwiseAbs().maxCoeff() + scale) / dir.norm());
  }

  void all_hits(const Vec3& origin, const Vec3& dir, double t_max, std::vector<RayHit>& out) const {
    out.clear();
    if (!dir.allFinite() || !origin.allFinite() || dir.squaredNorm() == 0.0) return;
    std::vector<RayHit> raw;
    RayPrep prep(origin, dir);
    RayContext rc;
    rtcInitIntersectContext(&rc.ctx);
    rc.impl = this;
    rc.ray = &prep;
    rc.t_min = 0.0;
    rc.t_max = t_max;
    rc.hits = &raw;
    trace(rc, origin, dir);
    auto by_t = [](const RayHit& x, const RayHit& y) {
      if (x.t != y.t) return x.t < y.t;
      if (x.surface != y.surface) return x.surface < y.surface;
      return x.triangle < y.triangle;
    };
    std::sort(raw.begin(), raw.end(), by_t);
    // Merge groups of hits at one point: one per (surface, along_normal), the smallest triangle.
    std::vector<RayHit> group;
    for (std::size_t i = 0; i < raw.size();) {
      const double tol = t_tolerance(origin, dir, raw[i].t);
      std::size_t j = i;
      while (j < raw.size() && raw[j].t - raw[i].t <= tol) ++j;
      group.assign(raw.begin() + static_cast<std::ptrdiff_t>(i), raw.begin() + static_cast<std::ptrdiff_t>(j));
      std::sort(group.begin(), group.end(), [](const RayHit& x, const RayHit& y) {
        if (x.surface != y.surface) return x.surface < y.surface;
        if (x.along_normal != y.along_normal) return x.along_normal < y.along_normal;
        return x.triangle < y.triangle;
      });
      const std::size_t first = out.size();
      for (std::size_t k = 0; k < group.size(); ++k) {
        if (k > 0 && group[k].surface == group[k - 1].surface && group[k].along_normal == group[k - 1].along_normal) {
          continue;
        }
        out.push_back(group[k]);
      }
      std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end(), by_t);
      i = j;
    }
  }

  /// One walk of `locate`: the volume at `p` along direction d (unit); `reliable` as in query.hpp.
  /// Distance along unit direction d from p (inside the box) to where the ray leaves the box.
  [[nodiscard]] double exit_distance(const Vec3& p, const Vec3& d) const {
    double s = kInf;
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0.0) s = std::min(s, (box.hi[a] - p[a]) / d[a]);
      if (d[a] < 0.0) s = std::min(s, (box.lo[a] - p[a]) / d[a]);
    }
    return std::max(0.0, s);
  }

  VolumeId walk(const Vec3& p, const Vec3& line, bool& reliable, std::vector<RayHit>& hits) const {
    // Walk the line through p from the side where it leaves the box sooner (fewer crossings).
    const double back = exit_distance(p, -line), ahead = exit_distance(p, line);
    const Vec3 d = back <= ahead ? line : Vec3(-line);
    const double length = std::min(back, ahead) + 1e-2 * scale;
    const Vec3 origin = p - length * d;
    all_hits(origin, d, length, hits);
    reliable = true;
    VolumeId state = kNone;
    for (std::size_t i = 0; i < hits.size();) {
      const double tol = t_tolerance(origin, d, hits[i].t);
      std::size_t j = i;
      while (j < hits.size() && hits[j].t - hits[i].t <= tol) ++j;
      VolumeId after = kNone;
      bool any = false, agree = true, consistent = true;
      for (std::size_t k = i; k < j; ++k) {
        // A surface crossed both ways at one point is a graze: skip it.
        bool both = false;
        for (std::size_t m = i; m < j; ++m) {
          both = both || (m != k && hits[m].surface == hits[k].surface && hits[m].along_normal != hits[k].along_normal);
        }
        if (both) continue;
        const Surface& s = brep.surfaces[hits[k].surface];
        const VolumeId before = hits[k].along_normal ? s.inner : s.outer;
        const VolumeId a = hits[k].along_normal ? s.outer : s.inner;
        consistent = consistent && (j - i > 1 || before == state);
        if (any && a != after) agree = false;
        after = a;
        any = true;
      }
      if (any) {
        if (!agree || !consistent) reliable = false;
        state = after;
      }
      i = j;
    }
    return state;
  }

  VolumeId locate(const Vec3& p) const {
    if (box.empty() || !p.allFinite()) return kNone;
    for (int a = 0; a < 3; ++a) {
      if (p[a] < box.lo[a] - pad || p[a] > box.hi[a] + pad) return kNone;
    }
    std::vector<RayHit> hits;
    std::array<VolumeId, 5> result{};
    std::array<bool, 5> ok{};
    const auto& dirs = walk_directions();
    int n = 0;
    for (; n < 3; ++n) result[n] = walk(p, dirs[n], ok[n], hits);
    if (ok[0] && ok[1] && ok[2] && result[0] == result[1] && result[1] == result[2]) return result[0];
    for (; n < 5; ++n) result[n] = walk(p, dirs[n], ok[n], hits);
    const bool any_ok = std::find(ok.begin(), ok.end(), true) != ok.end();
    VolumeId winner = kNone;
    int best_votes = 0;
    for (int i = 0; i < 5; ++i) {
      if (any_ok && !ok[i]) continue;
      int votes = 0;
      for (int k = 0; k < 5; ++k) votes += ((!any_ok || ok[k]) && result[k] == result[i]) ? 1 : 0;
      if (votes > best_votes) {
        best_votes = votes;
        winner = result[i];
      }
    }
    return winner;
  }
};

// ---------------------------------------------------------------------------------------------
// BRepQuery
// ---------------------------------------------------------------------------------------------

BRepQuery::BRepQuery(const BRep& brep) : brep_(brep), impl_(std::make_unique<Impl>(brep)) { impl_->build(); }

BRepQuery::~BRepQuery() = default;

SurfacePoint BRepQuery::closest_on_surface(SurfaceId s, const Vec3& p) const {
  if (s < 0 || s >= brep_.num_surfaces()) throw InvalidInput(fmt::format("BRepQuery: surface id {} out of range", s));
  return impl_->closest_surface(impl_->surface_scenes[s], s, p);
}

SurfacePoint BRepQuery::closest_on_any_surface(const Vec3& p) const {
  return impl_->closest_surface(impl_->all_surfaces, kNone, p);
}

CurvePoint BRepQuery::closest_on_curve(CurveId c, const Vec3& p) const {
  if (c < 0 || c >= brep_.num_curves()) throw InvalidInput(fmt::format("BRepQuery: curve id {} out of range", c));
  return impl_->closest_curve(impl_->curve_scenes[c], c, p);
}

CurvePoint BRepQuery::closest_on_any_curve(const Vec3& p) const {
  return impl_->closest_curve(impl_->all_curves, kNone, p);
}

CurvePoint BRepQuery::closest_on_other_curve(const Vec3& p, const std::vector<CurveId>& skip) const {
  return impl_->closest_curve(impl_->all_curves, kNone, p, &skip);
}

void BRepQuery::ray_hits(const Vec3& origin, const Vec3& dir, std::vector<RayHit>& hits) const {
  impl_->all_hits(origin, dir, kInf, hits);
}

bool BRepQuery::first_hit(const Vec3& origin, const Vec3& dir, double t_min, RayHit& hit) const {
  if (!dir.allFinite() || !origin.allFinite() || dir.squaredNorm() == 0.0) return false;
  RayPrep prep(origin, dir);
  Impl::RayContext rc;
  rtcInitIntersectContext(&rc.ctx);
  rc.impl = impl_.get();
  rc.ray = &prep;
  rc.t_min = std::max(0.0, t_min);
  rc.t_max = kInf;
  rc.nearest_only = true;
  impl_->trace(rc, origin, dir);
  if (rc.found) hit = rc.best;
  return rc.found;
}

VolumeId BRepQuery::locate(const Vec3& p) const { return impl_->locate(p); }

VolumeId BRepQuery::volume_after(const RayHit& hit) const {
  const Surface& s = brep_.surfaces[hit.surface];
  return hit.along_normal ? s.outer : s.inner;
}

}  // namespace hexembed
