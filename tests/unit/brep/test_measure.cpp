#include "hexembed/brep/measure.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/primitives.hpp"
#include "hexembed/brep/query.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace hexembed {
namespace {

/// Appends `b` to `a`. With `cavity`, b's surfaces become a cavity of volume 0 (inner kNone,
/// outer 0); otherwise b's volumes are appended as new volumes. Finalizes the result.
BRep append(BRep a, const BRep& b, bool cavity) {
  const auto po = static_cast<Index>(a.points.size());
  const Index vo = a.num_vertices(), so = a.num_surfaces(), volo = a.num_volumes();
  a.points.insert(a.points.end(), b.points.begin(), b.points.end());
  for (Vertex v : b.vertices) {
    v.point += po;
    a.vertices.push_back(v);
  }
  for (Curve c : b.curves) {
    for (Index& p : c.points) p += po;
    c.start += vo;
    c.end += vo;
    a.curves.push_back(c);
  }
  for (Surface s : b.surfaces) {
    for (Triangle& t : s.triangles) {
      for (Index& p : t) p += po;
    }
    if (cavity) {
      s.inner = kNone;
      s.outer = 0;
    } else {
      s.inner += volo;
    }
    a.surfaces.push_back(s);
  }
  if (cavity) {
    for (SurfaceId s = 0; s < b.num_surfaces(); ++s) a.volumes[0].surfaces.push_back({so + s, true});
  } else {
    for (Volume v : b.volumes) {
      for (SurfaceUse& u : v.surfaces) u.surface += so;
      a.volumes.push_back(v);
    }
  }
  finalize_brep(a, {.source = "append"});
  return a;
}

TEST(Measure, Box) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 2, 3), 2);
  const BRepQuery q(b);
  const BRepStats st = measure_brep(b, q);
  EXPECT_NEAR(st.diagonal, std::sqrt(14.0), 1e-12);
  EXPECT_NEAR(st.total_volume, 6.0, 1e-12);
  EXPECT_EQ(st.triangles, 6 * 2 * 2 * 2);
  EXPECT_EQ(st.max_vertex_valence, 3);
  EXPECT_EQ(st.max_valence_vertex, 0);
  // The shortest curves (length 1, along x) tie with the thin wall across x: curves win the tie.
  EXPECT_NEAR(st.smallest_feature.size, 1.0, 1e-12);
  EXPECT_EQ(st.smallest_feature.kind, "short curve");
  EXPECT_EQ(st.smallest_feature.a, (EntityRef{Dim::Curve, 0}));
  EXPECT_NEAR(st.smallest_feature.where.x(), 0.5, 1e-12);
  for (VertexId v = 0; v < b.num_vertices(); ++v) EXPECT_EQ(vertex_valence(b, v), 3);
}

TEST(Measure, ThinWallAroundCavity) {
  const BRep b =
      append(box_brep(Vec3(0, 0, 0), Vec3(3, 3, 3), 3), box_brep(Vec3(0.05, 0.1, 0.1), Vec3(2.8, 2.9, 2.9), 3), true);
  const BRepQuery q(b);
  const BRepStats st = measure_brep(b, q);
  EXPECT_NEAR(st.total_volume, 27.0 - 2.75 * 2.8 * 2.8, 1e-12);
  EXPECT_NEAR(st.smallest_feature.size, 0.05, 1e-12);
  EXPECT_EQ(st.smallest_feature.kind, "thin wall");
  // Between the outer face x = 0 (surface 0) and the cavity's face x = 0.05 (surface 6).
  EXPECT_EQ(st.smallest_feature.a.dim, Dim::Surface);
  EXPECT_EQ(std::min(st.smallest_feature.a.id, st.smallest_feature.b.id), 0);
  EXPECT_EQ(std::max(st.smallest_feature.a.id, st.smallest_feature.b.id), 6);
  EXPECT_NEAR(st.smallest_feature.where.x(), 0.025, 1e-12);
}

TEST(Measure, NarrowGapBetweenVolumes) {
  const BRep b = append(box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 2), box_brep(Vec3(1.02, 0, 0), Vec3(2, 1, 1), 2), false);
  ASSERT_EQ(b.num_volumes(), 2);
  const BRepQuery q(b);
  const BRepStats st = measure_brep(b, q);
  EXPECT_NEAR(st.smallest_feature.size, 0.02, 1e-12);
  EXPECT_EQ(st.smallest_feature.kind, "narrow gap");
  EXPECT_EQ(std::min(st.smallest_feature.a.id, st.smallest_feature.b.id), 1);  // x = 1 of box 0
  EXPECT_EQ(std::max(st.smallest_feature.a.id, st.smallest_feature.b.id), 6);  // x = 1.02 of box 1
}

TEST(Measure, ValenceOfAssembly) {
  const BRep b = two_box_brep();
  const BRepQuery q(b);
  const BRepStats st = measure_brep(b, q);
  EXPECT_EQ(st.max_vertex_valence, 4);
  EXPECT_EQ(b.vertex_point(st.max_valence_vertex).x(), 1.0);
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    EXPECT_EQ(vertex_valence(b, v), b.vertex_point(v).x() == 1.0 ? 4 : 3);
  }
  EXPECT_NEAR(st.total_volume, 2.0, 1e-12);
  EXPECT_NEAR(st.smallest_feature.size, 1.0, 1e-12);
}

TEST(Measure, FeaturesPerEntitySortedAndBelowACellSize) {
  // The cavity box: outer walls 0.05 (x), 0.1 (y, z) thick; curves 3 (outer) and 2.75..2.8 (cavity).
  const BRep b =
      append(box_brep(Vec3(0, 0, 0), Vec3(3, 3, 3), 3), box_brep(Vec3(0.05, 0.1, 0.1), Vec3(2.8, 2.9, 2.9), 3), true);
  const BRepQuery q(b);
  const BRepStats st = measure_brep(b, q);
  // One feature per curve and per surface, sorted, the first being the smallest feature.
  ASSERT_EQ(st.features.size(), static_cast<std::size_t>(b.num_curves() + b.num_surfaces()));
  EXPECT_TRUE(std::is_sorted(st.features.begin(), st.features.end(), smaller_feature));
  EXPECT_EQ(st.features.front().a, st.smallest_feature.a);
  EXPECT_DOUBLE_EQ(st.features.front().size, st.smallest_feature.size);
  // Below 0.075: the two x walls (outer x = 0 and cavity x = 0.05), nothing else.
  const auto thin = features_below(st, 0.075);
  ASSERT_EQ(thin.size(), 2u);
  for (const FeatureSize& f : thin) {
    EXPECT_EQ(f.kind, "thin wall");
    EXPECT_NEAR(f.size, 0.05, 1e-12);
  }
  // Below 0.15: also the four walls 0.1 thick (y = 0 | 0.1, y = 2.9 | 3 and the same in z), two
  // surfaces each; the x = 2.8 | 3 wall is 0.2 thick.
  EXPECT_EQ(features_below(st, 0.15).size(), 10u);
  EXPECT_TRUE(features_below(st, 0.01).empty());
  // Every entity is listed below a size larger than the model.
  EXPECT_EQ(features_below(st, 100.0).size(), st.features.size());
}

TEST(Measure, FeatureOfAnEntity) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 2, 3), 2);
  const BRepQuery q(b);
  const BRepStats st = measure_brep(b, q);
  for (CurveId c = 0; c < b.num_curves(); ++c)
    EXPECT_NEAR(feature_of(b, st, {Dim::Curve, c}), curve_length(b, c), 1e-12);
  // A vertex: the smallest of its curves (1, 2, 3) and of its surfaces (each 1 wide or 1 thick).
  for (VertexId v = 0; v < b.num_vertices(); ++v) EXPECT_NEAR(feature_of(b, st, {Dim::Vertex, v}), 1.0, 1e-12);
  // The volume: its thinnest direction (x, 1).
  EXPECT_NEAR(feature_of(b, st, {Dim::Volume, 0}), 1.0, 1e-12);
  // The 2 x 3 faces (x = 0 and x = 1): 1 thick across the material, 2 wide.
  for (SurfaceId s = 0; s < b.num_surfaces(); ++s) EXPECT_LE(feature_of(b, st, {Dim::Surface, s}), 2.0 + 1e-12);
  EXPECT_TRUE(std::isinf(feature_of(b, st, {Dim::Curve, 999})));
}

}  // namespace
}  // namespace hexembed
