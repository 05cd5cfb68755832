#include "hexembed/embed/embed_features.hpp"

#include "hexembed/embed/inout.hpp"

namespace hexembed {

namespace {

void append(EmbedReport& to, EmbedReport&& from) {
  for (auto& f : from.failures) to.failures.push_back(std::move(f));
  for (auto& n : from.notes) to.notes.push_back(std::move(n));
}

}  // namespace

EmbedReport embed_features(const BRepQuery& query, Embedding& embedding, const FeatureOptions& options) {
  const BRep& brep = query.brep();
  const BaseGrid& grid = embedding.grid();
  EmbedReport report;

  // Step 1: the side of the model each cell centre lies on (used only where no stage decides).
  std::vector<VolumeId> classification;
  classify_cells(query, grid, classification, options.progress);

  // Step 2: vertices (4.1). The octants at a vertex node that are not the volume's are outside.
  VertexEmbedding vertices;
  append(report, embed_vertices(brep, query, embedding, with_progress(options.vertices, options.progress), &vertices));
  for (const VertexChoice& vc : vertices.vertices) {
    if (vc.status != VertexStatus::Embedded) continue;
    for (GridIndex c : grid.node_cells(vc.node))
      if (c != kNoGrid && embedding.cell_owner(c) == kNone) embedding.set_cell_owner(c, kExcluded);
  }

  // Step 3: cells: the vertex octants stay, the rest by classification, repaired to a manifold
  // boundary; each volume's main component (4.4's flood fill).
  append(report, label_cells(query, classification, embedding, with_progress(options.surfaces, options.progress)));

  // Step 4: curves (4.2): edge chains along that boundary between the vertices' half-edges; the
  // faces beside each chain edge go to the curve's two surfaces.
  CurveEmbedding curves;
  append(report, embed_curve_paths(query, embedding, curves, with_progress(options.curves, options.progress)));
  append(report, claim_curve_faces(query, curves, embedding, with_progress(options.curve_cells, options.progress)));

  // Step 5: surfaces (4.3): advancing fronts from the captured faces.
  append(report, embed_surfaces(query, embedding, with_progress(options.surfaces, options.progress)));
  return report;
}

}  // namespace hexembed
