// pipeline/options.cpp: the names of methods, stages and sheet modes, the validation of the options
// (one InvalidInput naming the option), the import options that go with them, and the one hook the
// stages get from the progress and cancel hooks.
#include "hexembed/pipeline/options.hpp"

#include "expect_error.hpp"
#include "hexembed/core/errors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace hexembed {
namespace {

using test::expect_error;

TEST(MeshOptionNames, EveryNameParsesBackToItsValue) {
  for (MeshMethod m : {MeshMethod::Embed, MeshMethod::InOutInside, MeshMethod::InOutIntersect})
    EXPECT_EQ(parse_method(method_name(m)), m) << method_name(m);
  for (MeshStage s : {MeshStage::Base, MeshStage::Final}) EXPECT_EQ(parse_stage(stage_name(s)), s);
  for (PillowMode p : {PillowMode::None, PillowMode::Surfaces, PillowMode::Curves})
    EXPECT_EQ(parse_pillow(pillow_name(p)), p);
  EXPECT_EQ(method_name(MeshMethod::InOutIntersect), "inout-intersect");
  EXPECT_EQ(stage_name(MeshStage::Final), "final");
  EXPECT_EQ(pillow_name(PillowMode::Curves), "curves");
}

TEST(MeshOptionNames, AnUnknownNameIsInvalidInputListingTheKnownOnes) {
  expect_error<InvalidInput>([] { parse_method("sculpt"); },
                             {"--method", "'sculpt'", "embed, inout-inside, inout-intersect"});
  expect_error<InvalidInput>([] { parse_stage("Final"); }, {"--stage", "'Final'", "base, final"});
  expect_error<InvalidInput>([] { parse_pillow(""); }, {"--pillow", "''", "curves, surfaces, none"});
}

TEST(ValidateMeshOptions, TheDefaultsAndEveryUsableValuePass) {
  EXPECT_NO_THROW(validate_mesh_options(MeshOptions{}));
  MeshOptions o;
  o.cells = 1;
  o.min_quality = -1;
  o.max_iterations = 0;
  o.placement = 3;
  o.feature_angle_deg = 180;
  o.cell_budget = 1;
  EXPECT_NO_THROW(validate_mesh_options(o));
  o.cells = 0;
  o.cell_size = 1e-9;
  o.deflection = 1e-12;
  EXPECT_NO_THROW(validate_mesh_options(o));
}

struct BadOption {
  std::function<void(MeshOptions&)> set;
  std::vector<std::string> message;
};

TEST(ValidateMeshOptions, EachBadValueIsInvalidInputNamingTheOption) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<BadOption> bad = {
      {[](MeshOptions& o) { o.cell_size = -1; }, {"--cell-size -1", "positive"}},
      {[&](MeshOptions& o) { o.cell_size = nan; }, {"--cell-size nan"}},
      {[&](MeshOptions& o) { o.cell_size = inf; }, {"--cell-size inf"}},
      {[](MeshOptions& o) { o.cells = -5; }, {"--cells -5", "at least 1"}},
      {[](MeshOptions& o) { o.cell_size = 0.1, o.cells = 10; }, {"--cell-size 0.1 and --cells 10", "one of them"}},
      {[](MeshOptions& o) { o.min_quality = 1.5; }, {"--min-quality 1.5", "[-1, 1]"}},
      {[&](MeshOptions& o) { o.min_quality = nan; }, {"--min-quality"}},
      {[](MeshOptions& o) { o.max_iterations = -1; }, {"--max-iterations -1"}},
      {[](MeshOptions& o) { o.placement = 4; }, {"--placement 4", "0 to 3"}},
      {[](MeshOptions& o) { o.placement = -2; }, {"--placement -2"}},
      {[](MeshOptions& o) { o.feature_angle_deg = 181; }, {"--feature-angle 181", "degrees"}},
      {[](MeshOptions& o) { o.deflection = -0.5; }, {"--deflection -0.5"}},
      {[](MeshOptions& o) { o.cell_budget = 0; }, {"--cell-budget 0", "at least 1"}},
  };
  for (const BadOption& b : bad) {
    MeshOptions o;
    b.set(o);
    expect_error<InvalidInput>([&] { validate_mesh_options(o); }, b.message);
  }
}

TEST(ImportOptionsOfMeshOptions, CarryTheResolutionTessellationAndFeatureAngle) {
  MeshOptions o;
  o.cells = 42;
  o.deflection = 0.01;
  o.feature_angle_deg = 45;
  int calls = 0;
  const ImportOptions io = import_options(o, [&](std::string_view, double) { return ++calls > 0; });
  EXPECT_EQ(io.cells, 42);
  EXPECT_EQ(io.cell_size, 0.0);
  EXPECT_EQ(io.deflection, 0.01);
  EXPECT_EQ(io.feature_angle_deg, 45);
  ASSERT_TRUE(io.progress);
  EXPECT_TRUE(io.progress("import", 0.5));
  EXPECT_EQ(calls, 1);
  o.cells = 0;
  o.cell_size = 0.25;
  EXPECT_EQ(import_options(o).cell_size, 0.25);
  EXPECT_FALSE(import_options(o).progress);
}

TEST(RunHook, EmptyWithoutHooksAndPassesProgressOn) {
  EXPECT_FALSE(run_hook(MeshOptions{}));
  MeshOptions o;
  std::vector<std::pair<std::string, double>> seen;
  o.progress = [&](std::string_view stage, double f) {
    seen.emplace_back(std::string(stage), f);
    return f < 0.9;  // asks to stop near the end
  };
  const ProgressFn hook = run_hook(o);
  ASSERT_TRUE(hook);
  EXPECT_TRUE(hook("embed", 0.25));
  EXPECT_FALSE(hook("embed", 0.95));
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_EQ(seen[0].first, "embed");
  EXPECT_EQ(seen[0].second, 0.25);
  EXPECT_THROW(report_progress(hook, "embed", 0.95), Cancelled);
}

TEST(RunHook, TheCancelHookStopsTheStagesAndTheStepsBetweenThem) {
  MeshOptions o;
  bool stop = false;
  int progress_calls = 0;
  o.cancel = [&] { return stop; };
  const ProgressFn hook = run_hook(o);
  ASSERT_TRUE(hook);
  EXPECT_TRUE(hook("mesh", 0.1));
  EXPECT_NO_THROW(check_cancel(o));
  stop = true;
  EXPECT_FALSE(hook("mesh", 0.2));
  EXPECT_THROW(check_cancel(o), Cancelled);
  o.progress = [&](std::string_view, double) { return ++progress_calls > 0; };
  EXPECT_FALSE(run_hook(o)("mesh", 0.3));
  EXPECT_EQ(progress_calls, 0) << "a cancelled run does not report progress";
  EXPECT_NO_THROW(check_cancel(MeshOptions{}));
}

}  // namespace
}  // namespace hexembed
