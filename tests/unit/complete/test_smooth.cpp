// Tests of complete/smooth.cpp: tangled meshes are untangled, the worst scaled Jacobian rises to the
// target, nodes stay on their entities, and the result does not depend on the thread count.
#include "hexembed/complete/smooth.hpp"

#include "hexembed/brep/primitives.hpp"
#include "hexembed/mesh/structured.hpp"
#include "hexembed/quality/mesh_quality.hpp"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <random>

namespace hexembed {
namespace {

/// A box mesh with its interior nodes (and surface nodes within their planes) scrambled.
HexMesh scrambled_box(const Vec3& lo, const Vec3& hi, double amount, unsigned seed) {
  HexMesh m = structured_box_mesh(lo, hi, {5, 5, 5});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-amount, amount);
  for (std::size_t n = 0; n < m.nodes.size(); ++n)
    if (m.node_owner[n].dim == Dim::Volume) m.nodes[n] += Vec3(d(rng), d(rng), d(rng));
  return m;
}

TEST(Smooth, UntanglesAScrambledBox) {
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh m = scrambled_box(lo, hi, 0.25, 3);  // an edge is 0.2: many hexes inverted
  const MeshQuality before = measure_quality(m);
  ASSERT_GT(before.inverted, 0);
  const auto fixed = m.nodes;
  SmoothOptions o;
  o.min_quality = 0.5;
  const SmoothReport r = smooth_mesh(q, m, o);
  const MeshQuality after = measure_quality(m);
  EXPECT_EQ(after.inverted, 0) << r.iterations << " sweeps, " << r.moves << " moves";
  EXPECT_GE(after.min_scaled_jacobian, 0.5);
  EXPECT_TRUE(r.reached);
  EXPECT_NEAR(r.final_min, after.min_scaled_jacobian, 1e-12);
  EXPECT_LT(r.initial_min, 0.0);
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    const EntityRef ow = m.node_owner[n];
    if (ow.dim == Dim::Vertex) EXPECT_EQ(m.nodes[n], fixed[n]);
    if (ow.dim == Dim::Surface) EXPECT_LT(q.closest_on_surface(ow.id, m.nodes[n]).distance, 1e-9);
    if (ow.dim == Dim::Curve) EXPECT_LT(q.closest_on_curve(ow.id, m.nodes[n]).distance, 1e-9);
  }
}

TEST(Smooth, SameNodesWithOneThread) {
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh many = scrambled_box(lo, hi, 0.2, 11);
  HexMesh one = many;
  smooth_mesh(q, many);
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    smooth_mesh(q, one);
  }
  EXPECT_EQ(many.nodes, one.nodes);
}

TEST(Smooth, GoodMeshIsLeftAlone) {
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh m = structured_box_mesh(lo, hi, {3, 3, 3});
  const auto nodes = m.nodes;
  const SmoothReport r = smooth_mesh(q, m);
  EXPECT_EQ(r.iterations, 0);
  EXPECT_TRUE(r.reached);
  EXPECT_EQ(m.nodes, nodes);
}

TEST(Smooth, CurveNodesKeepTheirOrderAndPartOfTheirGap) {
  // A scrambled box: the untangler is free to move curve nodes along the box edges; none may pass
  // or fall onto its neighbour on the curve (each line keeps >= 30 % of its length before).
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh m = scrambled_box(lo, hi, 0.3, 11);
  ASSERT_FALSE(m.lines.empty());
  std::vector<double> before;
  std::vector<Vec3> dir;
  for (const auto& l : m.lines) {
    const Vec3 d = m.nodes[static_cast<std::size_t>(l[1])] - m.nodes[static_cast<std::size_t>(l[0])];
    before.push_back(d.norm());
    dir.push_back(d.normalized());
  }
  SmoothOptions o;
  o.min_quality = 0.9;  // out of reach: the smoother runs its sweeps and restarts
  smooth_mesh(q, m, o);
  for (std::size_t i = 0; i < m.lines.size(); ++i) {
    const Vec3 d = m.nodes[static_cast<std::size_t>(m.lines[i][1])] - m.nodes[static_cast<std::size_t>(m.lines[i][0])];
    EXPECT_GE(d.norm(), 0.3 * before[i] - 1e-12) << "line " << i;
    EXPECT_GT(d.dot(dir[i]), 0.0) << "line " << i << " turned round";
  }
}

}  // namespace
}  // namespace hexembed
