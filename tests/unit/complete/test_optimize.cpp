// Tests of complete/optimize.cpp: tangled meshes with a fixed boundary are untangled, the quality
// phase raises the worst scaled Jacobian, nodes stay on their entities (vertex nodes fixed), and
// the result does not depend on the thread count.
#include "hexembed/complete/optimize.hpp"

#include "hexembed/brep/primitives.hpp"
#include "hexembed/complete/pillow.hpp"
#include "hexembed/complete/project.hpp"
#include "hexembed/mesh/structured.hpp"
#include "hexembed/quality/mesh_quality.hpp"
#include "support_complete.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <random>

namespace hexembed {
namespace {

/// A box mesh with its interior nodes scrambled by up to `amount` along each axis.
HexMesh scrambled_box(const Vec3& lo, const Vec3& hi, std::array<int, 3> n, double amount, unsigned seed) {
  HexMesh m = structured_box_mesh(lo, hi, n);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> d(-amount, amount);
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if (m.node_owner[i].dim == Dim::Volume) m.nodes[i] += Vec3(d(rng), d(rng), d(rng));
  return m;
}

/// Every node on its entity: vertex nodes where they were, curve and surface nodes on the facets.
void expect_on_entities(const BRepQuery& q, const HexMesh& m, const std::vector<Vec3>& before) {
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    const EntityRef o = m.node_owner[n];
    if (o.dim == Dim::Vertex) EXPECT_EQ(m.nodes[n], before[n]) << "vertex node " << n << " moved";
    if (o.dim == Dim::Curve) EXPECT_LT(q.closest_on_curve(o.id, m.nodes[n]).distance, 1e-9) << "node " << n;
    if (o.dim == Dim::Surface) EXPECT_LT(q.closest_on_surface(o.id, m.nodes[n]).distance, 1e-9) << "node " << n;
  }
}

TEST(Optimize, UntanglesAScrambledBox) {
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh m = scrambled_box(lo, hi, {5, 5, 5}, 0.25, 3);  // an edge is 0.2: many hexes inverted
  const MeshQuality before = measure_quality(m);
  ASSERT_GT(before.inverted, 10);
  const auto start = m.nodes;
  OptimizeOptions o;
  o.min_quality = 0.5;
  const OptimizeReport r = optimize_mesh(q, m, o);
  const MeshQuality after = measure_quality(m);
  EXPECT_EQ(after.inverted, 0);
  EXPECT_EQ(r.initial_inverted, before.inverted);
  EXPECT_EQ(r.final_inverted, 0);
  EXPECT_GE(after.min_scaled_jacobian, 0.5) << "a box has room for a good mesh";
  EXPECT_TRUE(r.reached);
  EXPECT_NEAR(r.final_min, after.min_scaled_jacobian, 1e-12);
  EXPECT_NEAR(r.final_mean, after.mean_scaled_jacobian, 1e-12);
  EXPECT_GT(r.untangle_rounds, 0);
  expect_on_entities(q, m, start);
}

TEST(Optimize, UntanglesAFoldAcrossSeveralLayers) {
  // The interior nodes of one layer pushed two layers further along x: a fold through three
  // layers of hexes, with the boundary (all of it) fixed in its place or on its plane.
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh m = structured_box_mesh(lo, hi, {8, 8, 8});
  for (std::size_t i = 0; i < m.nodes.size(); ++i)
    if (m.node_owner[i].dim == Dim::Volume && std::abs(m.nodes[i].x() - 0.25) < 1e-9) m.nodes[i].x() += 0.3;
  const MeshQuality before = measure_quality(m);
  ASSERT_GT(before.inverted, 30);
  const auto start = m.nodes;
  const OptimizeReport r = optimize_mesh(q, m);
  EXPECT_EQ(measure_quality(m).inverted, 0);
  EXPECT_GE(r.final_min, 0.3);
  expect_on_entities(q, m, start);
}

TEST(Optimize, QualityPhaseRaisesTheWorstValue) {
  // A valid but poor box mesh (no hex inverted): only the quality phase runs, and it raises the
  // worst scaled Jacobian well above where it started.
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh m = scrambled_box(lo, hi, {5, 5, 5}, 0.07, 5);
  const MeshQuality before = measure_quality(m);
  ASSERT_EQ(before.inverted, 0);
  ASSERT_LT(before.min_scaled_jacobian, 0.5);
  const auto start = m.nodes;
  const OptimizeReport r = optimize_mesh(q, m);
  EXPECT_EQ(r.untangle_rounds, 0);
  EXPECT_GT(r.quality_rounds, 0);
  EXPECT_GT(r.final_min, before.min_scaled_jacobian + 0.2);
  EXPECT_GE(r.final_mean, before.mean_scaled_jacobian);
  expect_on_entities(q, m, start);
}

TEST(Optimize, GoodMeshIsLeftAlone) {
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh m = structured_box_mesh(lo, hi, {3, 3, 3});
  const auto nodes = m.nodes;
  const OptimizeReport r = optimize_mesh(q, m);
  EXPECT_EQ(r.regions, 0);
  EXPECT_EQ(r.evaluations, 0);
  EXPECT_TRUE(r.reached);
  EXPECT_EQ(m.nodes, nodes);
}

TEST(Optimize, NoIterationsMeansNoChange) {
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh m = scrambled_box(lo, hi, {4, 4, 4}, 0.25, 3);
  const auto nodes = m.nodes;
  OptimizeOptions o;
  o.max_iterations = 0;
  const OptimizeReport r = optimize_mesh(q, m, o);
  EXPECT_EQ(m.nodes, nodes);
  EXPECT_EQ(r.final_min, r.initial_min);
}

/// The generated cylinder's base mesh with its sheets, projected: curved surfaces and closed
/// curves, and hexes below the target at the rims.
HexMesh projected_cylinder(const BRep& b, const BRepQuery& q) {
  HexMesh m = test::base_mesh(b, 16);
  pillow_surfaces(m);
  pillow_curves(m);
  project_boundary(q, m);
  return m;
}

TEST(Optimize, NodesStayOnCurvedSurfacesAndCurves) {
  const BRep b = generate_model("cylinder");
  const BRepQuery q(b);
  HexMesh m = projected_cylinder(b, q);
  const auto start = m.nodes;
  const OptimizeReport r = optimize_mesh(q, m);
  ASSERT_GT(r.free_nodes, 0);
  EXPECT_EQ(r.final_inverted, 0);
  EXPECT_GE(r.final_min, r.initial_min);
  std::size_t moved_on_curves = 0, moved_on_surfaces = 0;
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    if ((m.nodes[n] - start[n]).norm() < 1e-6) continue;
    moved_on_curves += m.node_owner[n].dim == Dim::Curve ? 1 : 0;
    moved_on_surfaces += m.node_owner[n].dim == Dim::Surface ? 1 : 0;
  }
  EXPECT_GT(moved_on_curves, 0u) << "curve nodes slide along their curves";
  EXPECT_GT(moved_on_surfaces, 0u) << "surface nodes slide on their surfaces";
  expect_on_entities(q, m, start);
}

TEST(Optimize, SameNodesWithOneThreadAsWithTwo) {
  // Untangling and quality on a scrambled box, and the quality phase on the cylinder: the node
  // coordinates agree to the bit.
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  const BRep cyl = generate_model("cylinder");
  const BRepQuery cq(cyl);
  HexMesh box_two = scrambled_box(lo, hi, {6, 6, 6}, 0.2, 11), box_one = box_two;
  HexMesh cyl_two = projected_cylinder(cyl, cq), cyl_one = cyl_two;
  {
    tbb::global_control two(tbb::global_control::max_allowed_parallelism, 2);
    optimize_mesh(q, box_two);
    optimize_mesh(cq, cyl_two);
  }
  {
    tbb::global_control single(tbb::global_control::max_allowed_parallelism, 1);
    optimize_mesh(q, box_one);
    optimize_mesh(cq, cyl_one);
  }
  EXPECT_EQ(box_two.nodes, box_one.nodes);
  EXPECT_EQ(cyl_two.nodes, cyl_one.nodes);
}

TEST(Optimize, StatusComesFromEachPhase) {
  const Vec3 lo(0, 0, 0), hi(1, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh m = scrambled_box(lo, hi, {5, 5, 5}, 0.25, 3);
  std::vector<OptimizeStatus> seen;
  std::vector<std::string> phases;
  OptimizeOptions o;
  o.min_quality = 0.8;  // out of reach of the untangling alone: the quality phase runs too
  o.status = [&](const OptimizeStatus& s) {
    seen.push_back(s);
    phases.emplace_back(s.phase);
  };
  optimize_mesh(q, m, o);
  ASSERT_GE(seen.size(), 2u);
  EXPECT_EQ(phases.front(), "untangle");
  EXPECT_EQ(phases.back(), "optimise quality");
  EXPECT_EQ(seen.back().done, seen.back().total);
  EXPECT_EQ(seen.back().inverted, 0);
  EXPECT_GT(seen.back().worst, 0.0);
}

}  // namespace
}  // namespace hexembed
