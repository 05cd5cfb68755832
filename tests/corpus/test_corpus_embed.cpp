// Corpus tier: the paper's stress models (../shared/models/paper). Side by side with the in-out
// baselines at 20, 40 and 80 cells, the feature embedding must give a topologically equivalent base
// mesh, judged by hexembed's verifier and, when /usr/bin/python3 has gmsh, by the independent
// ../shared/tools/hexcheck.py. The baselines' verdicts are printed, not asserted (the paper predicts
// failures; what they do is a finding).
#include "hexembed/cad/import.hpp"
#include "hexembed/embed/embed_features.hpp"
#include "hexembed/embed/inout.hpp"
#include "hexembed/io/msh.hpp"
#include "hexembed/mesh/from_embedding.hpp"
#include "hexembed/verify/verify.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cctype>
#include <cstdio>
#include <string>
#include <utility>

using namespace hexembed;
namespace fs = std::filesystem;

namespace {

struct Verdict {
  bool embedded = false;  ///< every stage captured every entity (embed only)
  bool ours = false;      ///< hexembed's verifier
  int hexcheck = -1;      ///< exit code of hexcheck.py, -1 when not run
  int check_file = -1;    ///< hexembed's verifier on the MSH file read back (as `hexembed check --cad`)
  Index hexes = 0;
  std::string finding;
};

Verdict run(const fs::path& model, const std::string& method, std::int64_t cells, bool with_hexcheck) {
  ImportOptions io;
  io.cells = cells;
  const BRep brep = import_model(model, io);
  const BRepQuery query(brep);
  GridOptions go;
  go.cells = cells;
  const Grid grid = make_grid(brep.points, {}, go);
  Embedding emb(grid);
  Verdict v;
  if (method == "embed") {
    const EmbedReport r = embed_features(query, emb);
    v.embedded = r.ok();
    if (!r.ok()) v.finding = r.failures.front().reason;
  } else {
    InOutOptions o;
    o.mode = method == "inout-inside" ? InOutMode::Inside : InOutMode::InsideOrIntersected;
    embed_inout(query, emb, o);
  }
  const HexMesh mesh = mesh_from_embedding(brep, emb);
  v.hexes = mesh.num_hexes();
  VerifyOptions vo;
  vo.match_by_geometry = true;
  const VerifyReport vr = verify_against_brep(mesh, brep, query, vo);
  v.ours = vr.ok();
  if (!vr.ok() && v.finding.empty()) v.finding = vr.failures.front();
  if (with_hexcheck && mesh.num_hexes() > 0) {
    const fs::path out = test::temp_dir("corpus_embed") / (model.stem().string() + "_" + method + ".msh");
    write_msh(mesh, out);
    v.hexcheck = test::run_hexcheck(out, model);  // the output is captured and dropped
    const HexMesh back = read_msh(out);
    v.check_file = verify_against_brep(back, brep, query, vo).ok() ? 0 : 1;
  }
  return v;
}

/// A test name from a model file parameter: its stem, with '_' for what gtest does not allow.
std::string model_test_name(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = fs::path(info.param).stem().string();
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

}  // namespace

class PaperSideBySide : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(PaperSideBySide, EmbeddingPassesWhereBaselinesMayNot) {
  const auto& [name, cells] = GetParam();
  const fs::path model = test::shared_model("paper/" + name + ".step");
  if (model.empty()) GTEST_SKIP() << "../shared/models is absent: corpus tier skipped";
  const bool oracle = test::have_python_oracles() && !test::hexcheck_path().empty();
  for (const std::string method : {"inout-inside", "inout-intersect", "embed"}) {
    const Verdict v = run(model, method, cells, oracle);
    std::printf("%-10s %4d %-16s hexes %7d  ours %-4s  hexcheck %-4s  %s\n", name.c_str(), cells, method.c_str(),
                v.hexes, v.ours ? "PASS" : "FAIL", v.hexcheck < 0 ? "-" : (v.hexcheck == 0 ? "PASS" : "FAIL"),
                v.finding.substr(0, 80).c_str());
    // `hexembed check` and hexcheck.py agree on pass/fail, baselines included.
    if (v.hexcheck >= 0) EXPECT_EQ(v.check_file == 0, v.hexcheck == 0) << name << " " << method << " at " << cells;
    if (method == "embed") {
      EXPECT_TRUE(v.embedded) << name << " at " << cells << ": " << v.finding;
      EXPECT_TRUE(v.ours) << name << " at " << cells << ": " << v.finding;
      if (v.hexcheck >= 0) EXPECT_EQ(v.hexcheck, 0) << name << " at " << cells << ": hexcheck rejects the embedding";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Fig1To3, PaperSideBySide,
                         ::testing::Combine(::testing::Values("pyramid4", "cshape"), ::testing::Values(20, 40, 80)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::to_string(std::get<1>(info.param));
                         });

class PaperSingleVolumes : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(PaperSingleVolumes, EmbeddingIsTopologicallyEquivalent) {
  const auto& [name, cells] = GetParam();
  const fs::path model = test::shared_model("paper/" + name + ".step");
  if (model.empty()) GTEST_SKIP() << "../shared/models is absent: corpus tier skipped";
  const Verdict v = run(model, "embed", cells, false);
  EXPECT_TRUE(v.embedded) << name << " at " << cells << ": " << v.finding;
  EXPECT_TRUE(v.ours) << name << " at " << cells << ": " << v.finding;
}

INSTANTIATE_TEST_SUITE_P(Models, PaperSingleVolumes,
                         ::testing::Combine(::testing::Values("pyramid5", "pyramid6", "box_tilted", "cylinder",
                                                              "sphere", "torus", "plate_holes", "lbracket_fillet",
                                                              "block_chamfer"),
                                            ::testing::Values(20, 40)),
                         [](const auto& info) {
                           return std::get<0>(info.param) + "_" + std::to_string(std::get<1>(info.param));
                         });

TEST(PaperPyramid7, ValenceSevenEndsWithTheDiagnostic) {
  const fs::path model = test::shared_model("paper/pyramid7.step");
  if (model.empty()) GTEST_SKIP() << "../shared/models is absent: corpus tier skipped";
  ImportOptions io;
  io.cells = 20;
  const BRep brep = import_model(model, io);
  const BRepQuery query(brep);
  GridOptions go;
  go.cells = 20;
  Embedding emb(make_grid(brep.points, {}, go));
  const EmbedReport r = embed_features(query, emb);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.failures.front().kind, "valence");
  EXPECT_EQ(r.failures.front().entity.dim, Dim::Vertex);
}

// The visible triangle meshes at the resolution the tool picks itself, made by the hexembed command
// (base stage). hexcheck cannot import a triangle mesh as CAD, so it judges topology and ownership
// alone; the entity counts it reports must be the B-Rep's (`hexembed info --json`). netgen_hinge
// and occt_sh1 failed here before closed curves without vertices and curves that leave a vertex
// straight were handled (docs/embedding.md). cino_3holes (470k hexes) is left out for hexcheck's time.
class VisibleTriangleMesh : public ::testing::TestWithParam<std::string> {};

TEST_P(VisibleTriangleMesh, BaseMeshPassesHexcheckAtTheDefaultResolution) {
  const std::string& name = GetParam();
  const fs::path model = test::shared_model("visible/" + name);
  if (model.empty()) GTEST_SKIP() << "../shared/models/visible/" << name << " absent";
  if (!test::have_python_oracles()) GTEST_SKIP() << "/usr/bin/python3 lacks gmsh/numpy/scipy for hexcheck.py";
  const std::string exe = std::string(HEXEMBED_BINARY_DIR) + "/hexembed";
  const fs::path msh = test::temp_dir("corpus_trimesh") / (model.stem().string() + ".msh");
  std::string out;
  ASSERT_EQ(test::run_command(exe + " mesh " + model.string() + " --stage base -q -o " + msh.string(), &out), 0) << out;
  std::string info;
  ASSERT_EQ(test::run_command(exe + " info --json " + model.string(), &info), 0) << info;
  ASSERT_EQ(test::run_hexcheck(msh, {}, "", &out), 0) << out;
  // hexcheck's summary: "... entities={'points': P, 'curves': C, 'surfaces': S, 'volumes': V}".
  auto count_in = [](const std::string& text, const std::string& key, const std::string& sep) {
    const std::size_t at = text.rfind(key);
    if (at == std::string::npos) return -1L;
    return std::stol(text.substr(text.find(sep, at + key.size()) + sep.size()));
  };
  for (const auto& [checker, ours] : {std::pair<std::string, std::string>{"'points'", "\"vertices\""},
                                      {"'curves'", "\"curves\""},
                                      {"'surfaces'", "\"surfaces\""},
                                      {"'volumes'", "\"volumes\""}}) {
    EXPECT_EQ(count_in(out, checker, ":"), count_in(info, ours, ":")) << name << ": " << checker;
  }
  EXPECT_EQ(count_in(out, "'volumes'", ":"), 1) << out;
}

INSTANTIATE_TEST_SUITE_P(Visible, VisibleTriangleMesh,
                         ::testing::Values("netgen_hinge.stl", "occt_sh1.stl", "c3d_fandisk.obj",
                                           "cino_cube_minus_sphere.obj"),
                         model_test_name);

// Visible CAD parts at the resolution the tool picks itself, made by the hexembed command (base
// stage) and judged by hexcheck against the CAD model. gmsh_Angled and nist_ftc_09 have half
// cylinders and split circles, past whose bounds hexcheck's projection lands on the far side:
// they pass since straight rims are walked in front of half-turn surfaces and half circles are not
// left with both ends behind (docs/embedding.md); no mesh here is left overhanging one. mambo
// and nist_ftc_10 (0.5 and 2 million hexes) are left to scripts/acceptance.sh for hexcheck's time.
class VisibleCad : public ::testing::TestWithParam<std::string> {};

TEST_P(VisibleCad, BaseMeshPassesHexcheckAtTheDefaultResolution) {
  const std::string& name = GetParam();
  const fs::path model = test::shared_model("visible/" + name);
  if (model.empty()) GTEST_SKIP() << "../shared/models/visible/" << name << " absent";
  if (!test::have_python_oracles()) GTEST_SKIP() << "/usr/bin/python3 lacks gmsh/numpy/scipy for hexcheck.py";
  const std::string exe = std::string(HEXEMBED_BINARY_DIR) + "/hexembed";
  const fs::path msh = test::temp_dir("corpus_cad") / (model.stem().string() + ".msh");
  std::string log;
  ASSERT_EQ(test::run_command(exe + " mesh " + model.string() + " --stage base -o " + msh.string() + " 2>&1", &log), 0)
      << log;
  std::string out;
  EXPECT_EQ(test::run_hexcheck(msh, model, "", &out), 0) << out;
  EXPECT_NE(out.find("PASS"), std::string::npos) << out;
  EXPECT_EQ(log.find("overhung past"), std::string::npos) << name << ": " << log;
  EXPECT_EQ(log.find("more than a cell from"), std::string::npos) << name << ": " << log;
}

INSTANTIATE_TEST_SUITE_P(Visible, VisibleCad,
                         ::testing::Values("asi_box-corner-cut-fillet.stp", "asi_obstructed-hole.step",
                                           "nist_ftc_11_asme1_rb.stp", "gmsh_Angled.step", "nist_ftc_09_asme1_rd.stp"),
                         model_test_name);
