#pragma once
/// @file surfaces.hpp
/// Surface and volume embedding (paper sections 4.3 and 4.4).
///
/// After the vertex and curve stages, the cells next to every vertex node and curve edge are
/// decided and the faces there belong to their surfaces. The remaining cells take the side of the
/// model their centre lies on (the in-out classification, used only where nothing else decided).
/// Then:
///  1. manifold repair: wherever the decided cells would leave a non-manifold grid edge (the
///     paper's forbidden configuration of two diagonal cells at an edge, M0 and M1 only) or a
///     non-manifold node (a dangling face or cells touching at a corner), the undecided cell whose
///     flip makes the 2x2x2 block around the node manifold and whose new faces score best by mu
///     (eq. 1: face normal against the surface normal, face centre against its projection) is
///     flipped; cells decided by the vertex and curve stages never change;
///  2. volumes (4.4): per volume, the face-connected component of its cells that holds the cells
///     its vertices and curves decided is kept (a flood fill from known interior cells); other
///     pieces are discarded;
///  3. surfaces (4.3): an advancing front from the faces captured at vertices and curves: from each
///     front edge that is not on a curve, the next face is the one boundary face among the three
///     candidates (up, forward, down) that the cells imply; fronts of a surface advance until they
///     close against each other or stop at the surface's curves. A front that reaches a face of
///     another surface is a leak (reported). Boundary left unreached (a surface with no curves: a
///     sphere, a torus, a cavity) is given to the nearest such surface.

#include "hexembed/brep/query.hpp"
#include "hexembed/core/progress.hpp"
#include "hexembed/embed/embedding.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace hexembed {

/// Options of `embed_surfaces_and_volumes`.
struct SurfaceOptions {
  int max_repair_rounds = 50;  ///< passes of the manifold repair
  ProgressFn progress;
};

/// True when the boundary between the set cells and the others of a 2x2x2 block is a disc at the
/// block's centre node: both the set octants and the unset octants are face-connected and neither
/// is empty (octant bit a = positive side along axis a). 8-bit mask, bit o = octant o set.
bool manifold_octants(std::uint8_t mask);

/// Steps 1 and 2 of the stage on their own: fills the undecided cells from `classification`,
/// repairs the manifoldness (cells decided before the call never change) and keeps each volume's
/// main component. Afterwards every cell is a volume's or kExcluded.
EmbedReport label_cells(const BRepQuery& query, const std::vector<VolumeId>& classification, Embedding& embedding,
                        const SurfaceOptions& options = {});

/// Step 3 on its own: the advancing fronts from the faces already claimed (at vertices and curves),
/// over the boundary of the labelled cells; claims every boundary face for a surface.
EmbedReport embed_surfaces(const BRepQuery& query, Embedding& embedding, const SurfaceOptions& options = {});

/// The boundary faces of volume v around grid edge e as a run: the v cells around e (Grid::edge_cells
/// order) when they are 1 to 3 contiguous ones; count 0 when e is not a manifold boundary edge of v.
bool boundary_run(const Embedding& embedding, GridIndex edge, VolumeId v, int* first, int* count);

/// How the front moves at a front edge (paper Fig. 11): rotating about the edge from the outer cell
/// M3 of the current face through its inner cell M0, the next face leaves v right after M0 (Down:
/// a convex corner, no new cell), after the next cell M1 (Forward: a plane, one more cell) or after
/// M2 (Up: a concave corner, two more cells).
enum class FrontMove { Down, Forward, Up, None };

/// The next face of the front of volume v at grid edge `edge` after boundary face `face`
/// (kNoGrid and FrontMove::None when `face` is not a boundary face of v at `edge`).
GridIndex front_step(const Embedding& embedding, GridIndex edge, GridIndex face, VolumeId v, FrontMove* move = nullptr);

/// Fills the undecided cells from `classification` (a volume id or kNone per cell, e.g. from
/// classify_cells), repairs the manifoldness, keeps each volume's main component and assigns every
/// boundary face to a surface by advancing fronts. Entities that cannot be completed (a leak, a
/// volume split by a feature thinner than a cell, a surface with no faces) become diagnostics.
EmbedReport embed_surfaces_and_volumes(const BRepQuery& query, const std::vector<VolumeId>& classification,
                                       Embedding& embedding, const SurfaceOptions& options = {});

}  // namespace hexembed
