#pragma once
/// @file html_report.hpp
/// The report of a meshing run as one self-contained HTML page (what `hexembed mesh --report R.html`
/// writes): a 3D view of the boundary and interface quads coloured by surface or by the scaled
/// Jacobian of their hex (three.js), with the curves drawn and every diagnostic marked where it is;
/// the scaled-Jacobian histogram (Chart.js); the run's summary; a table of every B-Rep entity with
/// the mesh entities it owns and how far they lie from its geometry; and the diagnostics and warnings
/// (numbered as their markers). The JavaScript libraries are Debian's (libjs-three, libjs-chart.js),
/// read when the page is written and inlined: the page needs nothing else to open, offline.

#include "hexembed/pipeline/mesh_model.hpp"

#include <filesystem>
#include <string>

namespace hexembed {

/// Where `write_html_report` finds the libraries it inlines (Debian's paths by default).
struct HtmlReportOptions {
  std::filesystem::path three_js = "/usr/share/javascript/three/three.min.js";  ///< libjs-three (r111)
  /// libjs-three's mouse orbit, pan and zoom of the view (THREE.OrbitControls)
  std::filesystem::path orbit_controls_js = "/usr/share/javascript/three/examples/js/controls/OrbitControls.js";
  std::filesystem::path chart_js = "/usr/share/javascript/chart.js/chart.min.js";  ///< libjs-chart.js (3.x)
};

/// One surface's colour in the view and the entity table, "#rrggbb": hues spread by the golden angle
/// over the surface ids, so that neighbours in id differ.
std::string surface_colour(Index surface);

/// The page for `result` as a string (deterministic: no time, no memory figure). Throws IOError naming
/// a library file that cannot be read (and the Debian package that has it).
std::string html_report(const MeshResult& result, const HtmlReportOptions& options = {});

/// Writes `html_report(result, options)` to `path` atomically. Throws IOError (a library file or the
/// page cannot be read or written).
void write_html_report(const MeshResult& result, const std::filesystem::path& path,
                       const HtmlReportOptions& options = {});

/// Throws IOError naming the first library of `options` that cannot be read (and its Debian package):
/// what a caller checks before meshing so that a missing library does not cost the run.
void check_html_report_libraries(const HtmlReportOptions& options = {});

/// True when `path`'s extension is .html or .htm (any case): the report to write is this page, else JSON.
bool is_html_report(const std::filesystem::path& path);

}  // namespace hexembed
