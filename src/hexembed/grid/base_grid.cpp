#include "hexembed/grid/base_grid.hpp"

#include "hexembed/core/errors.hpp"

#include <algorithm>
#include <deque>
#include <unordered_set>

namespace hexembed {

namespace {

/// Lattice neighbour of node coordinate c along direction d (0..5 = +x, -x, +y, -y, +z, -z).
Int3 lattice_step(Int3 c, int d) {
  c[static_cast<std::size_t>(d / 2)] += d % 2 == 0 ? 1 : -1;
  return c;
}

/// A span of an adaptive grid's int32 ids as a fixed list of GridIndex.
template <class List>
List widen(std::span<const std::int32_t> ids) {
  List out;
  for (std::int32_t i : ids) out.push_back(i);
  return out;
}

}  // namespace

BaseGrid::BaseGrid(std::shared_ptr<const AdaptiveGrid> adaptive) : a_(std::move(adaptive)) {
  if (!a_) throw InvalidInput("BaseGrid: no adaptive grid given");
  grid_ = a_->base();
}

double BaseGrid::node_size(GridIndex n) const {
  if (!a_) return grid_.spacing();
  double h = a_->max_cell_size();
  for (std::int32_t c : a_->node_cells(n)) h = std::min(h, a_->cell_size(c));
  return h;
}

double BaseGrid::edge_size(GridIndex e) const {
  if (!a_) return grid_.spacing();
  double h = a_->max_cell_size();
  for (std::int32_t c : a_->edge_cells(e))
    if (c >= 0) h = std::min(h, a_->cell_size(c));
  return h;
}

Vec3 BaseGrid::cell_center(GridIndex c) const {
  if (!a_) return grid_.cell_center(c);
  Vec3 p = Vec3::Zero();
  for (GridIndex n : a_->cell_nodes(c)) p += a_->node_position(n);
  return p / 8.0;
}

Vec3 BaseGrid::edge_midpoint(GridIndex e) const {
  if (!a_) return grid_.edge_midpoint(e);
  const auto en = a_->edge_nodes(e);
  return 0.5 * (a_->node_position(en[0]) + a_->node_position(en[1]));
}

Vec3 BaseGrid::face_center(GridIndex f) const {
  if (!a_) return grid_.face_center(f);
  Vec3 p = Vec3::Zero();
  for (GridIndex n : a_->face_nodes(f)) p += a_->node_position(n);
  return p / 4.0;
}

Vec3 BaseGrid::edge_direction(GridIndex e, GridIndex n) const {
  const auto en = edge_nodes(e);
  if (a_) return (a_->node_position(en[0] == n ? en[1] : en[0]) - a_->node_position(n)).normalized();
  Vec3 d = Vec3::Zero();
  d[Grid::axis_of(e)] = en[0] == n ? 1.0 : -1.0;
  return d;
}

Vec3 BaseGrid::face_normal(GridIndex f) const {
  if (a_) {
    const auto fn = a_->face_nodes(f);
    const Vec3 d02 = a_->node_position(fn[2]) - a_->node_position(fn[0]);
    const Vec3 d13 = a_->node_position(fn[3]) - a_->node_position(fn[1]);
    return d02.cross(d13).normalized();
  }
  Vec3 d = Vec3::Zero();
  d[Grid::axis_of(f)] = 1.0;
  return d;
}

std::array<GridIndex, 4> BaseGrid::face_edges(GridIndex f) const {
  if (a_) return a_->face_edges(f);
  const int a = Grid::axis_of(f), b = (a + 1) % 3, c = (a + 2) % 3;
  const GridIndex n0 = Grid::base_node(f);
  Int3 nb = grid_.node_coord(n0), nc = nb;
  nb[static_cast<std::size_t>(b)] += 1;
  nc[static_cast<std::size_t>(c)] += 1;
  return {Grid::edge_id(n0, b), Grid::edge_id(n0, c), Grid::edge_id(grid_.node_id(nc), b),
          Grid::edge_id(grid_.node_id(nb), c)};
}

EdgeRing BaseGrid::edge_cells(GridIndex e) const {
  if (a_) return widen<EdgeRing>(a_->edge_cells(e));
  EdgeRing out;
  for (GridIndex c : grid_.edge_cells(e)) out.push_back(c);
  return out;
}

EdgeRing BaseGrid::edge_faces(GridIndex e) const {
  if (a_) return widen<EdgeRing>(a_->edge_faces(e));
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
  if (a_) return widen<NodeEdges>(a_->node_edges(n));
  NodeEdges out;
  const Int3 c = grid_.node_coord(n);
  for (int d = 0; d < 6; ++d) {
    const Int3 m = lattice_step(c, d);
    if (!grid_.node_in_range(m)) continue;
    out.push_back(Grid::edge_id(d % 2 == 0 ? n : grid_.node_id(m), d / 2));
  }
  return out;
}

int BaseGrid::travel_code(GridIndex e, GridIndex to) const {
  if (!a_) return 2 * Grid::axis_of(e) + (edge_nodes(e)[1] == to ? 0 : 1);
  const auto edges = a_->node_edges(to);
  return static_cast<int>(std::find(edges.begin(), edges.end(), e) - edges.begin());
}

GridIndex BaseGrid::edge_between(GridIndex a, GridIndex b) const {
  if (a_) {
    for (std::int32_t e : a_->node_edges(a))
      if (other_node(e, a) == b) return e;
    return kNoGrid;
  }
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
  if (a_) return widen<NodeCells>(a_->node_cells(n));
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
  std::vector<GridIndex> out;
  if (a_) {
    // The box of half-width r cells about the node, and the nodes inside it reached through edges
    // inside it (a breadth-first walk from the centre).
    const Vec3 c = a_->node_position(centre);
    const double w = static_cast<double>(r) * node_size(centre) * (1.0 + 1e-9);
    const Vec3 lo = grid_.node_position(Int3{0, 0, 0});
    const Vec3 hi = grid_.node_position(Int3{grid_.cells()[0], grid_.cells()[1], grid_.cells()[2]});
    if (whole) *whole = (c.array() - w <= lo.array()).all() && (c.array() + w >= hi.array()).all();
    std::unordered_set<GridIndex> seen{centre};
    std::deque<GridIndex> queue{centre};
    while (!queue.empty()) {
      const GridIndex n = queue.front();
      queue.pop_front();
      out.push_back(n);
      for (std::int32_t e : a_->node_edges(n)) {
        const GridIndex m = other_node(e, n);
        if ((a_->node_position(m) - c).lpNorm<Eigen::Infinity>() > w || !seen.insert(m).second) continue;
        queue.push_back(m);
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }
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
  out.reserve(static_cast<std::size_t>((hi[0] - lo[0] + 1) * (hi[1] - lo[1] + 1) * (hi[2] - lo[2] + 1)));
  for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
    for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
      for (std::int64_t i = lo[0]; i <= hi[0]; ++i) out.push_back(grid_.node_id(i, j, k));
  return out;
}

}  // namespace hexembed
