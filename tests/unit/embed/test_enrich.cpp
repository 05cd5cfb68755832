// Local enrichment (embed/enrich.hpp): the four embedding stages of section 4 on an adaptive grid,
// and refinement where an embedding fails. The meshes are judged by the independent verifier.
#include "hexembed/embed/enrich.hpp"

#include "hexembed/cad/generate.hpp"
#include "hexembed/mesh/from_embedding.hpp"
#include "hexembed/verify/verify.hpp"

#include <gtest/gtest.h>

using namespace hexembed;

namespace {

/// The uniform grid of `cells` along the model's longest side (the default grid placement).
Grid grid_of(const BRep& brep, std::int64_t cells) {
  GridOptions go;
  go.cells = cells;
  return make_grid(brep.points, {}, go);
}

VerifyReport verify(const BRep& brep, const BRepQuery& query, const Embedding& emb, HexMesh* mesh_out = nullptr) {
  const HexMesh mesh = mesh_from_embedding(brep, emb);
  VerifyOptions vo;
  vo.match_by_geometry = false;
  VerifyReport r = verify_against_brep(mesh, brep, query, vo);
  if (mesh_out) *mesh_out = mesh;
  return r;
}

std::string first(const EmbedReport& er, const VerifyReport& vr) {
  if (!er.failures.empty()) return er.failures.front().kind + ": " + er.failures.front().reason;
  return vr.failures.empty() ? std::string() : vr.failures.front();
}

}  // namespace

class EnrichGenerated : public ::testing::TestWithParam<std::string> {};

// Refined around the model's first vertex (two levels): the transition templates cross the
// model's surfaces, and the embedding stays topologically equivalent, with hexes of three sizes.
TEST_P(EnrichGenerated, RefinedAroundAVertexStaysEquivalent) {
  const std::string name = GetParam();
  ImportOptions io;
  io.cells = 20;
  const BRep brep = generate_model(name, io);
  const BRepQuery query(brep);
  const Grid base = grid_of(brep, 20);
  const Vec3 p = brep.num_vertices() > 0 ? brep.vertex_point(0) : brep.points.front();
  const Vec3 reach = Vec3::Constant(1.5 * base.spacing());
  const std::vector<RefineRequest> requests{{p - reach, p + reach, base.spacing() / 9.0}};
  EnrichOptions eo;
  eo.max_rounds = 0;
  const EnrichedEmbedding r = embed_enriched(query, base, requests, eo);
  ASSERT_EQ(r.rounds, 1);
  EXPECT_EQ(r.grid->deepest_level(), 2);
  HexMesh mesh;
  const VerifyReport vr = verify(brep, query, r.embedding, &mesh);
  EXPECT_TRUE(r.report.ok()) << name << ": " << first(r.report, vr);
  EXPECT_TRUE(vr.ok()) << name << ": " << first(r.report, vr);
  // Hexes of the base size, a third and a ninth of it are all in the mesh.
  std::set<int> levels;
  for (GridIndex c = 0; c < r.grid->num_cells(); ++c)
    if (r.embedding.cell_owner(c) >= 0) levels.insert(r.grid->cell_level(c));
  EXPECT_EQ(levels, (std::set<int>{0, 1, 2})) << name;
}

INSTANTIATE_TEST_SUITE_P(Generated, EnrichGenerated,
                         ::testing::Values("box", "pyramid4", "cshape", "cylinder", "lbracket", "two_boxes"));

// The C-shape's 0.6-wide gap and thin arms (paper Fig. 2) at 6 cells along its longest side: the
// uniform grid cannot separate them; rounds of refinement where the embedding fails do.
TEST(Enrich, FailuresAreRefinedUntilTheEmbeddingSucceeds) {
  ImportOptions io;
  io.cells = 6;
  const BRep brep = generate_model("cshape", io);
  const BRepQuery query(brep);
  const Grid base = grid_of(brep, 6);
  {
    Embedding uniform(base);
    const EmbedReport ur = embed_features(query, uniform);
    const VerifyReport uv = verify(brep, query, uniform);
    ASSERT_FALSE(ur.ok() && uv.ok()) << "the uniform grid must fail for this test to mean anything";
  }
  const EnrichedEmbedding r = embed_enriched(query, base, {});
  const VerifyReport vr = verify(brep, query, r.embedding);
  EXPECT_TRUE(r.report.ok()) << first(r.report, vr);
  EXPECT_TRUE(vr.ok()) << first(r.report, vr);
  EXPECT_GT(r.rounds, 1);
  EXPECT_GT(r.grid->deepest_level(), 0);
  ASSERT_EQ(r.failures_per_round.size(), static_cast<std::size_t>(r.rounds));
  EXPECT_EQ(r.failures_per_round.back(), r.report.failures.size());
}

TEST(Enrich, RequestsFromFailuresAskForAThirdOfTheLocalCell) {
  const Grid base(Vec3::Zero(), 1.0, {4, 4, 4});
  const BaseGrid grid(base);
  EmbedReport report;
  report.fail(grid, {Dim::Curve, 3}, "collision", Vec3(1.5, 2.5, 0.5), "test");
  report.fail(grid, {Dim::Curve, 4}, "collision", Vec3(2.5, 2.5, 0.5), "test");
  const auto requests = requests_from_failures(report, grid, 0.1);
  ASSERT_EQ(requests.size(), 2u);
  EXPECT_NEAR(requests[0].size, 1.0 / 3.0, 1e-12);
  EXPECT_NEAR((requests[0].lo - Vec3(-0.5, 0.5, -1.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((requests[0].hi - Vec3(3.5, 4.5, 2.5)).norm(), 0.0, 1e-12);
  // Already at the smallest size allowed: nothing to ask.
  EXPECT_TRUE(requests_from_failures(report, grid, 1.0).empty());
}
