#include "hexembed/embed/edge_star.hpp"

namespace hexembed {

std::array<GridIndex, 4> edge_faces(const Grid& grid, GridIndex edge) {
  const int a = Grid::axis_of(edge), b = (a + 1) % 3, c = (a + 2) % 3;
  const Int3 base = grid.node_coord(Grid::base_node(edge));
  std::array<GridIndex, 4> out{};
  for (int k = 0; k < 4; ++k) {
    // k = 0: towards +b (normal c); 1: +c (normal b); 2: -b (normal c); 3: -c (normal b).
    Int3 n = base;
    const int normal = (k % 2 == 0) ? c : b;
    if (k == 2) n[b] -= 1;
    if (k == 3) n[c] -= 1;
    Int3 far = n;
    far[a] += 1;
    far[normal == b ? c : b] += 1;
    out[static_cast<std::size_t>(k)] =
        (grid.node_in_range(n) && grid.node_in_range(far)) ? Grid::face_id(grid.node_id(n), normal) : kNoGrid;
  }
  return out;
}

std::array<GridIndex, 4> face_edges(const Grid& grid, GridIndex face) {
  const int a = Grid::axis_of(face), b = (a + 1) % 3, c = (a + 2) % 3;
  const Int3 base = grid.node_coord(Grid::base_node(face));
  Int3 nb = base, nc = base;
  nb[b] += 1;
  nc[c] += 1;
  const GridIndex n0 = Grid::base_node(face);
  return {Grid::edge_id(n0, b), Grid::edge_id(n0, c), Grid::edge_id(grid.node_id(nc), b),
          Grid::edge_id(grid.node_id(nb), c)};
}

int face_index_at_edge(const Grid& grid, GridIndex edge, GridIndex face) {
  const auto faces = edge_faces(grid, edge);
  for (int k = 0; k < 4; ++k)
    if (faces[static_cast<std::size_t>(k)] == face) return k;
  return -1;
}

}  // namespace hexembed
