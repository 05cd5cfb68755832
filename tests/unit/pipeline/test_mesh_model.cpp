// pipeline/mesh_model.cpp: the whole pipeline of `hexembed mesh` as one call on the project's
// generated models: a valid mesh verified equivalent with the B-Rep's entity counts, the per-entity
// diagnostic of a valence-7 vertex, inverted regions, features below the cell, the notes, the hooks
// (progress, cancel), the options' errors, and two calls in two threads (from B-Reps, and from
// files to the bytes written).
#include "hexembed/pipeline/mesh_model.hpp"

#include "expect_error.hpp"
#include "hexembed/cad/generate.hpp"
#include "hexembed/core/errors.hpp"
#include "support_pipeline.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numeric>
#include <string>
#include <thread>

namespace hexembed {
namespace {

using test::expect_error;

MeshOptions with_cells(std::int64_t cells, MeshStage stage = MeshStage::Final) {
  MeshOptions o;
  o.cells = cells;
  o.stage = stage;
  return o;
}

/// The mesh's entities (as the verifier counts them) are the B-Rep's, one for one.
void expect_entity_counts(const MeshResult& r, const BRep& b) {
  const auto fig = [&](const char* k) { return r.verify.figures.at(k); };
  EXPECT_EQ(fig("vertices"), b.num_vertices());
  EXPECT_EQ(fig("curves"), b.num_curves());
  EXPECT_EQ(fig("surfaces"), b.num_surfaces());
  EXPECT_EQ(fig("volumes"), b.num_volumes());
}

std::vector<std::string> stage_names(const MeshResult& r) { return test::stage_names(r.report); }

TEST(MeshModel, ABoxMeshesValidAndEquivalentWithItsEntityCounts) {
  const BRep b = generate_model("box");
  const MeshResult r = mesh_model(b, with_cells(10));
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.verify.ok()) << r.verify.failures.front();
  expect_entity_counts(r, b);
  EXPECT_EQ(b.num_vertices(), 8);
  EXPECT_EQ(b.num_surfaces(), 6);
  ASSERT_TRUE(r.completion);
  EXPECT_FALSE(r.inverted());
  EXPECT_EQ(r.quality.inverted, 0);
  EXPECT_GT(r.quality.min_scaled_jacobian, 0.3);
  EXPECT_EQ(r.quality.scaled_jacobian.size(), static_cast<std::size_t>(r.mesh.num_hexes()));
  EXPECT_TRUE(r.diagnostics.empty());
  EXPECT_TRUE(r.inverted_regions.empty());
  EXPECT_TRUE(r.notes.empty()) << "the cell size is given and placement 0 works";
  EXPECT_FALSE(r.resolution);
  EXPECT_EQ(r.placement, 0);
  // 10 cells along the box's 2 units: a 0.2 grid whose planes pass through the box's faces.
  EXPECT_NEAR(r.grid.spacing(), 0.2, 1e-12);
  EXPECT_EQ(stage_names(r), (std::vector<std::string>{"grid", "embed", "mesh", "verify", "complete"}));
}

TEST(MeshModel, TheBaseStageIsTheEmbeddedGridItself) {
  const BRep b = generate_model("box");
  const MeshResult r = mesh_model(b, with_cells(20, MeshStage::Base));
  EXPECT_TRUE(r.ok);
  EXPECT_FALSE(r.completion);
  expect_entity_counts(r, b);
  // The box [0,2]x[0,1.5]x[0,1] on a 0.1 grid with planes through its vertices: its faces lie on
  // grid planes and its hexes are its 20 x 15 x 10 cells, cubes.
  EXPECT_NEAR(r.quality.min_scaled_jacobian, 1.0, 1e-12);
  EXPECT_EQ(r.mesh.num_hexes(), 20 * 15 * 10);
  EXPECT_EQ(r.mesh.num_nodes(), 21 * 16 * 11);
}

TEST(MeshModel, FromAFileItImportsFirstAndNamesTheInput) {
  const auto dir = test::temp_dir("mesh_model_file");
  write_generated_step("lbracket", dir / "l.step");
  const MeshResult r = mesh_model(dir / "l.step", with_cells(12));
  EXPECT_TRUE(r.ok) << (r.verify.failures.empty() ? "" : r.verify.failures.front());
  const nlohmann::json& j = r.report.data();
  EXPECT_EQ(j["input"], (dir / "l.step").string());
  ASSERT_FALSE(stage_names(r).empty());
  EXPECT_EQ(stage_names(r).front(), "import");
  EXPECT_EQ(j["brep"]["volumes"], 1);
  EXPECT_EQ(j["counts"]["hexes"], r.mesh.num_hexes());
  expect_error<IOError>([&] { mesh_model(dir / "none.step", with_cells(12)); }, {"none.step", "no such file"});
}

TEST(MeshModel, AValence7VertexIsPillowedAndTheMeshIsEquivalent) {
  // Valence enrichment (docs/enrichment.md): the apex's node gets the diagonal edges of the pillowed
  // leaves around it, so that 7 curves pair with 7 of its edges.
  const BRep b = generate_model("pyramid7");
  const MeshResult r = mesh_model(b, with_cells(20, MeshStage::Base));
  ASSERT_TRUE(r.ok) << (r.diagnostics.empty() ? "" : r.diagnostics.front().reason);
  ASSERT_NE(r.adaptive, nullptr) << "pillows need the adaptive grid";
  EXPECT_DOUBLE_EQ(r.smallest_cell, r.grid.spacing()) << "a user resolution: nothing refined";
  expect_entity_counts(r, b);
  const auto note = std::find_if(r.notes.begin(), r.notes.end(),
                                 [](const MeshNote& n) { return n.text.find("pillowed") != std::string::npos; });
  EXPECT_NE(note, r.notes.end()) << "the run says which nodes it pillowed";
  // The apex's node: 7 curve edges of the mesh end there.
  Index apex = kNone;
  for (VertexId v = 0; v < b.num_vertices(); ++v)
    if (vertex_valence(b, v) == 7) apex = v;
  ASSERT_NE(apex, kNone);
  const Index node = r.mesh.vertex_node.at(static_cast<std::size_t>(apex));
  int ends = 0;
  for (const auto& e : r.mesh.lines) ends += (e[0] == node) + (e[1] == node);
  EXPECT_EQ(ends, 7);
  // The final stage on it: the corpus tier (FinalPaperModel, pyramid7 with hexcheck).
}

TEST(MeshModel, AFailedEmbeddingIsDiagnosedByEntityAndNotCompleted) {
  const BRep b = generate_model("cshape");  // its slot is thinner than a cell at 6 cells
  const MeshResult r = mesh_model(b, with_cells(6));
  EXPECT_FALSE(r.ok);
  EXPECT_FALSE(r.completion) << "a failed embedding is not completed";
  ASSERT_FALSE(r.diagnostics.empty());
  for (const EntityDiagnostic& d : r.diagnostics) {
    EXPECT_FALSE(d.kind.empty());
    EXPECT_FALSE(d.reason.empty());
    EXPECT_TRUE(d.where.allFinite());
  }
}

TEST(MeshModel, HexesLeftInvertedAreReportedRegionByRegion) {
  const BRep b = generate_model("pyramid4");
  MeshOptions o = with_cells(10);
  o.pillow = PillowMode::None;  // the apex hexes stay inverted without sheets
  o.placement = 0;              // as on every other placement (the CLI test says so), one is enough
  const MeshResult r = mesh_model(b, o);
  ASSERT_TRUE(r.inverted());
  EXPECT_FALSE(r.ok);
  ASSERT_FALSE(r.inverted_regions.empty());
  std::int64_t hexes = 0;
  for (const InvertedRegion& g : r.inverted_regions) hexes += g.hexes;
  EXPECT_EQ(hexes, r.quality.inverted);
  EXPECT_EQ(r.inverted_regions.front().at.dim, Dim::Vertex);
  EXPECT_EQ(vertex_valence(b, r.inverted_regions.front().at.id), 4) << "at the apex";
  EXPECT_FALSE(std::isnan(r.completion->first_attempt_min)) << "the guarded retry ran";
}

TEST(MeshModel, FeaturesBelowTheCellAreNamedWithTheSizeThatCapturesThem) {
  const BRep b = generate_model("cshape");
  const MeshResult r = mesh_model(b, with_cells(10, MeshStage::Base));
  ASSERT_FALSE(r.features_below_cell.empty());
  for (const FeatureBelowCell& f : r.features_below_cell) {
    EXPECT_LT(f.feature.size, r.grid.spacing());
    EXPECT_DOUBLE_EQ(f.suggested_cell_size, 0.5 * f.feature.size);
  }
  for (const FarFromGeometry& f : r.far_entities) {
    EXPECT_GT(f.entity.mean_cells, 1.0);
    EXPECT_DOUBLE_EQ(f.suggested_cell_size, 0.5 * r.grid.spacing() / f.entity.mean_cells);
  }
}

TEST(MeshModel, TheDefaultResolutionIsChosenAndSaidInANote) {
  const BRep b = generate_model("box");
  MeshOptions o;
  o.stage = MeshStage::Base;
  std::vector<MeshNote> heard;
  o.on_note = [&](const MeshNote& n) { heard.push_back(n); };
  const MeshResult r = mesh_model(b, o);
  ASSERT_TRUE(r.resolution);
  EXPECT_DOUBLE_EQ(r.grid.spacing(), r.resolution->cell_size);
  ASSERT_FALSE(r.notes.empty());
  EXPECT_EQ(r.notes.front().kind, MeshNote::Kind::Resolution);
  EXPECT_EQ(r.notes.front().text, r.resolution->reason);
  ASSERT_EQ(heard.size(), r.notes.size());
  for (std::size_t i = 0; i < heard.size(); ++i) EXPECT_EQ(heard[i].text, r.notes[i].text);
  EXPECT_EQ(r.report.data()["resolution"]["cell_size"], r.resolution->cell_size);
}

TEST(MeshModel, ABaselineIsOneAttemptWhoseFindingsAreNotAFailure) {
  const BRep b = generate_model("cshape");
  MeshOptions o = with_cells(20, MeshStage::Base);
  o.method = MeshMethod::InOutInside;
  const MeshResult r = mesh_model(b, o);
  EXPECT_TRUE(r.ok);
  EXPECT_TRUE(r.diagnostics.empty());
  const std::vector<std::string> stages = stage_names(r);
  EXPECT_EQ(std::count(stages.begin(), stages.end(), "embed"), 1);
  EXPECT_EQ(r.report.data()["method"], "inout-inside");
}

TEST(MeshModel, OnePlacementOnRequestAndAnErrorForOneThatDoesNotApply) {
  const BRep b = generate_model("box");
  MeshOptions o = with_cells(10, MeshStage::Base);
  o.placement = 1;
  const MeshResult r = mesh_model(b, o);
  EXPECT_EQ(r.placement, 1);
  EXPECT_TRUE(r.centred);
  o.centre_grid = true;  // only the centred placement applies
  o.placement = 2;
  expect_error<InvalidInput>([&] { mesh_model(b, o); }, {"--placement 2", "only placements 0 to 0 apply"});
}

TEST(MeshModel, BadOptionsAreInvalidInputBeforeAnyWork) {
  const BRep b = generate_model("box");
  MeshOptions o;
  o.cell_size = -0.1;
  int calls = 0;
  o.progress = [&](std::string_view, double) { return ++calls > 0; };
  expect_error<InvalidInput>([&] { mesh_model(b, o); }, {"--cell-size -0.1"});
  expect_error<InvalidInput>([&] { mesh_model(std::filesystem::path("absent.step"), o); }, {"--cell-size"});
  EXPECT_EQ(calls, 0);
}

TEST(MeshModel, TheCancelHookStopsTheRunWithCancelled) {
  const BRep b = generate_model("lbracket");
  MeshOptions o = with_cells(12);
  o.cancel = [] { return true; };
  EXPECT_THROW(mesh_model(b, o), Cancelled);
  // Cancelled in the middle: after some progress of the embedding.
  std::atomic<int> reports{0};
  o.cancel = [&] { return reports.load() > 3; };
  o.progress = [&](std::string_view, double) {
    ++reports;
    return true;
  };
  EXPECT_THROW(mesh_model(b, o), Cancelled);
  EXPECT_GT(reports.load(), 3);
  // A progress hook that returns false cancels too.
  o.cancel = {};
  o.progress = [](std::string_view stage, double) { return stage.find("quality") == std::string_view::npos; };
  EXPECT_THROW(mesh_model(b, o), Cancelled);
}

TEST(MeshModel, TwoCallsInTwoThreadsGiveWhatEachGivesAlone) {
  const BRep box = generate_model("box"), bracket = generate_model("lbracket");
  const MeshResult alone_box = mesh_model(box, with_cells(10)), alone_bracket = mesh_model(bracket, with_cells(12));
  MeshResult threaded_box, threaded_bracket;
  std::thread t1([&] { threaded_box = mesh_model(box, with_cells(10)); });
  std::thread t2([&] { threaded_bracket = mesh_model(bracket, with_cells(12)); });
  t1.join();
  t2.join();
  EXPECT_EQ(threaded_box.mesh.nodes, alone_box.mesh.nodes);
  EXPECT_EQ(threaded_box.mesh.hexes, alone_box.mesh.hexes);
  EXPECT_EQ(threaded_bracket.mesh.nodes, alone_bracket.mesh.nodes);
  EXPECT_EQ(threaded_bracket.mesh.hexes, alone_bracket.mesh.hexes);
  EXPECT_EQ(threaded_bracket.quality.min_scaled_jacobian, alone_bracket.quality.min_scaled_jacobian);
}

std::string file_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(MeshModel, TwoFilesMeshedInTwoThreadsWriteTheBytesTheyWriteOneAfterTheOther) {
  // Re-entrancy from the file on (what the Python module relies on): two STEP files imported by
  // OpenCASCADE, meshed to the final stage and written as MSH, at once in two threads of one
  // process, give the files that the same calls give one after the other.
  const auto dir = test::temp_dir("mesh_model_threads");
  write_generated_step("lbracket", dir / "lbracket.step");
  write_generated_step("box", dir / "box.step");
  auto mesh_to = [&](const char* model, std::int64_t cells, const std::string& out) {
    const MeshResult r = mesh_model(dir / (std::string(model) + ".step"), with_cells(cells));
    ASSERT_TRUE(r.ok) << model;
    write_mesh(r.mesh, dir / out, result_write_options(r, false));
  };
  mesh_to("lbracket", 12, "bracket_alone.msh");
  mesh_to("box", 10, "box_alone.msh");
  std::thread t1([&] { mesh_to("lbracket", 12, "bracket_threaded.msh"); });
  std::thread t2([&] { mesh_to("box", 10, "box_threaded.msh"); });
  t1.join();
  t2.join();
  const std::string bracket = file_bytes(dir / "bracket_alone.msh"), box = file_bytes(dir / "box_alone.msh");
  EXPECT_GT(bracket.size(), 1000u);
  EXPECT_GT(box.size(), 1000u);
  EXPECT_TRUE(file_bytes(dir / "bracket_threaded.msh") == bracket) << "the bracket's MSH differs when threaded";
  EXPECT_TRUE(file_bytes(dir / "box_threaded.msh") == box) << "the box's MSH differs when threaded";
}

TEST(ResultWriteOptions, QualityArraysForTheVtuWithInfinitiesWrittenAs1e30) {
  MeshResult r;
  r.quality.scaled_jacobian = {0.5, -0.1};
  r.quality.condition = {1.5, std::numeric_limits<double>::infinity()};
  r.quality.edge_ratio = {1.2, 3.0};
  const WriteOptions wo = result_write_options(r, true);
  EXPECT_TRUE(wo.msh.binary);
  ASSERT_EQ(wo.vtu.hex_arrays.size(), 3u);
  EXPECT_EQ(wo.vtu.hex_arrays[0].first, "scaled_jacobian");
  EXPECT_EQ(wo.vtu.hex_arrays[0].second, r.quality.scaled_jacobian);
  EXPECT_EQ(wo.vtu.hex_arrays[1].first, "condition");
  EXPECT_EQ(wo.vtu.hex_arrays[1].second, (std::vector<double>{1.5, 1e30}));
  EXPECT_EQ(wo.vtu.hex_arrays[2].first, "edge_ratio");
  EXPECT_FALSE(result_write_options(r, false).msh.binary);
}

}  // namespace
}  // namespace hexembed
