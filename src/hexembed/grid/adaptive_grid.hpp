#pragma once
/// @file adaptive_grid.hpp
/// The adaptive base grid of issue 14 (docs/enrichment.md): the uniform Cartesian `Grid` refined
/// locally by node-marked 3-refinement on a strongly balanced 27-tree (refinement_tree.hpp), every
/// leaf replaced by its conforming template (refinement_templates.hpp). The result is a conforming
/// all-hex complex in grid space with explicit adjacency; the feature embedding of paper section 4
/// runs on it (that part is the embed module's). Without refinement it is the base grid itself: the
/// same node positions, node ids (lattice order) and cell ids.
///
/// Ids are dense, deterministic and stored as int32 (counts are limited to kMaxAdaptiveCells hexes,
/// so every id and adjacency offset stays below 2^31); fixed-size accessors return GridIndex, the
/// variable-length lists return spans of int32 (they convert to GridIndex on use):
///   node  ordered by its exact lattice key (z, then y, then x), as Grid's node ids;
///   cell  ordered by (root = base cell id, child path in the tree, template hex);
///   edge  ordered by (lower node id, higher node id); edge_nodes = {lower, higher};
///   face  ordered by (lowest node id, the rest of face_nodes), face_nodes starting at the lowest id.
/// Positions are exact: every node is a rational point of its leaf (a multiple of 1 / kTemplateUnits
/// of its edge) and is keyed on the integer lattice of edge h0 / (kTemplateUnits * 3^deepest_level),
/// so leaves sharing a face make the same nodes there; the position is
/// origin + h0 * (key / (kTemplateUnits * 3^deepest_level)).

#include "hexembed/core/types.hpp"
#include "hexembed/grid/grid.hpp"
#include "hexembed/grid/refinement_tree.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace hexembed {

/// The faces of a hex in `AdaptiveGrid::cell_faces` order (the -x, +x, -y, +y, -z, +z faces of the
/// reference hex, as Grid::cell_faces), each given by local corners (VTK order) counter-clockwise
/// seen from outside the hex.
inline constexpr std::array<std::array<int, 4>, 6> kHexLocalFaces = {
    {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4}, {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}}};
/// The edges of a hex in `AdaptiveGrid::cell_edges` order (VTK's): the bottom face's four, the top
/// face's four, then the four vertical ones.
inline constexpr std::array<std::array<int, 2>, 12> kHexLocalEdges = {
    {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};

/// A conforming all-hex complex over the base grid's box, refined where requested.
class AdaptiveGrid {
 public:
  /// Which template a cell comes from: the leaf itself, or one of the hexes of an EDGE (1 -> 5), FACE
  /// (1 -> 13), CORNER (1 -> 9) or COMPOSITE (1 -> 23..67) transition template, or of a PILLOW (1 -> 7, valence
  /// enrichment) (the values of TemplateKind).
  enum class CellKind : std::uint8_t {
    Regular,
    EdgeTemplate,
    FaceTemplate,
    CornerTemplate,
    CompositeTemplate,
    PillowTemplate
  };

  AdaptiveGrid() = default;

  /// The complex for `requests` (grid space) over `base`. Throws InvalidInput (options out of range,
  /// a bad request), ResourceError (the base grid, the tree or the hexes over options.max_cells, or
  /// too little memory: both checked before the complex is allocated), Cancelled (progress hook).
  /// Deterministic: the same arrays for any thread count.
  static AdaptiveGrid build(const Grid& base, std::span<const RefineRequest> requests,
                            const AdaptiveGridOptions& options);

  [[nodiscard]] const Grid& base() const { return base_; }
  [[nodiscard]] GridIndex num_nodes() const { return static_cast<GridIndex>(positions_.size()); }
  [[nodiscard]] GridIndex num_edges() const { return static_cast<GridIndex>(edge_nodes_.size() / 2); }
  [[nodiscard]] GridIndex num_faces() const { return static_cast<GridIndex>(face_cells_.size() / 2); }
  [[nodiscard]] GridIndex num_cells() const { return static_cast<GridIndex>(cell_level_.size()); }

  /// Grid-space position of node n (model units).
  [[nodiscard]] const Vec3& node_position(GridIndex n) const { return positions_[n]; }
  /// The level L of the tree leaf cell c comes from (0 = a base cell).
  [[nodiscard]] int cell_level(GridIndex c) const { return cell_level_[c]; }
  /// The edge of that leaf, h0 / 3^L (model units); a template's hexes report their leaf's edge.
  [[nodiscard]] double cell_size(GridIndex c) const { return level_size_[cell_level_[c]]; }
  [[nodiscard]] CellKind cell_kind(GridIndex c) const { return static_cast<CellKind>(cell_kind_[c]); }

  /// The 8 corners in the VTK/Gmsh hexahedron order, positively oriented.
  [[nodiscard]] std::array<GridIndex, 8> cell_nodes(GridIndex c) const { return widen<8>(cell_nodes_, c); }
  /// The 6 faces in kHexLocalFaces order.
  [[nodiscard]] std::array<GridIndex, 6> cell_faces(GridIndex c) const { return widen<6>(cell_faces_, c); }
  /// The 12 edges in kHexLocalEdges order.
  [[nodiscard]] std::array<GridIndex, 12> cell_edges(GridIndex c) const { return widen<12>(cell_edges_, c); }
  /// The two nodes of an edge, the lower id first.
  [[nodiscard]] std::array<GridIndex, 2> edge_nodes(GridIndex e) const { return widen<2>(edge_nodes_, e); }
  /// The four nodes of a face in cyclic order, starting at the lowest id, oriented so that the
  /// largest component of the normal (p2 - p0) x (p3 - p1) is positive (an axis-aligned face is
  /// counter-clockwise about +axis, as in Grid::face_nodes).
  [[nodiscard]] std::array<GridIndex, 4> face_nodes(GridIndex f) const { return widen<4>(face_nodes_, f); }
  /// The two cells of a face: [0] on the side opposite the right-hand normal of face_nodes, [1] on
  /// its side; kNoGrid outside the domain (as Grid::face_cells).
  [[nodiscard]] std::array<GridIndex, 2> face_cells(GridIndex f) const { return widen<2>(face_cells_, f); }
  /// face_edges[i] joins face_nodes[i] and face_nodes[(i + 1) % 4].
  [[nodiscard]] std::array<GridIndex, 4> face_edges(GridIndex f) const { return widen<4>(face_edges_, f); }

  /// Edges, faces and cells at a node, ascending ids.
  [[nodiscard]] std::span<const std::int32_t> node_edges(GridIndex n) const {
    return row(node_edge_off_, node_edges_, n);
  }
  [[nodiscard]] std::span<const std::int32_t> node_faces(GridIndex n) const {
    return row(node_face_off_, node_faces_, n);
  }
  [[nodiscard]] std::span<const std::int32_t> node_cells(GridIndex n) const {
    return row(node_cell_off_, node_cells_, n);
  }
  /// The faces around an edge in cyclic order, counter-clockwise about edge_nodes[0] -> [1]. At an
  /// edge on the domain boundary the first face is the one after the outside gap, the last the one
  /// before it.
  [[nodiscard]] std::span<const std::int32_t> edge_faces(GridIndex e) const {
    return row(edge_ring_off_, edge_faces_, e);
  }
  /// Same length as edge_faces: edge_cells[k] lies between edge_faces[k] and edge_faces[(k+1) % n];
  /// kNoGrid (the last entry) for the gap outside the domain at a domain-boundary edge.
  [[nodiscard]] std::span<const std::int32_t> edge_cells(GridIndex e) const {
    return row(edge_ring_off_, edge_cells_, e);
  }

  /// The cell containing grid-space point p, clamped into the domain (via the tree, then the
  /// trilinear map of the leaf's hexes; on a shared face either cell may be returned). Never throws.
  [[nodiscard]] GridIndex containing_cell(const Vec3& p) const;
  /// The node nearest to p clamped into the domain (exact: every leaf within the distance of the
  /// containing cell's nearest corner is searched); ties go to the lower id. Never throws.
  [[nodiscard]] GridIndex nearest_node(const Vec3& p) const;

  [[nodiscard]] double min_cell_size() const { return level_size_[deepest_]; }
  [[nodiscard]] double max_cell_size() const { return level_size_[shallowest_]; }
  /// The deepest leaf level (0 without refinement).
  [[nodiscard]] int deepest_level() const { return deepest_; }
  /// Bytes held by this object's arrays.
  [[nodiscard]] std::uint64_t memory_bytes() const;

 private:
  friend class AdaptiveGridBuilder;

  template <std::size_t N>
  static std::array<GridIndex, N> widen(const std::vector<std::int32_t>& v, GridIndex i) {
    std::array<GridIndex, N> out{};
    for (std::size_t k = 0; k < N; ++k) out[k] = v[N * static_cast<std::size_t>(i) + k];
    return out;
  }
  static std::span<const std::int32_t> row(const std::vector<std::int32_t>& off, const std::vector<std::int32_t>& v,
                                           GridIndex i) {
    return {v.data() + off[i], v.data() + off[i + 1]};
  }
  /// How far (in reference coordinates) p lies outside hex c's trilinear image: 0 inside.
  [[nodiscard]] double outside(GridIndex c, const Vec3& p) const;
  /// p clamped into the domain box.
  [[nodiscard]] Vec3 clamp_to_domain(const Vec3& p) const;

  Grid base_;
  int deepest_ = 0;
  int shallowest_ = 0;
  std::array<double, kMaxRefinementLevel + 1> level_size_{};

  std::vector<Vec3> positions_;
  std::vector<std::int32_t> cell_nodes_, cell_faces_, cell_edges_;
  std::vector<std::uint8_t> cell_level_;
  std::vector<std::uint8_t> cell_kind_;
  std::vector<std::int32_t> edge_nodes_, face_nodes_, face_cells_, face_edges_;
  std::vector<std::int32_t> node_edge_off_, node_edges_, node_face_off_, node_faces_, node_cell_off_, node_cells_;
  std::vector<std::int32_t> edge_ring_off_, edge_faces_, edge_cells_;
  /// Per tree cell: its first child (>= 0), or -(leaf ordinal) - 1 for a leaf.
  std::vector<std::int32_t> tree_link_;
  /// Per leaf ordinal (tree order), its first hex; one entry more at the end.
  std::vector<std::int32_t> leaf_first_hex_;
};

/// The hexes `AdaptiveGrid::build` would make for these arguments (the tree and its templates only,
/// no complex): for `hexembed info` and cell budgets. A count above options.max_cells means build
/// would throw ResourceError. Throws InvalidInput as build, ResourceError when the base grid or the
/// tree's leaves alone exceed options.max_cells, Cancelled.
std::int64_t count_adaptive_cells(const Grid& base, std::span<const RefineRequest> requests,
                                  const AdaptiveGridOptions& options);

/// Bytes `AdaptiveGrid::build` needs for a complex of `cells` hexes, its build-time scratch included
/// (for the memory check made before the complex is allocated).
std::uint64_t estimate_adaptive_grid_bytes(std::int64_t cells);

}  // namespace hexembed
