// Tests of complete/project.cpp: after projection vertex nodes sit on their vertices, curve nodes on
// their curves at equal arc-length steps, surface nodes on their surfaces.
#include "hexembed/complete/project.hpp"

#include "hexembed/complete/pillow.hpp"
#include "hexembed/quality/mesh_quality.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/primitives.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/mesh/structured.hpp"
#include "support_complete.hpp"

#include <gtest/gtest.h>

#include <random>

namespace hexembed {
namespace {

TEST(Project, PerturbedBoxGoesBackOntoItsGeometry) {
  const Vec3 lo(0, 0, 0), hi(2, 1, 1);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh m = structured_box_mesh(lo, hi, {8, 4, 4});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> d(-0.08, 0.08);
  for (auto& p : m.nodes) p += Vec3(d(rng), d(rng), d(rng));
  const ProjectReport r = project_boundary(q, m);
  EXPECT_GT(r.max_vertex_move, 0.0);
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    const EntityRef o = m.node_owner[n];
    const Vec3& p = m.nodes[n];
    if (o.dim == Dim::Vertex) EXPECT_NEAR((p - b.vertex_point(o.id)).norm(), 0.0, 1e-12);
    if (o.dim == Dim::Curve) EXPECT_NEAR(q.closest_on_curve(o.id, p).distance, 0.0, 1e-9);
    if (o.dim == Dim::Surface) EXPECT_NEAR(q.closest_on_surface(o.id, p).distance, 0.0, 1e-9);
  }
  // Curve 0 runs along x over 8 edges: its nodes, in node (= chain) order, increase along it and
  // sit half way between the equal steps x = 0.25 k and their perturbed positions (within 0.04).
  std::vector<double> xs;
  for (std::size_t n = 0; n < m.nodes.size(); ++n)
    if (m.node_owner[n] == EntityRef{Dim::Curve, 0}) xs.push_back(m.nodes[n].x());
  ASSERT_EQ(xs.size(), 7u);
  for (std::size_t k = 0; k < xs.size(); ++k) {
    EXPECT_NEAR(xs[k], 0.25 * static_cast<double>(k + 1), 0.04 + 1e-12);
    if (k > 0) EXPECT_GT(xs[k], xs[k - 1]);
  }
}

TEST(Project, StaircaseOfAPyramidEndsOnTheFacets) {
  const BRep b = generate_model("pyramid4");
  const BRepQuery q(b);
  HexMesh m = test::base_mesh(b, 20);
  project_boundary(q, m);
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    const EntityRef o = m.node_owner[n];
    if (o.dim == Dim::Curve) EXPECT_LT(q.closest_on_curve(o.id, m.nodes[n]).distance, 1e-9);
    if (o.dim == Dim::Surface) EXPECT_LT(q.closest_on_surface(o.id, m.nodes[n]).distance, 1e-9);
  }
}

TEST(Project, CurvePointAtArcLength) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(2, 1, 1));
  EXPECT_NEAR((curve_point_at(b, 0, 0.5) - Vec3(0.5, 0, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((curve_point_at(b, 0, -1) - Vec3(0, 0, 0)).norm(), 0.0, 1e-12);  // clamped
  EXPECT_NEAR((curve_point_at(b, 0, 5) - Vec3(2, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(Project, MeshOfAnotherBRepIsRefused) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const BRepQuery q(b);
  HexMesh m = structured_lattice_mesh({std::vector<double>{0, 1, 2}, {0, 1}, {0, 1}}, {0, 1}, {1, 1, 1});
  EXPECT_THROW(project_boundary(q, m), InvalidInput);
}

// The guarded interior relaxation (Step 4 with guard_volume_relax): in one round no hex falls
// below min(floor, the worst scaled Jacobian before the round among the hexes sharing a node with
// it); over all rounds the worst never falls below min(worst before, floor). The sheeted L-bracket
// has a re-entrant edge, where the plain Laplacian pulls the nodes next to the curve into the notch.
TEST(Project, GuardedRelaxationKeepsEveryHexWithinItsAllowance) {
  const BRep b = generate_model("lbracket");
  const BRepQuery q(b);
  HexMesh sheeted = test::base_mesh(b, 12);
  pillow_surfaces(sheeted);
  pillow_curves(sheeted);
  auto sj_of = [](const HexMesh& m) { return measure_quality(m).scaled_jacobian; };
  auto project = [&](int iterations, bool guard, double floor) {
    HexMesh m = sheeted;
    ProjectOptions o;
    o.volume_relax_iterations = iterations;
    o.guard_volume_relax = guard;
    o.guard_floor = floor;
    project_boundary(q, m, o);
    return m;
  };
  const HexMesh projected = project(0, false, 0.0);  // projected, not relaxed
  const std::vector<double> before = sj_of(projected);
  const double worst_before = *std::min_element(before.begin(), before.end());
  // Per hex, the worst before among the hexes sharing a node with it.
  std::vector<double> node_low(projected.nodes.size(), 1.0), near_low(before.size(), 1.0);
  for (std::size_t h = 0; h < before.size(); ++h)
    for (Index k : projected.hexes[h])
      node_low[static_cast<std::size_t>(k)] = std::min(node_low[static_cast<std::size_t>(k)], before[h]);
  for (std::size_t h = 0; h < before.size(); ++h)
    for (Index k : projected.hexes[h]) near_low[h] = std::min(near_low[h], node_low[static_cast<std::size_t>(k)]);
  // The plain relaxation takes hexes below that: what the guard is for.
  {
    const std::vector<double> plain = sj_of(project(20, false, 0.0));
    int worse = 0;
    for (std::size_t h = 0; h < before.size(); ++h) worse += plain[h] < std::min(near_low[h], 0.0) - 1e-12 ? 1 : 0;
    EXPECT_GT(worse, 0);
  }
  for (double floor : {0.0, 0.2}) {
    const std::vector<double> one = sj_of(project(1, true, floor));
    for (std::size_t h = 0; h < before.size(); ++h)
      EXPECT_GE(one[h], std::min(near_low[h], floor) - 1e-12) << "hex " << h << " at floor " << floor;
    const HexMesh m = project(20, true, floor);
    const std::vector<double> after = sj_of(m);
    EXPECT_GE(*std::min_element(after.begin(), after.end()), std::min(worst_before, floor) - 1e-12);
    int moved = 0;
    for (std::size_t n = 0; n < m.nodes.size(); ++n) moved += m.nodes[n] != projected.nodes[n] ? 1 : 0;
    EXPECT_GT(moved, 0) << "the guarded relaxation still moves nodes";
  }
}

}  // namespace
}  // namespace hexembed
