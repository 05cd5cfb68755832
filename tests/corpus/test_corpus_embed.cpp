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

#include <cstdio>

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
