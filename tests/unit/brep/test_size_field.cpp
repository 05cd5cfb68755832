// Tests of brep/size_field.cpp: the sources of small models built in code, their sizes and their
// boxes (where each size is wanted), the clamps, the kinds, the summary and determinism.

#include "hexembed/brep/size_field.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/primitives.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/core/errors.hpp"
#include "polylines.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace hexembed {
namespace {

constexpr double kEps = 1e-9;

/// A 2 x 1 x 1 block with a step 0.1 high on its left half: x in [0, 2], y in [0, 1], z in [0, 1]
/// everywhere and up to 1.1 over x in [0, 1]. The lattice makes each lattice face a surface, so the
/// top layer has 0.1-wide strips on its sides and 0.1-long vertical curves at its corners.
BRep step_block(int divisions = 1) {
  return lattice_brep({std::vector<double>{0, 1, 2}, {0, 1}, {0, 1, 1.1}}, {0, 0, 0, kNone}, divisions);
}

/// A 4 x 1 x 0.5 base plate with a fin 0.05 thick (x in [2, 2.05]) standing 1.5 high on it.
BRep plate_with_fin() {
  return lattice_brep({std::vector<double>{0, 2, 2.05, 4}, {0, 1}, {0, 0.5, 2}}, {0, 0, 0, kNone, 0, kNone}, 2);
}

/// Two unit cubes, volumes 0 and 1, 0.02 apart along x.
BRep two_cubes_with_gap() {
  return lattice_brep({std::vector<double>{0, 1, 1.02, 2.02}, {0, 1}, {0, 1}}, {0, kNone, 1}, 2);
}

/// A faceted cylinder on the z axis, radius r, height h, n facets round: two closed rim curves
/// without vertices, the caps fans from their centres.
BRep cylinder(double r, double h, int n) {
  BRep b;
  for (int k = 0; k < 2; ++k)
    for (int i = 0; i < n; ++i) {
      const double a = 2.0 * std::numbers::pi * i / n;
      b.points.emplace_back(r * std::cos(a), r * std::sin(a), k * h);
    }
  b.points.emplace_back(0, 0, 0);
  b.points.emplace_back(0, 0, h);
  const Index cb = 2 * n, ct = 2 * n + 1;
  Surface bottom, top, side;
  for (Index i = 0; i < n; ++i) {
    const Index j = (i + 1) % n;
    bottom.triangles.push_back({cb, j, i});  // normal -z
    top.triangles.push_back({ct, n + i, n + j});
    side.triangles.push_back({i, j, n + j});  // normal outward
    side.triangles.push_back({i, n + j, n + i});
  }
  for (Surface* s : {&bottom, &top, &side}) {
    s->inner = 0;
    b.surfaces.push_back(*s);
  }
  for (int k = 0; k < 2; ++k) {
    Curve c;
    for (Index i = 0; i <= n; ++i) c.points.push_back(k * n + i % n);
    b.curves.push_back(c);
  }
  b.volumes.push_back({{{0, false}, {1, false}, {2, false}}, ""});
  finalize_brep(b, {.source = "cylinder"});
  return b;
}

/// One planar surface in z = 0 (no volume: only what the size field reads, built by hand): two unit
/// squares [0, 1]^2 and [2, 3] x [0, 1] joined by a neck [1, 2] x [0.45, 0.55], 0.1 wide, each of
/// its 12 outline edges a curve between two vertices.
BRep dumbbell_face() {
  BRep b;
  const std::vector<std::array<double, 2>> outline{{0, 0}, {1, 0}, {1, 0.45}, {2, 0.45}, {2, 0}, {3, 0},
                                                   {3, 1}, {2, 1}, {2, 0.55}, {1, 0.55}, {1, 1}, {0, 1}};
  for (const auto& p : outline) b.points.emplace_back(p[0], p[1], 0.0);
  Surface s;
  // Left square: a fan from (0, 0); the neck; the right square: a fan from (3, 0).
  s.triangles = {{0, 1, 2}, {0, 2, 9}, {0, 9, 10}, {0, 10, 11}, {2, 3, 8},
                 {2, 8, 9}, {5, 6, 7}, {5, 7, 8},  {5, 8, 3},   {5, 3, 4}};
  b.surfaces.push_back(s);
  const auto n = static_cast<Index>(outline.size());
  for (Index i = 0; i < n; ++i) {
    Vertex v;
    v.point = i;
    v.curves = {(i + n - 1) % n, i};
    std::sort(v.curves.begin(), v.curves.end());
    b.vertices.push_back(v);
    Curve c;
    c.points = {i, (i + 1) % n};
    c.start = i;
    c.end = (i + 1) % n;
    c.surfaces = {0};
    b.curves.push_back(c);
  }
  return b;
}

SizeField field_of(const BRep& b, const SizeFieldOptions& o = {}) {
  const BRepQuery q(b);
  return measure_size_field(b, q, o);
}

bool inside(const Box3& inner, const Box3& outer, double tol = kEps) {
  return (inner.lo.array() >= outer.lo.array() - tol).all() && (inner.hi.array() <= outer.hi.array() + tol).all();
}

Box3 box(const Vec3& lo, const Vec3& hi) {
  Box3 b;
  b.lo = lo;
  b.hi = hi;
  return b;
}

TEST(SizeField, StepGivesItsShortCurvesHalfTheirLengthAndNothingFiner) {
  const BRep b = step_block();
  const SizeField f = field_of(b);
  ASSERT_FALSE(f.sources.empty());
  EXPECT_TRUE(std::is_sorted(f.sources.begin(), f.sources.end(),
                             [](const SizeSource& x, const SizeSource& y) { return x.size < y.size; }));
  // Nothing asks for less than 0.05, half the step's height.
  EXPECT_NEAR(f.sources.front().size, 0.05, kEps);
  // The riser's vertical curve at (1, 0): a "short curve" source of 0.05 over the curve's box, grown
  // by one cell of 0.05.
  CurveId riser = kNone;
  for (CurveId c = 0; c < b.num_curves(); ++c) {
    const Vec3 p = b.vertex_point(b.curves[c].start), q = b.vertex_point(b.curves[c].end);
    if (p.isApprox(Vec3(1, 0, 1)) && q.isApprox(Vec3(1, 0, 1.1))) riser = c;
  }
  ASSERT_NE(riser, kNone);
  const auto it = std::find_if(f.sources.begin(), f.sources.end(), [&](const SizeSource& s) {
    return s.feature.kind == "short curve" && s.feature.a == EntityRef{Dim::Curve, riser};
  });
  ASSERT_NE(it, f.sources.end());
  EXPECT_NEAR(it->size, 0.05, kEps);
  EXPECT_NEAR(it->feature.size, 0.1, kEps);
  EXPECT_TRUE(it->box.lo.isApprox(Vec3(0.95, -0.05, 0.95)));
  EXPECT_TRUE(it->box.hi.isApprox(Vec3(1.05, 0.05, 1.15)));
  EXPECT_TRUE(it->feature.where.isApprox(Vec3(1, 0, 1.05)));
  // Every source of 0.05 is about the step's layer, z in [1, 1.1] (its curves and 0.1-wide strips);
  // everything else asks for 0.5 or more (the unit faces and walls).
  for (const SizeSource& s : f.sources) {
    if (s.size < 0.05 + kEps) {
      EXPECT_GE(s.feature.where.z(), 1.0 - kEps) << s.feature.kind;
      EXPECT_TRUE(inside(s.box, box(Vec3(-0.05, -0.05, 0.95), Vec3(2.05, 1.05, 1.15)))) << s.feature.kind;
      EXPECT_TRUE(s.feature.kind == "short curve" || s.feature.kind == "narrow surface") << s.feature.kind;
    } else {
      EXPECT_GE(s.size, 0.5 - kEps) << s.feature.kind;
    }
  }
}

TEST(SizeField, ThinWallOnlyNearTheWall) {
  const BRep b = plate_with_fin();
  const SizeField f = field_of(b);
  ASSERT_FALSE(f.sources.empty());
  EXPECT_NEAR(f.sources.front().size, 0.025, kEps);
  // The wall: rays across the fin between its sides x = 2 and x = 2.05, over the whole fin side
  // (z from 0.5 to 2), grown by one cell.
  Box3 walls;
  int wall_sources = 0;
  for (const SizeSource& s : f.sources) {
    if (s.feature.kind != "thin wall" || s.size > 0.025 + kEps) continue;
    ++wall_sources;
    EXPECT_NEAR(s.feature.size, 0.05, kEps);
    EXPECT_TRUE(inside(s.box, box(Vec3(1.975, -0.025, 0.475), Vec3(2.075, 1.025, 2.025))));
    walls.extend(s.box.lo);
    walls.extend(s.box.hi);
  }
  EXPECT_GT(wall_sources, 0);
  EXPECT_TRUE(inside(box(Vec3(2, 0, 0.5), Vec3(2.05, 1, 2)), walls));
  // Everything finer than the plate's own 0.25 (half its thickness) is at the fin: its wall, its
  // faces and curves, and the lattice's 0.05-wide strips of the plate's faces under it.
  for (const SizeSource& s : f.sources) {
    if (s.size < 0.25 - kEps) {
      EXPECT_NEAR(s.size, 0.025, kEps) << s.feature.kind;
      EXPECT_GE(s.feature.where.x(), 2.0 - kEps) << s.feature.kind;
      EXPECT_LE(s.feature.where.x(), 2.05 + kEps) << s.feature.kind;
      EXPECT_TRUE(inside(s.box, box(Vec3(1.975, -0.025, -0.025), Vec3(2.075, 1.025, 2.025)))) << s.feature.kind;
    }
  }
}

TEST(SizeField, NarrowGapBetweenTwoCubes) {
  const BRep b = two_cubes_with_gap();
  ASSERT_EQ(b.num_volumes(), 2);
  const SizeField f = field_of(b);
  ASSERT_FALSE(f.sources.empty());
  EXPECT_NEAR(f.sources.front().size, 0.01, kEps);
  // The gap: rays between the faces x = 1 and x = 1.02 over the whole face; the cubes' facing
  // corners are 0.02 apart too ("close vertices").
  Box3 gap;
  bool corners = false;
  for (const SizeSource& s : f.sources) {
    if (s.size > 0.01 + kEps) {
      EXPECT_GE(s.size, 0.5 - kEps) << s.feature.kind;  // the cubes' own faces, curves, walls
      continue;
    }
    EXPECT_TRUE(inside(s.box, box(Vec3(0.99, -0.01, -0.01), Vec3(1.03, 1.01, 1.01)))) << s.feature.kind;
    if (s.feature.kind == "narrow gap") {
      EXPECT_NEAR(s.feature.size, 0.02, kEps);
      EXPECT_EQ(s.feature.a.dim, Dim::Surface);
      EXPECT_EQ(b.surfaces[s.feature.a.id].outer, kNone);
      gap.extend(s.box.lo);
      gap.extend(s.box.hi);
    } else {
      EXPECT_EQ(s.feature.kind, "close vertices");
      corners = true;
    }
  }
  EXPECT_TRUE(inside(box(Vec3(1, 0, 0), Vec3(1.02, 1, 1)), gap));
  EXPECT_TRUE(corners);
}

TEST(SizeField, CylinderRimsAndSideFollowTheCurvatureRule) {
  // Radius 1, 32 facets: the rule asks for R pi/4 per cell (8 round a full circle) on both rims and
  // on the side, exactly on the inscribed polygon.
  const BRep b = cylinder(1.0, 3.0, 32);
  const SizeField f = field_of(b);
  Box3 rims[2], side;
  for (const SizeSource& s : f.sources) {
    if (s.feature.kind == "curve turning") {
      EXPECT_NEAR(s.size, std::numbers::pi / 4, kEps);
      EXPECT_NEAR(s.feature.size, std::numbers::pi / 2, kEps);
      ASSERT_EQ(s.feature.a.dim, Dim::Curve);
      Box3& r = rims[s.feature.a.id];
      r.extend(s.box.lo);
      r.extend(s.box.hi);
      EXPECT_NEAR(s.feature.where.z(), s.feature.a.id == 0 ? 0.0 : 3.0, kEps);
    } else if (s.feature.kind == "surface turning") {
      // Round the side (the caps are flat) R pi/4; along it and aslant it turns less.
      EXPECT_EQ(s.feature.a, (EntityRef{Dim::Surface, 2}));
      EXPECT_GE(s.size, std::numbers::pi / 4 - kEps);
      if (s.size > std::numbers::pi / 4 + kEps) continue;
      side.extend(s.box.lo);
      side.extend(s.box.hi);
    }
  }
  // Each rim's sources cover the whole circle, the side's the whole side.
  EXPECT_TRUE(inside(box(Vec3(-1, -1, 0), Vec3(1, 1, 0)), rims[0]));
  EXPECT_TRUE(inside(box(Vec3(-1, -1, 3), Vec3(1, 1, 3)), rims[1]));
  EXPECT_TRUE(inside(box(Vec3(-1, -1, 0), Vec3(1, 1, 3)), side));
  // The turning is the finest need: the rims are 2 pi long, the caps and the body about 2 across.
  EXPECT_NEAR(f.sources.front().size, std::numbers::pi / 4, kEps);
  const SizeFieldSummary sum = summarize(f);
  EXPECT_NEAR(sum.smallest, std::numbers::pi / 4, kEps);
}

TEST(SizeField, CurvatureRuleOnACoarseCircle) {
  // 8 facets round: still R pi/4 (the radius through the polygon's segments), one cell a facet.
  const BRep b = cylinder(2.0, 1.0, 8);
  const SizeField f = field_of(
      b,
      {.kinds = {.curves = false, .surfaces = false, .walls_and_gaps = false, .vertices = false, .curvature = true}});
  const SizeFieldSummary sum = summarize(f);
  ASSERT_EQ(sum.kinds.size(), 2u);
  for (const auto& k : sum.kinds) EXPECT_NEAR(k.smallest, 2.0 * std::numbers::pi / 4, kEps) << k.kind;
}

TEST(SizeField, CurveTurningWantsBendsNotKinks) {
  // Curve 0: ten unit segments with one 20-degree kink in the middle (a feature line's kink): no
  // turning. Curve 1: a quarter circle of radius 2, 12 segments: R pi/4, what its length asks for
  // too (both rules agree at a quarter turn). Curve 2: 60 degrees of radius 2: less than a quarter
  // turn, its length asks for less. Curve 3: three quarters of a circle of radius 1: R pi/4.
  std::vector<Vec3> kinked;
  const double k = 20.0 * std::numbers::pi / 180.0;
  for (int i = 0; i <= 5; ++i) kinked.emplace_back(i, 0, 0);
  for (int i = 1; i <= 5; ++i) kinked.emplace_back(5 + i * std::cos(k), i * std::sin(k), 0);
  std::vector<Vec3> three_quarters = test::arc_points(1.0, 1.5 * std::numbers::pi, 24);
  for (Vec3& p : three_quarters) p += Vec3(0, 0, 5);
  const BRep b = test::polyline_brep({kinked, test::arc_points(2.0, 0.5 * std::numbers::pi, 12),
                                      test::arc_points(2.0, std::numbers::pi / 3, 8), three_quarters});
  const SizeField f = field_of(
      b, {.kinds = {.curves = true, .surfaces = false, .walls_and_gaps = false, .vertices = false, .curvature = true}});
  std::array<double, 4> turning{0, 0, 0, 0}, length{0, 0, 0, 0};
  for (const SizeSource& s : f.sources) {
    ASSERT_EQ(s.feature.a.dim, Dim::Curve);
    auto& at = s.feature.kind == "curve turning" ? turning : length;
    at[static_cast<std::size_t>(s.feature.a.id)] = at[static_cast<std::size_t>(s.feature.a.id)] == 0
                                                       ? s.size
                                                       : std::min(at[static_cast<std::size_t>(s.feature.a.id)], s.size);
  }
  EXPECT_EQ(turning[0], 0.0);
  EXPECT_NEAR(turning[1], 2.0 * std::numbers::pi / 4, kEps);
  EXPECT_NEAR(length[1], 2.0 * std::numbers::pi / 4, 1e-2);  // the polyline is a little shorter
  EXPECT_EQ(turning[2], 0.0);
  EXPECT_NEAR(turning[3], std::numbers::pi / 4, kEps);
  EXPECT_GT(length[3], 2.0 * turning[3]);
}

TEST(SizeField, NarrowSurfaceOnlyAtItsNeck) {
  const BRep b = dumbbell_face();
  const SizeField f = field_of(
      b,
      {.kinds = {.curves = false, .surfaces = true, .walls_and_gaps = false, .vertices = false, .curvature = false}});
  Box3 neck;
  for (const SizeSource& s : f.sources) {
    ASSERT_EQ(s.feature.kind, "narrow surface");
    EXPECT_EQ(s.feature.a, (EntityRef{Dim::Surface, 0}));
    if (s.size < 0.4) {
      // The neck (0.1 wide, so 0.05), from one side of the neck to the other.
      EXPECT_NEAR(s.size, 0.05, kEps);
      EXPECT_TRUE(inside(s.box, box(Vec3(0.95, 0.4, -0.05), Vec3(2.05, 0.6, 0.05))));
      neck.extend(s.box.lo);
      neck.extend(s.box.hi);
    } else {
      EXPECT_GE(s.size, 0.5 - kEps);  // the squares: 1 across
    }
  }
  EXPECT_TRUE(inside(box(Vec3(1, 0.45, 0), Vec3(2, 0.55, 0)), neck));
  // With the vertices: the neck's corners face each other 0.1 apart.
  const SizeField all = field_of(b);
  EXPECT_NEAR(all.sources.front().size, 0.05, kEps);
  for (const SizeSource& s : all.sources)
    if (s.feature.kind == "close vertices" && s.size < 0.1) {
      EXPECT_NEAR(s.feature.size, 0.1, kEps);
      EXPECT_NEAR(s.feature.where.y(), 0.5, kEps);
    }
}

TEST(SizeField, ClampsApplyToSizesAndBoxes) {
  const BRep b = plate_with_fin();
  SizeFieldOptions o;
  o.min_size = 0.04;
  o.max_size = 0.3;
  const SizeField f = field_of(b, o);
  EXPECT_NEAR(f.sources.front().size, 0.04, kEps);
  EXPECT_NEAR(f.sources.front().feature.size, 0.05, kEps);  // the feature is still what was measured
  EXPECT_NEAR(f.sources.back().size, 0.3, kEps);
  for (const SizeSource& s : f.sources) {
    EXPECT_GE(s.size, 0.04 - kEps);
    EXPECT_LE(s.size, 0.3 + kEps);
    EXPECT_NEAR(s.size, std::clamp(s.feature.size / 2, 0.04, 0.3), kEps);
  }
  // The margin is one cell of the clamped size.
  SizeFieldOptions bare = o;
  bare.margin = 0.0;
  const SizeField tight = field_of(b, bare);
  ASSERT_EQ(tight.sources.size(), f.sources.size());
  for (std::size_t i = 0; i < f.sources.size(); ++i) {
    EXPECT_TRUE((f.sources[i].box.lo - (tight.sources[i].box.lo - Vec3::Constant(f.sources[i].size))).isZero(1e-12));
    EXPECT_TRUE((f.sources[i].box.hi - (tight.sources[i].box.hi + Vec3::Constant(f.sources[i].size))).isZero(1e-12));
  }
}

TEST(SizeField, KindsAndCellsPerFeature) {
  const BRep b = step_block();
  SizeFieldOptions o;
  o.kinds = {.curves = true, .surfaces = false, .walls_and_gaps = false, .vertices = false, .curvature = false};
  const SizeField curves = field_of(b, o);
  ASSERT_EQ(curves.sources.size(), static_cast<std::size_t>(b.num_curves()));  // one per curve
  for (const SizeSource& s : curves.sources) {
    EXPECT_EQ(s.feature.kind, "short curve");
    EXPECT_NEAR(s.size, curve_length(b, s.feature.a.id) / 2, kEps);
  }
  o.cells_per_feature = 4;
  const SizeField finer = field_of(b, o);
  ASSERT_EQ(finer.sources.size(), curves.sources.size());
  for (std::size_t i = 0; i < finer.sources.size(); ++i)
    EXPECT_NEAR(finer.sources[i].size, curves.sources[i].size / 2, kEps);
}

TEST(SizeField, SummaryNamesTheSmallestAndCountsPerKind) {
  const BRep b = step_block();
  const SizeField f = field_of(b);
  const SizeFieldSummary sum = summarize(f, 3);
  EXPECT_EQ(sum.sources, f.sources.size());
  EXPECT_NEAR(sum.smallest, 0.05, kEps);
  EXPECT_NEAR(sum.largest, f.sources.back().size, 0.0);
  EXPECT_EQ(sum.largest_source.feature.kind, f.sources.back().feature.kind);
  ASSERT_EQ(sum.smallest_sources.size(), 3u);
  for (std::size_t i = 0; i < sum.smallest_sources.size(); ++i) {
    EXPECT_NEAR(sum.smallest_sources[i].size, 0.05, kEps);
    for (std::size_t k = 0; k < i; ++k)
      EXPECT_FALSE(sum.smallest_sources[k].feature.kind == sum.smallest_sources[i].feature.kind &&
                   sum.smallest_sources[k].feature.a == sum.smallest_sources[i].feature.a);
  }
  std::size_t total = 0;
  for (const auto& k : sum.kinds) {
    total += k.sources;
    EXPECT_NE(std::find(size_kinds().begin(), size_kinds().end(), k.kind), size_kinds().end());
    const auto first =
        std::find_if(f.sources.begin(), f.sources.end(), [&](const SizeSource& s) { return s.feature.kind == k.kind; });
    ASSERT_NE(first, f.sources.end());
    EXPECT_EQ(k.smallest, first->size);
  }
  EXPECT_EQ(total, f.sources.size());
  // A uniform grid at 0.05 over the 2 x 1 x 1.1 box: 40 x 20 x 22 cells (the last may round up).
  const double s = sum.smallest;
  EXPECT_EQ(sum.uniform_cells, std::ceil(2 / s) * std::ceil(1 / s) * std::ceil(1.1 / s));
  EXPECT_GE(sum.uniform_cells, 40.0 * 20 * 22);
  EXPECT_LE(sum.uniform_cells, 41.0 * 21 * 23);
  // An empty field.
  const SizeFieldSummary none = summarize(SizeField{});
  EXPECT_EQ(none.sources, 0u);
  EXPECT_EQ(none.smallest, 0.0);
  EXPECT_TRUE(none.kinds.empty());
}

TEST(SizeField, DeterministicForAnyThreadCount) {
  // Fine facets (more than one chunk of rays) on a model with every kind of source.
  const BRep b =
      lattice_brep({std::vector<double>{0, 2, 2.05, 4}, {0, 1}, {0, 0.5, 2}}, {0, 0, 0, kNone, 0, kNone}, 24);
  const BRepQuery q(b);
  const SizeField first = measure_size_field(b, q);
  const SizeField again = measure_size_field(b, q);
  EXPECT_TRUE(first == again);
  SizeField one;
  {
    tbb::global_control only(tbb::global_control::max_allowed_parallelism, 1);
    one = measure_size_field(b, q);
  }
  EXPECT_TRUE(first == one);
  EXPECT_GT(first.sources.size(), 10u);
}

TEST(SizeField, ProgressAndCancel) {
  const BRep b = step_block();
  const BRepQuery q(b);
  SizeFieldOptions o;
  std::vector<double> seen;
  o.progress = [&](std::string_view stage, double x) {
    EXPECT_EQ(stage, "size field");
    seen.push_back(x);
    return true;
  };
  measure_size_field(b, q, o);
  ASSERT_GE(seen.size(), 2u);
  EXPECT_TRUE(std::is_sorted(seen.begin(), seen.end()));
  EXPECT_EQ(seen.back(), 1.0);
  o.progress = [](std::string_view, double x) { return x < 0.3; };
  EXPECT_THROW(measure_size_field(b, q, o), Cancelled);
}

TEST(SizeField, BadOptionsAndEmptyModel) {
  const BRep b = step_block();
  const BRepQuery q(b);
  EXPECT_THROW(measure_size_field(b, q, {.cells_per_feature = 0}), InvalidInput);
  EXPECT_THROW(measure_size_field(b, q, {.min_size = 0.5, .max_size = 0.1}), InvalidInput);
  EXPECT_THROW(measure_size_field(b, q, {.min_size = -1}), InvalidInput);
  EXPECT_THROW(measure_size_field(b, q, {.margin = -1}), InvalidInput);
  EXPECT_THROW(measure_size_field(b, q, {.cluster_cells = 0.5}), InvalidInput);
  const BRep empty;
  const BRepQuery eq(empty);
  EXPECT_TRUE(measure_size_field(empty, eq).sources.empty());
}

}  // namespace
}  // namespace hexembed
