// pipeline/placements.cpp: the grid placements (which apply, how each is placed) and the scan that
// compares them: placement 0 kept when it works, the next one tried with a note when it does not,
// one placement on request, and a hopeless embedding stopping the scan.
#include "hexembed/pipeline/placements.hpp"

#include "support_pipeline.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace hexembed {
namespace {

using test::through_vertices;

TEST(GridInput, OnlyTheUsedPointsAndOneNormalPerTriangleSummingToZero) {
  BRep b = generate_model("box");
  b.points.push_back(Vec3(100, 100, 100));  // in the pool, on no triangle
  const GridInput in = grid_input(b);
  std::size_t triangles = 0;
  for (const Surface& s : b.surfaces) triangles += s.triangles.size();
  EXPECT_EQ(in.normals.size(), triangles);
  EXPECT_EQ(in.points.size(), b.points.size() - 1);
  EXPECT_TRUE(std::none_of(in.points.begin(), in.points.end(), [](const Vec3& p) { return p.x() > 50; }));
  Vec3 sum = Vec3::Zero();
  double area = 0;
  for (const Vec3& n : in.normals) sum += n, area += n.norm();
  EXPECT_LT(sum.norm(), 1e-9 * area) << "a closed surface";
  EXPECT_NEAR(area, 2 * (2 * 1.5 + 2 * 1 + 1.5 * 1), 1e-9) << "the box's area";
}

TEST(Placements, FourForTheEmbeddingThroughVerticesElseOne) {
  const BRep b = generate_model("box");
  const GridOptions first = through_vertices(b, 10);
  EXPECT_EQ(placement_count(first, MeshMethod::Embed), 4);
  EXPECT_EQ(placement_count(first, MeshMethod::InOutInside), 1);
  GridOptions centred = first;
  centred.plane_points.clear();
  EXPECT_EQ(placement_count(centred, MeshMethod::Embed), 1);
  const Grid g = make_grid(b.points, {}, centred);
  const std::vector<GridOptions> one = grid_placements(b, centred, g, MeshMethod::Embed);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_TRUE(one[0].plane_points.empty());
  EXPECT_EQ(placement_name(0), "through the vertices");
  EXPECT_EQ(placement_name(3), "through the box's centre");
  EXPECT_EQ(placement_name(4), "?");
  EXPECT_EQ(placement_name(-1), "?");
}

TEST(Placements, EachIsPlacedAsDocumented) {
  const BRep b = generate_model("box");  // [0,2] x [0,1.5] x [0,1]
  const GridOptions first = through_vertices(b, 10);
  const Grid g = make_grid(b.points, {}, first);
  const std::vector<GridOptions> p = grid_placements(b, first, g, MeshMethod::Embed);
  ASSERT_EQ(p.size(), 4u);
  for (const GridOptions& o : p) EXPECT_EQ(o.cells, 10);
  EXPECT_EQ(p[0].plane_points, first.plane_points);
  EXPECT_TRUE(p[1].plane_points.empty());
  ASSERT_EQ(p[2].plane_points.size(), first.plane_points.size());
  for (std::size_t i = 0; i < first.plane_points.size(); ++i)
    EXPECT_LT((p[2].plane_points[i] - first.plane_points[i] - Vec3::Constant(0.05)).norm(), 1e-12)
        << "a quarter of the 0.2 cell along each axis";
  ASSERT_EQ(p[3].plane_points.size(), 2u);
  EXPECT_LT((p[3].plane_points[0] - Vec3(1, 0.75, 0.5)).norm(), 1e-9);
  EXPECT_EQ(p[3].plane_points[0], p[3].plane_points[1]);
}

/// A run of the scan on a model at `cells`, placements from the grid through its vertices.
struct Scan : test::ModelRun {
  GridInput input;
  std::vector<GridOptions> placements;
  Grid first;

  Scan(BRep b, std::int64_t cells, MeshOptions o) : ModelRun(std::move(b), std::move(o)), input(grid_input(brep)) {
    const GridOptions go = through_vertices(brep, cells);
    first = make_grid(input.points, input.normals, go);
    placements = grid_placements(brep, go, first, options.method);
  }
  PlacementAttempt scan() { return choose_placement(run, input, placements, first, true); }
  /// How many placements were tried (each embeds once).
  long attempts() const {
    const std::vector<std::string> stages = test::stage_names(report);
    return std::count(stages.begin(), stages.end(), "embed");
  }
};

MeshOptions base_stage() {
  MeshOptions o;
  o.stage = MeshStage::Base;
  return o;
}

TEST(ChoosePlacement, TheFirstIsKeptWhenItWorks) {
  Scan s(generate_model("box"), 10, base_stage());
  const PlacementAttempt at = s.scan();
  EXPECT_TRUE(at.ok);
  EXPECT_EQ(at.placement, 0);
  EXPECT_TRUE(s.run.notes().empty());
  EXPECT_EQ(s.attempts(), 1);
}

// The generated pyramid at 7 cells does not embed on the grid through its vertices (the CLI says so
// for examples/pyramid4.step); the centred grid does.
TEST(ChoosePlacement, AFailedPlacementIsANoteAndTheNextIsTried) {
  const auto dir = test::temp_dir("placements_pyramid");
  write_generated_step("pyramid4", dir / "p.step");
  MeshOptions o = base_stage();
  o.cells = 7;
  Scan s(import_model(dir / "p.step", import_options(o)), 7, o);
  const PlacementAttempt at = s.scan();
  EXPECT_TRUE(at.ok);
  EXPECT_EQ(at.placement, 1);
  EXPECT_TRUE(at.centred);
  ASSERT_EQ(s.run.notes().size(), 1u);
  EXPECT_EQ(s.run.notes()[0].kind, MeshNote::Kind::Placement);
  EXPECT_EQ(s.run.notes()[0].placement, 0);
  EXPECT_EQ(s.run.notes()[0].text,
            "the grid through the vertices did not give a valid mesh; trying the grid centred on the box");
  EXPECT_EQ(s.attempts(), 2);
}

TEST(ChoosePlacement, OnlyTheRequestedPlacementRuns) {
  MeshOptions o = base_stage();
  o.placement = 3;
  Scan s(generate_model("box"), 10, o);
  const PlacementAttempt at = s.scan();
  EXPECT_EQ(at.placement, 3);
  EXPECT_FALSE(at.centred);
  EXPECT_EQ(s.attempts(), 1);
}

TEST(ChoosePlacement, AHopelessEmbeddingStopsTheScanWithTheFailure) {
  Scan s(generate_model("pyramid7"), 20, base_stage());
  const PlacementAttempt at = s.scan();
  EXPECT_FALSE(at.ok);
  EXPECT_TRUE(at.hopeless());
  EXPECT_TRUE(s.run.notes().empty());
  EXPECT_EQ(s.attempts(), 1);
}

}  // namespace
}  // namespace hexembed
