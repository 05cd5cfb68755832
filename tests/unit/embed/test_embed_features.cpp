// Integration: the four embedding stages on the project's own generated models give meshes that the
// independent verifier finds topologically equivalent to the B-Rep (paper section 4).
#include "hexembed/cad/generate.hpp"
#include "hexembed/embed/embed_features.hpp"
#include "hexembed/mesh/from_embedding.hpp"
#include "hexembed/verify/verify.hpp"

#include <gtest/gtest.h>

#include "faceted_models.hpp"

#include <tbb/global_control.h>

using namespace hexembed;

namespace {

struct Outcome {
  EmbedReport report;
  VerifyReport verify;
  HexMesh mesh;
};

Outcome embed_and_verify_on(const BRep& brep, const Grid& grid) {
  const BRepQuery query(brep);
  Embedding emb(grid);
  Outcome r;
  r.report = embed_features(query, emb);
  r.mesh = mesh_from_embedding(brep, emb);
  VerifyOptions vo;
  vo.match_by_geometry = false;
  r.verify = verify_against_brep(r.mesh, brep, query, vo);
  return r;
}

Outcome embed_and_verify(const BRep& brep, std::int64_t cells) {
  GridOptions go;
  go.cells = cells;
  return embed_and_verify_on(brep, make_grid(brep.points, {}, go));
}

std::string first(const Outcome& r) {
  if (!r.report.failures.empty()) return r.report.failures.front().reason;
  return r.verify.failures.empty() ? std::string() : r.verify.failures.front();
}

}  // namespace

class EmbedGenerated : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(EmbedGenerated, TopologicallyEquivalent) {
  const auto& [name, cells] = GetParam();
  ImportOptions io;
  io.cells = cells;
  const BRep brep = generate_model(name, io);
  const Outcome r = embed_and_verify(brep, cells);
  EXPECT_TRUE(r.report.ok()) << name << " at " << cells << ": " << first(r);
  EXPECT_TRUE(r.verify.ok()) << name << " at " << cells << ": " << first(r);
  // Every B-Rep entity owns mesh entities of its own dimension.
  std::vector<int> quads(static_cast<std::size_t>(brep.num_surfaces()), 0);
  for (Index s : r.mesh.quad_surface) ++quads[static_cast<std::size_t>(s)];
  for (SurfaceId s = 0; s < brep.num_surfaces(); ++s) EXPECT_GT(quads[static_cast<std::size_t>(s)], 0) << "surface " << s;
  for (VertexId v = 0; v < brep.num_vertices(); ++v) EXPECT_NE(r.mesh.vertex_node[static_cast<std::size_t>(v)], kNone);
}

INSTANTIATE_TEST_SUITE_P(Models, EmbedGenerated,
                         ::testing::Combine(::testing::Values("box", "pyramid4", "pyramid5", "pyramid6", "cshape",
                                                              "cylinder", "sphere", "torus", "lbracket"),
                                            ::testing::Values(20, 40)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::to_string(std::get<1>(info.param));
                         });

TEST(EmbedFeatures, ValenceSevenIsReportedNotCrashed) {
  ImportOptions io;
  io.cells = 20;
  const BRep brep = generate_model("pyramid7", io);
  const Outcome r = embed_and_verify(brep, 20);
  ASSERT_FALSE(r.report.ok());
  bool valence = false;
  for (const auto& d : r.report.failures)
    valence |= d.kind == "valence" && d.entity.dim == Dim::Vertex && d.reason.find("7") != std::string::npos;
  EXPECT_TRUE(valence) << first(r);
}

TEST(EmbedFeatures, SameResultForAnyThreadCount) {
  ImportOptions io;
  io.cells = 30;
  const BRep brep = generate_model("lbracket", io);
  HexMesh one, two;
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 1);
    one = embed_and_verify(brep, 30).mesh;
  }
  {
    tbb::global_control g(tbb::global_control::max_allowed_parallelism, 2);
    two = embed_and_verify(brep, 30).mesh;
  }
  EXPECT_EQ(one.hexes, two.hexes);
  EXPECT_EQ(one.quads, two.quads);
  EXPECT_EQ(one.quad_surface, two.quad_surface);
  EXPECT_EQ(one.lines, two.lines);
  EXPECT_EQ(one.vertex_node, two.vertex_node);
}

// Triangle-mesh models with the shapes where netgen_hinge.stl and occt_sh1.stl failed: a hinge
// leaf's end, whose corner has a curve that leaves straight and bends only at the knuckle, on a
// grid that puts the corner 0.634 of a cell into its cell; and closed curves without vertices
// (tilted cylinders, their rims' first points turned through one facet in steps).
TEST(EmbedFeatures, FacetedHingeAndClosedRimsAreTopologicallyEquivalent) {
  const BRep hinge = test::faceted_prism(test::hinge_profile(), 4.0);
  const Outcome a = embed_and_verify_on(hinge, Grid(Vec3(-2, 3.183 - 12 * 0.5, -2), 0.5, {16, 24, 18}));
  EXPECT_TRUE(a.report.ok()) << first(a);
  EXPECT_TRUE(a.verify.ok()) << first(a);
  for (const int cells : {20, 40}) {
    const Outcome b = embed_and_verify(hinge, cells);
    EXPECT_TRUE(b.report.ok() && b.verify.ok()) << "hinge at " << cells << ": " << first(b);
  }
  for (int k = 0; k < 6; ++k) {
    const BRep cyl = test::faceted_cylinder(1.3, 0.8, 36, (2.0 * M_PI / 36) * k / 6.0, 0.5);
    ASSERT_EQ(cyl.num_vertices(), 0);
    const Outcome c = embed_and_verify(cyl, 20);
    EXPECT_TRUE(c.report.ok() && c.verify.ok()) << "cylinder, phase step " << k << ": " << first(c);
  }
}
