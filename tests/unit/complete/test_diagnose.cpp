// Tests of complete/diagnose.cpp: hexes left below the quality target are grouped in regions, each
// named by the entity at its worst corner with the configuration there (on a box every dihedral
// angle and every angle between curves at a vertex is 90 degrees).
#include "hexembed/complete/diagnose.hpp"

#include "hexembed/brep/primitives.hpp"
#include "hexembed/complete/adjacency.hpp"
#include "hexembed/mesh/structured.hpp"
#include "hexembed/quality/metrics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace hexembed {
namespace {

std::vector<double> scaled_jacobians(const HexMesh& m) {
  std::vector<double> sj(m.hexes.size());
  for (std::size_t h = 0; h < sj.size(); ++h) sj[h] = hex_scaled_jacobian(hex_points(m, static_cast<Index>(h)));
  return sj;
}

/// Node (i, j, k) of structured_box_mesh with n cells along each axis.
Index grid_node(int n, int i, int j, int k) { return static_cast<Index>(i + (n + 1) * (j + (n + 1) * k)); }

TEST(Diagnose, EveryRegionBelowTheTargetIsNamedWithItsConfiguration) {
  const int n = 6;
  const Vec3 lo(0, 0, 0), hi(6, 6, 6);
  const BRep b = box_brep(lo, hi);
  const BRepQuery q(b);
  HexMesh m = structured_box_mesh(lo, hi, {n, n, n});
  // Three bad places far apart: next to the vertex at the origin, next to the curve along x at
  // y = z = 6, and under the surface x = 6; each an interior node pushed towards the boundary.
  m.nodes[static_cast<std::size_t>(grid_node(n, 1, 1, 1))] = Vec3(0.35, 0.35, 0.35);
  m.nodes[static_cast<std::size_t>(grid_node(n, 3, 5, 5))] = Vec3(3.0, 5.7, 5.7);
  m.nodes[static_cast<std::size_t>(grid_node(n, 5, 3, 1))] = Vec3(5.8, 3.6, 1.5);
  const std::vector<double> sj = scaled_jacobians(m);
  const double target = 0.3;
  const std::vector<LowQualityRegion> r = explain_low_quality(q, m, sj, target);
  const auto below = std::count_if(sj.begin(), sj.end(), [&](double v) { return v < target; });
  ASSERT_GT(below, 0);
  ASSERT_EQ(r.size(), 3u) << "three separate places";
  EXPECT_EQ(r[0].where.at, (EntityRef{Dim::Vertex, 0})) << "the region at the origin, the largest, first";
  std::int64_t counted = 0;
  for (const LowQualityRegion& g : r) {
    counted += g.where.hexes;
    ASSERT_NE(g.where.worst_hex, kNone);
    EXPECT_DOUBLE_EQ(g.where.worst, sj[static_cast<std::size_t>(g.where.worst_hex)]);
    EXPECT_LT(g.where.worst, target);
    EXPECT_FALSE(g.reason.empty());
    // The worst corner's node is a node of the worst hex; its owner is named in the reason.
    if (g.corner_at.dim == Dim::None) continue;
    const auto& hex = m.hexes[static_cast<std::size_t>(g.where.worst_hex)];
    EXPECT_TRUE(std::any_of(hex.begin(), hex.end(),
                            [&](Index v) { return m.node_owner[static_cast<std::size_t>(v)] == g.corner_at; }));
    EXPECT_NE(g.reason.find(std::string(dim_name(g.corner_at.dim))), std::string::npos) << g.reason;
    EXPECT_GE(g.hexes_at_node, 1);
    if (g.corner_at.dim == Dim::Curve || g.corner_at.dim == Dim::Vertex)
      EXPECT_NEAR(g.dihedral_deg, 90.0, 1.0) << g.reason;
    if (g.corner_at.dim == Dim::Vertex) EXPECT_NEAR(g.curve_angle_deg, 90.0, 1.0) << g.reason;
    if (g.corner_at.dim == Dim::Volume)
      EXPECT_NE(g.reason.find("8 hexes share the node"), std::string::npos) << "a regular interior node: " << g.reason;
  }
  EXPECT_EQ(counted, below) << "every hex below the target is in a region";
}

TEST(Diagnose, NothingBelowTheTargetGivesNoRegionAndAWrongSizeThrows) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const BRepQuery q(b);
  const HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), {3, 3, 3});
  EXPECT_TRUE(explain_low_quality(q, m, scaled_jacobians(m), 0.3).empty());
  EXPECT_THROW(explain_low_quality(q, m, std::vector<double>(2, 1.0), 0.3), std::invalid_argument);
}

}  // namespace
}  // namespace hexembed
