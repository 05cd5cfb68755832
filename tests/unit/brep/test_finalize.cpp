#include "hexembed/brep/finalize.hpp"

#include "hexembed/brep/primitives.hpp"
#include "hexembed/core/errors.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>
#include <string>

namespace hexembed {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

/// Unit normal of a surface's first triangle (planar surfaces), oriented as the surface.
Vec3 surface_normal(const BRep& b, SurfaceId s) {
  const Triangle& t = b.surfaces[s].triangles[0];
  return (b.points[t[1]] - b.points[t[0]]).cross(b.points[t[2]] - b.points[t[0]]).normalized();
}

/// The neighbour point of vertex v along curve c at the end given by at_start.
Vec3 curve_direction(const BRep& b, CurveId c, bool at_start) {
  const auto& p = b.curves[c].points;
  const Index q = at_start ? p[1] : p[p.size() - 2];
  const Index o = at_start ? p[0] : p.back();
  return b.points[q] - b.points[o];
}

/// Checks a star of a vertex whose adjacent surfaces are planar: the curves turn strictly
/// counter-clockwise about the outward direction (the sum of the outward surface normals) once
/// around, and each surface between two curves is bounded by both.
void expect_ccw_star(const BRep& b, VertexId v, const VertexStar& star) {
  ASSERT_EQ(star.curves.size(), star.surfaces.size());
  ASSERT_EQ(star.curves.size(), star.curve_at_start.size());
  ASSERT_GE(star.curves.size(), 2u);
  Vec3 out = Vec3::Zero();
  for (SurfaceId s : std::set<SurfaceId>(star.surfaces.begin(), star.surfaces.end())) {
    const Vec3 n = surface_normal(b, s);
    out += b.surfaces[s].inner == star.volume ? n : Vec3(-n);
  }
  ASSERT_GT(out.norm(), 1e-9);
  out.normalize();
  const Vec3 e1 = (std::abs(out.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(out).normalized();
  const Vec3 e2 = out.cross(e1);
  double turned = 0.0;
  const std::size_t n = star.curves.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d0 = curve_direction(b, star.curves[i], star.curve_at_start[i]);
    const Vec3 d1 = curve_direction(b, star.curves[(i + 1) % n], star.curve_at_start[(i + 1) % n]);
    double a0 = std::atan2(d0.dot(e2), d0.dot(e1)), a1 = std::atan2(d1.dot(e2), d1.dot(e1));
    double step = a1 - a0;
    while (step <= 0.0) step += 2.0 * std::numbers::pi;
    turned += step;
    const auto& s0 = b.curves[star.curves[i]].surfaces;
    const auto& s1 = b.curves[star.curves[(i + 1) % n]].surfaces;
    EXPECT_NE(std::find(s0.begin(), s0.end(), star.surfaces[i]), s0.end()) << "vertex " << v;
    EXPECT_NE(std::find(s1.begin(), s1.end(), star.surfaces[i]), s1.end()) << "vertex " << v;
  }
  EXPECT_NEAR(turned, 2.0 * std::numbers::pi, 1e-9) << "vertex " << v << ": curves not once around CCW";
}

/// Signed area of a loop about unit normal n.
double loop_area(const BRep& b, const std::vector<CurveUse>& loop, const Vec3& n) {
  std::vector<Vec3> poly;
  for (const CurveUse& u : loop) {
    auto p = b.curves[u.curve].points;
    if (u.reversed) std::reverse(p.begin(), p.end());
    for (std::size_t i = 0; i + 1 < p.size(); ++i) poly.push_back(b.points[p[i]]);
  }
  Vec3 area = Vec3::Zero();
  for (std::size_t i = 0; i < poly.size(); ++i) area += poly[i].cross(poly[(i + 1) % poly.size()]);
  return 0.5 * area.dot(n);
}

/// Each use of a loop ends where the next one starts.
void expect_chained(const BRep& b, const std::vector<CurveUse>& loop) {
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const CurveUse& u = loop[i];
    const CurveUse& w = loop[(i + 1) % loop.size()];
    const auto& pu = b.curves[u.curve].points;
    const auto& pw = b.curves[w.curve].points;
    EXPECT_EQ(u.reversed ? pu.front() : pu.back(), w.reversed ? pw.back() : pw.front());
  }
}

/// Merges surfaces of one B-Rep into one (they must have the same sides), dropping the curves
/// between them, and finalizes again (loops derived anew).
BRep merge_surfaces(BRep b, const std::set<SurfaceId>& merge) {
  const SurfaceId target = *merge.begin();
  std::vector<SurfaceId> new_id(b.surfaces.size(), kNone);
  std::vector<Surface> surfaces;
  for (SurfaceId s = 0; s < b.num_surfaces(); ++s) {
    if (merge.count(s) && s != target) {
      new_id[s] = new_id[target];
      auto& tris = surfaces[static_cast<std::size_t>(new_id[target])].triangles;
      tris.insert(tris.end(), b.surfaces[s].triangles.begin(), b.surfaces[s].triangles.end());
      continue;
    }
    new_id[s] = static_cast<SurfaceId>(surfaces.size());
    surfaces.push_back(b.surfaces[s]);
  }
  for (Surface& s : surfaces) s.loops.clear();
  std::vector<Curve> curves;
  for (const Curve& c : b.curves) {
    bool inside = true;
    for (SurfaceId s : c.surfaces) inside = inside && merge.count(s) > 0;
    if (!inside) curves.push_back(c);
  }
  for (Volume& v : b.volumes) {
    std::vector<SurfaceUse> uses;
    for (SurfaceUse u : v.surfaces) {
      u.surface = new_id[u.surface];
      if (uses.empty() ||
          std::none_of(uses.begin(), uses.end(), [&](const SurfaceUse& x) { return x.surface == u.surface; })) {
        uses.push_back(u);
      }
    }
    v.surfaces = uses;
  }
  b.surfaces = std::move(surfaces);
  b.curves = std::move(curves);
  finalize_brep(b, {.source = "merged"});
  return b;
}

TEST(Finalize, BoxAdjacency) {
  for (int d : {1, 3}) {
    const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 2, 3), d);
    for (CurveId c = 0; c < b.num_curves(); ++c) {
      // Curve c runs along axis c / 4; its two surfaces are the faces normal to the other axes.
      ASSERT_EQ(b.curves[c].surfaces.size(), 2u);
      for (SurfaceId s : b.curves[c].surfaces) EXPECT_NE(s / 2, c / 4);
    }
    for (VertexId v = 0; v < 8; ++v) {
      EXPECT_EQ(b.vertices[v].curves.size(), 3u);
      ASSERT_EQ(b.vertices[v].stars.size(), 1u);
      const VertexStar& star = b.vertices[v].stars[0];
      EXPECT_EQ(star.volume, 0);
      EXPECT_EQ(star.curves.size(), 3u);
      EXPECT_EQ(std::set<SurfaceId>(star.surfaces.begin(), star.surfaces.end()).size(), 3u);
      expect_ccw_star(b, v, star);
    }
    for (SurfaceId s = 0; s < 6; ++s) {
      ASSERT_EQ(b.surfaces[s].loops.size(), 1u);
      EXPECT_EQ(b.surfaces[s].loops[0].size(), 4u);
      expect_chained(b, b.surfaces[s].loops[0]);
      EXPECT_NEAR(loop_area(b, b.surfaces[s].loops[0], surface_normal(b, s)), surface_area(b, s), 1e-12);
    }
  }
}

TEST(Finalize, StarAtValenceFourVertex) {
  // Two cells of one volume: the vertex in the middle of the lower front edge has 4 curves.
  const BRep b = lattice_brep({std::vector<double>{0, 1, 2}, {0, 1}, {0, 1}}, {0, 0}, 2);
  int four = 0;
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    ASSERT_EQ(b.vertices[v].stars.size(), 1u);
    expect_ccw_star(b, v, b.vertices[v].stars[0]);
    four += b.vertices[v].stars[0].curves.size() == 4 ? 1 : 0;
  }
  EXPECT_EQ(four, 4);
}

TEST(Finalize, StarsPerVolumeOfAssembly) {
  const BRep b = two_box_brep(2);
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    const bool shared = b.vertex_point(v).x() == 1.0;
    ASSERT_EQ(b.vertices[v].stars.size(), shared ? 2u : 1u) << "vertex " << v;
    for (const VertexStar& star : b.vertices[v].stars) {
      EXPECT_EQ(star.curves.size(), 3u);
      expect_ccw_star(b, v, star);
    }
    if (shared) {
      EXPECT_EQ(b.vertices[v].stars[0].volume, 0);
      EXPECT_EQ(b.vertices[v].stars[1].volume, 1);
      EXPECT_EQ(b.vertices[v].curves.size(), 4u);
    }
  }
}

TEST(Finalize, LoopsOfSurfaceWithHole) {
  // A 3x3x1 frame (centre cell empty); merge the 8 faces of its top into one surface with a hole.
  std::vector<VolumeId> labels(9, 0);
  labels[4] = kNone;
  const BRep frame = lattice_brep({std::vector<double>{0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1}}, labels, 2);
  std::set<SurfaceId> top;
  for (SurfaceId s = 0; s < frame.num_surfaces(); ++s) {
    const Vec3 n = surface_normal(frame, s);
    if (n.z() > 0.5 && frame.points[frame.surfaces[s].triangles[0][0]].z() == 1.0) top.insert(s);
  }
  ASSERT_EQ(top.size(), 8u);
  const BRep b = merge_surfaces(frame, top);
  const SurfaceId s = *top.begin();
  ASSERT_EQ(b.surfaces[s].loops.size(), 2u);
  std::multiset<std::size_t> sizes{b.surfaces[s].loops[0].size(), b.surfaces[s].loops[1].size()};
  EXPECT_EQ(sizes, (std::multiset<std::size_t>{4, 12}));
  double total = 0.0;
  for (const auto& loop : b.surfaces[s].loops) {
    expect_chained(b, loop);
    const double a = loop_area(b, loop, Vec3::UnitZ());
    EXPECT_NEAR(std::abs(a), loop.size() == 12 ? 9.0 : 1.0, 1e-12);
    EXPECT_EQ(a > 0.0, loop.size() == 12);  // outer CCW about the normal, hole clockwise
    total += a;
  }
  EXPECT_NEAR(total, surface_area(b, s), 1e-12);
  // The vertices at the hole corners now see a surface of two curves only on top.
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    for (const VertexStar& star : b.vertices[v].stars) expect_ccw_star(b, v, star);
  }
}

/// An octagonal prism whose rims are closed curves: without vertices, or with one seam vertex each.
BRep prism(bool with_vertices) {
  constexpr int kSides = 8;
  BRep b;
  for (int z = 0; z < 2; ++z) {
    for (int i = 0; i < kSides; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kSides;
      b.points.emplace_back(std::cos(a), std::sin(a), z);
    }
  }
  b.points.emplace_back(0, 0, 0);
  b.points.emplace_back(0, 0, 1);
  auto bot = [](int i) { return static_cast<Index>(i % kSides); };
  auto top = [](int i) { return static_cast<Index>(kSides + i % kSides); };
  b.surfaces.resize(3);  // 0 bottom, 1 side, 2 top
  for (int i = 0; i < kSides; ++i) {
    b.surfaces[0].triangles.push_back({2 * kSides, bot(i + 1), bot(i)});
    b.surfaces[2].triangles.push_back({2 * kSides + 1, top(i), top(i + 1)});
    b.surfaces[1].triangles.push_back({bot(i), bot(i + 1), top(i + 1)});
    b.surfaces[1].triangles.push_back({bot(i), top(i + 1), top(i)});
  }
  for (Surface& s : b.surfaces) s.inner = 0;
  b.volumes.resize(1);
  b.volumes[0].surfaces = {{0, false}, {1, false}, {2, false}};
  for (int z = 0; z < 2; ++z) {
    Curve c;
    for (int i = 0; i <= kSides; ++i) c.points.push_back(z ? top(i) : bot(i));
    if (with_vertices) {
      Vertex v;
      v.point = c.points[0];
      c.start = c.end = static_cast<VertexId>(b.vertices.size());
      b.vertices.push_back(v);
    }
    b.curves.push_back(c);
  }
  finalize_brep(b, {.source = "prism"});
  return b;
}

BRep unit_box() { return box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 2); }

std::string finalize_error(BRep b) {
  try {
    finalize_brep(b, {.source = "model.step"});
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "no error";
}

TEST(Finalize, ClosedCurves) {
  for (bool with_vertices : {false, true}) {
    const BRep b = prism(with_vertices);
    EXPECT_EQ(b.curves[0].surfaces, (std::vector<SurfaceId>{0, 1}));
    EXPECT_EQ(b.curves[1].surfaces, (std::vector<SurfaceId>{1, 2}));
    // Caps: one loop of one use; the side: both rims, the bottom one reversed (the side's interior
    // is to the left of a loop seen from outside: the bottom rim runs clockwise about +z there).
    ASSERT_EQ(b.surfaces[0].loops.size(), 1u);
    EXPECT_EQ(b.surfaces[0].loops[0].size(), 1u);
    EXPECT_TRUE(b.surfaces[0].loops[0][0].reversed);  // bottom normal -z: the rim runs CCW about +z
    ASSERT_EQ(b.surfaces[2].loops.size(), 1u);
    EXPECT_FALSE(b.surfaces[2].loops[0][0].reversed);
    ASSERT_EQ(b.surfaces[1].loops.size(), 2u);
    EXPECT_EQ(b.surfaces[1].loops[0].size(), 1u);
    EXPECT_EQ(b.surfaces[1].loops[0][0].curve, 0);
    EXPECT_FALSE(b.surfaces[1].loops[0][0].reversed);
    EXPECT_EQ(b.surfaces[1].loops[1][0].curve, 1);
    EXPECT_TRUE(b.surfaces[1].loops[1][0].reversed);
    EXPECT_NEAR(loop_area(b, b.surfaces[2].loops[0], Vec3::UnitZ()), surface_area(b, 2), 1e-12);
    if (!with_vertices) continue;
    for (VertexId v = 0; v < 2; ++v) {
      ASSERT_EQ(b.vertices[v].curves, (std::vector<CurveId>{v}));
      ASSERT_EQ(b.vertices[v].stars.size(), 1u);
      const VertexStar& star = b.vertices[v].stars[0];
      EXPECT_EQ(star.curves, (std::vector<CurveId>{v, v}));
      EXPECT_EQ(star.curve_at_start, (std::vector<bool>{true, false}));
      // Seen from outside, a quarter turn counter-clockwise about the outward direction from the
      // rim's start direction points into the surface that follows it: up the side for the bottom
      // rim, across the cap for the top rim.
      const Vec3 p = b.vertex_point(v);
      const Vec3 out = Vec3(p.x(), p.y(), v == 0 ? -1.0 : 1.0).normalized();  // outward at the rim
      const Vec3 w = out.cross(curve_direction(b, v, true));
      const bool into_side = w.z() * (v == 0 ? 1.0 : -1.0) > 0.0;
      const SurfaceId expected = into_side ? 1 : (v == 0 ? 0 : 2);
      EXPECT_EQ(star.surfaces[0], expected) << "vertex " << v;
      EXPECT_NE(star.surfaces[1], star.surfaces[0]);
    }
  }
}

TEST(Finalize, RejectsNonFinite) {
  BRep b = unit_box();
  b.points[3].y() = std::nan("");
  const std::string e = finalize_error(b);
  EXPECT_THAT(e, StartsWith("model.step: "));
  EXPECT_THAT(e, HasSubstr("non-finite"));
}

TEST(Finalize, RejectsOpenShell) {
  BRep b = unit_box();
  b.surfaces[2].triangles.pop_back();
  const std::string e = finalize_error(b);
  EXPECT_THAT(e, StartsWith("model.step: "));
  EXPECT_THAT(e, HasSubstr("not closed"));
  EXPECT_THAT(e, HasSubstr("surface 2"));
}

TEST(Finalize, RejectsNonManifoldEdge) {
  // Two cells of one volume touching along one lattice edge only.
  try {
    lattice_brep({std::vector<double>{0, 1, 2}, {0, 1, 2}, {0, 1}}, {0, kNone, kNone, 0});
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), StartsWith("lattice: "));
    EXPECT_THAT(e.what(), HasSubstr("non-manifold edge"));
  }
}

TEST(Finalize, RejectsOutOfRange) {
  BRep b = unit_box();
  b.surfaces[1].triangles[0][2] = static_cast<Index>(b.points.size());
  EXPECT_THAT(finalize_error(b), HasSubstr("out of range"));
  b = unit_box();
  b.curves[0].end = 8;
  EXPECT_THAT(finalize_error(b), HasSubstr("out of range"));
  b = unit_box();
  b.surfaces[0].inner = 1;
  EXPECT_THAT(finalize_error(b), HasSubstr("out of range"));
}

TEST(Finalize, RejectsZeroAndNegativeVolume) {
  // A flat shell: one triangle used from both sides, bounded by three curves.
  BRep flat;
  flat.points = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  flat.vertices.resize(3);
  for (Index i = 0; i < 3; ++i) flat.vertices[i].point = i;
  for (Index i = 0; i < 3; ++i) {
    Curve c;
    c.points = {i, (i + 1) % 3};
    c.start = i;
    c.end = (i + 1) % 3;
    flat.curves.push_back(c);
  }
  flat.surfaces.resize(2);
  flat.surfaces[0].triangles = {{0, 1, 2}};
  flat.surfaces[1].triangles = {{0, 2, 1}};
  flat.surfaces[0].inner = flat.surfaces[1].inner = 0;
  flat.volumes.resize(1);
  flat.volumes[0].surfaces = {{0, false}, {1, false}};
  EXPECT_THAT(finalize_error(flat), HasSubstr("volume 0 encloses no volume"));
  // A box turned inside out.
  BRep b = unit_box();
  for (Surface& s : b.surfaces) {
    for (Triangle& t : s.triangles) std::swap(t[1], t[2]);
  }
  EXPECT_THAT(finalize_error(b), HasSubstr("volume 0 encloses no volume"));
}

TEST(Finalize, RejectsBadCurvesAndSurfaces) {
  BRep b = unit_box();
  Curve diag;  // corner 0 to corner 7: no triangle edge
  diag.points = {b.vertices[0].point, b.vertices[7].point};
  diag.start = 0;
  diag.end = 7;
  b.curves.push_back(diag);
  EXPECT_THAT(finalize_error(b), HasSubstr("does not run along triangle edges"));
  b = unit_box();
  b.surfaces[4].triangles.clear();
  EXPECT_THAT(finalize_error(b), HasSubstr("surface 4 is empty"));
  b = unit_box();
  b.curves[3].start = 0;  // curve 3 does not start at corner 0
  EXPECT_THAT(finalize_error(b), HasSubstr("curve 3 does not start at its start vertex"));
  b = unit_box();
  b.curves.erase(b.curves.begin() + 5);  // two faces meet without a curve
  for (Surface& s : b.surfaces) s.loops.clear();
  EXPECT_THAT(finalize_error(b), HasSubstr("on no curve"));
}

TEST(Finalize, DropsDegenerateTriangles) {
  BRep b = unit_box();
  const std::size_t n = b.surfaces[0].triangles.size();
  const Index p = b.surfaces[0].triangles[0][0];
  b.surfaces[0].triangles.push_back({p, p, b.surfaces[0].triangles[0][1]});
  finalize_brep(b);
  EXPECT_EQ(b.surfaces[0].triangles.size(), n);
  EXPECT_NEAR(enclosed_volume(b, 0), 1.0, 1e-12);
}

TEST(Finalize, Measures) {
  const BRep b = box_brep(Vec3(-1, 0, 0), Vec3(1, 3, 0.5), 4);
  EXPECT_NEAR(curve_length(b, 0), 2.0, 1e-12);
  EXPECT_NEAR(curve_length(b, 4), 3.0, 1e-12);
  EXPECT_NEAR(curve_length(b, 8), 0.5, 1e-12);
  EXPECT_NEAR(surface_area(b, 4), 6.0, 1e-12);
  const Box3 box = bounding_box(b);
  EXPECT_EQ(box.lo, Vec3(-1, 0, 0));
  EXPECT_EQ(box.hi, Vec3(1, 3, 0.5));
}

}  // namespace
}  // namespace hexembed
