// Corpus tier: assemblies (paper section 6) at the resolution the tool picks itself, base and final
// stage, made by the hexembed command and judged by the independent ../shared/tools/hexcheck.py
// (which imprints the CAD solids itself): one volume per solid, every interface a surface bounded
// by the right curves; the final mesh with a minimum scaled Jacobian of 0.2. Skips with a message
// when ../shared or the Python oracles are absent.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

namespace fs = std::filesystem;

namespace {

/// (model path under ../shared/models, stage)
class AssemblyModel : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {};

/// The number of volume entities in an MSH 4.1 file's $Entities (its first line: counts of points,
/// curves, surfaces, volumes).
int msh_volume_entities(const fs::path& msh) {
  std::ifstream in(msh);
  std::string line;
  while (std::getline(in, line))
    if (line == "$Entities") break;
  int np = -1, nc = -1, ns = -1, nv = -1;
  in >> np >> nc >> ns >> nv;
  return nv;
}

/// Runs `hexembed mesh MODEL ARGS -o MSH -q`; returns its exit code, its output in `out`.
int run_mesh(const fs::path& model, const std::string& args, const fs::path& msh, std::string* out) {
  const std::string exe = std::string(HEXEMBED_BINARY_DIR) + "/hexembed";
  return hexembed::test::run_command(exe + " mesh " + model.string() + " " + args + " -o " + msh.string() + " -q", out);
}

TEST_P(AssemblyModel, PassesHexcheckAtTheDefaultResolution) {
  const auto [name, stage] = GetParam();
  const fs::path model = hexembed::test::shared_model(name);
  if (model.empty()) GTEST_SKIP() << "../shared/models/" << name << " absent";
  if (!hexembed::test::have_python_oracles()) GTEST_SKIP() << "/usr/bin/python3 lacks gmsh/numpy/scipy for hexcheck.py";
  const fs::path dir =
      hexembed::test::temp_dir(std::string("assembly_") + fs::path(name).stem().string() + "_" + stage);
  const fs::path msh = dir / "m.msh";
  std::string out;
  ASSERT_EQ(run_mesh(model, std::string("--stage ") + stage, msh, &out), 0) << out;
  // More than one block: the mesh is an assembly's, not one merged volume.
  EXPECT_GE(msh_volume_entities(msh), 2);
  const std::string thresholds = std::string(stage) == "final" ? "--min-sj 0.2" : "";
  const int hc = hexembed::test::run_hexcheck(msh, model, thresholds, &out);
  EXPECT_EQ(hc, 0) << out;
}

INSTANTIATE_TEST_SUITE_P(Assemblies, AssemblyModel,
                         ::testing::Combine(::testing::Values("paper/two_boxes.step", "paper/sandwich3.step",
                                                              "paper/eight_cubes.step", "paper/rod_in_block.step",
                                                              "visible/c2d_test_two_joined_cubes.brep"),
                                            ::testing::Values("base", "final")),
                         [](const ::testing::TestParamInfo<AssemblyModel::ParamType>& info) {
                           std::string n =
                               fs::path(std::get<0>(info.param)).stem().string() + "_" + std::get<1>(info.param);
                           for (char& ch : n)
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           return n;
                         });

// The six nested cylinders of c2d_multi_volume_cylinders have interfaces whose quads fold on the
// circles (a staircase along a curve). Without the two-sided curve sheet of pillow_curves those
// quads keep a straight angle after projection: at a cell of 8 the final stage used to end with 44
// inverted hexes. Coarser than the default (4) to keep hexcheck's run short.
TEST(AssemblyInterfaces, NestedCylindersFinalPassesWithTwoSidedCurveSheets) {
  const fs::path model = hexembed::test::shared_model("visible/c2d_multi_volume_cylinders.stp");
  if (model.empty()) GTEST_SKIP() << "../shared/models/visible/c2d_multi_volume_cylinders.stp absent";
  if (!hexembed::test::have_python_oracles()) GTEST_SKIP() << "/usr/bin/python3 lacks gmsh/numpy/scipy for hexcheck.py";
  const fs::path dir = hexembed::test::temp_dir("assembly_cylinders_final");
  const fs::path msh = dir / "m.msh";
  std::string out;
  ASSERT_EQ(run_mesh(model, "--cell-size 8", msh, &out), 0) << out;
  EXPECT_EQ(msh_volume_entities(msh), 6);
  const int hc = hexembed::test::run_hexcheck(msh, model, "--min-sj 0.2", &out);
  EXPECT_EQ(hc, 0) << out;
}

}  // namespace
