#pragma once
/// @file base_grid.hpp
/// The grid the feature embedding (paper section 4) runs on, seen only through its entities and
/// their adjacency: nodes, edges, faces and cells with integer ids, the edges at a node, the faces
/// and cells around an edge in cyclic order, the two cells of a face. The uniform Cartesian grid
/// answers every query by arithmetic on its ids (`Grid`, nothing stored); the same queries on a
/// locally refined grid read stored adjacency. The stages of `embed/` are written against this
/// class only, so that they run unchanged on either.
///
/// Conventions (those of `Grid`, kept by every grid):
/// - face_nodes are cyclic; face_cells[0] lies on the side opposite the face's right-hand normal,
///   face_cells[1] on its side (kNoGrid outside the domain);
/// - edge_cells and edge_faces have the same length and run counter-clockwise about
///   edge_nodes[0] -> edge_nodes[1]: face k lies between cell k-1 and cell k (cyclically); a cell
///   off the domain is kNoGrid;
/// - cell_nodes in the VTK/Gmsh hexahedron order, positively oriented.
/// Positions are in grid space (model space after `transform()`); sizes are cell edges in grid
/// units (= model units: the transform is rigid).

#include "hexembed/grid/adaptive_grid.hpp"
#include "hexembed/grid/fixed_list.hpp"
#include "hexembed/grid/grid.hpp"

#include <array>
#include <memory>
#include <vector>

namespace hexembed {

/// Capacities of the variable-length neighbourhoods (a Cartesian node has 6 edges, 12 faces and 8
/// cells; transition nodes of a refined grid have a few more).
inline constexpr std::size_t kMaxNodeEdges = 24;
inline constexpr std::size_t kMaxNodeCells = 48;
inline constexpr std::size_t kMaxEdgeRing = 12;

using NodeEdges = FixedList<GridIndex, kMaxNodeEdges>;
using NodeCells = FixedList<GridIndex, kMaxNodeCells>;
using EdgeRing = FixedList<GridIndex, kMaxEdgeRing>;

/// A read-only view of the embedding's grid. Cheap to copy (an adaptive grid is shared).
class BaseGrid {
 public:
  BaseGrid() = default;
  /// The uniform Cartesian grid (arithmetic adjacency).
  explicit BaseGrid(const Grid& uniform) : grid_(uniform) {}
  /// A locally refined grid (stored adjacency); `uniform()` is then its base (level 0).
  explicit BaseGrid(std::shared_ptr<const AdaptiveGrid> adaptive);

  /// Whether the grid is locally refined (false: the uniform Cartesian grid).
  [[nodiscard]] bool adaptive() const { return a_ != nullptr; }
  /// The uniform grid itself, or the adaptive grid's base grid.
  [[nodiscard]] const Grid& uniform() const { return grid_; }
  /// The adaptive grid (nullptr for the uniform one).
  [[nodiscard]] const AdaptiveGrid* refined() const { return a_.get(); }
  [[nodiscard]] const GridTransform& transform() const { return grid_.transform(); }

  // --- counts and sizes ---------------------------------------------------------------------------
  [[nodiscard]] GridIndex num_cells() const { return a_ ? a_->num_cells() : grid_.num_cells(); }
  [[nodiscard]] GridIndex num_nodes() const { return a_ ? a_->num_nodes() : grid_.num_nodes(); }
  /// The largest cell edge (the uniform grid's spacing).
  [[nodiscard]] double max_spacing() const { return a_ ? a_->max_cell_size() : grid_.spacing(); }
  /// The smallest cell edge.
  [[nodiscard]] double min_spacing() const { return a_ ? a_->min_cell_size() : grid_.spacing(); }
  /// Edge of cell c (a transition template's hexes: the edge of the cell they replace).
  [[nodiscard]] double cell_size(GridIndex c) const { return a_ ? a_->cell_size(c) : grid_.spacing(); }
  /// The local cell size at node n: the smallest edge of the cells at it.
  [[nodiscard]] double node_size(GridIndex n) const;
  /// The local cell size at edge e: the smallest edge of the cells around it.
  [[nodiscard]] double edge_size(GridIndex e) const;

  // --- positions (grid space) ---------------------------------------------------------------------
  [[nodiscard]] Vec3 node_position(GridIndex n) const { return a_ ? a_->node_position(n) : grid_.node_position(n); }
  [[nodiscard]] Vec3 cell_center(GridIndex c) const;
  [[nodiscard]] Vec3 edge_midpoint(GridIndex e) const;
  [[nodiscard]] Vec3 face_center(GridIndex f) const;
  /// Unit vector along edge e leaving node n (one of its two nodes).
  [[nodiscard]] Vec3 edge_direction(GridIndex e, GridIndex n) const;
  /// Unit normal of face f, right-handed about face_nodes (towards face_cells[1]).
  [[nodiscard]] Vec3 face_normal(GridIndex f) const;

  // --- adjacency ----------------------------------------------------------------------------------
  [[nodiscard]] std::array<GridIndex, 2> edge_nodes(GridIndex e) const {
    return a_ ? a_->edge_nodes(e) : grid_.edge_nodes(e);
  }
  [[nodiscard]] std::array<GridIndex, 4> face_nodes(GridIndex f) const {
    return a_ ? a_->face_nodes(f) : grid_.face_nodes(f);
  }
  [[nodiscard]] std::array<GridIndex, 2> face_cells(GridIndex f) const {
    return a_ ? a_->face_cells(f) : grid_.face_cells(f);
  }
  /// The 4 edges of face f (uniform grid: along the first in-plane axis at the base node, along the
  /// second there, then their opposite edges; the order fronts visit them in).
  [[nodiscard]] std::array<GridIndex, 4> face_edges(GridIndex f) const;
  [[nodiscard]] std::array<GridIndex, 8> cell_nodes(GridIndex c) const {
    return a_ ? a_->cell_nodes(c) : grid_.cell_nodes(c);
  }
  [[nodiscard]] std::array<GridIndex, 6> cell_faces(GridIndex c) const {
    return a_ ? a_->cell_faces(c) : grid_.cell_faces(c);
  }
  /// Cells around edge e in cyclic order (see the conventions); kNoGrid off the domain.
  [[nodiscard]] EdgeRing edge_cells(GridIndex e) const;
  /// Faces around edge e in cyclic order: face k between cell k-1 and cell k; kNoGrid off the domain.
  [[nodiscard]] EdgeRing edge_faces(GridIndex e) const;
  /// The edges at node n. Uniform grid: in the order +x, -x, +y, -y, +z, -z, those off the grid
  /// left out; adaptive grid: ascending ids.
  [[nodiscard]] NodeEdges node_edges(GridIndex n) const;
  /// The node at the other end of edge e from node n.
  [[nodiscard]] GridIndex other_node(GridIndex e, GridIndex n) const {
    const auto en = edge_nodes(e);
    return en[0] == n ? en[1] : en[0];
  }
  /// A small code (0..31) of edge e among the edges at node `to`, distinct per edge: on the uniform
  /// grid the direction of travel along e arriving at `to` (0..5 = +x, -x, +y, -y, +z, -z), on an
  /// adaptive grid its position in node_edges(to). Keys of searches over (node, incoming edge) states.
  [[nodiscard]] int travel_code(GridIndex e, GridIndex to) const;
  /// The edge joining nodes a and b, kNoGrid when they are not adjacent.
  [[nodiscard]] GridIndex edge_between(GridIndex a, GridIndex b) const;
  /// The cells at node n (uniform grid: the 8 octants in node_graph order, bit a of the index set
  /// on the positive side of axis a, kNoGrid off the grid; adaptive grid: ascending ids, only cells
  /// of the grid).
  [[nodiscard]] NodeCells node_cells(GridIndex n) const;

  // --- location -----------------------------------------------------------------------------------
  /// The node nearest to grid-space point p (within the domain).
  [[nodiscard]] GridIndex nearest_node(const Vec3& p) const {
    return a_ ? a_->nearest_node(p) : grid_.node_id(grid_.nearest_node(p));
  }
  /// The cell containing grid-space point p (clamped into the domain).
  [[nodiscard]] GridIndex containing_cell(const Vec3& p) const {
    return a_ ? a_->containing_cell(p) : grid_.cell_id(grid_.containing_cell(p));
  }
  /// The nodes within `r` cells of node `centre` along each axis (the cell size at `centre`), in
  /// ascending id order; `*whole` (optional) is set when that box covers the whole domain.
  [[nodiscard]] std::vector<GridIndex> nodes_around(GridIndex centre, std::int64_t r, bool* whole = nullptr) const;

 private:
  Grid grid_;
  std::shared_ptr<const AdaptiveGrid> a_;
};

}  // namespace hexembed
