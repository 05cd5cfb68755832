// pipeline/attempt.cpp: one grid placement's base mesh and its completion, what the attempts of a
// run share (notes, stage times, the cancel hook, the finer tessellation for projection), and the
// order in which attempts are preferred.
#include "hexembed/pipeline/attempt.hpp"

#include "hexembed/core/errors.hpp"
#include "support_pipeline.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace hexembed {
namespace {

using test::ModelRun;

Grid grid_of(const BRep& b, std::int64_t cells) { return make_grid(b.points, {}, test::through_vertices(b, cells)); }

TEST(RunBase, ABoxEmbedsVerifiedWithItsEntitiesOnGridCubes) {
  ModelRun m(generate_model("box"));
  const Grid g = grid_of(m.brep, 10);
  const PlacementAttempt at = run_base(m.run, 0, g, false);
  EXPECT_TRUE(at.ok);
  EXPECT_TRUE(at.embedding.ok());
  EXPECT_TRUE(at.verify.ok()) << at.verify.failures.front();
  EXPECT_FALSE(at.hopeless());
  EXPECT_FALSE(at.completion);
  EXPECT_EQ(at.verify.figures.at("vertices"), 8);
  EXPECT_EQ(at.verify.figures.at("curves"), 12);
  EXPECT_EQ(at.verify.figures.at("surfaces"), 6);
  EXPECT_EQ(at.grid.spacing(), g.spacing());
  EXPECT_EQ(at.quality.inverted, 0);
  EXPECT_NEAR(at.quality.min_scaled_jacobian, 1.0, 1e-12) << "grid cubes";
  EXPECT_EQ(at.off_geometry(), at.verify.far_entities.size() + at.verify.overhangs.size());
  EXPECT_EQ(test::stage_names(m.report), (std::vector<std::string>{"embed", "mesh", "verify"}));
}

TEST(RunBase, AValence7VertexIsHopeless) {
  ModelRun m(generate_model("pyramid7"));
  const PlacementAttempt at = run_base(m.run, 0, grid_of(m.brep, 20), false);
  EXPECT_FALSE(at.ok);
  EXPECT_FALSE(at.embedding.ok());
  EXPECT_TRUE(at.hopeless());
}

TEST(CompleteAttempt, TheFinalMeshHasSheetsAndNoInvertedHex) {
  ModelRun m(generate_model("lbracket"));
  PlacementAttempt at = run_base(m.run, 0, grid_of(m.brep, 12), false);
  ASSERT_TRUE(at.ok);
  const Index base_hexes = at.mesh.num_hexes();
  complete_attempt(m.run, at);
  ASSERT_TRUE(at.completion);
  EXPECT_TRUE(at.ok);
  EXPECT_EQ(at.mesh.num_hexes(), base_hexes + at.completion->pillow.new_hexes);
  EXPECT_GT(at.completion->pillow.new_hexes, 0);
  EXPECT_EQ(at.quality.inverted, 0);
  EXPECT_TRUE(at.verify.ok()) << at.verify.failures.front();
  EXPECT_EQ(at.quality.scaled_jacobian.size(), static_cast<std::size_t>(at.mesh.num_hexes()));
}

TEST(MeshRun, NotesGoToTheHookInOrderAndBeginHonoursCancel) {
  MeshOptions o;
  std::vector<std::string> heard;
  o.on_note = [&](const MeshNote& n) { heard.push_back(n.text); };
  bool stop = false;
  o.cancel = [&] { return stop; };
  ModelRun m(generate_model("box"), o);
  MeshRun& run = m.run;
  run.note(MeshNote::Kind::Placement, "first", 0);
  run.note(MeshNote::Kind::Tessellation, "second");
  EXPECT_EQ(heard, (std::vector<std::string>{"first", "second"}));
  ASSERT_EQ(run.notes().size(), 2u);
  EXPECT_EQ(run.notes()[0].placement, 0);
  EXPECT_EQ(run.notes()[1].placement, -1);
  EXPECT_NO_THROW(run.begin("grid"));
  stop = true;
  EXPECT_THROW(run.begin("embed"), Cancelled);
  ASSERT_TRUE(run.hook());
  EXPECT_FALSE(run.hook()("embed", 0.5));
}

TEST(MeshRun, ACadSourceIsTessellatedFinerForTheProjectionOnce) {
  const auto dir = test::temp_dir("projection_target");
  write_generated_step("lbracket", dir / "l.step");
  MeshOptions o;
  o.source = dir / "l.step";
  o.cells = 12;
  ModelRun m(import_model(o.source, import_options(o)), o);
  const BRep& b = m.brep;
  MeshRun& run = m.run;
  const double spacing = 0.5 * b.info.tessellation_deflection / 0.02;  // wants half the deflection
  const BRep& fine = run.projection_target(spacing);
  ASSERT_NE(&fine, &b);
  EXPECT_EQ(fine.num_curves(), b.num_curves());
  EXPECT_LE(fine.info.tessellation_deflection, 0.02 * spacing * (1 + 1e-12));
  std::size_t coarse_triangles = 0, fine_triangles = 0;
  for (const Surface& s : b.surfaces) coarse_triangles += s.triangles.size();
  for (const Surface& s : fine.surfaces) fine_triangles += s.triangles.size();
  EXPECT_GT(fine_triangles, coarse_triangles);
  EXPECT_EQ(&run.projection_target(spacing), &fine) << "made once";
  EXPECT_TRUE(run.notes().empty());
}

TEST(MeshRun, WithoutACadSourceOrWithADeflectionTheModelItselfIsTheTarget) {
  ModelRun m(generate_model("box"));  // no source: a B-Rep from memory
  EXPECT_EQ(&m.run.projection_target(1e-6), &m.brep);
  MeshOptions o;
  o.source = "part.stl";  // a triangle mesh cannot be tessellated again
  MeshRun mesh_file(m.brep, m.query, o, m.report);
  EXPECT_EQ(&mesh_file.projection_target(1e-6), &m.brep);
  o.source = "part.step";
  o.deflection = 1e-3;  // the user's deflection stands
  MeshRun asked(m.brep, m.query, o, m.report);
  EXPECT_EQ(&asked.projection_target(1e-6), &m.brep);
}

PlacementAttempt attempt(bool ok, bool embedded, std::size_t far) {
  PlacementAttempt a;
  a.ok = ok;
  if (!embedded) a.embedding.failures.push_back({{Dim::Curve, 0}, "blocked path", Vec3::Zero(), "blocked", 0.1});
  a.verify.far_entities.resize(far);
  return a;
}

TEST(BetterAttempt, ValidThenEmbeddedThenFewerOffTheGeometry) {
  EXPECT_TRUE(better_attempt(attempt(true, true, 3), attempt(false, true, 0)));
  EXPECT_FALSE(better_attempt(attempt(false, true, 0), attempt(true, true, 3)));
  EXPECT_TRUE(better_attempt(attempt(false, true, 0), attempt(false, false, 0)));
  EXPECT_TRUE(better_attempt(attempt(true, true, 1), attempt(true, true, 2)));
  EXPECT_FALSE(better_attempt(attempt(true, true, 2), attempt(true, true, 2))) << "a tie keeps the earlier";
  EXPECT_FALSE(better_attempt(attempt(false, true, 1), attempt(false, true, 2)))
      << "failures are not compared by geometry";
}

}  // namespace
}  // namespace hexembed
