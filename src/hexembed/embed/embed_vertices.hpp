#pragma once
/// @file embed_vertices.hpp
/// The vertex-embedding stage (paper section 4.1): every B-Rep vertex gets a grid node, each of its
/// curve ends a half-edge at that node (ranked by the sum of mu, eq. 1), each surface sector a path
/// of quarter faces between the half-edges of its two curves (scored by m, eqs. 2-3; together a
/// simple closed loop), and the octant cells on the loop's inside side go to the star's volume.
///
/// All geometry is evaluated on the facets (model units) and mapped to grid space with
/// `grid.transform()`; lattice choices are in grid cells.

#include "hexembed/brep/query.hpp"
#include "hexembed/core/progress.hpp"
#include "hexembed/embed/embedding.hpp"
#include "hexembed/embed/node_star.hpp"

#include <cstddef>
#include <span>
#include <vector>

namespace hexembed {

/// Options of `embed_vertices`.
struct VertexOptions {
  /// How many of the best curve -> half-edge pairings (by the sum of mu) are tried for a face loop
  /// (the paper: "a limited number of edge-curve pairings will need to be tested").
  std::size_t max_pairings = 24;
  /// Collision resolution searches free nodes within this many cells (per axis, in the cell size at
  /// the vertex) of a vertex's nearest node first, then in boxes twice as large, up to the whole grid.
  int collision_search_radius = 2;
  ProgressFn progress;
};

/// Step (a) on its own: where each vertex goes. `points` are the vertices' positions in grid space;
/// `related[v]` lists (sorted) the vertices sharing a curve with v. Each vertex takes its nearest
/// node (`BaseGrid::nearest_node`); when several want one node the closest keeps it (ties: lower id)
/// and the others, in order of their distance to their wanted node (then id), take the nearest free
/// node within `search_radius` cells (per axis) of it, preferring nodes not adjacent (one grid edge
/// away) to the node of a vertex they do not share a curve with, then the smaller distance, then the
/// smaller node id. Nodes adjacent to a related vertex are allowed (the curve between them can be
/// that edge). Returns the node per vertex; `displaced[v]` (optional output) is set for
/// the vertices moved off their nearest node. Throws InvalidInput for size mismatches and
/// ResourceError when there are more vertices than nodes.
///
/// `fronts[v]` (optional, grid space) lists the directions in which v's curved curves leave it.
/// Where given, the wanted node is the corner of the cell containing v that lies behind the fewest
/// of them (a dot product with the node's offset from v below -tolerance), then behind the fewest
/// half-turn arcs whose other end was already placed behind (vertices in id order), then the nearest; a
/// node behind the start of an arc would take the curve's first grid edge back over its end (and a
/// projection onto the arc from there can fall onto its other end). Where two arcs leave v in
/// opposite directions (the two halves of a circle) every corner lies behind one of them; the
/// second rule then keeps a half circle from having both its ends behind. Straight curves need no
/// entry. Vertices with another vertex within two cells keep the plain rule (their room is needed
/// for collisions).
struct ArcFront {
  Vec3 direction;         ///< unit tangent, grid space, pointing into the curve
  CurveId curve = kNone;  ///< the curve leaving the vertex in that direction
  /// How far behind (grid cells) still counts as in front. An arc that turns by less than half a
  /// turn has no point opposite a node a little behind its start, so a projection from there
  /// stays at the start: `embed_vertices` gives such arcs a quarter cell (a corner 0.1 cells
  /// behind need not give way to one 0.9 cells in front, with the curves at the vertex following
  /// it a cell off their geometry). Half circles and longer arcs get none.
  double tolerance = 0.0;
  /// A half circle or longer arc (no tolerance): its two ends are kept from both lying behind it.
  bool half_turn = false;
};
std::vector<GridIndex> assign_vertex_nodes(const BaseGrid& grid, std::span<const Vec3> points,
                                           std::span<const std::vector<VertexId>> related, int search_radius,
                                           std::vector<bool>* displaced = nullptr,
                                           std::span<const std::vector<ArcFront>> fronts = {});

/// What the stage chose for one curve end at a vertex.
struct CurveEndChoice {
  CurveId curve = kNone;
  bool at_start = true;            ///< the curve leaves the vertex at its start
  int half_edge = -1;              ///< NodeStar numbering, -1 when not embedded
  GridIndex grid_edge = kNoGrid;   ///< the grid edge claimed for the curve
  double mu = 0.0;                 ///< eq. 1 value of the chosen pairing
};

/// The face path chosen for one surface sector of a star.
struct SectorChoice {
  SurfaceId surface = kNone;
  HalfEdgePath path;                ///< half-edges from curve i's to curve i+1's (star order)
  std::vector<int> quarter_faces;   ///< the path's quarter faces (NodeStar numbering)
  std::vector<GridIndex> grid_faces;///< the same as grid face ids (claimed for `surface`)
  double m = 0.0;                   ///< eq. 2 value (normalised, see path_metric)
  int ideal_faces = 0;              ///< J of eq. 3
};

/// The face loop and inside cells chosen for one star (one volume) at a vertex.
struct StarChoice {
  VolumeId volume = kNone;
  std::vector<SectorChoice> sectors;   ///< per star surface, in star order
  StarMask inside = 0;                 ///< octants on the inside (right) side of the loop
  std::vector<GridIndex> inside_cells; ///< their cells (owned by `volume`), ascending octant
  bool normals_agree = true;           ///< the surfaces' normals point to the outside side
};

/// Outcome of one vertex.
enum class VertexStatus {
  Embedded,    ///< node, half-edges, faces and cells claimed
  NoCurves,    ///< a vertex ending no curve: only the node is claimed
  Valence,     ///< more curve ends than the node has edges: only the node is claimed
  NoFaceLoop,  ///< no tried pairing admits a face loop: only the node is claimed
  Collision,   ///< a loop exists only through grid entities owned by others: only the node is claimed
  NoNode,      ///< no free node was found (or claimed) for the vertex
};

/// Everything chosen for one vertex (what curve and surface embedding start from).
struct VertexChoice {
  GridIndex node = kNoGrid;
  bool displaced = false;              ///< moved off its nearest node by collision resolution
  VertexStatus status = VertexStatus::NoNode;
  std::vector<CurveEndChoice> ends;    ///< the vertex's curve ends, sorted by (curve, start end first)
  std::vector<StarChoice> stars;       ///< per `Vertex::stars` entry
  int pairing_rank = -1;               ///< rank (0 = best mu sum) of the pairing used
  double mu_sum = 0.0;                 ///< sum of mu of that pairing
  double m_sum = 0.0;                  ///< sum of m over all sectors of all stars
};

/// Result of the vertex stage for later stages, indexed by VertexId.
struct VertexEmbedding {
  std::vector<VertexChoice> vertices;

  /// The choice for curve end (c, at_start) at vertex v, nullptr when v has no such end.
  [[nodiscard]] const CurveEndChoice* find_end(VertexId v, CurveId c, bool at_start) const;
};

/// Paper 4.1 on every vertex of `brep`, into `embedding` (whose grid is used; typically fresh):
///  (a) nodes by `assign_vertex_nodes`, claimed for their vertices;
///  (b) curve ends -> half-edges ranked by the sum of mu (eq. 1, P_G at arc length h/2), skipping
///      half-edges off the grid, owned by another curve, or ending at another vertex's node unless
///      the curve ends there;
///  (c) for the best `max_pairings` pairings, a backtracking search over the face paths of each
///      surface sector (between consecutive paired half-edges in star order; faces and half-edges
///      used once; together a simple closed cycle) maximising the sum of m (eq. 2); the best total
///      wins, ties to the better mu rank. Stars of several volumes at one vertex are searched in
///      order and share the path of a surface between them;
///  (d) the octants on the right of the loop (the star runs counter-clockwise seen from outside,
///      so the left is outside) -> cells of the star's volume, cross-checked against the sectors'
///      outward normals (a disagreement is noted in the report);
///  (e) claims half-edges (grid edges -> curves) and quarter faces (grid faces -> surfaces).
/// Loops whose inside disagrees with the normals are used only when no agreeing loop exists.
/// Vertices are processed in id order; the result is deterministic. Embedding failures become
/// EntityDiagnostics (kind "valence" with suggested_cell_size 0, "no face loop" or "collision" with
/// half the current cell size; `where` = the vertex, model units) and leave only the node claimed.
/// `query` is accepted for interface symmetry with the other stages (the vertex metrics need only
/// the facets). `result` (optional) receives what was chosen. Throws Cancelled from the progress
/// hook, ResourceError when the grid has fewer nodes than the B-Rep has vertices, TopologyError for
/// a B-Rep whose vertex stars do not match its curves (one not completed by `finalize_brep`).
EmbedReport embed_vertices(const BRep& brep, const BRepQuery& query, Embedding& embedding, const VertexOptions& options,
                           VertexEmbedding* result = nullptr);

}  // namespace hexembed
