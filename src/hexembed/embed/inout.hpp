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
///
/// Details: each ray starts one cell before the lower of the grid's and the model's box and is
/// shifted perpendicular to itself by ~1e-6 h (distinct irrational-ish fractions per axis), so it
/// runs along no lattice plane or line and through no diagonal of a lattice-aligned facet. Hits at
/// one point that disagree on the volume after them (a graze) leave the walk's volume unchanged.
/// Vote: the z label stands unless the x and y labels agree against it; when all three differ
/// (several volumes only) the z label is kept. `out` is resized to the grid's cell count; memory
/// beyond it is proportional to the cells where the x and z labels disagree. Throws Cancelled.

void classify_cells(const BRepQuery& query, const Grid& grid, std::vector<VolumeId>& out,
                    const ProgressFn& progress = {});

/// The same on any grid. The uniform grid as above; on an adaptive grid the cells of level 0 take
/// their base cell's column classification and the refined ones (the deeper levels and the
/// transition templates' hexes, all near features) `BRepQuery::locate` of their centre.
/// Multithreaded over fixed chunks (the same result for any thread count). Throws Cancelled.
void classify_cells(const BRepQuery& query, const BaseGrid& grid, std::vector<VolumeId>& out,
                    const ProgressFn& progress = {});

/// Marks the cells each surface triangle passes through (the "intersected" cells of Fig. 3, left).
/// `out[c]` is set to 1 for such cells (0 elsewhere). Exact separating-axis test of each closed
/// triangle (mapped to grid space) against the *open* cell: a triangle lying in a lattice plane, or
/// touching a cell only on its boundary, does not mark it (so a box with faces on lattice planes
/// marks no cell). Multithreaded over triangles; deterministic. Throws Cancelled.
void mark_intersected_cells(const BRep& brep, const Grid& grid, std::vector<std::uint8_t>& out,
                            const ProgressFn& progress = {});

/// Builds an in-out base grid and its traditional ownership in `embedding` (whose cells must be
/// unowned). Never throws for a topologically wrong result: that is the verifier's finding.
///
/// Steps: (1) cell_owner = `classify_cells`; (2) InsideOrIntersected: every marked cell outside is
/// added, owned by the inner volume of the surface nearest its centre (else the lowest volume of its
/// face neighbours); (3) each boundary face of the kept cells (kept vs not kept or off the grid, or
/// between two volumes) -> the surface nearest its centre, or, when that surface does not separate
/// the face's two volumes, the nearest of those that do (searched when there are at most 64);
/// (4) in vertex order, each vertex -> the nearest node of those faces (ties: lower node id); when
/// an earlier vertex holds it, the next nearest free node and a "collision" failure in the report
/// (no node at all: a "no boundary" failure); (5) each edge of those faces whose owned faces belong
/// to at least two surfaces -> the curve nearest its midpoint, or, when that curve bounds fewer than
/// two of those surfaces, the nearest curve that does; (6) the cells not kept become kExcluded
/// (every cell is decided). Notes give the counts. Throws InvalidInput when `embedding` already has
/// owners or labels, Cancelled, ResourceError (memory).
EmbedReport embed_inout(const BRepQuery& query, Embedding& embedding, const InOutOptions& options);

}  // namespace hexembed
