// Corpus tier: the finished mesh (the default final stage: sheets, projection, smoothing) of every
// single-volume paper model at 20 cells, made by the hexembed command a user runs and judged by the
// independent ../shared/tools/hexcheck.py with the completion acceptance's thresholds (a minimum
// scaled Jacobian of 0.2, nodes within 0.05 cells of their CAD entity, volume kept), plus an Exodus
// file written in the same run. Skips with a message when ../shared or the Python oracles are absent.
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace fs = std::filesystem;

namespace {

class FinalPaperModel : public ::testing::TestWithParam<const char*> {};

TEST_P(FinalPaperModel, PassesHexcheckWithCompletionThresholds) {
  const fs::path model = hexembed::test::shared_model(std::string("paper/") + GetParam() + ".step");
  if (model.empty()) GTEST_SKIP() << "../shared/models/paper absent";
  if (!hexembed::test::have_python_oracles()) GTEST_SKIP() << "/usr/bin/python3 lacks gmsh/numpy/scipy for hexcheck.py";
  const fs::path dir = hexembed::test::temp_dir(std::string("final_") + GetParam());
  const fs::path msh = dir / "m.msh", exo = dir / "m.exo";
  const std::string exe = std::string(HEXEMBED_BINARY_DIR) + "/hexembed";
  std::string out;
  const int rc = hexembed::test::run_command(exe + " mesh " + model.string() + " --cells 20 -o " + msh.string() + " -o " +
                                                 exo.string() + " -q",
                                             &out);
  ASSERT_EQ(rc, 0) << out;
  ASSERT_TRUE(fs::exists(exo));
  const int hc = hexembed::test::run_hexcheck(msh, model, "--min-sj 0.2 --max-dist-cells 0.05", &out);
  EXPECT_EQ(hc, 0) << out;
}

INSTANTIATE_TEST_SUITE_P(Paper, FinalPaperModel,
                         ::testing::Values("block_chamfer", "box_tilted", "cshape", "cylinder", "lbracket_fillet",
                                           "plate_holes", "pyramid4", "pyramid5", "pyramid6", "pyramid7", "sphere", "torus"));

}  // namespace
