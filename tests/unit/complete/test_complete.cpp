// Integration of complete/complete.cpp on the project's generated models: the final mesh keeps the
// topology of the B-Rep (independent verifier), its nodes lie on their geometry, no hex is inverted
// and the worst scaled Jacobian clears 0.2 (the completion acceptance's threshold).
#include "hexembed/complete/complete.hpp"

#include "hexembed/quality/mesh_quality.hpp"
#include "hexembed/verify/verify.hpp"
#include "support_complete.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hexembed {
namespace {

class CompleteModel : public ::testing::TestWithParam<const char*> {};

TEST_P(CompleteModel, FinalMeshIsEquivalentOnTheGeometryAndValid) {
  const BRep b = generate_model(GetParam());
  const BRepQuery q(b);
  HexMesh m = test::base_mesh(b, 20);
  const Index base_hexes = m.num_hexes();
  const CompleteReport r = complete_mesh(q, m);
  EXPECT_GT(m.num_hexes(), base_hexes);
  EXPECT_EQ(r.pillow.new_hexes, m.num_hexes() - base_hexes);
  VerifyOptions vo;
  vo.match_by_geometry = false;
  vo.max_distance_cells = 1e-6;  // on the facets of its own B-Rep
  vo.min_scaled_jacobian = 0.2;
  const VerifyReport v = verify_against_brep(m, b, q, vo);
  EXPECT_TRUE(v.ok()) << v.failures[0];
  const MeshQuality mq = measure_quality(m);
  EXPECT_EQ(mq.inverted, 0);
  EXPECT_GE(mq.min_scaled_jacobian, 0.2);
  EXPECT_NEAR(r.smooth.final_min, mq.min_scaled_jacobian, 1e-12);
}

INSTANTIATE_TEST_SUITE_P(Generated, CompleteModel, ::testing::Values("lbracket", "pyramid4", "cshape"));

TEST(Complete, WithoutSheetsTheBoundaryHexesStay) {
  const BRep b = generate_model("lbracket");
  const BRepQuery q(b);
  HexMesh m = test::base_mesh(b, 12);
  const Index hexes = m.num_hexes();
  CompleteOptions o;
  o.pillow = PillowMode::None;
  const CompleteReport r = complete_mesh(q, m, o);
  EXPECT_EQ(m.num_hexes(), hexes);
  EXPECT_EQ(r.pillow.new_hexes, 0);
}

// A completion that leaves hexes inverted runs again with the guarded interior relaxation and
// keeps the better attempt; with the retry off, the first attempt is what the mesh holds.
TEST(Complete, HexesLeftInvertedGetASecondAttemptWithTheGuardedRelaxation) {
  const BRep b = generate_model("pyramid4");
  const BRepQuery q(b);
  const HexMesh base = test::base_mesh(b, 10);
  CompleteOptions o;
  o.pillow = PillowMode::None;  // the apex hexes stay inverted without sheets
  o.retry_guarded = false;
  HexMesh first = base;
  const CompleteReport r1 = complete_mesh(q, first, o);
  ASSERT_LE(r1.smooth.final_min, 0.0) << "the first attempt must leave hexes inverted for this test";
  EXPECT_TRUE(std::isnan(r1.first_attempt_min));
  EXPECT_FALSE(r1.guarded);
  o.retry_guarded = true;
  HexMesh second = base;
  const CompleteReport r2 = complete_mesh(q, second, o);
  EXPECT_DOUBLE_EQ(r2.first_attempt_min, r1.smooth.final_min) << "the first attempt is the same";
  EXPECT_GE(r2.smooth.final_min, r1.smooth.final_min);
  EXPECT_NEAR(measure_quality(second).min_scaled_jacobian, r2.smooth.final_min, 1e-12);
  if (!r2.guarded) {
    for (std::size_t n = 0; n < first.nodes.size(); ++n) EXPECT_EQ(second.nodes[n], first.nodes[n]);
  }
}

}  // namespace
}  // namespace hexembed
