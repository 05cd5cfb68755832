#pragma once
/// @file inout.hpp
/// The traditional in-out base grids of the paper's section 3 and Fig. 3, kept as baselines:
/// cells whose centroid is inside the model (`InOutMode::Inside`), or those plus every cell the
/// boundary passes through (`InOutMode::InsideOrIntersected`), with ownership assigned the
/// traditional way: each boundary face of the selected cells to the nearest surface, each B-Rep
/// vertex to the nearest boundary node, and boundary edges between faces of two different surfaces
/// to the nearest curve. The paper predicts that these grids are not topologically equivalent to
/// the B-Rep in general (Figs. 1 and 3); the verifier says where.

#include "hexembed/brep/query.hpp"
#include "hexembed/core/progress.hpp"
#include "hexembed/embed/embedding.hpp"

namespace hexembed {

/// Which cells an in-out base grid keeps.
enum class InOutMode { Inside, InsideOrIntersected };

/// Options of `classify_cells` and `embed_inout`.
struct InOutOptions {
  InOutMode mode = InOutMode::Inside;
  ProgressFn progress;
};

/// Volume containing each cell centroid (grid space -> model space through the grid transform),
/// kNone outside: the dense result `out[c]` for every cell c. Casts one ray per grid column along
/// each of the three axes (slightly offset off the lattice) and takes the majority of the three
/// parity walks per cell, so a ray grazing a triangle edge cannot flip a cell. Multithreaded over
/// columns; the result does not depend on the thread count. O(cells + columns * hits).
void classify_cells(const BRepQuery& query, const Grid& grid, std::vector<VolumeId>& out,
                    const ProgressFn& progress = {});

/// Marks the cells each surface triangle passes through (the "intersected" cells of Fig. 3, left).
/// `out[c]` is set to 1 for such cells (0 elsewhere).
void mark_intersected_cells(const BRep& brep, const Grid& grid, std::vector<std::uint8_t>& out,
                            const ProgressFn& progress = {});

/// Builds an in-out base grid and its traditional ownership in `embedding` (whose cells must be
/// unowned). Never throws for a topologically wrong result: that is the verifier's finding.
EmbedReport embed_inout(const BRepQuery& query, Embedding& embedding, const InOutOptions& options);

}  // namespace hexembed
