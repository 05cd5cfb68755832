// pipeline/model_info.cpp: what `hexembed info` tells before meshing: the counts, the figures, and
// the embedding problems they predict (a vertex of valence 7, the resolution the smallest feature needs).
#include "hexembed/pipeline/model_info.hpp"

#include "expect_error.hpp"
#include "hexembed/cad/generate.hpp"
#include "hexembed/core/errors.hpp"
#include "test_support.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

namespace hexembed {
namespace {

TEST(ModelInfo, AValence7VertexIsPredictedBeforeTheResolution) {
  const BRep b = generate_model("pyramid7");
  const ModelInfo info = model_info(b);
  EXPECT_EQ(info.vertices, b.num_vertices());
  EXPECT_EQ(info.curves, 14);  // 7 base edges, 7 to the apex
  EXPECT_EQ(info.surfaces, 8);
  EXPECT_EQ(info.volumes, 1);
  EXPECT_EQ(info.stats.max_vertex_valence, 7);
  EXPECT_EQ(info.max_valence_point, b.vertex_point(info.stats.max_valence_vertex));
  EXPECT_TRUE(info.cad());
  ASSERT_EQ(info.predicted.size(), 2u);
  const PredictedProblem& v = info.predicted[0];
  EXPECT_EQ(v.kind, "valence");
  EXPECT_EQ(v.entity.dim, Dim::Vertex);
  EXPECT_EQ(v.entity.id, info.stats.max_valence_vertex);
  ASSERT_TRUE(v.where);
  EXPECT_EQ(*v.where, info.max_valence_point);
  EXPECT_EQ(v.reason, "7 curves meet here; a Cartesian grid node has only 6 edges");
  const PredictedProblem& r = info.predicted[1];
  EXPECT_EQ(r.kind, "resolution");
  EXPECT_FALSE(r.where);
  EXPECT_EQ(r.entity.dim, info.stats.smallest_feature.a.dim);
  EXPECT_EQ(r.entity.id, info.stats.smallest_feature.a.id);
  EXPECT_NE(r.reason.find(fmt::format("{:.4g}", 0.5 * info.stats.smallest_feature.size)), std::string::npos)
      << r.reason;
}

TEST(ModelInfo, ABoxHasNoValenceProblemAndItsOwnFigures) {
  const BRep b = generate_model("box");
  const ModelInfo info = model_info(b);
  EXPECT_EQ(info.stats.max_vertex_valence, 3);
  EXPECT_NEAR(info.stats.total_volume, 2 * 1.5 * 1, 1e-9);
  EXPECT_NEAR(info.stats.smallest_feature.size, 1.0, 1e-9) << "its shortest edge";
  ASSERT_EQ(info.predicted.size(), 1u);
  EXPECT_EQ(info.predicted[0].kind, "resolution");
}

TEST(ModelInfo, FromAFileOrAnErrorNamingIt) {
  const auto dir = test::temp_dir("model_info");
  write_generated_step("two_boxes", dir / "t.step");
  const ModelInfo info = model_info(dir / "t.step");
  EXPECT_EQ(info.volumes, 2);
  EXPECT_EQ(info.import.format, "STEP");
  test::expect_error<IOError>([&] { model_info(dir / "none.step"); }, {"none.step"});
}

}  // namespace
}  // namespace hexembed
