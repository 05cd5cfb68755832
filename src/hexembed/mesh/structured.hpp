#pragma once
/// @file structured.hpp
/// Structured hex meshes with full ownership, numbered like `box_brep` and `lattice_brep`
/// (brep/primitives.hpp): reference meshes for tests of writers, readers and the verifier (single
/// volumes, assemblies with interfaces, cavities), and small examples of how a HexMesh is filled.

#include "hexembed/mesh/hex_mesh.hpp"

#include <array>
#include <vector>

namespace hexembed {

/// The box [lo, hi] (model units) split into n[0] x n[1] x n[2] equal hexes, with the topology of
/// `box_brep(lo, hi)`: 8 vertices (vertex `ix + 2*iy + 4*iz` at the corner (ix ? hi.x : lo.x, ...)),
/// 12 curves (0-3 along x at (iy, iz) = (0,0), (1,0), (0,1), (1,1); 4-7 along y at (ix, iz); 8-11
/// along z at (ix, iy); each from its lower to its higher vertex), 6 surfaces (0: x = lo, 1: x = hi,
/// 2: y = lo, 3: y = hi, 4: z = lo, 5: z = hi; inner = volume 0, outer = outside), 1 volume named "box".
///
/// Nodes: grid node (i, j, k) is node `i + (n0+1)*(j + (n1+1)*k)`, owned by the lowest-dimensional
/// entity it lies on. Hexes in cell order (i fastest), corners in VTK order with positive Jacobian.
/// Quads: the boundary faces, grouped by surface, oriented outward (out of volume 0). Lines: the
/// mesh edges on each curve, grouped by curve, in order from the curve's start to its end.
/// Throws InvalidInput when some n[a] < 1 or the box is empty or not finite along some axis.
HexMesh structured_box_mesh(const Vec3& lo, const Vec3& hi, std::array<int, 3> n);

/// A structured hex mesh of a labelled rectilinear lattice with the topology of
/// `lattice_brep(planes, cell_volume)` (same numbering: surfaces are the lattice faces between
/// different labels, axis-major then by lower lattice node; curves the lattice edges of those faces,
/// axis-major then by lower node, each from its lower to its higher node; vertices their end nodes in
/// node order; a surface between two volumes has inner = the smaller id). Each lattice cell is split
/// into n[0] x n[1] x n[2] equal hexes. Cell (i, j, k) of the lattice is `cell_volume[i + nx*(j + ny*k)]`
/// (kNone: empty). Nodes: the fine grid nodes of labelled cells in grid order (i fastest), each owned
/// by the lowest-dimensional entity it lies on. Hexes in fine cell order; quads per surface in
/// surface order, oriented out of the surface's inner volume; lines per curve from start to end.
/// Names are empty. Throws InvalidInput for bad planes (fewer than 2 per axis, not finite or not
/// increasing), a label count that is not the cell count, unused or invalid labels, no labelled
/// cell, some n[a] < 1, or more than 2^28 fine nodes.
HexMesh structured_lattice_mesh(const std::array<std::vector<double>, 3>& planes, const std::vector<Index>& cell_volume,
                                std::array<int, 3> n);

}  // namespace hexembed
