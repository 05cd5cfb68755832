// The HTML report: the run's figures as static HTML (readable without JavaScript), the view's data as JSON,
// the libraries and the page's own script inlined. See html_report.hpp.
#include "hexembed/pipeline/html_report.hpp"

#include "hexembed/core/atomic_file.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/io/ownership_sets.hpp"
#include "hexembed/pipeline/html_page.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace hexembed {

namespace fs = std::filesystem;

namespace {

/// A finding marked in the view: its number, what it is and where.
struct Marker {
  std::string category;  ///< "cannot be embedded", "inverted hexes", ...
  EntityRef entity;
  std::string text;
  Vec3 where = Vec3::Zero();
};

std::string escape(std::string_view s) {
  std::string out;
  out.reserve(s.size());
  for (char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string read_library(const fs::path& path, const char* package) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  if (in) s << in.rdbuf();
  if (!in || s.str().empty())
    throw IOError(fmt::format("{}: cannot read it for the HTML report (Debian package {})", path.string(), package));
  return s.str();
}

/// `text` safe inside <script>: "</script" (any case) cannot end the element early.
std::string script_safe(std::string text) {
  for (std::size_t at = text.find("</"); at != std::string::npos; at = text.find("</", at + 2)) {
    std::string tail = text.substr(at + 2, 6);
    std::transform(tail.begin(), tail.end(), tail.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (tail == "script") text.replace(at, 2, "<\\/");
  }
  return text;
}

std::string entity_name(EntityRef e) { return fmt::format("{} {}", dim_name(e.dim), e.id); }

std::string point_text(const Vec3& p) { return fmt::format("({:.4g}, {:.4g}, {:.4g})", p.x(), p.y(), p.z()); }

/// Every finding with a place, in the order the page lists them (numbered from 1).
std::vector<Marker> markers(const MeshResult& r) {
  std::vector<Marker> out;
  for (const EntityDiagnostic& d : r.diagnostics)
    out.push_back({"cannot be embedded", d.entity,
                   d.kind + ": " + d.reason +
                       (d.suggested_cell_size > 0 ? fmt::format(" (try cell size {:.3g})", d.suggested_cell_size) : ""),
                   d.where});
  for (const InvertedRegion& g : r.inverted_regions)
    out.push_back({"inverted hexes", g.at,
                   fmt::format("{} inverted hex{} in volume {} (worst scaled Jacobian {:.3f})", g.hexes,
                               g.hexes == 1 ? "" : "es", g.volume, g.worst),
                   g.centre});
  for (const FeatureBelowCell& s : r.features_below_cell)
    out.push_back({"feature below the cell", s.feature.a,
                   fmt::format("{} of {:.3g} (cell {:.3g}; try cell size {:.3g})", s.feature.kind, s.feature.size,
                               r.grid.spacing(), s.suggested_cell_size),
                   s.feature.where});
  for (const FarFromGeometry& f : r.far_entities)
    out.push_back({"far from its geometry",
                   {f.entity.dim, f.entity.id},
                   fmt::format("{:.2f} cells from its geometry on average (try cell size {:.3g})", f.entity.mean_cells,
                               f.suggested_cell_size),
                   f.entity.where});
  for (const FarEntity& f : r.overhangs)
    out.push_back(
        {"overhangs its geometry",
         {f.dim, f.id},
         fmt::format("the mesh overhangs this half-turn entity ({:.2f} cells, pessimistic mean)", f.mean_cells),
         f.where});
  return out;
}

// --- The view's data ----------------------------------------------------------------------------------

/// Per quad, the hex it is a face of (the one of its surface's inner volume when there are two), or kNone.
std::vector<Index> quad_hexes(const HexMesh& mesh) {
  using Key = std::array<Index, 4>;
  std::vector<std::pair<Key, Index>> keys;
  keys.reserve(mesh.quads.size());
  for (std::size_t q = 0; q < mesh.quads.size(); ++q) {
    Key k = mesh.quads[q];
    std::sort(k.begin(), k.end());
    keys.push_back({k, static_cast<Index>(q)});
  }
  std::sort(keys.begin(), keys.end());
  std::vector<Index> out(mesh.quads.size(), kNone);
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h) {
    for (const auto& face : kHexFaces) {
      Key k{};
      for (std::size_t c = 0; c < 4; ++c) k[c] = mesh.hexes[h][static_cast<std::size_t>(face[c])];
      std::sort(k.begin(), k.end());
      auto it = std::lower_bound(keys.begin(), keys.end(), std::pair<Key, Index>{k, kNone});
      for (; it != keys.end() && it->first == k; ++it) {
        const auto q = static_cast<std::size_t>(it->second);
        const Index s = mesh.quad_surface[q];
        const bool inner = s >= 0 && s < mesh.topology.num_surfaces() &&
                           mesh.topology.surface_volumes[static_cast<std::size_t>(s)][0] == mesh.hex_volume[h];
        if (out[q] == kNone || inner) out[q] = static_cast<Index>(h);
      }
    }
  }
  return out;
}

/// A number for the page's JSON (6 significant digits; null when not finite).
void append_number(std::string& out, double x) {
  if (std::isfinite(x))
    fmt::format_to(std::back_inserter(out), "{:.6g}", x);
  else
    out += "null";
}

template <class T, class F>
void append_array(std::string& out, const char* name, const std::vector<T>& items, F each) {
  fmt::format_to(std::back_inserter(out), "\"{}\":[", name);
  bool first = true;
  for (const T& x : items) {
    if (!first) out += ',';
    first = false;
    each(out, x);
  }
  out += "],";
}

/// The JSON the script draws from (see html_page.hpp): only the nodes on quads and lines, renumbered.
std::string view_data(const MeshResult& r, const std::vector<Marker>& marks) {
  const HexMesh& m = r.mesh;
  std::vector<Index> renumber(m.nodes.size(), kNone);
  std::vector<Vec3> points;
  auto use = [&](Index n) {
    if (renumber[static_cast<std::size_t>(n)] == kNone) {
      renumber[static_cast<std::size_t>(n)] = static_cast<Index>(points.size());
      points.push_back(m.nodes[static_cast<std::size_t>(n)]);
    }
    return renumber[static_cast<std::size_t>(n)];
  };
  std::vector<Index> quads, lines;
  for (const auto& q : m.quads)
    for (Index n : q) quads.push_back(use(n));
  for (const auto& l : m.lines)
    for (Index n : l) lines.push_back(use(n));
  std::vector<double> quad_sj;
  for (Index h : quad_hexes(m))
    quad_sj.push_back(h == kNone || static_cast<std::size_t>(h) >= r.quality.scaled_jacobian.size()
                          ? std::nan("")
                          : r.quality.scaled_jacobian[static_cast<std::size_t>(h)]);

  std::string out = "{";
  append_array(out, "nodes", points, [](std::string& o, const Vec3& p) {
    append_number(o, p.x());
    o += ',';
    append_number(o, p.y());
    o += ',';
    append_number(o, p.z());
  });
  const auto index = [](std::string& o, Index i) { fmt::format_to(std::back_inserter(o), "{}", i); };
  append_array(out, "quads", quads, index);
  append_array(out, "quad_surface", m.quad_surface, index);
  append_array(out, "quad_sj", quad_sj, append_number);
  append_array(out, "lines", lines, index);
  std::vector<Index> surfaces(static_cast<std::size_t>(m.topology.num_surfaces()));
  for (std::size_t s = 0; s < surfaces.size(); ++s) surfaces[s] = static_cast<Index>(s);
  append_array(out, "surface_colours", surfaces, [](std::string& o, Index s) { o += "\"" + surface_colour(s) + "\""; });
  int number = 0;
  append_array(out, "markers", marks, [&](std::string& o, const Marker& mk) {
    fmt::format_to(std::back_inserter(o), "{{\"number\":{},\"where\":[", ++number);
    append_number(o, mk.where.x());
    o += ',';
    append_number(o, mk.where.y());
    o += ',';
    append_number(o, mk.where.z());
    o += "]}";
  });
  const Histogram& h = r.quality.sj_histogram;
  std::vector<std::size_t> bins(h.counts.size());
  for (std::size_t b = 0; b < bins.size(); ++b) bins[b] = b;
  out += "\"histogram\":{";
  append_array(out, "labels", bins, [&](std::string& o, std::size_t b) {
    fmt::format_to(std::back_inserter(o), "\"[{:.2f}, {:.2f}{}\"", h.edges[b], h.edges[b + 1],
                   b + 1 == bins.size() ? "]" : ")");
  });
  append_array(out, "counts", h.counts,
               [](std::string& o, std::int64_t c) { fmt::format_to(std::back_inserter(o), "{}", c); });
  append_array(out, "centres", bins,
               [&](std::string& o, std::size_t b) { append_number(o, 0.5 * (h.edges[b] + h.edges[b + 1])); });
  out.back() = '}';
  out += ",";
  out += "\"cell_size\":";
  append_number(out, r.grid.spacing());
  out += "}";
  // '<' only occurs inside strings here (names are not in the data); keep "</script" out anyway.
  return script_safe(std::move(out));
}

// --- The static parts ------------------------------------------------------------------------------------

std::string summary(const MeshResult& r) {
  const nlohmann::json& d = r.report.data();
  const auto& q = r.quality;
  std::string verdict;
  if (r.ok)
    verdict = r.verify.ok()
                  ? "<span class=\"verdict-ok\">valid: topologically equivalent to the B-Rep (verified)</span>"
                  : "<span class=\"verdict-ok\">valid (a baseline: not topologically equivalent)</span>";
  else if (r.inverted())
    verdict = fmt::format("<span class=\"verdict-failed\">failed: {} hexes stay inverted</span>", q.inverted);
  else
    verdict = fmt::format(
        "<span class=\"verdict-failed\">failed: {} entities could not be embedded, {} verifier "
        "findings</span>",
        r.diagnostics.size(), r.verify.failures.size());
  std::string s = "<dl class=\"summary\">";
  auto row = [&](const std::string& k, const std::string& v) { s += "<dt>" + k + "</dt><dd>" + v + "</dd>"; };
  row("Verdict", verdict);
  row("Method / stage", escape(d.value("method", "")) + " / " + escape(d.value("stage", "")));
  if (d.contains("brep"))
    row("B-Rep",
        fmt::format("{} vertices, {} curves, {} surfaces, {} volumes", d["brep"]["vertices"].get<int>(),
                    d["brep"]["curves"].get<int>(), d["brep"]["surfaces"].get<int>(), d["brep"]["volumes"].get<int>()));
  row("Mesh", fmt::format("{} hexes, {} nodes, {} quads, {} curve edges", r.mesh.num_hexes(), r.mesh.num_nodes(),
                          r.mesh.quads.size(), r.mesh.lines.size()));
  const auto& c = r.grid.cells();
  row("Grid",
      fmt::format("{} x {} x {} cells of {:.4g}, placement {}{}{}", c[0], c[1], c[2], r.grid.spacing(), r.placement,
                  r.centred ? ", centred" : "", r.grid.transform().is_identity() ? "" : ", aligned"));
  if (r.resolution) row("Cell size chosen", escape(r.resolution->reason));
  row("Scaled Jacobian",
      fmt::format("min {:.3f}, mean {:.3f}; condition max {:.3g}; edge ratio max {:.3g}; {} inverted",
                  q.min_scaled_jacobian, q.mean_scaled_jacobian, q.max_condition, q.max_edge_ratio, q.inverted));
  if (r.completion) {
    const CompleteReport& cr = *r.completion;
    row("Completion", fmt::format("{} sheet hexes; smoothing {} sweeps, worst scaled Jacobian {:.3f} -> {:.3f}{}",
                                  cr.pillow.new_hexes, cr.smooth.iterations, cr.smooth.initial_min,
                                  q.min_scaled_jacobian, cr.guarded ? " (guarded relaxation)" : ""));
  }
  for (const std::string& f : r.verify.failures) row("Verifier", escape(f));
  for (const MeshNote& n : r.notes) row("Note", escape(n.text));
  if (r.completion)
    for (const std::string& n : r.completion->project.notes) row("Note", escape(n));
  return s + "</dl>";
}

/// Per dimension and id, the numbers of the markers that name the entity.
std::map<std::pair<int, Index>, std::string> findings_by_entity(const std::vector<Marker>& marks) {
  std::map<std::pair<int, Index>, std::string> out;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    std::string& s = out[{static_cast<int>(marks[i].entity.dim), marks[i].entity.id}];
    s += fmt::format("{}<a href=\"#finding-{}\">#{}</a> {}", s.empty() ? "" : "<br>", i + 1, i + 1,
                     escape(marks[i].category));
  }
  return out;
}

std::string entity_table(const MeshResult& r, const std::vector<Marker>& marks) {
  const HexMesh& m = r.mesh;
  const MeshTopology& t = m.topology;
  // Names as the files write them (ownership_sets), the CAD's where the mesh is too broken for that.
  std::array<std::vector<std::string>, 4> names = {t.vertex_names, t.curve_names, t.surface_names, t.volume_names};
  try {
    OwnershipSets sets = ownership_sets(m);
    names = {sets.vertex_names, sets.curve_names, sets.surface_names, sets.volume_names};
  } catch (const std::logic_error&) {
  }
  // What each entity owns: its nodes, and its lines, quads or hexes.
  const std::array<Index, 4> count = {t.num_vertices, t.num_curves(), t.num_surfaces(), t.num_volumes()};
  std::array<std::vector<std::int64_t>, 4> nodes, cells;
  for (int d = 0; d < 4; ++d) {
    nodes[d].assign(static_cast<std::size_t>(count[d]), 0);
    cells[d].assign(static_cast<std::size_t>(count[d]), 0);
  }
  for (const EntityRef& o : m.node_owner)
    if (o.valid() && o.id < count[static_cast<int>(o.dim)])
      ++nodes[static_cast<int>(o.dim)][static_cast<std::size_t>(o.id)];
  auto tally = [&](int d, const std::vector<Index>& owner) {
    for (Index e : owner)
      if (e >= 0 && e < count[d]) ++cells[d][static_cast<std::size_t>(e)];
  };
  tally(1, m.line_curve);
  tally(2, m.quad_surface);
  tally(3, m.hex_volume);
  std::map<std::pair<int, Index>, EntityDistance> distance;
  for (const EntityDistance& e : r.verify.distances) distance[{static_cast<int>(e.dim), e.id}] = e;
  const auto median = r.verify.figures.find("median_edge");
  const double h = median != r.verify.figures.end() ? median->second : 0.0;
  const auto findings = findings_by_entity(marks);

  std::string s =
      "<div class=\"entity-table\"><table id=\"entities\"><thead><tr><th>B-Rep entity</th><th>Name (in the files)</th>"
      "<th>Mesh entities owned</th><th>Distance to geometry<br>mean / max (cells)</th><th>Findings</th></tr></thead>"
      "<tbody>";
  static constexpr std::array<const char*, 4> kOwned = {"", "lines", "quads", "hexes"};
  for (int d = 0; d < 4; ++d) {
    const auto dim = static_cast<Dim>(d);
    for (Index id = 0; id < count[d]; ++id) {
      const auto i = static_cast<std::size_t>(id);
      std::string owned;
      if (d == 0) {
        const Index node = i < m.vertex_node.size() ? m.vertex_node[i] : kNone;
        owned = node == kNone ? "<span class=\"verdict-failed\">not captured</span>" : fmt::format("node {}", node);
      } else {
        owned = fmt::format("{} {}, {} nodes", cells[d][i], kOwned[static_cast<std::size_t>(d)], nodes[d][i]);
      }
      std::string dist = "<span class=\"muted\">-</span>";
      if (const auto it = distance.find({d, id}); it != distance.end() && h > 0)
        dist = d == 0 ? fmt::format("{:.3g} ({:.2f})", it->second.mean_cells * h, it->second.mean_cells)
                      : fmt::format("{:.3g} / {:.3g} ({:.2f} / {:.2f})", it->second.mean_cells * h,
                                    it->second.max_cells * h, it->second.mean_cells, it->second.max_cells);
      const std::string swatch =
          d == 2 ? "<span class=\"swatch\" style=\"background:" + surface_colour(id) + "\"></span>" : "";
      const auto f = findings.find({d, id});
      s += fmt::format(
          "<tr data-kind=\"{}\" data-id=\"{}\"><td>{}{} {}</td><td>{}</td><td class=\"num\">{}</td>"
          "<td class=\"num\">{}</td><td>{}</td></tr>",
          dim_name(dim), id, swatch, dim_name(dim), id,
          escape(i < names[static_cast<std::size_t>(d)].size() ? names[static_cast<std::size_t>(d)][i] : ""), owned,
          dist, f == findings.end() ? "" : f->second);
    }
  }
  return s + "</tbody></table></div>";
}

std::string findings_list(const std::vector<Marker>& marks) {
  if (marks.empty()) return "<p id=\"findings\" class=\"muted\">None: every entity is captured and resolved.</p>";
  std::string s = "<ol id=\"findings\" class=\"findings\">";
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const Marker& mk = marks[i];
    s += fmt::format(
        "<li id=\"finding-{}\" data-marker=\"{}\"><span class=\"marker-no\">#{}</span> <b>{}</b>: {}: {} "
        "<span class=\"muted\">at {}</span></li>",
        i + 1, i + 1, i + 1, escape(mk.category), escape(mk.entity.valid() ? entity_name(mk.entity) : "model"),
        escape(mk.text), point_text(mk.where));
  }
  return s + "</ol>";
}

}  // namespace

std::string surface_colour(Index surface) {
  // Hue by the golden angle; two saturation/value levels alternate so that similar hues differ too.
  const double hue = std::fmod(0.11 + 0.618033988749895 * static_cast<double>(surface), 1.0) * 6.0;
  const double sat = surface % 2 ? 0.45 : 0.60, val = surface % 2 ? 0.92 : 0.80;
  const double c = val * sat, x = c * (1 - std::fabs(std::fmod(hue, 2.0) - 1)), m = val - c;
  const int sector = static_cast<int>(hue);
  const std::array<std::array<double, 3>, 6> rgb = {{{c, x, 0}, {x, c, 0}, {0, c, x}, {0, x, c}, {x, 0, c}, {c, 0, x}}};
  const auto& p = rgb[static_cast<std::size_t>(std::clamp(sector, 0, 5))];
  auto byte = [&](double v) { return static_cast<int>(std::lround(255.0 * (v + m))); };
  return fmt::format("#{:02x}{:02x}{:02x}", byte(p[0]), byte(p[1]), byte(p[2]));
}

std::string html_report(const MeshResult& r, const HtmlReportOptions& options) {
  const std::string three = read_library(options.three_js, "libjs-three");
  const std::string orbit = read_library(options.orbit_controls_js, "libjs-three");
  const std::string chart = read_library(options.chart_js, "libjs-chart.js");
  const std::vector<Marker> marks = markers(r);
  const std::string input = r.report.data().value("input", "");
  const std::string title = input.empty() ? std::string("model") : fs::path(input).filename().string();

  std::string page;
  page += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n";
  page += "<link rel=\"icon\" href=\"data:,\">\n";
  page += "<title>hexembed report: " + escape(title) + "</title>\n<style>" + std::string(html_report_style()) +
          "</style>\n</head><body>\n";
  page += "<header><h1>hexembed report: " + escape(title) + "</h1><p>" + escape(input) + "</p></header>\n<main>\n";
  page += "<section><h2>Summary</h2>" + summary(r) + "</section>\n";
  page +=
      "<section><h2>Mesh</h2><div class=\"columns\"><div><div id=\"view\"><div id=\"view-status\"></div></div>"
      "<div class=\"controls\">Colour: <label><input type=\"radio\" name=\"colour\" value=\"surface\" checked> "
      "by surface</label><label><input type=\"radio\" name=\"colour\" value=\"sj\"> by scaled Jacobian</label>"
      "</div><div class=\"legend-box\"><span id=\"legend-surface\">each surface its colour (the swatches in the "
      "entity table); black lines: curves; red spheres: findings, numbered as below</span><span id=\"legend-sj\" "
      "style=\"display:none\">scaled Jacobian of the quad's hex: 0 <span id=\"legend\"></span> 1 "
      "(dark red: inverted, grey: no hex)</span></div></div>"
      "<div><canvas id=\"histogram\" width=\"460\" height=\"300\"></canvas></div></div></section>\n";
  page += fmt::format("<section><h2>Diagnostics and warnings ({})</h2>", marks.size()) + findings_list(marks) +
          "</section>\n";
  page += "<section><h2>Entities</h2>" + entity_table(r, marks) + "</section>\n</main>\n";
  page += "<script type=\"application/json\" id=\"hexembed-data\">" + view_data(r, marks) + "</script>\n";
  page += "<script>" + script_safe(three) + "</script>\n<script>" + script_safe(orbit) + "</script>\n<script>" +
          script_safe(chart) + "</script>\n<script>" + std::string(html_report_script()) + "</script>\n";
  page += "</body></html>\n";
  return page;
}

void write_html_report(const MeshResult& result, const fs::path& path, const HtmlReportOptions& options) {
  const std::string page = html_report(result, options);
  AtomicFile file(path);
  file.stream() << page;
  file.commit();
}

void check_html_report_libraries(const HtmlReportOptions& options) {
  const std::array<std::pair<const fs::path*, const char*>, 3> libraries = {
      {{&options.three_js, "libjs-three"},
       {&options.orbit_controls_js, "libjs-three"},
       {&options.chart_js, "libjs-chart.js"}}};
  for (const auto& [path, package] : libraries) {
    std::ifstream in(*path, std::ios::binary);
    if (!in || in.peek() == std::ifstream::traits_type::eof())
      throw IOError(fmt::format("{}: cannot read it for the HTML report (Debian package {})", path->string(), package));
  }
}

bool is_html_report(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".html" || ext == ".htm";
}

}  // namespace hexembed
