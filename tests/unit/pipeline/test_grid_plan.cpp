// pipeline/grid_plan.cpp: when a run takes an adaptive grid (wants_enrichment), the plan of that
// grid (base cell, smallest cell, the hex estimate against the budget, the uniform grid capturing
// the same features), the plan of `hexembed info` and `hexembed mesh` being the same, and a run on
// the planned grid through mesh_model.
#include "hexembed/pipeline/grid_plan.hpp"

#include "hexembed/brep/measure.hpp"
#include "hexembed/cad/generate.hpp"
#include "hexembed/pipeline/mesh_model.hpp"
#include "hexembed/pipeline/model_info.hpp"
#include "hexembed/pipeline/placements.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace hexembed {
namespace {

/// A model with its query, stats and grid input, as mesh_model computes them.
struct Planned {
  BRep brep;
  BRepQuery query;
  BRepStats stats;
  GridInput input;
  explicit Planned(const std::string& name)
      : brep(generate_model(name)), query(brep), stats(measure_brep(brep, query)), input(grid_input(brep)) {}
};

MeshOptions budget(std::int64_t hexes) {
  MeshOptions o;
  o.hex_budget = hexes;
  return o;
}

/// A coarse base (the cshape's slot, 0.2 wide, wants cells of 0.2 down from it) within 20000 hexes.
MeshOptions coarse_base() {
  MeshOptions o = budget(20000);
  o.max_cell_size = 1.0;
  return o;
}

TEST(WantsEnrichment, OnlyWhereTheUniformRuleExceedsTheBudgetOrTheOptionsAskForIt) {
  const Planned m("cshape");
  const double h = std::min(0.5 * m.stats.smallest_feature.size, m.stats.box.size().maxCoeff() / 20.0);
  const auto uniform_hexes = static_cast<std::int64_t>(m.stats.total_volume / (h * h * h));
  ASSERT_GT(uniform_hexes, 2000) << "the test needs a model the feature rule puts over a small budget";
  struct Row {
    const char* what;
    MeshOptions options;
    bool wanted;
  };
  MeshOptions cells = budget(1000);
  cells.cells = 20;
  MeshOptions cells_min = cells;
  cells_min.min_cell_size = 0.05;
  MeshOptions baseline = budget(1000);
  baseline.method = MeshMethod::InOutInside;
  MeshOptions max_cell;
  max_cell.max_cell_size = 1.0;
  const Row rows[] = {
      {"the default budget holds the feature rule", budget(10 * uniform_hexes), false},
      {"a budget below the feature rule", budget(uniform_hexes / 4), true},
      {"a user resolution keeps the uniform grid", cells, false},
      {"a user resolution with --min-cell-size refines", cells_min, true},
      {"the in-out baselines take the uniform grid", baseline, false},
      {"--max-cell-size asks for the adaptive grid", max_cell, true},
  };
  for (const Row& r : rows) EXPECT_EQ(wants_enrichment(r.options, m.stats, std::nullopt), r.wanted) << r.what;
}

TEST(PlanAdaptiveGrid, StaysWithinTheBudgetAndReportsTheUniformGridCapturingTheSameFeatures) {
  const Planned m("cshape");
  const MeshOptions o = coarse_base();
  const GridPlan plan = plan_grid(m.query, m.stats, o, m.input);
  ASSERT_TRUE(plan.adaptive);
  const AdaptivePlan& a = *plan.adaptive;
  EXPECT_DOUBLE_EQ(plan.first.cell_size, a.base_cell) << "placement 0 takes the adaptive grid's base cell";
  EXPECT_LT(a.smallest_cell, a.base_cell) << "refined";
  EXPECT_LE(a.estimated_hexes, 20000.0);
  EXPECT_GT(a.estimated_hexes, 0.0);
  EXPECT_LE(a.smallest_cell, a.base_cell);
  EXPECT_GE(a.smallest_cell, a.finest_wanted * (1 - 1e-9)) << "never finer than the field asks";
  // The smallest cell is a level of the base (a power of 3 below it) or what the field asks for.
  const double levels = std::log(a.base_cell / a.smallest_cell) / std::log(3.0);
  const bool on_a_level = std::abs(levels - std::round(levels)) < 1e-6;
  EXPECT_TRUE(on_a_level || std::abs(a.smallest_cell - a.finest_wanted) < 1e-9 * a.finest_wanted) << levels;
  const double f = std::min(a.finest_wanted, a.base_cell);
  EXPECT_NEAR(a.uniform_hexes, m.stats.total_volume / (f * f * f), 1e-9 * a.uniform_hexes);
  EXPECT_FALSE(a.field.sources.empty());
  // Deterministic: the same plan again.
  const GridPlan again = plan_grid(m.query, m.stats, o, m.input);
  ASSERT_TRUE(again.adaptive);
  EXPECT_EQ(again.adaptive->base_cell, a.base_cell);
  EXPECT_EQ(again.adaptive->smallest_cell, a.smallest_cell);
  EXPECT_EQ(again.adaptive->estimated_hexes, a.estimated_hexes);
}

TEST(PlanAdaptiveGrid, TheUserBaseCellIsTheOnlyCandidate) {
  const Planned m("cshape");
  MeshOptions o;
  o.max_cell_size = 1.0;
  const GridPlan plan = plan_grid(m.query, m.stats, o, m.input);
  ASSERT_TRUE(plan.adaptive);
  EXPECT_NEAR(plan.adaptive->base_cell, 1.0, 1e-9);
  EXPECT_LT(plan.adaptive->smallest_cell, 1.0) << "the cshape's slot asks for cells below 1";
}

TEST(PlanGrid, AModelTheBudgetResolvesKeepsTheUniformResolution) {
  const Planned m("box");
  const GridPlan plan = plan_grid(m.query, m.stats, MeshOptions{}, m.input);
  EXPECT_FALSE(plan.adaptive);
  ASSERT_TRUE(plan.uniform);
  EXPECT_DOUBLE_EQ(plan.first.cell_size, plan.uniform->cell_size);
}

TEST(PlanGrid, InfoAndMeshPlanTheSameGrid) {
  const Planned m("cshape");
  const ModelInfo info = model_info(m.brep);
  const GridPlan plan = plan_grid(m.query, m.stats, MeshOptions{}, m.input);
  EXPECT_EQ(info.grid.adaptive.has_value(), plan.adaptive.has_value());
  EXPECT_EQ(info.grid.first.cell_size, plan.first.cell_size);
}

TEST(MeshModelOnThePlannedGrid, IsRefinedVerifiedAndNearTheEstimate) {
  const BRep b = generate_model("cshape");
  MeshOptions o = coarse_base();
  o.stage = MeshStage::Base;
  const MeshResult r = mesh_model(b, o);
  ASSERT_TRUE(r.ok) << "the adaptive base mesh is verified topologically equivalent";
  ASSERT_NE(r.adaptive, nullptr);
  EXPECT_GE(r.refinement_rounds, 1);
  EXPECT_LT(r.smallest_cell, r.grid.spacing()) << "refined below the base cell";
  const Planned m("cshape");
  const AdaptivePlan plan = *plan_grid(m.query, m.stats, o, m.input).adaptive;
  // The estimate samples leaf centres: within a factor of two of the hexes made (no failure-driven
  // rounds on this model, which would add hexes).
  if (r.refinement_rounds == 1) {
    EXPECT_GT(static_cast<double>(r.mesh.hexes.size()), 0.5 * plan.estimated_hexes);
    EXPECT_LT(static_cast<double>(r.mesh.hexes.size()), 2.0 * plan.estimated_hexes);
  }
}

}  // namespace
}  // namespace hexembed
