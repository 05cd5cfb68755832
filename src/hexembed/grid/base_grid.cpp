#include "hexembed/grid/base_grid.hpp"

#include <algorithm>

namespace hexembed {

namespace {

/// Lattice neighbour of node coordinate c along direction d (0..5 = +x, -x, +y, -y, +z, -z).
Int3 lattice_step(Int3 c, int d) {
  c[static_cast<std::size_t>(d / 2)] += d % 2 == 0 ? 1 : -1;
  return c;
}

}  // namespace

Vec3 BaseGrid::edge_direction(GridIndex e, GridIndex n) const {
  const auto en = edge_nodes(e);
  Vec3 d = Vec3::Zero();
  d[Grid::axis_of(e)] = en[0] == n ? 1.0 : -1.0;
  return d;
}

Vec3 BaseGrid::face_normal(GridIndex f) const {
  Vec3 d = Vec3::Zero();
  d[Grid::axis_of(f)] = 1.0;
  return d;
}

std::array<GridIndex, 4> BaseGrid::face_edges(GridIndex f) const {
  const int a = Grid::axis_of(f), b = (a + 1) % 3, c = (a + 2) % 3;
  const GridIndex n0 = Grid::base_node(f);
  Int3 nb = grid_.node_coord(n0), nc = nb;
  nb[static_cast<std::size_t>(b)] += 1;
  nc[static_cast<std::size_t>(c)] += 1;
  return {Grid::edge_id(n0, b), Grid::edge_id(n0, c), Grid::edge_id(grid_.node_id(nc), b),
          Grid::edge_id(grid_.node_id(nb), c)};
}

EdgeRing BaseGrid::edge_cells(GridIndex e) const {
  EdgeRing out;
  for (GridIndex c : grid_.edge_cells(e)) out.push_back(c);
  return out;
}

EdgeRing BaseGrid::edge_faces(GridIndex e) const {
  const int a = Grid::axis_of(e), b = (a + 1) % 3, c = (a + 2) % 3;
  const Int3 base = grid_.node_coord(Grid::base_node(e));
  EdgeRing out;
  for (int k = 0; k < 4; ++k) {
    // k = 0: towards +b (normal c); 1: +c (normal b); 2: -b (normal c); 3: -c (normal b).
    Int3 n = base;
    const int normal = (k % 2 == 0) ? c : b;
    if (k == 2) n[static_cast<std::size_t>(b)] -= 1;
    if (k == 3) n[static_cast<std::size_t>(c)] -= 1;
    Int3 far = n;
    far[static_cast<std::size_t>(a)] += 1;
    far[static_cast<std::size_t>(normal == b ? c : b)] += 1;
    out.push_back(grid_.node_in_range(n) && grid_.node_in_range(far) ? Grid::face_id(grid_.node_id(n), normal)
                                                                     : kNoGrid);
  }
  return out;
}

NodeEdges BaseGrid::node_edges(GridIndex n) const {
  NodeEdges out;
  const Int3 c = grid_.node_coord(n);
  for (int d = 0; d < 6; ++d) {
    const Int3 m = lattice_step(c, d);
    if (!grid_.node_in_range(m)) continue;
    out.push_back(Grid::edge_id(d % 2 == 0 ? n : grid_.node_id(m), d / 2));
  }
  return out;
}

GridIndex BaseGrid::edge_between(GridIndex a, GridIndex b) const {
  const Int3 ca = grid_.node_coord(a), cb = grid_.node_coord(b);
  for (int ax = 0; ax < 3; ++ax) {
    const auto u = static_cast<std::size_t>(ax);
    const bool rest_equal = ca[(u + 1) % 3] == cb[(u + 1) % 3] && ca[(u + 2) % 3] == cb[(u + 2) % 3];
    if (!rest_equal) continue;
    if (cb[u] == ca[u] + 1) return Grid::edge_id(a, ax);
    if (cb[u] == ca[u] - 1) return Grid::edge_id(b, ax);
  }
  return kNoGrid;
}

NodeCells BaseGrid::node_cells(GridIndex n) const {
  NodeCells out;
  const Int3 c = grid_.node_coord(n);
  for (int o = 0; o < 8; ++o) {
    Int3 x = c;
    for (int a = 0; a < 3; ++a)
      if (!((o >> a) & 1)) x[static_cast<std::size_t>(a)] -= 1;
    out.push_back(grid_.cell_in_range(x) ? grid_.cell_id(x) : kNoGrid);
  }
  return out;
}

std::vector<GridIndex> BaseGrid::nodes_around(GridIndex centre, std::int64_t r, bool* whole) const {
  const Int3 c = grid_.node_coord(centre);
  const auto& cells = grid_.cells();
  std::array<std::int64_t, 3> lo{}, hi{};
  bool covers = true;
  for (std::size_t a = 0; a < 3; ++a) {
    lo[a] = std::max<std::int64_t>(c[a] - r, 0);
    hi[a] = std::min<std::int64_t>(c[a] + r, cells[a]);
    if (lo[a] > 0 || hi[a] < cells[a]) covers = false;
  }
  if (whole) *whole = covers;
  std::vector<GridIndex> out;
  out.reserve(static_cast<std::size_t>((hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1)));
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i) out.push_back(grid_.node_id(i, j, k));
  return out;
}

}  // namespace hexembed
