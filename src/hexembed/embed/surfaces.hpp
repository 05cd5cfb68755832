#pragma once
/// @file surfaces.hpp
/// Surface and volume embedding (paper sections 4.3 and 4.4).
///
/// Two steps of `embed_features`, with the curve stage between them:
///  - `label_cells`, after the vertex stage: the cells at vertex nodes are decided; every other cell
///    takes the side of the model its centre lies on (the in-out classification). Then a manifold
///    repair: at every node whose 2x2x2 block is not manifold (the paper's forbidden configurations:
///    two cells diagonal at an edge, M0 and M1 only; cells touching at a corner), the undecided cell
///    of the block nearest to the surfaces (the most ambiguous one) is flipped, preferring a flip that
///    makes the block manifold; decided cells never change. Then 4.4: per volume, the face-connected
///    component holding the cells its vertices decided is kept (a flood fill from known interior
///    cells); other pieces are discarded.
///  - `embed_surfaces` (4.3), after the curves: an advancing front from the faces captured at
///    vertices and curves; from each front edge that is not on a curve, the next face is the one
///    boundary face among the three candidates (down, forward, up) that the cells imply; fronts
///    advance until they close against each other or stop at curves. A front that reaches a face of
///    another surface is a leak (reported). Boundary left unreached (a surface with no curves: a
///    sphere, a torus) is given to the surface most of its faces are nearest to.

#include "hexembed/brep/query.hpp"
#include "hexembed/core/progress.hpp"
#include "hexembed/embed/embedding.hpp"
#include "hexembed/embed/node_star.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace hexembed {

/// Options of `label_cells` and `embed_surfaces`.
struct SurfaceOptions {
  int max_repair_rounds = 50;  ///< passes of the manifold repair
  ProgressFn progress;
};

/// The cells at one node (a 2x2x2 block on the uniform grid) and which of them share a face there.
struct CellBlock {
  NodeCells cells;                               ///< BaseGrid::node_cells order (kNoGrid off the grid)
  FixedList<StarMask, kMaxNodeCells> adjacency;  ///< bit j of adjacency[i]: cells i and j share a face at the node
};

/// The block of cells at `node`.
CellBlock cell_block(const BaseGrid& grid, GridIndex node);

/// True when the boundary between the cells of `set` (bit i = block.cells[i]) and the other cells of
/// the block is a disc at the block's node: both are face-connected, or one of them is empty. A cell
/// off the grid counts as a cell outside the set.
bool manifold_block(const CellBlock& block, StarMask set);

/// Fills the undecided cells from `classification`,
/// repairs the manifoldness (cells decided before the call never change) and keeps each volume's
/// main component. Afterwards every cell is a volume's or kExcluded.
EmbedReport label_cells(const BRepQuery& query, const std::vector<VolumeId>& classification, Embedding& embedding,
                        const SurfaceOptions& options = {});

/// The advancing fronts from the faces already claimed (at vertices and curves),
/// over the boundary of the labelled cells; claims every boundary face for a surface.
EmbedReport embed_surfaces(const BRepQuery& query, Embedding& embedding, const SurfaceOptions& options = {});

/// The boundary faces of volume v around grid edge e as a run: the v cells around e
/// (BaseGrid::edge_cells order) when they are one contiguous run short of all of them; count 0 when
/// e is not a manifold boundary edge of v.
bool boundary_run(const Embedding& embedding, GridIndex edge, VolumeId v, int* first, int* count);

/// How the front moves at a front edge (paper Fig. 11): rotating about the edge from the outer cell
/// of the current face through its inner cell M0, the next face leaves v right after M0 (Down:
/// a convex corner, no new cell), after the next cell M1 (Forward: a plane, one more cell) or after
/// M2 or later (Up: a concave corner, two or more cells; at a Cartesian edge exactly two).
enum class FrontMove { Down, Forward, Up, None };

/// The next face of the front of volume v at grid edge `edge` after boundary face `face`
/// (kNoGrid and FrontMove::None when `face` is not a boundary face of v at `edge`).
GridIndex front_step(const Embedding& embedding, GridIndex edge, GridIndex face, VolumeId v, FrontMove* move = nullptr);

}  // namespace hexembed
