#pragma once
/// @file size_field.hpp
/// The size field of a faceted B-Rep: every place where the grid needs small cells, with the cell
/// size wanted there and the entities that want it (issue 14, local enrichment). The paper asks for
/// cells "approximately smaller than the smallest feature size" (section 4); a uniform grid takes
/// the smallest over the whole model (`choose_resolution`), an adaptive grid takes each feature's
/// own size where that feature is. Rules and their justification: docs/enrichment.md, "Size field".
///
/// Units: everything here is in model units, in the model's frame. The grid module lies above
/// brep in the dependency order, so mapping a source to grid space is the caller's: the box's
/// corners go through `GridTransform::to_grid` and the request takes their bounds (the box itself
/// when the transform is the identity; an aligned grid's bounds hold a little more), the size
/// stays as it is (the transform is rigid).

#include "hexembed/brep/measure.hpp"
#include "hexembed/core/progress.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace hexembed {

class BRepQuery;

/// One place that needs cells of at most `size`.
struct SizeSource {
  /// Where, model units: around the measured feature (a curve's box, a wall's rays, ...), grown by
  /// `SizeFieldOptions::margin` cells of `size` on every side. Never empty; may be thin.
  Box3 box;
  /// The cell edge wanted, model units: `feature.size / cells_per_feature`, clamped to
  /// [min_size, max_size].
  double size = 0.0;
  /// What asks for it: the measured feature size (model units, before the division), the point
  /// where the smallest one was measured, the entities (`feature.a`, and `feature.b` where two are
  /// involved) and the kind, one of `size_kinds()`.
  FeatureSize feature;
  friend bool operator==(const SizeSource&, const SizeSource&) = default;
};

/// The measurements to make (all by default).
struct SizeKinds {
  bool curves = true;          ///< "short curve": each curve's length
  bool surfaces = true;        ///< "narrow surface": widths across each surface between its rims
  bool walls_and_gaps = true;  ///< "thin wall", "narrow gap": rays across the material or the outside
  bool vertices = true;        ///< "close vertices", "vertex near curve"
  bool curvature = true;       ///< "curve turning", "surface turning"
};

/// Options of `measure_size_field`.
struct SizeFieldOptions {
  /// Cells wanted across each feature (the uniform default resolution takes 2 as well,
  /// `ResolutionOptions::cells_per_feature`). > 0.
  double cells_per_feature = 2.0;
  double min_size = 0.0;  ///< clamp: no source asks for less (model units; 0 = no clamp; --min-cell-size)
  double max_size = 0.0;  ///< clamp: no source asks for more (model units; 0 = no clamp; --max-cell-size)
  /// Each box is grown by this many cells of its size on every side, so that the cells next to a
  /// feature get the size too, not only those it crosses. >= 0.
  double margin = 1.0;
  /// The samples of one kind and entity (pair) are merged per octave of size and per cube of this
  /// many cells of the octave's size: the count of sources stays near the features' extent in
  /// cells over this, and a merged box asks for at most twice too fine a size. >= 1.
  double cluster_cells = 8.0;
  SizeKinds kinds;
  /// Progress hook, stage "size field"; throws Cancelled when it returns false.
  ProgressFn progress;
};

/// The size field: its sources, smallest size first.
struct SizeField {
  Box3 box;  ///< the model's bounding box (model units)
  /// Sorted by size, then by `smaller_feature` of the features, then kind and box: the same list
  /// for any thread count.
  std::vector<SizeSource> sources;
  /// Exact equality (every coordinate): what determinism tests compare.
  friend bool operator==(const SizeField&, const SizeField&) = default;
};

/// The kinds of source, in the order summaries list them: "short curve", "curve turning",
/// "narrow surface", "surface turning", "thin wall", "narrow gap", "close vertices",
/// "vertex near curve".
const std::vector<std::string>& size_kinds();

/// Measures where the B-Rep needs which cell size (docs/enrichment.md, "Size field"), in model units:
/// - "short curve": each curve's length; box = the curve's box; a = the curve;
/// - "curve turning": at each polyline point where the curve turns, the radius R of the circle
///   through its two segments (R = mean segment / (2 sin(turn / 2)), exact on an inscribed
///   polygon), feature = R pi/2, the length of a quarter turn (so 2 cells per quarter turn, 8
///   round a full circle: for an arc turning by theta over L, L/theta pi/4 per cell); it counts
///   where the direction turns by at least half of that rule's turn per cell (pi/8) across one
///   cell round the point (a bend rather than a lone kink of a few degrees) and the quarter turn is
///   not longer than the curve, within 10 % (else the length asks for less); box = the two segments;
/// - "narrow surface": from each rim edge (from up to 16 points along an edge long for the width)
///   a straight walk across the surface's facets, perpendicular to the rim, to the rim again; it
///   counts unless the two curves leave a common vertex less than 120 degrees apart (a wedge at a
///   corner: the vertices' business) or it returns to the open curve it left within twice its
///   length along it (a circle through its vertex faces itself across its disc, two half circles
///   each other). Where no walk counts, or where the surface is elongated and the rectangle width
///   of `measure_brep` is less than half of every walk, that width over the whole surface. box =
///   the walk and its piece of rim; a = the surface, b = the curve reached;
/// - "surface turning": on a surface whose facet normals turn by an eighth of a turn or more (less
///   asks for less than one cell), along each facet edge the radius of the circle through its ends
///   with the surface's normals there (R = length / (2 sin(turn / 2)), angle-weighted point
///   normals), feature = R pi/2, unless longer than the surface's box diagonal; box = the facets at
///   the edge;
/// - "thin wall", "narrow gap": the rays of `measure_brep` (FeatureRays), each one a sample; box =
///   the source triangle and the ray; a = the source surface, b = the surface reached;
/// - "close vertices", "vertex near curve": from each vertex the closest point on a curve not
///   incident to it (curves whose closest point is a vertex sharing a curve with it are passed
///   over: that distance is a curve's length); a vertex at that point makes it "close vertices"
///   (b = that vertex), else b = the curve. Also two ends of one curve closer than half its length.
/// Samples of one kind and entity (pair) are merged per octave of size and cube of
/// `cluster_cells` cells (the smallest sample names the source). An empty model gives no sources.
/// Deterministic: fixed chunks and ordered merges, the same result for any thread count.
/// `query` must have been built on `brep`. Throws InvalidInput for invalid options, Cancelled.
/// Cost: O(T) rays and O(R sqrt T) walk steps for T triangles and R rim edges, one closest-curve
/// query per vertex.
SizeField measure_size_field(const BRep& brep, const BRepQuery& query, const SizeFieldOptions& options = {});

/// Figures of a size field for `hexembed info` and reports.
struct SizeFieldSummary {
  double smallest = 0.0;  ///< the smallest size wanted (model units; 0 when there is no source)
  double largest = 0.0;   ///< the largest size wanted
  /// The smallest sources, one per (kind, entity a), smallest first: where the smallest cells are
  /// needed and why.
  std::vector<SizeSource> smallest_sources;
  SizeSource largest_source;  ///< the source of the largest size
  /// Per kind present, in `size_kinds()` order: how many sources, and the smallest size they want.
  struct Kind {
    std::string kind;
    std::size_t sources = 0;
    double smallest = 0.0;
  };
  std::vector<Kind> kinds;
  std::size_t sources = 0;
  /// Cells of a uniform grid at the smallest size over the field's box (prod ceil(extent /
  /// smallest), at least 1 per axis): what a uniform grid capturing every feature would take.
  double uniform_cells = 0.0;
};

/// Summarises `field`, listing at most `shown` smallest sources.
SizeFieldSummary summarize(const SizeField& field, std::size_t shown = 5);

}  // namespace hexembed
