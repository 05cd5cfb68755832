#pragma once
/// @file node_star.hpp
/// The neighbourhood of one grid node: the graph of the paper's Figs. 4-6 (section 4.1) and
/// DESIGN.md "The neighbourhood of one grid node", for a node of any valence. Its elements are
///  - half-edges: the grid edges at the node (the graph's vertices);
///  - quarter faces: the corners of the grid faces at the node, each bounded by two half-edges
///    (the graph's arcs);
///  - octants: the corners of the cells at the node, the regions the quarter faces bound (each
///    quarter face separates two octants).
/// Around an interior node these form a triangulation of the sphere about the node (a Cartesian
/// node: the octahedron, 6 half-edges, 12 quarter faces, 8 octants).
///
/// Cartesian numbering (fixed; later stages and tests rely on it):
/// - half-edges 0..5 = +x, -x, +y, -y, +z, -z;
/// - quarter faces 0..11 = the unordered pairs {a, b}, a < b, of perpendicular half-edges in
///   lexicographic order: 0 {+x,+y}, 1 {+x,-y}, 2 {+x,+z}, 3 {+x,-z}, 4 {-x,+y}, 5 {-x,-y},
///   6 {-x,+z}, 7 {-x,-z}, 8 {+y,+z}, 9 {+y,-z}, 10 {-y,+z}, 11 {-y,-z};
/// - octants 0..7: bit a of the index set when the octant is on the positive side of axis a.
/// Sets of elements are bit masks (`StarMask`, bit i = element i).

#include "hexembed/core/types.hpp"
#include "hexembed/grid/base_grid.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace hexembed {

/// A set of half-edges, quarter faces or octants of one star: bit i = element i.
using StarMask = std::uint64_t;
/// A sequence of half-edges; consecutive entries bound a common quarter face.
using HalfEdgePath = std::vector<int>;

/// How a closed cycle of half-edges splits the octants.
struct CycleSplit {
  bool valid = false;  ///< a simple cycle (>= 3 distinct half-edges, consecutive ones adjacent)
  StarMask left = 0;   ///< the side on the left of the directed cycle seen from outside the sphere
  StarMask right = 0;  ///< the other side
  StarMask faces = 0;  ///< the cycle's quarter faces
};

/// The star of one node. Element counts are at most 64 (masks).
class NodeStar {
 public:
  struct HalfEdge {
    GridIndex edge = kNoGrid;       ///< kNoGrid when the edge leaves the domain
    GridIndex far = kNoGrid;        ///< the node at its other end (kNoGrid off the domain)
    Vec3 direction = Vec3::Zero();  ///< unit, leaving the node (grid space)
  };
  struct QuarterFace {
    GridIndex face = kNoGrid;         ///< kNoGrid when the face leaves the domain
    std::array<int, 2> half_edges{};  ///< a < b
    std::array<int, 2> octants{};     ///< [0] opposite `normal`, [1] on its side
    Vec3 tangent = Vec3::Zero();      ///< normalize(dir a + dir b): the face's outward tangent at the node (eq. 2)
    Vec3 normal = Vec3::Zero();       ///< unit normal of the face
  };
  struct Octant {
    GridIndex cell = kNoGrid;       ///< kNoGrid off the domain
    Vec3 direction = Vec3::Zero();  ///< unit, from the node towards the cell's centre
  };

  /// The star of `node` in `grid`; on the uniform grid the octahedron in the Cartesian numbering
  /// (elements off the grid are kept, with kNoGrid ids), elsewhere `from_adjacency`.
  NodeStar(const BaseGrid& grid, GridIndex node);
  /// The star built from the grid's adjacency alone (any grid, any valence): half-edges are the
  /// edges at the node, the axis-parallel ones first in the Cartesian order (+x, -x, ..., -z), then
  /// the others by id; octants are the cells at the node, cube corners first by their sign bits,
  /// then the others by id, plus one octant with cell kNoGrid standing for everything off the
  /// domain when the node lies on its boundary; quarter faces are the faces at the node in
  /// lexicographic order of their two half-edges. On a uniform grid's interior node this is the
  /// octahedron of the constructor. Throws std::logic_error for a node of more than 64 elements.
  static NodeStar from_adjacency(const BaseGrid& grid, GridIndex node);
  /// The Cartesian octahedron with no grid ids (for the combinatorics alone).
  static NodeStar octahedron();

  [[nodiscard]] GridIndex node() const { return node_; }
  [[nodiscard]] const std::vector<HalfEdge>& half_edges() const { return half_edges_; }
  [[nodiscard]] const std::vector<QuarterFace>& faces() const { return faces_; }
  [[nodiscard]] const std::vector<Octant>& octants() const { return octants_; }
  [[nodiscard]] int num_half_edges() const { return static_cast<int>(half_edges_.size()); }
  [[nodiscard]] int num_faces() const { return static_cast<int>(faces_.size()); }
  [[nodiscard]] int num_octants() const { return static_cast<int>(octants_.size()); }
  /// Every octant a cell of the grid (the node is not on the domain's boundary).
  [[nodiscard]] bool complete() const;

  /// The quarter face bounded by half-edges a and b (either order); -1 when they bound none.
  /// Throws InvalidInput for a half-edge out of range.
  [[nodiscard]] int face_index(int a, int b) const;
  /// The quarter faces crossed by a path (one per consecutive pair; with `closed`, also the face from
  /// the last half-edge back to the first). Throws InvalidInput when two consecutive half-edges bound
  /// no common face.
  [[nodiscard]] std::vector<int> path_faces(std::span<const int> path, bool closed = false) const;
  /// Every simple path of half-edges from `from` to `to` (paper 4.1, Fig. 6: face paths), each
  /// starting with `from` and ending with `to`, consecutive half-edges adjacent, no half-edge
  /// repeated; intermediate half-edges not in `blocked_half_edges` (the ends never count as
  /// blocked), no quarter face in `blocked_faces`. For `from == to`: every simple closed cycle through
  /// `from` of at least 3 faces, written as a path returning to `from` (each direction listed).
  /// Order: depth first, neighbours in ascending index. Throws InvalidInput for an index out of range.
  [[nodiscard]] std::vector<HalfEdgePath> simple_paths(int from, int to, StarMask blocked_half_edges = 0,
                                                       StarMask blocked_faces = 0) const;
  /// Splits the octants by the closed cycle e_0 -> ... -> e_{n-1} -> e_0 (e_0 not repeated): the two
  /// sides are the components of the octants linked through faces off the cycle; the left one holds,
  /// for every arc e_i -> e_{i+1}, the octant of its face on the positive side of dir e_i x dir e_{i+1}
  /// (the left of the walk seen from outside the sphere). Invalid (masks 0) for a non-simple cycle,
  /// fewer than 3 half-edges, a step across no face, or arcs that do not agree on a left side.
  [[nodiscard]] CycleSplit split_cycle(std::span<const int> cycle) const;
  /// The octant on the left of the directed arc a -> b (see split_cycle). Throws InvalidInput when
  /// a and b bound no face.
  [[nodiscard]] int left_octant_of_arc(int a, int b) const;
  /// The normalised mean outward tangent T_P of a path's quarter faces (eq. 2); zero when empty or
  /// when the tangents cancel.
  [[nodiscard]] Vec3 path_tangent(std::span<const int> faces) const;

 private:
  NodeStar() = default;
  void index_faces();
  void check_half_edge(int h) const;

  GridIndex node_ = kNoGrid;
  std::vector<HalfEdge> half_edges_;
  std::vector<QuarterFace> faces_;
  std::vector<Octant> octants_;
  std::vector<int> face_at_;  ///< half-edge a * num_half_edges + b -> face index, -1
};

}  // namespace hexembed
