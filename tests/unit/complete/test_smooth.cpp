// Tests of complete/smooth.cpp: tangled meshes are untangled, the worst scaled Jacobian rises to the
// target, nodes stay on their entities, and the result does not depend on the thread count.
#include "hexembed/complete/smooth.hpp"

#include "hexembed/brep/primitives.hpp"
#include "hexembed/mesh/structured.hpp"
#include "hexembed/quality/mesh_quality.hpp"

#include <gtest/gtest.h>

#include <map>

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

/// Per hex edge (a, b) with a < b, its length in `m`.
std::map<std::pair<Index, Index>, double> hex_edge_lengths(const HexMesh& m) {
  static constexpr int kEdges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                        {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  std::map<std::pair<Index, Index>, double> out;
  for (const auto& h : m.hexes)
    for (const auto& e : kEdges) {
      const Index a = h[static_cast<std::size_t>(e[0])], b = h[static_cast<std::size_t>(e[1])];
      out[{std::min(a, b), std::max(a, b)}] =
          (m.nodes[static_cast<std::size_t>(a)] - m.nodes[static_cast<std::size_t>(b)]).norm();
    }
  return out;
}

/// How many hex edges of `m` ended shorter than `fraction` of their length in `before`.
int edges_shrunk_below(const HexMesh& m, const std::map<std::pair<Index, Index>, double>& before, double fraction) {
  int n = 0;
  for (const auto& [e, len] : hex_edge_lengths(m)) n += len < fraction * before.at(e) - 1e-12 ? 1 : 0;
  return n;
}

TEST(Smooth, NoHexEdgeShrinksBelowItsFloor) {
  // The scaled Jacobian does not see a hex flattened into a pancake; the edge floor does. On a
  // scrambled box driven hard (a target out of reach), no edge ends below 10 % of its length
  // before, while with the floor off some do.
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  SmoothOptions o;
  o.min_quality = 0.9;
  o.max_kicks = 0;  // restarts move nodes to their neighbours' mean, outside the optimiser's rules
  HexMesh m = scrambled_box(lo, hi, 0.3, 11);
  const auto before = hex_edge_lengths(m);
  smooth_mesh(q, m, o);
  EXPECT_EQ(edges_shrunk_below(m, before, o.min_edge_fraction), 0);
  HexMesh free = scrambled_box(lo, hi, 0.3, 11);
  SmoothOptions off = o;
  off.min_edge_fraction = 0.0;
  smooth_mesh(q, free, off);
  EXPECT_GT(edges_shrunk_below(free, before, o.min_edge_fraction), 0) << "the case no longer needs the floor";
}

}  // namespace
}  // namespace hexembed
