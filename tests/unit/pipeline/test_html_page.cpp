// pipeline/html_page.cpp: the report's fixed style and script agree with the page html_report.cpp makes:
// every field of the view's data the script reads is in the page's JSON, every element it looks up by id
// is in the page, and neither the style nor the script can end its element early when inlined.
#include "hexembed/pipeline/html_page.hpp"

#include "hexembed/cad/generate.hpp"
#include "hexembed/pipeline/html_report.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <set>
#include <string>

namespace hexembed {
namespace {

namespace fs = std::filesystem;

/// The names `pattern`'s first group matches in `text`.
std::set<std::string> matches(std::string_view text, const std::string& pattern) {
  std::set<std::string> out;
  const std::string s(text);
  const std::regex re(pattern);
  for (auto it = std::sregex_iterator(s.begin(), s.end(), re); it != std::sregex_iterator(); ++it)
    out.insert((*it)[1].str());
  return out;
}

/// A page of the pyramid at 6 cells with made-up libraries (the real ones: tests/python/test_html_report.py).
std::string pyramid_page() {
  const fs::path dir = test::temp_dir("html_page");
  HtmlReportOptions o;
  o.three_js = dir / "three.js";
  o.orbit_controls_js = dir / "orbit.js";
  o.chart_js = dir / "chart.js";
  for (const auto& p : {o.three_js, o.orbit_controls_js, o.chart_js}) std::ofstream(p) << "var FAKE = 1;";
  MeshOptions mo;
  mo.cells = 6;
  mo.source = "pyramid4.step";
  return html_report(mesh_model(generate_model("pyramid4"), mo), o);
}

TEST(HtmlPage, ScriptReadsOnlyFieldsThePageHas) {
  const std::set<std::string> read = matches(html_report_script(), R"(\bdata\.([a-z_]+))");
  ASSERT_GE(read.size(), 8U);  // nodes, quads, quad_surface, quad_sj, lines, surface_colours, markers, histogram
  const std::string page = pyramid_page();
  const std::string open = "id=\"hexembed-data\">";
  const auto begin = page.find(open);
  ASSERT_NE(begin, std::string::npos);
  const std::string json = page.substr(begin + open.size(), page.find("</script>", begin) - begin - open.size());
  for (const std::string& field : read) EXPECT_NE(json.find("\"" + field + "\":"), std::string::npos) << field;
}

TEST(HtmlPage, ScriptFindsEveryElementItLooksUp) {
  const std::set<std::string> ids = matches(html_report_script(), R"(getElementById\('([A-Za-z0-9_-]+)'\))");
  ASSERT_FALSE(ids.empty());
  const std::string page = pyramid_page();
  for (const std::string& id : ids) EXPECT_NE(page.find("id=\"" + id + "\""), std::string::npos) << id;
}

TEST(HtmlPage, InlinedTextCannotCloseItsElement) {
  const std::regex closing("</(script|style)", std::regex::icase);
  EXPECT_FALSE(std::regex_search(std::string(html_report_script()), closing));
  EXPECT_FALSE(std::regex_search(std::string(html_report_style()), closing));
  EXPECT_NE(html_report_script().find("dataset.view = 'ready'"), std::string_view::npos);  // what the browser test waits for
}

}  // namespace
}  // namespace hexembed
