#pragma once
/// @file node_graph.hpp
/// The neighbourhood of one grid node: the graph of the paper's Figs. 4-6 (section 4.1) and
/// DESIGN.md "The neighbourhood of one grid node". Pure, allocation-light combinatorics; the only
/// grid-dependent part is the mapping to grid ids at the end.
///
/// Local numbering (fixed; later stages and tests rely on it):
/// - half-edges 0..5 = +x, -x, +y, -y, +z, -z: half-edge h lies along axis h/2 with sign
///   (h % 2 == 0 ? +1 : -1);
/// - quarter faces 0..11 = the unordered pairs {a, b}, a < b, of perpendicular half-edges in
///   lexicographic order: 0 {+x,+y}, 1 {+x,-y}, 2 {+x,+z}, 3 {+x,-z}, 4 {-x,+y}, 5 {-x,-y},
///   6 {-x,+z}, 7 {-x,-z}, 8 {+y,+z}, 9 {+y,-z}, 10 {-y,+z}, 11 {-y,-z};
/// - octants 0..7: bit a of the index is set when the octant is on the positive side of axis a
///   (octant 0 = (-,-,-), octant 7 = (+,+,+)).
///
/// Sets of half-edges, quarter faces and octants are bit masks (`HalfEdgeMask`, `FaceMask`,
/// `OctantMask`): bit i set = element i in the set.

#include "hexembed/core/types.hpp"
#include "hexembed/grid/grid.hpp"

#include <array>
#include <cstdint>
#include <span>
#include <vector>

namespace hexembed::nodegraph {

inline constexpr int kHalfEdges = 6;
inline constexpr int kQuarterFaces = 12;
inline constexpr int kOctants = 8;

using HalfEdgeMask = std::uint8_t;  ///< bit h = half-edge h
using FaceMask = std::uint16_t;     ///< bit q = quarter face q
using OctantMask = std::uint8_t;    ///< bit o = octant o

/// A sequence of half-edges; consecutive entries are perpendicular (joined by a quarter face).
using HalfEdgePath = std::vector<int>;

// --- half-edges ------------------------------------------------------------------------------------
/// Axis (0 = x, 1 = y, 2 = z) of half-edge h.
[[nodiscard]] constexpr int half_edge_axis(int h) { return h / 2; }
/// +1 or -1: the direction of half-edge h along its axis.
[[nodiscard]] constexpr int half_edge_sign(int h) { return h % 2 == 0 ? 1 : -1; }
/// The half-edge along `axis` with sign `sign` (+1 / -1).
[[nodiscard]] constexpr int half_edge_of(int axis, int sign) { return 2 * axis + (sign > 0 ? 0 : 1); }
/// The opposite half-edge (+x <-> -x, ...).
[[nodiscard]] constexpr int opposite_half_edge(int h) { return h ^ 1; }
/// True when half-edges a and b are perpendicular (different axes), i.e. bound a common quarter face.
[[nodiscard]] constexpr bool perpendicular(int a, int b) { return half_edge_axis(a) != half_edge_axis(b); }
/// Unit direction vector of half-edge h (grid space).
[[nodiscard]] Vec3 half_edge_direction(int h);
/// The 4 octants incident to half-edge h (those on h's side of its axis), ascending.
[[nodiscard]] std::array<int, 4> half_edge_octants(int h);

// --- quarter faces ---------------------------------------------------------------------------------
/// The two half-edges {a, b}, a < b, bounding quarter face q (see the numbering above).
[[nodiscard]] std::array<int, 2> quarter_face_half_edges(int q);
/// Index of the quarter face bounded by half-edges a and b (either order); -1 when a and b are not
/// perpendicular (equal or opposite).
[[nodiscard]] int quarter_face_index(int a, int b);
/// The axis normal to quarter face q (the one neither of its half-edges lies along).
[[nodiscard]] int quarter_face_normal_axis(int q);
/// The two octants that quarter face q separates: they agree with q's half-edges along those two
/// axes and differ along the normal axis; [0] is on the negative side of the normal axis, [1] on
/// the positive side.
[[nodiscard]] std::array<int, 2> quarter_face_octants(int q);
/// The outward tangent of quarter face q at the node: normalize(dir a + dir b) (used by paper eq. 2).
[[nodiscard]] Vec3 quarter_face_tangent(int q);

// --- octants ---------------------------------------------------------------------------------------
/// The sign (+1 / -1) of octant o along axis a.
[[nodiscard]] constexpr int octant_sign(int o, int axis) { return (o >> axis) & 1 ? 1 : -1; }
/// The octant with the given signs per axis.
[[nodiscard]] constexpr int octant_of(int sx, int sy, int sz) {
  return (sx > 0 ? 1 : 0) | (sy > 0 ? 2 : 0) | (sz > 0 ? 4 : 0);
}
/// Unit vector from the node towards octant o's cell centre: (sx, sy, sz) / sqrt(3).
[[nodiscard]] Vec3 octant_direction(int o);

// --- paths and cycles ------------------------------------------------------------------------------
/// The quarter faces crossed by a path (one per consecutive pair of half-edges; for a closed cycle
/// pass `closed` = true to include the face from the last half-edge back to the first).
/// Throws InvalidInput when two consecutive half-edges are not perpendicular.
[[nodiscard]] std::vector<int> path_faces(std::span<const int> path, bool closed = false);

/// Every simple path of half-edges from `from` to `to` (paper 4.1, Fig. 6: face paths), each a
/// sequence starting with `from`, ending with `to`, consecutive half-edges perpendicular, no
/// half-edge repeated. Intermediate half-edges must not be in `blocked_half_edges` (the end points
/// are never treated as blocked); the quarter faces used must not be in `blocked_faces`.
/// For `from == to` the result is every simple closed cycle through `from` of at least 3 quarter
/// faces, written as a path that returns to `from` (first == last; each direction listed).
/// Order: lexicographic in the half-edge sequence (depth-first, neighbours ascending).
/// Throws InvalidInput for a half-edge outside 0..5.
[[nodiscard]] std::vector<HalfEdgePath> simple_paths(int from, int to, HalfEdgeMask blocked_half_edges = 0,
                                                      FaceMask blocked_faces = 0);

/// How a closed cycle of half-edges splits the 8 octants.
struct CycleSplit {
  bool valid = false;      ///< a simple cycle (>= 3 distinct half-edges, consecutive perpendicular)
  OctantMask left = 0;     ///< the side on the left of the directed cycle seen from outside the sphere
  OctantMask right = 0;    ///< the other side
  FaceMask faces = 0;      ///< the cycle's quarter faces
};

/// Splits the octants by the closed cycle e_0 -> e_1 -> ... -> e_{n-1} -> e_0 (do not repeat e_0 at
/// the end). The two sides are the connected components of the octants linked through quarter
/// faces not on the cycle; the left side is the one holding, for an arc e_i -> e_{i+1}, the octant
/// on the positive side of e_i x e_{i+1} (the left of the walk seen from outside the unit sphere
/// about the node). `valid` is false (masks 0) for a non-simple cycle, fewer than 3 half-edges, a
/// non-perpendicular step, or a cycle whose arcs do not put one side consistently on the left.
[[nodiscard]] CycleSplit split_cycle(std::span<const int> cycle);

/// The octants on the left of a single directed arc a -> b (perpendicular half-edges).
[[nodiscard]] int left_octant_of_arc(int a, int b);

// --- grid ids --------------------------------------------------------------------------------------
/// Grid edge id of half-edge h at the node with lattice coordinate `node` (a negative direction
/// uses the neighbouring node as the edge's base); kNoGrid when the edge leaves the grid.
[[nodiscard]] GridIndex half_edge_grid_edge(const Grid& grid, const Int3& node, int h);
/// Lattice coordinate of the node at the far end of half-edge h (may be out of range).
[[nodiscard]] Int3 half_edge_far_node(const Int3& node, int h);
/// Grid face id of quarter face q at `node` (the grid face having `node` as a corner and spanned
/// by q's two half-edges); kNoGrid when the face leaves the grid.
[[nodiscard]] GridIndex quarter_face_grid_face(const Grid& grid, const Int3& node, int q);
/// Grid cell id of octant o at `node`; kNoGrid when the cell is off the grid.
[[nodiscard]] GridIndex octant_grid_cell(const Grid& grid, const Int3& node, int o);

}  // namespace hexembed::nodegraph
