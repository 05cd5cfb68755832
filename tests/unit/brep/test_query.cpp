#include "hexembed/brep/query.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/primitives.hpp"
#include "hexembed/core/errors.hpp"

#include <gtest/gtest.h>
#include <tbb/parallel_for.h>
#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <numeric>
#include <random>

namespace hexembed {
namespace {

// ---- independent reference geometry -------------------------------------------------------------

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 d = b - a;
  const double u = std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0);
  return (a + u * d - p).norm();
}

/// Point-triangle distance by projection onto the plane and edge fallbacks.
double triangle_distance(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a).normalized();
  const Vec3 q = p - (p - a).dot(n) * n;
  const bool inside =
      (b - a).cross(q - a).dot(n) >= 0 && (c - b).cross(q - b).dot(n) >= 0 && (a - c).cross(q - c).dot(n) >= 0;
  if (inside) return std::abs((p - a).dot(n));
  return std::min({segment_distance(p, a, b), segment_distance(p, b, c), segment_distance(p, c, a)});
}

double brute_surface_distance(const BRep& b, SurfaceId only, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (SurfaceId s = 0; s < b.num_surfaces(); ++s) {
    if (only != kNone && s != only) continue;
    for (const Triangle& t : b.surfaces[s].triangles) {
      best = std::min(best, triangle_distance(p, b.points[t[0]], b.points[t[1]], b.points[t[2]]));
    }
  }
  return best;
}

double brute_curve_distance(const BRep& b, CurveId only, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (CurveId c = 0; c < b.num_curves(); ++c) {
    if (only != kNone && c != only) continue;
    const auto& pts = b.curves[c].points;
    for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
      best = std::min(best, segment_distance(p, b.points[pts[i]], b.points[pts[i + 1]]));
    }
  }
  return best;
}

/// An L-shaped lattice solid with uneven planes, rotated about a skew axis (non-axis triangles).
BRep rotated_l_shape() {
  BRep b = lattice_brep({std::vector<double>{0, 0.3, 1.7}, {0, 1}, {-0.5, 0.2, 0.9}}, {0, 0, 0, kNone}, 3);
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  for (Vec3& p : b.points) p = r * p + Vec3(5, -2, 1);
  finalize_brep(b, {.source = "rotated"});
  return b;
}

/// Appends `inner` to `outer`: a cavity (inner's normals point into the cavity's complement, so the
/// surfaces keep their triangles with inner = kNone, outer = 0) or an inclusion (volume 1).
BRep nested_boxes(bool inclusion) {
  BRep b = box_brep(Vec3(0, 0, 0), Vec3(3, 3, 3), 2);
  const BRep in = box_brep(Vec3(1, 1, 1), Vec3(2, 2, 2), 2);
  const auto po = static_cast<Index>(b.points.size());
  const Index vo = b.num_vertices(), so = b.num_surfaces();
  b.points.insert(b.points.end(), in.points.begin(), in.points.end());
  for (Vertex v : in.vertices) {
    v.point += po;
    b.vertices.push_back(v);
  }
  for (Curve c : in.curves) {
    for (Index& p : c.points) p += po;
    c.start += vo;
    c.end += vo;
    b.curves.push_back(c);
  }
  if (inclusion) b.volumes.emplace_back();
  for (SurfaceId s = 0; s < in.num_surfaces(); ++s) {
    Surface su = in.surfaces[s];
    for (Triangle& t : su.triangles) {
      for (Index& p : t) p += po;
    }
    su.inner = inclusion ? 1 : kNone;
    su.outer = 0;
    b.volumes[0].surfaces.push_back({so + s, true});
    if (inclusion) b.volumes[1].surfaces.push_back({so + s, false});
    b.surfaces.push_back(su);
  }
  for (Surface& s : b.surfaces) s.loops.clear();
  finalize_brep(b, {.source = "nested"});
  return b;
}

/// A faceted sphere (subdivided icosahedron, radius 1 at the vertices): one closed surface without
/// curves or vertices.
BRep icosphere(int levels) {
  BRep b;
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  b.points = {Vec3(-1, t, 0),  Vec3(1, t, 0),  Vec3(-1, -t, 0), Vec3(1, -t, 0), Vec3(0, -1, t),  Vec3(0, 1, t),
              Vec3(0, -1, -t), Vec3(0, 1, -t), Vec3(t, 0, -1),  Vec3(t, 0, 1),  Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  for (Vec3& p : b.points) p.normalize();
  std::vector<Triangle> tris = {{0, 11, 5},  {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                                {3, 8, 9},   {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<Index, Index>, Index> mid;
    auto midpoint = [&](Index a, Index c) {
      const auto key = std::minmax(a, c);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      b.points.push_back((b.points[a] + b.points[c]).normalized());
      return mid[key] = static_cast<Index>(b.points.size() - 1);
    };
    std::vector<Triangle> next;
    for (const Triangle& tr : tris) {
      const Index ab = midpoint(tr[0], tr[1]), bc = midpoint(tr[1], tr[2]), ca = midpoint(tr[2], tr[0]);
      next.push_back({tr[0], ab, ca});
      next.push_back({tr[1], bc, ab});
      next.push_back({tr[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    tris = std::move(next);
  }
  b.surfaces.resize(1);
  b.surfaces[0].triangles = tris;
  b.surfaces[0].inner = 0;
  b.volumes.resize(1);
  b.volumes[0].surfaces = {{0, false}};
  finalize_brep(b, {.source = "icosphere"});
  return b;
}

bool in_box(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return (p.array() > lo.array()).all() && (p.array() < hi.array()).all();
}

// ---- closest points -----------------------------------------------------------------------------

TEST(BRepQuery, ClosestPointsMatchBruteForce) {
  for (const BRep& b : {rotated_l_shape(), two_box_brep(2)}) {
    const BRepQuery q(b);
    const Box3 box = bounding_box(b);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.3, 1.3);
    for (int i = 0; i < 300; ++i) {
      const Vec3 p = box.lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(box.size());
      const SurfacePoint sp = q.closest_on_any_surface(p);
      EXPECT_NEAR(sp.distance, brute_surface_distance(b, kNone, p), 1e-12);
      EXPECT_NEAR((sp.point - p).norm(), sp.distance, 1e-12);
      ASSERT_NE(sp.surface, kNone);
      const Triangle& t = b.surfaces[sp.surface].triangles[sp.triangle];
      EXPECT_NEAR(triangle_distance(sp.point, b.points[t[0]], b.points[t[1]], b.points[t[2]]), 0.0, 1e-12);
      const Vec3 n = (b.points[t[1]] - b.points[t[0]]).cross(b.points[t[2]] - b.points[t[0]]).normalized();
      EXPECT_NEAR((sp.normal - n).norm(), 0.0, 1e-12);
      const SurfaceId s = i % b.num_surfaces();
      const SurfacePoint one = q.closest_on_surface(s, p);
      EXPECT_EQ(one.surface, s);
      EXPECT_NEAR(one.distance, brute_surface_distance(b, s, p), 1e-12);

      const CurvePoint cp = q.closest_on_any_curve(p);
      EXPECT_NEAR(cp.distance, brute_curve_distance(b, kNone, p), 1e-12);
      const CurveId c = i % b.num_curves();
      const CurvePoint cc = q.closest_on_curve(c, p);
      EXPECT_EQ(cc.curve, c);
      EXPECT_NEAR(cc.distance, brute_curve_distance(b, c, p), 1e-12);
      // Arc length and tangent agree with the segment.
      const auto& pts = b.curves[c].points;
      const Vec3 a = b.points[pts[cc.segment]], e = b.points[pts[cc.segment + 1]];
      double before = 0.0;
      for (Index k = 0; k < cc.segment; ++k) before += (b.points[pts[k + 1]] - b.points[pts[k]]).norm();
      EXPECT_NEAR(cc.arc_length, before + (cc.point - a).norm(), 1e-12);
      EXPECT_NEAR((cc.tangent - (e - a).normalized()).norm(), 0.0, 1e-12);
    }
  }
}

TEST(BRepQuery, ClosestOnOtherCurveSkipsTheGivenCurves) {
  // Against brute force over the curves not skipped: each vertex's own curves, and a random set.
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 2, 3), 50);  // curves of 50 segments: their own BVHs
  const BRepQuery q(b);
  auto brute = [&](const Vec3& p, const std::vector<CurveId>& skip) {
    double best = std::numeric_limits<double>::infinity();
    for (CurveId c = 0; c < b.num_curves(); ++c)
      if (!std::binary_search(skip.begin(), skip.end(), c)) best = std::min(best, brute_curve_distance(b, c, p));
    return best;
  };
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    const std::vector<CurveId>& own = b.vertices[v].curves;
    const CurvePoint cp = q.closest_on_other_curve(b.vertex_point(v), own);
    ASSERT_NE(cp.curve, kNone);
    EXPECT_FALSE(std::binary_search(own.begin(), own.end(), cp.curve));
    EXPECT_NEAR(cp.distance, brute(b.vertex_point(v), own), 1e-12);
    EXPECT_NEAR(cp.distance, 1.0, 1e-12);  // the nearest edge not at the corner: across the 1 x 2 face
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 4.0);
  for (int i = 0; i < 50; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    std::vector<CurveId> skip;
    for (CurveId c = 0; c < b.num_curves(); ++c)
      if ((c * 7 + i) % 3 != 0) skip.push_back(c);
    const CurvePoint cp = q.closest_on_other_curve(p, skip);
    EXPECT_NEAR(cp.distance, brute(p, skip), 1e-12);
    EXPECT_NEAR(q.closest_on_other_curve(p, {}).distance, q.closest_on_any_curve(p).distance, 0.0);
  }
  std::vector<CurveId> all(static_cast<std::size_t>(b.num_curves()));
  std::iota(all.begin(), all.end(), 0);
  const CurvePoint none = q.closest_on_other_curve(Vec3::Zero(), all);
  EXPECT_EQ(none.curve, kNone);
  EXPECT_TRUE(std::isinf(none.distance));
}

TEST(BRepQuery, LargeEntitiesMatchBruteForce) {
  // Faces of 5000 triangles and curves of 50 segments: large enough for their own BVHs.
  const Vec3 lo(0, 0, 0), hi(1, 2, 3);
  const BRep b = box_brep(lo, hi, 50);
  const BRepQuery q(b);
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> u(-1.0, 4.0);
  for (int i = 0; i < 100; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const SurfaceId s = i % 6;
    EXPECT_NEAR(q.closest_on_surface(s, p).distance, brute_surface_distance(b, s, p), 1e-12);
    const CurveId c = i % 12;
    const CurvePoint cp = q.closest_on_curve(c, p);
    EXPECT_NEAR(cp.distance, brute_curve_distance(b, c, p), 1e-12);
    EXPECT_NEAR(cp.arc_length, (cp.point - b.vertex_point(b.curves[c].start)).norm(), 1e-12);
    EXPECT_NEAR(q.closest_on_any_curve(p).distance, brute_curve_distance(b, kNone, p), 1e-12);
    const double inside = std::min((p - lo).minCoeff(), (hi - p).minCoeff());
    EXPECT_NEAR(q.closest_on_any_surface(p).distance,
                in_box(p, lo, hi) ? inside : (p - p.cwiseMax(lo).cwiseMin(hi)).norm(), 1e-12);
    EXPECT_EQ(q.locate(p), in_box(p, lo, hi) ? 0 : kNone);
  }
}

TEST(BRepQuery, BoxDistancesAnalytic) {
  const Vec3 lo(-1, -2, -3), hi(2, 1, 0.5);
  const BRep b = box_brep(lo, hi, 4);
  const BRepQuery q(b);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int i = 0; i < 200; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    double expected = 0.0;
    if (in_box(p, lo, hi)) {
      expected = std::min((p - lo).minCoeff(), (hi - p).minCoeff());
    } else {
      expected = (p - p.cwiseMax(lo).cwiseMin(hi)).norm();
    }
    EXPECT_NEAR(q.closest_on_any_surface(p).distance, expected, 1e-12);
  }
  EXPECT_THROW((void)q.closest_on_surface(6, Vec3::Zero()), InvalidInput);
  EXPECT_THROW((void)q.closest_on_curve(-1, Vec3::Zero()), InvalidInput);
}

// ---- rays ---------------------------------------------------------------------------------------

TEST(BRepQuery, RayHitsThroughEdgesAndVertices) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 2);
  const BRepQuery q(b);
  std::vector<RayHit> hits;
  struct Case {
    Vec3 origin, dir;
    std::size_t expected;
  };
  const Case cases[] = {
      {Vec3(-1, 0.5, 0.5), Vec3(1, 0, 0), 2},    // through interior vertices of faces 0 and 1
      {Vec3(-1, 0.25, 0.25), Vec3(1, 0, 0), 2},  // through quad diagonals (triangle edges)
      {Vec3(-1, 0.5, 0.3), Vec3(1, 0, 0), 2},    // through a grid line of the faces
      {Vec3(0.3, 0.7, 5), Vec3(0, 0, -2), 2},    // along -z, dir not unit
      {Vec3(-1, 0, 0), Vec3(1, 0, 0), 2},        // along curve 0: only the end faces count
      {Vec3(-1, -1, 0.3), Vec3(1, 1, 0), 4},     // through two box edges: 2 faces each
      {Vec3(-1, -1, -1), Vec3(1, 1, 1), 6},      // through two corners: 3 faces each
      {Vec3(0.5, 0.5, 0.5), Vec3(0, 1, 0), 1},   // from inside
      {Vec3(2, 0.5, 0.5), Vec3(1, 0, 0), 0},     // away from the box
  };
  for (const Case& c : cases) {
    q.ray_hits(c.origin, c.dir, hits);
    EXPECT_EQ(hits.size(), c.expected) << c.origin.transpose() << " dir " << c.dir.transpose();
    for (std::size_t i = 0; i < hits.size(); ++i) {
      if (i > 0) EXPECT_LE(hits[i - 1].t, hits[i].t);
      const Vec3 x = c.origin + hits[i].t * c.dir;
      // The hit lies on the face of its surface, entering before the box centre's side is crossed.
      const int axis = hits[i].surface / 2;
      EXPECT_NEAR(x[axis], hits[i].surface % 2 ? 1.0 : 0.0, 1e-12);
      const double sign = hits[i].surface % 2 ? 1.0 : -1.0;
      EXPECT_EQ(hits[i].along_normal, sign * c.dir[axis] > 0.0);
      EXPECT_EQ(q.volume_after(hits[i]), hits[i].along_normal ? kNone : 0);
    }
    // No surface appears twice (a box is convex: each face is crossed once).
    for (std::size_t i = 0; i < hits.size(); ++i) {
      for (std::size_t j = i + 1; j < hits.size(); ++j) EXPECT_NE(hits[i].surface, hits[j].surface);
    }
  }
  q.ray_hits(Vec3(0, 0, 0), Vec3(0, 0, 0), hits);
  EXPECT_TRUE(hits.empty());
}

TEST(BRepQuery, FirstHitIsNearest) {
  const BRep b = two_box_brep(3);
  const BRepQuery q(b);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<RayHit> hits;
  for (int i = 0; i < 100; ++i) {
    const Vec3 o(u(rng) + 1.0, u(rng) + 0.5, u(rng) + 0.5);
    const Vec3 d(u(rng), u(rng), u(rng));
    q.ray_hits(o, d, hits);
    RayHit h;
    const bool found = q.first_hit(o, d, 0.0, h);
    ASSERT_EQ(found, !hits.empty());
    if (found) {
      EXPECT_DOUBLE_EQ(h.t, hits[0].t);
      EXPECT_EQ(h.surface, hits[0].surface);
    }
  }
}

TEST(BRepQuery, RandomRaysCrossBoxTwice) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 5);
  const BRepQuery q(b);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<RayHit> hits;
  for (int i = 0; i < 200; ++i) {
    const Vec3 inside(u(rng), u(rng), u(rng));
    const Vec3 d = Vec3(u(rng) - 0.5, u(rng) - 0.5, u(rng) - 0.5).normalized();
    q.ray_hits(inside - 3.0 * d, d, hits);
    ASSERT_EQ(hits.size(), 2u);
    EXPECT_FALSE(hits[0].along_normal);
    EXPECT_TRUE(hits[1].along_normal);
  }
}

// ---- locate -------------------------------------------------------------------------------------

TEST(BRepQuery, LocateBox) {
  const Vec3 lo(0.1, -0.2, 0.3), hi(1.1, 0.7, 0.9);
  const BRep b = box_brep(lo, hi, 3);
  const BRepQuery q(b);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    EXPECT_EQ(q.locate(p), in_box(p, lo, hi) ? 0 : kNone) << p.transpose();
  }
  // Lattice points aligned with the facets' vertices and edges (axis-aligned rays would be
  // degenerate here; the walks are not).
  for (int i = -2; i <= 12; ++i) {
    for (int j = -2; j <= 12; ++j) {
      const Vec3 p(0.1 + 0.1 * i + 0.05, -0.2 + 0.1 * j, 0.6);
      if (std::abs(p.y() - lo.y()) < 1e-9 || std::abs(p.y() - hi.y()) < 1e-9) continue;
      EXPECT_EQ(q.locate(p), in_box(p, lo, hi) ? 0 : kNone) << p.transpose();
    }
  }
}

TEST(BRepQuery, LocateNestedAndAssembly) {
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.5, 3.5);
  const Vec3 o0(0, 0, 0), o1(3, 3, 3), i0(1, 1, 1), i1(2, 2, 2);
  for (bool inclusion : {false, true}) {
    const BRep b = nested_boxes(inclusion);
    EXPECT_NEAR(enclosed_volume(b, 0), 26.0, 1e-12);
    const BRepQuery q(b);
    for (int i = 0; i < 500; ++i) {
      const Vec3 p(u(rng), u(rng), u(rng));
      VolumeId expected = in_box(p, o0, o1) ? 0 : kNone;
      if (in_box(p, i0, i1)) expected = inclusion ? 1 : kNone;
      EXPECT_EQ(q.locate(p), expected) << p.transpose() << (inclusion ? " inclusion" : " cavity");
    }
  }
  const BRep two = two_box_brep(2);
  const BRepQuery q(two);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = Vec3(u(rng), u(rng), u(rng)) / 1.5;
    VolumeId expected = kNone;
    if (in_box(p, Vec3(0, 0, 0), Vec3(1, 1, 1))) expected = 0;
    if (in_box(p, Vec3(1, 0, 0), Vec3(2, 1, 1))) expected = 1;
    EXPECT_EQ(q.locate(p), expected) << p.transpose();
  }
}

TEST(BRepQuery, FarFromOrigin) {
  // Float BVH boxes are relative to the model's centre: a small model far from the origin works.
  const Vec3 lo(1e5, -2e5, 3e5), hi = lo + Vec3(1.0, 0.5, 0.25);
  const BRep b = box_brep(lo, hi, 4);
  const BRepQuery q(b);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.5, 1.5);
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
    EXPECT_EQ(q.locate(p), in_box(p, lo, hi) ? 0 : kNone);
    EXPECT_NEAR(q.closest_on_any_surface(p).distance, brute_surface_distance(b, kNone, p), 1e-9);
  }
  // A query point far away still finds the nearest facet.
  const Vec3 far = lo + Vec3(1e4, 3e3, -2e4);
  EXPECT_NEAR(q.closest_on_any_surface(far).distance, brute_surface_distance(b, kNone, far), 1e-9);
  EXPECT_NEAR(q.closest_on_any_curve(far).distance, brute_curve_distance(b, kNone, far), 1e-9);
}

TEST(BRepQuery, SphereWithoutCurves) {
  const BRep b = icosphere(3);
  ASSERT_EQ(b.surfaces[0].triangles.size(), 1280u);
  EXPECT_TRUE(b.surfaces[0].loops.empty());
  EXPECT_GT(enclosed_volume(b, 0), 0.95 * 4.0 / 3.0 * std::numbers::pi * 0.97);
  const BRepQuery q(b);
  EXPECT_EQ(q.closest_on_any_curve(Vec3::Zero()).curve, kNone);
  // The facets lie between the inscribed radius (> 0.99 at this level) and 1.
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  int checked = 0;
  for (int i = 0; i < 1000; ++i) {
    const Vec3 p(u(rng), u(rng), u(rng));
    const double r = p.norm();
    if (r > 0.99 && r < 1.0) continue;
    EXPECT_EQ(q.locate(p), r < 0.99 ? 0 : kNone) << p.transpose();
    EXPECT_NEAR(q.closest_on_any_surface(p).distance, brute_surface_distance(b, kNone, p), 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 900);
  // Rays through the centre cross the closed surface exactly twice.
  std::vector<RayHit> hits;
  for (const Vec3& d : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1), Vec3(1, 1, 1)}) {
    q.ray_hits(-2.0 * d, d, hits);
    EXPECT_EQ(hits.size(), 2u) << d.transpose();
  }
  // Through every original vertex of the icosahedron (a valence-5 facet vertex).
  for (Index v = 0; v < 12; ++v) {
    const Vec3 d = b.points[v];
    q.ray_hits(-2.0 * d, d, hits);
    EXPECT_EQ(hits.size(), 2u) << "vertex " << v;
  }
}

TEST(BRepQuery, EmptyModel) {
  BRep b;
  finalize_brep(b);
  const BRepQuery q(b);
  EXPECT_EQ(q.locate(Vec3::Zero()), kNone);
  EXPECT_EQ(q.closest_on_any_surface(Vec3::Zero()).surface, kNone);
  EXPECT_EQ(q.closest_on_any_curve(Vec3::Zero()).curve, kNone);
  std::vector<RayHit> hits(3);
  q.ray_hits(Vec3::Zero(), Vec3::UnitX(), hits);
  EXPECT_TRUE(hits.empty());
}

TEST(BRepQuery, ConcurrentQueriesMatchSerial) {
  const BRep b = nested_boxes(true);
  const BRepQuery q(b);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.5, 3.5);
  std::vector<Vec3> pts(2000);
  for (Vec3& p : pts) p = Vec3(u(rng), u(rng), u(rng));
  std::vector<VolumeId> serial(pts.size()), parallel(pts.size());
  std::vector<double> ds(pts.size()), dp(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    serial[i] = q.locate(pts[i]);
    ds[i] = q.closest_on_any_surface(pts[i]).distance;
  }
  tbb::parallel_for(std::size_t{0}, pts.size(), [&](std::size_t i) {
    parallel[i] = q.locate(pts[i]);
    dp[i] = q.closest_on_any_surface(pts[i]).distance;
  });
  EXPECT_EQ(serial, parallel);
  EXPECT_EQ(ds, dp);
}

}  // namespace
}  // namespace hexembed
