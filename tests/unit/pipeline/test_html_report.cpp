// pipeline/html_report.cpp (with html_page.cpp): the page holds a row per B-Rep entity with what it owns,
// the view's data agrees with the mesh (nodes of the quads and lines, renumbered; a scaled Jacobian per quad
// from its hex), every finding is listed and marked, names are escaped, the libraries are inlined, the page
// is deterministic, and missing libraries are named with their Debian package. (The page in a browser:
// tests/python/test_html_report.py.)
#include "hexembed/pipeline/html_report.hpp"

#include "hexembed/cad/generate.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/pipeline/html_page.hpp"
#include "test_support.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <regex>
#include <set>

namespace hexembed {
namespace {

namespace fs = std::filesystem;

MeshResult mesh_of(const std::string& model, std::int64_t cells, PillowMode pillow = PillowMode::Curves) {
  MeshOptions o;
  o.cells = cells;
  o.pillow = pillow;
  o.source = model + ".step";
  return mesh_model(generate_model(model), o);
}

/// Libraries made up for the tests: the page is checked without Debian's (the real ones: the Python test).
HtmlReportOptions fake_libraries(const fs::path& dir) {
  HtmlReportOptions o;
  o.three_js = dir / "three.js";
  o.orbit_controls_js = dir / "orbit.js";
  o.chart_js = dir / "chart.js";
  std::ofstream(o.three_js) << "var THREE_FAKE = '</script>';";
  std::ofstream(o.orbit_controls_js) << "var ORBIT_FAKE = 1;";
  std::ofstream(o.chart_js) << "var CHART_FAKE = 1;";
  return o;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

nlohmann::json view_data(const std::string& page) {
  const std::string open = "<script type=\"application/json\" id=\"hexembed-data\">";
  const auto begin = page.find(open) + open.size();
  return nlohmann::json::parse(page.substr(begin, page.find("</script>", begin) - begin));
}

TEST(HtmlReport, ARowPerEntityWithWhatItOwns) {
  const MeshResult r = mesh_of("lbracket", 12);
  ASSERT_TRUE(r.ok);
  const auto dir = test::temp_dir("html_rows");
  const std::string page = html_report(r, fake_libraries(dir));
  const MeshTopology& t = r.mesh.topology;
  EXPECT_EQ(count(page, "<tr data-kind=\"vertex\""), static_cast<std::size_t>(t.num_vertices));
  EXPECT_EQ(count(page, "<tr data-kind=\"curve\""), static_cast<std::size_t>(t.num_curves()));
  EXPECT_EQ(count(page, "<tr data-kind=\"surface\""), static_cast<std::size_t>(t.num_surfaces()));
  EXPECT_EQ(count(page, "<tr data-kind=\"volume\""), static_cast<std::size_t>(t.num_volumes()));
  EXPECT_NE(page.find(fmt::format("{} hexes, ", r.mesh.num_hexes())), std::string::npos);  // the volume's row
  EXPECT_NE(page.find(fmt::format("node {}", r.mesh.vertex_node[0])), std::string::npos);
  EXPECT_NE(page.find("valid: topologically equivalent to the B-Rep (verified)"), std::string::npos);
  // Distances to geometry from the verifier, in cells: a completed mesh lies on its curves and surfaces.
  EXPECT_EQ(r.verify.distances.size(), static_cast<std::size_t>(t.num_vertices + t.num_curves() + t.num_surfaces()));
  for (const EntityDistance& d : r.verify.distances) {
    EXPECT_LE(d.mean_cells, d.max_cells + 1e-12);
    EXPECT_LT(d.max_cells, 0.5) << dim_name(d.dim) << " " << d.id;
  }
}

TEST(HtmlReport, ViewDataIsTheMesh) {
  const MeshResult r = mesh_of("pyramid4", 10);
  const auto dir = test::temp_dir("html_data");
  const nlohmann::json d = view_data(html_report(r, fake_libraries(dir)));
  const HexMesh& m = r.mesh;
  std::set<Index> used;
  for (const auto& q : m.quads) used.insert(q.begin(), q.end());
  for (const auto& l : m.lines) used.insert(l.begin(), l.end());
  EXPECT_EQ(d["nodes"].size(), 3 * used.size());
  ASSERT_EQ(d["quads"].size(), 4 * m.quads.size());
  EXPECT_EQ(d["lines"].size(), 2 * m.lines.size());
  EXPECT_EQ(d["quad_surface"].get<std::vector<Index>>(), m.quad_surface);
  EXPECT_EQ(d["surface_colours"].size(), static_cast<std::size_t>(m.topology.num_surfaces()));
  // Each quad's first corner where the mesh has it (6 significant digits).
  for (std::size_t q = 0; q < m.quads.size(); ++q) {
    const auto k = d["quads"][4 * q].get<std::size_t>();
    const Vec3& p = m.nodes[static_cast<std::size_t>(m.quads[q][0])];
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(d["nodes"][3 * k + c].get<double>(), p[c], 1e-5 * (1 + std::abs(p[c])));
  }
  // Every quad of a one-volume model is a face of a hex: its scaled Jacobian is one of the mesh's.
  for (const auto& v : d["quad_sj"]) {
    ASSERT_TRUE(v.is_number());
    EXPECT_GE(v.get<double>(), r.quality.min_scaled_jacobian - 1e-5);
    EXPECT_LE(v.get<double>(), 1.0 + 1e-9);
  }
  EXPECT_EQ(d["histogram"]["counts"].get<std::vector<std::int64_t>>(), r.quality.sj_histogram.counts);
  EXPECT_EQ(d["markers"].size(), 0u);
}

TEST(HtmlReport, FindingsListedAndMarked) {
  // Without boundary sheets the pyramid keeps inverted hexes at its apex (vertex 4).
  const MeshResult r = mesh_of("pyramid4", 10, PillowMode::None);
  ASSERT_TRUE(r.inverted());
  ASSERT_FALSE(r.inverted_regions.empty());
  const auto dir = test::temp_dir("html_findings");
  const std::string page = html_report(r, fake_libraries(dir));
  const nlohmann::json d = view_data(page);
  const std::size_t n = r.diagnostics.size() + r.inverted_regions.size() + r.features_below_cell.size() +
                        r.far_entities.size() + r.overhangs.size();
  ASSERT_EQ(d["markers"].size(), n);
  EXPECT_EQ(count(page, "<li id=\"finding-"), n);
  const Vec3& c = r.inverted_regions.front().centre;
  const std::size_t first = r.diagnostics.size();  // inverted regions follow the embedding's diagnostics
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(d["markers"][first]["where"][k].get<double>(), c[k], 1e-5);
  EXPECT_NE(page.find("verdict-failed"), std::string::npos);
  EXPECT_NE(page.find("<a href=\"#finding-1\">#1</a> inverted hexes"), std::string::npos);  // in the entity's row
}

TEST(HtmlReport, NamesEscapedAndLibrariesInlined) {
  MeshResult r = mesh_of("box", 6);
  r.mesh.topology.surface_names[0] = "</script><b>top</b>";
  const auto dir = test::temp_dir("html_escape");
  const std::string page = html_report(r, fake_libraries(dir));
  EXPECT_EQ(page.find("<b>top</b>"), std::string::npos);
  EXPECT_NE(page.find("var THREE_FAKE = '<\\/script>';"), std::string::npos);
  EXPECT_NE(page.find("var CHART_FAKE = 1;"), std::string::npos);
  EXPECT_NE(page.find(std::string(html_report_script()).substr(0, 200)), std::string::npos);
  EXPECT_EQ(std::regex_search(page, std::regex("<script[^>]* src=")), false);
  // Only the script elements close a script: the libraries', the data's and the page's own.
  EXPECT_EQ(count(page, "</script>"), 5u);
}

TEST(HtmlReport, DeterministicAndWrittenAtomically) {
  const MeshResult r = mesh_of("box", 6);
  const auto dir = test::temp_dir("html_write");
  const HtmlReportOptions libs = fake_libraries(dir);
  write_html_report(r, dir / "a.html", libs);
  write_html_report(r, dir / "b.html", libs);
  EXPECT_EQ(read_file(dir / "a.html"), read_file(dir / "b.html"));
  EXPECT_EQ(read_file(dir / "a.html"), html_report(r, libs));
  EXPECT_THROW(write_html_report(r, dir / "missing" / "c.html", libs), IOError);
}

TEST(HtmlReport, MissingLibraryNamedWithItsPackage) {
  const MeshResult r = mesh_of("box", 6);
  const auto dir = test::temp_dir("html_missing");
  HtmlReportOptions libs = fake_libraries(dir);
  libs.chart_js = dir / "no_chart.js";
  for (auto call : {+[](const MeshResult&m, const HtmlReportOptions&o) { (void)html_report(m, o); },
                    +[](const MeshResult&, const HtmlReportOptions&o) { check_html_report_libraries(o); }}) {
    try {
      call(r, libs);
      ADD_FAILURE() << "no IOError";
    } catch (const IOError& e) {
      EXPECT_NE(std::string(e.what()).find("no_chart.js"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("libjs-chart.js"), std::string::npos) << e.what();
    }
  }
  EXPECT_NO_THROW(check_html_report_libraries(fake_libraries(dir)));
  EXPECT_FALSE(fs::exists(dir / "c.html"));
}

TEST(HtmlReport, SurfaceColoursDistinctAndStable) {
  std::set<std::string> seen;
  for (Index s = 0; s < 64; ++s) {
    const std::string c = surface_colour(s);
    EXPECT_TRUE(std::regex_match(c, std::regex("#[0-9a-f]{6}"))) << c;
    seen.insert(c);
  }
  EXPECT_EQ(seen.size(), 64u);
  EXPECT_EQ(surface_colour(3), surface_colour(3));
}

TEST(HtmlReport, IsHtmlReportByExtension) {
  EXPECT_TRUE(is_html_report("r.html"));
  EXPECT_TRUE(is_html_report("dir/R.HTM"));
  EXPECT_FALSE(is_html_report("r.json"));
  EXPECT_FALSE(is_html_report("html"));
}

}  // namespace
}  // namespace hexembed
