#pragma once
/// @file enrich.hpp
/// Local enrichment: the feature embedding of section 4 on an adaptive grid (grid/adaptive_grid.hpp)
/// refined where the B-Rep needs smaller cells, and refined again where an embedding still fails:
/// the paper's future work (section 7: "combine mesh enrichment with topology embedding").
/// docs/enrichment.md describes the rounds.

#include "hexembed/brep/size_field.hpp"
#include "hexembed/embed/embed_features.hpp"
#include "hexembed/grid/adaptive_grid.hpp"

#include <memory>
#include <vector>

namespace hexembed {

/// Options of `embed_enriched`.
struct EnrichOptions {
  AdaptiveGridOptions grid;  ///< levels, grading and the hex limit of every round's grid
  /// Rounds of refining where the embedding failed and embedding again, after the first.
  int max_rounds = 3;
  /// A failure asks for cells this much smaller than those where it happened (3: one level).
  double refine_factor = 3.0;
  /// A failure's refinement box reaches this many of the local cells around its place.
  double reach_cells = 2.0;
  FeatureOptions features;
  ProgressFn progress;  ///< passed to every round's stages that have none of their own
};

/// An embedding on an adaptive grid and how it was reached.
struct EnrichedEmbedding {
  std::shared_ptr<const AdaptiveGrid> grid;     ///< the last round's grid
  Embedding embedding;                          ///< on `grid`
  EmbedReport report;                           ///< the last round's report
  std::vector<RefineRequest> requests;          ///< the last round's requests (grid space)
  int rounds = 0;                               ///< embeddings run (1 when the first succeeded)
  std::vector<std::size_t> failures_per_round;  ///< per round, the embedding's failures
};

/// Refinement requests (grid space) for the sources of a size field (brep/size_field.hpp, model
/// units) that ask for cells smaller than `base`'s: each source's box mapped to grid space (the
/// bounds of its transformed corners), its size no smaller than `min_size`. Sources that ask for the
/// base cell or more need nothing. Deterministic (source order).
std::vector<RefineRequest> requests_from_size_field(const SizeField& field, const Grid& base, double min_size);

/// Refinement requests (grid space) for the failures of `report` that name a place: a box of
/// `reach_cells` local cells around it (the cell containing it on `grid`) asking for cells
/// `refine_factor` times smaller. A failure whose cell is already of the size `min_size` or below
/// asks for nothing (refining there is not possible). Deterministic (report order).
std::vector<RefineRequest> requests_from_failures(const EmbedReport& report, const BaseGrid& grid, double min_size,
                                                  double refine_factor = 3.0, double reach_cells = 2.0);

/// Embeds on the adaptive grid over `base` refined by `requests`; while the embedding fails and
/// rounds remain, refines around the failures (`requests_from_failures`) and embeds again from
/// scratch on the finer grid. Stops early when a round's failures ask for no new refinement. The
/// result is the last round's (whether or not it succeeded). Throws what AdaptiveGrid::build and
/// embed_features throw (InvalidInput, ResourceError, Cancelled).
EnrichedEmbedding embed_enriched(const BRepQuery& query, const Grid& base, std::vector<RefineRequest> requests,
                                 const EnrichOptions& options = {});

}  // namespace hexembed
