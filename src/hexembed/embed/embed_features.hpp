#pragma once
/// @file embed_features.hpp
/// The paper's feature embedding (section 4), bottom-up: vertices (4.1), curves (4.2), surfaces
/// (4.3) and volumes (4.4), producing a base grid that is topologically equivalent to the B-Rep
/// whenever every stage succeeds.

#include "hexembed/embed/curve_cells.hpp"
#include "hexembed/embed/curve_paths.hpp"
#include "hexembed/embed/embed_vertices.hpp"
#include "hexembed/embed/surfaces.hpp"

namespace hexembed {

/// Options of every stage of `embed_features`.
struct FeatureOptions {
  VertexOptions vertices;
  CurvePathOptions curves;
  CurveCellOptions curve_cells;
  SurfaceOptions surfaces;
  ProgressFn progress;  ///< passed to every stage that has none of its own
};

/// Runs the four stages on a fresh `embedding` (no cell owned). The report collects every stage's
/// per-entity diagnostics; `ok()` means each stage captured every entity (the verifier still
/// decides whether the result is topologically equivalent). Throws Cancelled from the hook.
EmbedReport embed_features(const BRepQuery& query, Embedding& embedding, const FeatureOptions& options = {});

}  // namespace hexembed
