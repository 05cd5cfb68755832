#pragma once
/// @file edge_star.hpp
/// The star of a grid edge: its 4 cells and 4 faces in counter-clockwise order about the edge's
/// +axis, and the 4 edges of a face. Pure arithmetic on grid ids (paper Figs. 9 and 11).

#include "hexembed/grid/grid.hpp"

#include <array>

namespace hexembed {

/// The 4 faces around edge e: face k lies at angle 90k degrees from the +b axis towards +c
/// (b = axis+1, c = axis+2), between quadrant k-1 and quadrant k of Grid::edge_cells.
/// kNoGrid for faces off the grid.
std::array<GridIndex, 4> edge_faces(const Grid& grid, GridIndex edge);

/// The 4 edges of a face (both in-plane axes, at both sides).
std::array<GridIndex, 4> face_edges(const Grid& grid, GridIndex face);

/// The index k (0..3) of face f in edge_faces(grid, e), or -1 when f is not at e.
int face_index_at_edge(const Grid& grid, GridIndex edge, GridIndex face);

}  // namespace hexembed
