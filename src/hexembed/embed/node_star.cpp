#include "hexembed/embed/node_star.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hexembed {

namespace {

/// The 12 quarter faces of the octahedron as (a, b), a < b, in the documented lexicographic order.
constexpr std::array<std::array<int, 2>, 12> kOctahedronFaces = {{
    {0, 2},
    {0, 3},
    {0, 4},
    {0, 5},
    {1, 2},
    {1, 3},
    {1, 4},
    {1, 5},
    {2, 4},
    {2, 5},
    {3, 4},
    {3, 5},
}};

int half_edge_axis(int h) { return h / 2; }
int half_edge_sign(int h) { return h % 2 == 0 ? 1 : -1; }

Vec3 axis_direction(int h) {
  Vec3 d = Vec3::Zero();
  d[half_edge_axis(h)] = half_edge_sign(h);
  return d;
}

/// The octahedron's elements with their geometry (no grid ids).
void fill_octahedron(std::vector<NodeStar::HalfEdge>& he, std::vector<NodeStar::QuarterFace>& faces,
                     std::vector<NodeStar::Octant>& octants) {
  for (int h = 0; h < 6; ++h) he.push_back({kNoGrid, kNoGrid, axis_direction(h)});
  for (const auto& [a, b] : kOctahedronFaces) {
    NodeStar::QuarterFace q;
    q.half_edges = {a, b};
    const int normal = 3 - half_edge_axis(a) - half_edge_axis(b);
    int base = 0;
    if (half_edge_sign(a) > 0) base |= 1 << half_edge_axis(a);
    if (half_edge_sign(b) > 0) base |= 1 << half_edge_axis(b);
    q.octants = {base, base | (1 << normal)};
    q.tangent = (axis_direction(a) + axis_direction(b)).normalized();
    q.normal = Vec3::Zero();
    q.normal[normal] = 1.0;
    faces.push_back(q);
  }
  for (int o = 0; o < 8; ++o) {
    const Vec3 d(o & 1 ? 1 : -1, o & 2 ? 1 : -1, o & 4 ? 1 : -1);
    octants.push_back({kNoGrid, d / std::sqrt(3.0)});
  }
}

/// Depth-first enumeration of simple paths (see NodeStar::simple_paths).
struct PathSearch {
  const std::vector<int>& face_at;
  int n;
  int target;
  StarMask blocked_h;
  StarMask blocked_f;
  std::vector<HalfEdgePath>* out;
  HalfEdgePath path;
  StarMask visited = 0;

  void extend(int at) {
    for (int next = 0; next < n; ++next) {
      const int q = face_at[static_cast<std::size_t>(at * n + next)];
      if (q < 0 || (blocked_f >> q) & 1u) continue;
      if (next == target) {
        // A closed cycle (from == to) needs at least 3 faces: the path holds >= 3 half-edges.
        if (path.front() == target && path.size() < 3) continue;
        path.push_back(next);
        out->push_back(path);
        path.pop_back();
        continue;
      }
      if (((visited >> next) & 1u) || ((blocked_h >> next) & 1u)) continue;
      visited |= StarMask{1} << next;
      path.push_back(next);
      extend(next);
      path.pop_back();
      visited &= ~(StarMask{1} << next);
    }
  }
};

}  // namespace

NodeStar NodeStar::octahedron() {
  NodeStar s;
  fill_octahedron(s.half_edges_, s.faces_, s.octants_);
  s.index_faces();
  return s;
}

NodeStar::NodeStar(const BaseGrid& grid, GridIndex node) : node_(node) {
  if (grid.adaptive()) {
    *this = from_adjacency(grid, node);
    return;
  }
  // The uniform grid: the octahedron, its elements resolved to grid ids arithmetically.
  fill_octahedron(half_edges_, faces_, octants_);
  const Grid& g = grid.uniform();
  const Int3 c = g.node_coord(node);
  auto far_coord = [&](const Int3& x, int h) {
    Int3 y = x;
    y[static_cast<std::size_t>(half_edge_axis(h))] += half_edge_sign(h);
    return y;
  };
  for (int h = 0; h < 6; ++h) {
    const Int3 far = far_coord(c, h);
    if (!g.node_in_range(c) || !g.node_in_range(far)) continue;
    HalfEdge& he = half_edges_[static_cast<std::size_t>(h)];
    he.far = g.node_id(far);
    he.edge = Grid::edge_id(g.node_id(half_edge_sign(h) > 0 ? c : far), half_edge_axis(h));
  }
  for (QuarterFace& q : faces_) {
    const auto [a, b] = q.half_edges;
    const Int3 far = far_coord(far_coord(c, a), b);
    if (!g.node_in_range(c) || !g.node_in_range(far)) continue;
    Int3 base = c;
    for (int h : {a, b})
      if (half_edge_sign(h) < 0) base[static_cast<std::size_t>(half_edge_axis(h))] -= 1;
    q.face = Grid::face_id(g.node_id(base), 3 - half_edge_axis(a) - half_edge_axis(b));
  }
  const NodeCells cells = grid.node_cells(node);
  for (std::size_t o = 0; o < octants_.size(); ++o) octants_[o].cell = cells[o];
  index_faces();
}

namespace {

/// The order key of a direction: an axis-parallel one gets its Cartesian half-edge number 0..5,
/// any other 6.
int axis_rank(const Vec3& d) {
  for (int a = 0; a < 3; ++a)
    if (std::abs(d[a]) > 1.0 - 1e-9) return 2 * a + (d[a] > 0 ? 0 : 1);
  return 6;
}

/// The sign-bit index 0..7 of a direction towards a cube corner cell (all three components of one
/// magnitude), 8 for any other.
int corner_rank(const Vec3& d) {
  const double m = std::abs(d[0]);
  if (std::abs(std::abs(d[1]) - m) > 1e-9 * m || std::abs(std::abs(d[2]) - m) > 1e-9 * m) return 8;
  return (d[0] > 0 ? 1 : 0) | (d[1] > 0 ? 2 : 0) | (d[2] > 0 ? 4 : 0);
}

}  // namespace

NodeStar NodeStar::from_adjacency(const BaseGrid& grid, GridIndex node) {
  NodeStar s;
  s.node_ = node;
  const Vec3 at = grid.node_position(node);
  // Step 1: half-edges, axis-parallel ones first in the Cartesian order.
  std::vector<std::pair<int, GridIndex>> edges;
  for (GridIndex e : grid.node_edges(node)) edges.emplace_back(axis_rank(grid.edge_direction(e, node)), e);
  std::sort(edges.begin(), edges.end());
  for (const auto& [rank, e] : edges)
    s.half_edges_.push_back({e, grid.other_node(e, node), grid.edge_direction(e, node)});
  auto half_edge_of = [&](GridIndex far) {
    for (std::size_t h = 0; h < s.half_edges_.size(); ++h)
      if (s.half_edges_[h].far == far) return static_cast<int>(h);
    throw std::logic_error("node star: a cell corner's edge is not an edge at the node");
  };
  // Step 2: octants, cube corners first by their sign bits; the cells' faces at the node.
  std::vector<std::pair<int, GridIndex>> cells;
  for (GridIndex c : grid.node_cells(node))
    if (c != kNoGrid) cells.emplace_back(corner_rank((grid.cell_center(c) - at).normalized()), c);
  std::sort(cells.begin(), cells.end());
  std::vector<GridIndex> faces;
  for (const auto& [rank, c] : cells) {
    s.octants_.push_back({c, (grid.cell_center(c) - at).normalized()});
    for (GridIndex f : grid.cell_faces(c)) {
      const auto fn = grid.face_nodes(f);
      if (std::find(fn.begin(), fn.end(), node) != fn.end()) faces.push_back(f);
    }
  }
  std::sort(faces.begin(), faces.end());
  faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
  const bool boundary = std::any_of(faces.begin(), faces.end(), [&](GridIndex f) {
    const auto fc = grid.face_cells(f);
    return fc[0] == kNoGrid || fc[1] == kNoGrid;
  });
  if (boundary) s.octants_.push_back({kNoGrid, Vec3::Zero()});  // everything off the domain
  auto octant_of = [&](GridIndex c) {
    if (c == kNoGrid) return static_cast<int>(s.octants_.size()) - 1;
    for (std::size_t o = 0; o < s.octants_.size(); ++o)
      if (s.octants_[o].cell == c) return static_cast<int>(o);
    throw std::logic_error("node star: a face's cell is not a cell at the node");
  };
  // Step 3: quarter faces: each face's two edges at the node.
  for (GridIndex f : faces) {
    const auto fn = grid.face_nodes(f);
    const auto i = static_cast<std::size_t>(std::find(fn.begin(), fn.end(), node) - fn.begin());
    int a = half_edge_of(fn[(i + 1) % 4]), b = half_edge_of(fn[(i + 3) % 4]);
    if (a > b) std::swap(a, b);
    QuarterFace q;
    q.face = f;
    q.half_edges = {a, b};
    const auto fc = grid.face_cells(f);
    q.octants = {octant_of(fc[0]), octant_of(fc[1])};
    q.tangent =
        (s.half_edges_[static_cast<std::size_t>(a)].direction + s.half_edges_[static_cast<std::size_t>(b)].direction)
            .normalized();
    q.normal = grid.face_normal(f);
    s.faces_.push_back(q);
  }
  std::sort(s.faces_.begin(), s.faces_.end(),
            [](const QuarterFace& x, const QuarterFace& y) { return x.half_edges < y.half_edges; });
  if (s.half_edges_.size() > 64 || s.faces_.size() > 64 || s.octants_.size() > 64)
    throw std::logic_error("node star: more than 64 elements at a node");
  s.index_faces();
  return s;
}

void NodeStar::index_faces() {
  const int n = num_half_edges();
  face_at_.assign(static_cast<std::size_t>(n * n), -1);
  for (int q = 0; q < num_faces(); ++q) {
    const auto [a, b] = faces_[static_cast<std::size_t>(q)].half_edges;
    face_at_[static_cast<std::size_t>(a * n + b)] = q;
    face_at_[static_cast<std::size_t>(b * n + a)] = q;
  }
}

bool NodeStar::complete() const {
  for (const Octant& o : octants_)
    if (o.cell == kNoGrid) return false;
  return !octants_.empty();
}

void NodeStar::check_half_edge(int h) const {
  if (h < 0 || h >= num_half_edges())
    throw InvalidInput(fmt::format("node star: half-edge {} is not in 0..{}", h, num_half_edges() - 1));
}

int NodeStar::face_index(int a, int b) const {
  check_half_edge(a);
  check_half_edge(b);
  return face_at_[static_cast<std::size_t>(a * num_half_edges() + b)];
}

std::vector<int> NodeStar::path_faces(std::span<const int> path, bool closed) const {
  std::vector<int> out;
  const std::size_t n = path.size();
  const std::size_t steps = closed ? n : (n == 0 ? 0 : n - 1);
  out.reserve(steps);
  for (std::size_t i = 0; i < steps; ++i) {
    const int q = face_index(path[i], path[(i + 1) % n]);
    if (q < 0)
      throw InvalidInput(fmt::format("node star: half-edges {} and {} bound no face", path[i], path[(i + 1) % n]));
    out.push_back(q);
  }
  return out;
}

std::vector<HalfEdgePath> NodeStar::simple_paths(int from, int to, StarMask blocked_half_edges,
                                                 StarMask blocked_faces) const {
  check_half_edge(from);
  check_half_edge(to);
  std::vector<HalfEdgePath> out;
  PathSearch s{face_at_, num_half_edges(), to, blocked_half_edges, blocked_faces, &out, {from}, StarMask{1} << from};
  s.extend(from);
  return out;
}

int NodeStar::left_octant_of_arc(int a, int b) const {
  const int q = face_index(a, b);
  if (q < 0) throw InvalidInput(fmt::format("node star: arc {} -> {} crosses no face", a, b));
  const QuarterFace& f = faces_[static_cast<std::size_t>(q)];
  const Vec3 left =
      half_edges_[static_cast<std::size_t>(a)].direction.cross(half_edges_[static_cast<std::size_t>(b)].direction);
  return left.dot(f.normal) > 0 ? f.octants[1] : f.octants[0];
}

CycleSplit NodeStar::split_cycle(std::span<const int> cycle) const {
  CycleSplit out;
  const std::size_t n = cycle.size();
  if (n < 3) return out;
  // Step 1: simple, consecutive half-edges bounding a face.
  StarMask seen = 0;
  for (int h : cycle) {
    if (h < 0 || h >= num_half_edges() || ((seen >> h) & 1u)) return out;
    seen |= StarMask{1} << h;
  }
  StarMask faces = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int q = face_index(cycle[i], cycle[(i + 1) % n]);
    if (q < 0) return out;
    faces |= StarMask{1} << q;
  }
  // Step 2: components of the octant graph without the cycle's faces (flood fill from octant 0).
  const StarMask all = num_octants() == 64 ? ~StarMask{0} : (StarMask{1} << num_octants()) - 1;
  auto component = [&](int start) {
    StarMask comp = StarMask{1} << start;
    for (bool grew = true; grew;) {
      grew = false;
      for (int q = 0; q < num_faces(); ++q) {
        if ((faces >> q) & 1u) continue;
        const auto [o0, o1] = faces_[static_cast<std::size_t>(q)].octants;
        const bool in0 = (comp >> o0) & 1u, in1 = (comp >> o1) & 1u;
        if (in0 != in1) {
          comp |= (StarMask{1} << o0) | (StarMask{1} << o1);
          grew = true;
        }
      }
    }
    return comp;
  };
  const StarMask side0 = component(0);
  if (side0 == all) return out;  // cannot happen for a simple cycle on the sphere
  int other = 0;
  while ((side0 >> other) & 1u) ++other;
  const StarMask side1 = component(other);
  if ((side0 | side1) != all) return out;  // more than two sides
  // Step 3: the left side holds every arc's left octant.
  StarMask lefts = 0;
  for (std::size_t i = 0; i < n; ++i) lefts |= StarMask{1} << left_octant_of_arc(cycle[i], cycle[(i + 1) % n]);
  if ((lefts & side0) == lefts) {
    out.left = side0;
    out.right = side1;
  } else if ((lefts & side1) == lefts) {
    out.left = side1;
    out.right = side0;
  } else {
    return out;
  }
  out.valid = true;
  out.faces = faces;
  return out;
}

Vec3 NodeStar::path_tangent(std::span<const int> faces) const {
  Vec3 sum = Vec3::Zero();
  for (int q : faces) sum += faces_[static_cast<std::size_t>(q)].tangent;
  const double n = sum.norm();
  // Cancelling tangents (|sum| tiny against the face count) have no direction.
  if (faces.empty() || n <= 1e-12 * static_cast<double>(faces.size())) return Vec3::Zero();
  return sum / n;
}

}  // namespace hexembed
