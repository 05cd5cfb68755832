// The verifier agrees with ../shared/tools/hexcheck.py, the independent acceptance checker: for a set
// of good and corrupted meshes written to MSH 4.1, verify_mesh(read_msh(FILE)).ok() is true exactly
// when hexcheck exits 0, and the figures both compute (hexes, nodes, scaled Jacobian, volume, Euler
// characteristic per surface) are equal.

#include "hexembed/io/msh.hpp"
#include "hexembed/mesh/structured.hpp"
#include "hexembed/verify/verify.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

namespace hexembed {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// One case: a mesh file and whether hexembed's verifier should pass it (a guard against both
/// checkers agreeing on a wrong verdict).
struct Case {
  std::string name;
  fs::path file;
  bool expect_ok = true;
  double min_sj = -1e300;  ///< passed to both as a minimum scaled Jacobian when > -1e300
};

HexMesh box() { return structured_box_mesh(Vec3(0.0, -1.0, 0.5), Vec3(2.0, 0.5, 1.5), {3, 3, 3}); }

std::vector<Case> write_cases(const fs::path& dir) {
  std::vector<Case> cases;
  auto add = [&](const std::string& name, const HexMesh& m, bool ok, bool binary = false, double min_sj = -1e300) {
    const fs::path f = dir / (name + ".msh");
    write_msh(m, f, {binary});
    cases.push_back({name, f, ok, min_sj});
  };
  add("box", box(), true);
  add("box_binary", box(), true, true);
  {
    HexMesh m = box();  // a quad removed from surface 0
    m.quads.erase(m.quads.begin() + 4);
    m.quad_surface.erase(m.quad_surface.begin() + 4);
    add("quad_removed", m, false);
  }
  {
    HexMesh m = box();  // curve 0 split: its middle line removed
    std::size_t seen = 0;
    for (std::size_t i = 0; i < m.lines.size(); ++i) {
      if (m.line_curve[i] == 0 && seen++ == 1) {
        m.lines.erase(m.lines.begin() + static_cast<std::ptrdiff_t>(i));
        m.line_curve.erase(m.line_curve.begin() + static_cast<std::ptrdiff_t>(i));
        break;
      }
    }
    add("curve_split", m, false);
  }
  {
    HexMesh m = box();  // vertex 0's point element on the first interior node of curve 0
    for (std::size_t i = 0; i < m.lines.size(); ++i) {
      if (m.line_curve[i] == 0) {
        m.vertex_node[0] = m.lines[i][1];
        break;
      }
    }
    add("vertex_moved", m, false);
  }
  {
    HexMesh m = box();  // the centre hex removed: a cavity whose faces are on no surface
    m.hexes.erase(m.hexes.begin() + 13);
    m.hex_volume.erase(m.hex_volume.begin() + 13);
    add("hex_removed", m, false);
  }
  {
    HexMesh m = box();  // surfaces 0 and 2 merged
    for (Index& s : m.quad_surface) s = s == 2 ? 0 : s;
    add("surfaces_merged", m, false);
  }
  {
    HexMesh m = box();  // the centre hex mirrored: topology intact, quality not
    auto& h = m.hexes[13];
    h = {h[4], h[5], h[6], h[7], h[0], h[1], h[2], h[3]};
    add("inverted", m, true);
    add("inverted_min_sj", m, false, false, 0.2);
  }
  // Assemblies with interfaces, a cavity, and corruptions at an interface.
  const std::vector<double> p01{0, 1}, p012{0, 1, 2}, p0123{0, 1, 2, 3};
  std::vector<Index> cavity(27, 0);
  cavity[13] = kNone;
  const HexMesh two = structured_lattice_mesh({p012, p01, p01}, {0, 1}, {2, 2, 2});
  add("two_boxes", two, true);
  add("eight_cubes", structured_lattice_mesh({p012, p012, p012}, {0, 1, 2, 3, 4, 5, 6, 7}, {2, 2, 2}), true, true);
  add("cavity", structured_lattice_mesh({p0123, p0123, p0123}, cavity, {1, 2, 1}), true);
  {
    HexMesh m = two;  // a quad of the interface (surface 1) removed
    const auto q = static_cast<std::size_t>(std::find(m.quad_surface.begin(), m.quad_surface.end(), 1) - m.quad_surface.begin());
    m.quads.erase(m.quads.begin() + static_cast<std::ptrdiff_t>(q));
    m.quad_surface.erase(m.quad_surface.begin() + static_cast<std::ptrdiff_t>(q));
    add("interface_quad_removed", m, false);
  }
  {
    HexMesh m = two;  // the interface's interior node owned by volume 0
    for (EntityRef& o : m.node_owner) {
      if (o == EntityRef{Dim::Surface, 1}) o = {Dim::Volume, 0};
    }
    add("interface_node_in_volume", m, false);
  }
  {
    HexMesh m = two;  // the interface's quads given to surface 0 (x = 0)
    for (Index& s : m.quad_surface) s = s == 1 ? 0 : s;
    add("interface_merged", m, false);
  }
  return cases;
}

/// A hex box meshed by gmsh itself (transfinite, recombined), MSH 4.1.
const char* kGmshBox = R"PY(
import gmsh, sys
gmsh.initialize(["box"], readConfigFiles=False)
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.occ.addBox(0, 0, 0, 1, 2, 3)
gmsh.model.occ.synchronize()
for _, t in gmsh.model.getEntities(1):
    gmsh.model.mesh.setTransfiniteCurve(t, 4)
for _, t in gmsh.model.getEntities(2):
    gmsh.model.mesh.setTransfiniteSurface(t)
    gmsh.model.mesh.setRecombine(2, t)
gmsh.model.mesh.setTransfiniteVolume(1)
gmsh.model.mesh.generate(3)
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.write(sys.argv[1])
gmsh.finalize()
)PY";

/// hexcheck's exit status and its --json figures.
struct HexcheckResult {
  int status = -1;
  json figures;
  std::string output;
};

/// Runs hexcheck --json on every case at once (one process each, in parallel: its start-up
/// dominates) and collects the exit status and figures of each.
std::vector<HexcheckResult> run_hexcheck(const std::vector<Case>& cases) {
  std::string cmd;
  for (const Case& c : cases) {
    const std::string f = c.file.string();
    std::string one = "/usr/bin/python3 " + test::hexcheck_path().string() + " --json " + f;
    if (c.min_sj > -1e300) one += " --min-sj " + std::to_string(c.min_sj);
    cmd += "(" + one + " > " + f + ".out 2>&1; echo $? > " + f + ".rc) & ";
  }
  cmd += "wait";
  std::string ignored;
  test::run_command(cmd, &ignored);
  std::vector<HexcheckResult> results;
  for (const Case& c : cases) {
    HexcheckResult r;
    std::ifstream rc(c.file.string() + ".rc");
    rc >> r.status;
    std::ifstream out(c.file.string() + ".out");
    for (std::string line; std::getline(out, line);) {
      r.output += line + "\n";
      if (!line.empty() && line.front() == '{') r.figures = json::parse(line);
    }
    results.push_back(std::move(r));
  }
  return results;
}

TEST(AgreesWithHexcheck, SameVerdictAndFigures) {
  if (test::hexcheck_path().empty()) GTEST_SKIP() << "../shared/tools/hexcheck.py is absent";
  if (!test::have_python_oracles()) GTEST_SKIP() << "/usr/bin/python3 cannot import gmsh, numpy and scipy";
  const fs::path dir = test::temp_dir("agrees_with_hexcheck");
  std::vector<Case> cases = write_cases(dir);
  {
    std::ofstream(dir / "gmsh_box.py") << kGmshBox;
    std::string out;
    const fs::path f = dir / "gmsh_box.msh";
    ASSERT_EQ(test::run_command("/usr/bin/python3 " + (dir / "gmsh_box.py").string() + " " + f.string(), &out), 0) << out;
    cases.push_back({"gmsh_box", f, true});
  }
  const std::vector<HexcheckResult> checked = run_hexcheck(cases);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const HexcheckResult& h = checked[i];
    SCOPED_TRACE(c.name);
    VerifyOptions o;
    o.min_scaled_jacobian = c.min_sj;
    const HexMesh m = read_msh(c.file);
    const VerifyReport r = verify_mesh(m, o);
    ASSERT_TRUE(h.status == 0 || h.status == 1) << h.output;
    std::string ours;
    for (const auto& f : r.failures) ours += "  " + f + "\n";
    EXPECT_EQ(r.ok(), h.status == 0) << "ours:\n" << ours << "hexcheck:\n" << h.output;
    EXPECT_EQ(r.ok(), c.expect_ok) << ours;
    // Figures both compute.
    ASSERT_TRUE(h.figures.is_object()) << h.output;
    EXPECT_EQ(r.figures.at("hexes"), h.figures["hexes"].get<double>());
    EXPECT_EQ(r.figures.at("nodes"), h.figures["nodes"].get<double>());
    EXPECT_NEAR(r.figures.at("min_scaled_jacobian"), h.figures["min_scaled_jacobian"].get<double>(), 1e-12);
    EXPECT_NEAR(r.figures.at("mean_scaled_jacobian"), h.figures["mean_scaled_jacobian"].get<double>(), 1e-12);
    EXPECT_EQ(r.figures.at("inverted"), h.figures["inverted"].get<double>());
    EXPECT_NEAR(r.figures.at("volume"), h.figures["volume"].get<double>(), 1e-9);
    EXPECT_NEAR(r.figures.at("median_edge"), h.figures["median_edge"].get<double>(), 1e-12);
    if (h.figures.contains("surface_euler")) {
      for (Index s = 0; s < static_cast<Index>(r.surface_euler.size()); ++s) {
        EXPECT_EQ(r.surface_euler[static_cast<std::size_t>(s)], h.figures["surface_euler"][std::to_string(s + 1)].get<int>()) << "surface " << s;
      }
    }
  }
}

}  // namespace
}  // namespace hexembed
