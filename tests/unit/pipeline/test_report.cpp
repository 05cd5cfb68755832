// pipeline/report.cpp: the report's figures agree with the result they describe (counts, grid,
// verdict, quality, diagnostics, completion), entities are named and points are [x, y, z].
#include "hexembed/pipeline/report.hpp"

#include "hexembed/cad/generate.hpp"

#include <gtest/gtest.h>

#include <numeric>

namespace hexembed {
namespace {

MeshOptions cells(std::int64_t n, MeshStage stage) {
  MeshOptions o;
  o.cells = n;
  o.stage = stage;
  return o;
}

TEST(ReportFigures, DescribeAFinalMeshAsItIs) {
  const BRep b = generate_model("lbracket");
  MeshOptions o = cells(12, MeshStage::Final);
  o.source = "bracket.step";  // only named in the report
  const MeshResult r = mesh_model(b, o);
  const nlohmann::json j = report_figures(b, o, r);
  EXPECT_EQ(j["input"], "bracket.step");
  EXPECT_EQ(j["method"], "embed");
  EXPECT_EQ(j["stage"], "final");
  EXPECT_EQ(j["brep"]["vertices"], b.num_vertices());
  EXPECT_EQ(j["brep"]["surfaces"], b.num_surfaces());
  EXPECT_EQ(j["counts"]["hexes"], r.mesh.num_hexes());
  EXPECT_EQ(j["counts"]["nodes"], r.mesh.num_nodes());
  EXPECT_EQ(j["counts"]["quads"], r.mesh.quads.size());
  EXPECT_EQ(j["grid"]["cell_size"], r.grid.spacing());
  EXPECT_EQ(j["grid"]["cells"][0], r.grid.cells()[0]);
  EXPECT_EQ(j["grid"]["aligned"], false);
  EXPECT_EQ(j["verify"]["ok"], true);
  EXPECT_EQ(j["verify"]["figures"]["hexes"], r.mesh.num_hexes());
  EXPECT_EQ(j["quality"]["min_scaled_jacobian"], r.quality.min_scaled_jacobian);
  EXPECT_EQ(j["quality"]["inverted"], 0);
  const std::vector<std::int64_t> counts = j["quality"]["sj_histogram"]["counts"];
  EXPECT_EQ(std::accumulate(counts.begin(), counts.end(), std::int64_t{0}), r.mesh.num_hexes());
  ASSERT_TRUE(j.contains("completion"));
  EXPECT_EQ(j["completion"]["pillow_hexes"], r.completion->pillow.new_hexes);
  EXPECT_EQ(j["completion"]["smoothing_sweeps"], r.completion->smooth.iterations);
  EXPECT_EQ(j["completion"].contains("first_attempt_min_scaled_jacobian"),
            !std::isnan(r.completion->first_attempt_min));
  EXPECT_TRUE(j["diagnostics"].empty());
  EXPECT_TRUE(j["inverted_regions"].empty());
  EXPECT_FALSE(j.contains("resolution")) << "the cell size was given";
  for (const auto& key : j.items())
    EXPECT_EQ(r.report.data().at(key.key()), key.value()) << key.key() << ": merged into the result's report";
}

TEST(ReportFigures, NameEachDiagnosticWithItsPlaceAndSize) {
  const BRep b = generate_model("pyramid7");
  const MeshOptions o = cells(20, MeshStage::Base);
  const MeshResult r = mesh_model(b, o);
  const nlohmann::json j = report_figures(b, o, r);
  ASSERT_EQ(j["diagnostics"].size(), r.diagnostics.size());
  ASSERT_FALSE(r.diagnostics.empty());
  for (std::size_t i = 0; i < r.diagnostics.size(); ++i) {
    const EntityDiagnostic& d = r.diagnostics[i];
    const nlohmann::json& e = j["diagnostics"][i];
    EXPECT_EQ(e["entity"], std::string(dim_name(d.entity.dim)) + " " + std::to_string(d.entity.id));
    EXPECT_EQ(e["kind"], d.kind);
    EXPECT_EQ(e["reason"], d.reason);
    EXPECT_EQ(e["where"], (nlohmann::json{d.where.x(), d.where.y(), d.where.z()}));
    EXPECT_EQ(e["suggested_cell_size"], d.suggested_cell_size);
  }
  EXPECT_EQ(j["verify"]["ok"], r.verify.ok());
  EXPECT_FALSE(j.contains("completion"));
  EXPECT_EQ(j["stage"], "base");
}

TEST(ReportFigures, FeaturesBelowTheCellAndTheChosenResolution) {
  const BRep b = generate_model("cshape");
  MeshOptions o = cells(10, MeshStage::Base);
  const MeshResult small = mesh_model(b, o);
  const nlohmann::json j = report_figures(b, o, small);
  ASSERT_EQ(j["features_below_cell"].size(), small.features_below_cell.size());
  ASSERT_FALSE(small.features_below_cell.empty());
  const FeatureBelowCell& f = small.features_below_cell.front();
  EXPECT_EQ(j["features_below_cell"][0]["size"], f.feature.size);
  EXPECT_EQ(j["features_below_cell"][0]["kind"], f.feature.kind);
  EXPECT_EQ(j["features_below_cell"][0]["suggested_cell_size"], f.suggested_cell_size);
  EXPECT_EQ(j["far_from_geometry"].size(), small.far_entities.size());
  EXPECT_EQ(j["overhanging_geometry"].size(), small.overhangs.size());
  o.cells = 0;
  const MeshResult chosen = mesh_model(b, o);
  const nlohmann::json k = report_figures(b, o, chosen);
  ASSERT_TRUE(k.contains("resolution"));
  EXPECT_EQ(k["resolution"]["cell_size"], chosen.resolution->cell_size);
  EXPECT_EQ(k["resolution"]["reason"], chosen.resolution->reason);
}

}  // namespace
}  // namespace hexembed
