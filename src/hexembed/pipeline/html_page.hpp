#pragma once
/// @file html_page.hpp
/// The fixed parts of the HTML report (html_report.hpp): its style sheet and the script that draws the
/// 3D view and the histogram from the page's data (the JSON in <script id="hexembed-data">).

#include <string_view>

namespace hexembed {

/// The report's CSS.
std::string_view html_report_style();

/// The report's script. Reads the data: "nodes" (flat x y z), "quads" (flat, 4 node indices each),
/// "quad_surface", "quad_sj" (the scaled Jacobian of each quad's hex, null when none), "lines" (flat, 2
/// each), "surface_colours" (per surface, "#rrggbb"), "markers" (number, where), "histogram" (labels,
/// counts, centres). Needs THREE (with THREE.OrbitControls) and Chart; sets
/// document.documentElement.dataset.view to "ready" after the first frame.
std::string_view html_report_script();

}  // namespace hexembed
