#pragma once
/// @file mesh_quality.hpp
/// Per-hex quality of a whole mesh (Verdict's metrics, metrics.hpp) with its summary and a
/// histogram of the scaled Jacobian, for the terminal and the JSON report.

#include "hexembed/mesh/hex_mesh.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace hexembed {

/// A histogram: bin i counts values in [edges[i], edges[i+1]) (the last bin includes its top edge).
struct Histogram {
  std::vector<double> edges;         ///< size bins + 1, increasing
  std::vector<std::int64_t> counts;  ///< size bins
};

/// The quality of every hex and its summary.
struct MeshQuality {
  std::vector<double> scaled_jacobian;  ///< per hex, [-1, 1]
  std::vector<double> condition;        ///< per hex, >= 1 (+inf when inverted)
  std::vector<double> edge_ratio;       ///< per hex, >= 1
  double min_scaled_jacobian = 1.0;
  double mean_scaled_jacobian = 1.0;
  double max_condition = 1.0;
  double max_edge_ratio = 1.0;
  std::int64_t inverted = 0;            ///< hexes with scaled Jacobian <= 0
  /// Scaled Jacobian in 12 bins: [-1, 0), [0, 0.1), ..., [0.9, 1.0), [1.0 - 1e-9, 1] (the last
  /// catches the exact cubes of a grid; values at 1 are not in the [0.9, 1.0) bin).
  Histogram sj_histogram;
};

/// Measures every hex of `mesh` (multithreaded; the result does not depend on the thread count).
/// An empty mesh gives empty arrays and the neutral summary above.
MeshQuality measure_quality(const HexMesh& mesh);

/// The histogram as terminal lines, e.g. "  [0.3, 0.4)      1234  ###", one per non-empty bin.
std::string format_histogram(const Histogram& h, int bar_width = 40);

}  // namespace hexembed
