#pragma once
/// @file metrics.hpp
/// Verdict's hexahedron quality metrics (Stimpson, Ernst, Knupp, Pebay, Thompson: "The Verdict
/// Geometric Quality Library", SAND2007-1751), one element at a time. Corner order is VTK's (the
/// order of `HexMesh::hexes`). All metrics are invariant under translation, rotation and uniform
/// scaling; a unit cube scores 1 on each.

#include "hexembed/core/types.hpp"

#include <array>

namespace hexembed {

/// Per corner (in `kHexCorners[i][0]`): the three neighbours along its edges, ordered so that the
/// determinant of their edge vectors is positive for an untangled hex (Verdict's corner frames).
inline constexpr std::array<std::array<int, 4>, 8> kHexCorners = {{{0, 1, 3, 4},
                                                                   {1, 2, 0, 5},
                                                                   {2, 3, 1, 6},
                                                                   {3, 0, 2, 7},
                                                                   {4, 7, 5, 0},
                                                                   {5, 4, 6, 1},
                                                                   {6, 5, 7, 2},
                                                                   {7, 6, 4, 3}}};

/// The determinant of the unit edge vectors at corner `corner` (0..7), in [-1, 1]: Verdict's
/// scaled Jacobian at that corner. -1 when an edge at the corner has zero length.
double corner_scaled_jacobian(const std::array<Vec3, 8>& p, int corner);

/// Verdict's hex scaled Jacobian: the minimum of the 8 corner values and the value at the centre
/// (the normalised principal axes). In [-1, 1]; 1 for a parallelepiped with right angles, <= 0 for
/// an inverted or degenerate element. Degenerate (a zero-length edge or axis) gives -1 here, as in
/// ../shared/tools/hexcheck.py (Verdict returns 0); both count it as inverted.
double hex_scaled_jacobian(const std::array<Vec3, 8>& p);

/// Verdict's hex condition number: the largest, over the 8 corners and the centre, of
/// |A|_F |A^-1|_F / 3 with A the (unnormalised) edge matrix there. 1 for a cube, >= 1 otherwise;
/// +infinity when some A is singular or inverted (Verdict returns VERDICT_DBL_MAX).
double hex_condition(const std::array<Vec3, 8>& p);

/// Verdict's hex edge ratio: longest over shortest of the 12 edges; +infinity for a zero edge.
double hex_edge_ratio(const std::array<Vec3, 8>& p);

}  // namespace hexembed
