#include "hexembed/embed/node_graph.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>

#include <cmath>

namespace hexembed::nodegraph {

namespace {

/// The 12 quarter faces as (a, b), a < b, in the documented lexicographic order.
constexpr std::array<std::array<int, 2>, kQuarterFaces> kFaces = {{
    {0, 2}, {0, 3}, {0, 4}, {0, 5}, {1, 2}, {1, 3}, {1, 4}, {1, 5}, {2, 4}, {2, 5}, {3, 4}, {3, 5},
}};

void check_half_edge(int h, const char* what) {
  if (h < 0 || h >= kHalfEdges) throw InvalidInput(fmt::format("node graph: {} half-edge {} is not in 0..5", what, h));
}

void check_face(int q) {
  if (q < 0 || q >= kQuarterFaces) throw InvalidInput(fmt::format("node graph: quarter face {} is not in 0..11", q));
}

/// Depth-first enumeration of simple paths (see simple_paths).
struct PathSearch {
  int target;
  HalfEdgeMask blocked_h;
  FaceMask blocked_f;
  std::vector<HalfEdgePath>* out;
  HalfEdgePath path;
  HalfEdgeMask visited = 0;
  FaceMask used = 0;

  void extend(int at) {
    for (int next = 0; next < kHalfEdges; ++next) {
      if (!perpendicular(at, next)) continue;
      const int q = quarter_face_index(at, next);
      if (blocked_f & (1u << q)) continue;
      if (next == target) {
        // A closed cycle (from == to) needs at least 3 faces: the path holds >= 3 half-edges.
        if (path.front() == target && path.size() < 3) continue;
        path.push_back(next);
        out->push_back(path);
        path.pop_back();
        continue;
      }
      if ((visited & (1u << next)) || (blocked_h & (1u << next))) continue;
      visited = static_cast<HalfEdgeMask>(visited | (1u << next));
      path.push_back(next);
      extend(next);
      path.pop_back();
      visited = static_cast<HalfEdgeMask>(visited & ~(1u << next));
    }
  }
};

}  // namespace

Vec3 half_edge_direction(int h) {
  check_half_edge(h, "direction of");
  Vec3 d = Vec3::Zero();
  d[half_edge_axis(h)] = half_edge_sign(h);
  return d;
}

std::array<int, 4> half_edge_octants(int h) {
  check_half_edge(h, "octants of");
  const int a = half_edge_axis(h);
  std::array<int, 4> out{};
  int n = 0;
  for (int o = 0; o < kOctants; ++o) {
    if (octant_sign(o, a) == half_edge_sign(h)) out[static_cast<std::size_t>(n++)] = o;
  }
  return out;
}

std::array<int, 2> quarter_face_half_edges(int q) {
  check_face(q);
  return kFaces[static_cast<std::size_t>(q)];
}

int quarter_face_index(int a, int b) {
  check_half_edge(a, "face of");
  check_half_edge(b, "face of");
  if (!perpendicular(a, b)) return -1;
  if (a > b) std::swap(a, b);
  for (int q = 0; q < kQuarterFaces; ++q) {
    if (kFaces[static_cast<std::size_t>(q)][0] == a && kFaces[static_cast<std::size_t>(q)][1] == b) return q;
  }
  return -1;  // unreachable for perpendicular half-edges
}

int quarter_face_normal_axis(int q) {
  const auto [a, b] = quarter_face_half_edges(q);
  return 3 - half_edge_axis(a) - half_edge_axis(b);
}

std::array<int, 2> quarter_face_octants(int q) {
  const auto [a, b] = quarter_face_half_edges(q);
  const int n = quarter_face_normal_axis(q);
  int base = 0;
  if (half_edge_sign(a) > 0) base |= 1 << half_edge_axis(a);
  if (half_edge_sign(b) > 0) base |= 1 << half_edge_axis(b);
  return {base, base | (1 << n)};
}

Vec3 quarter_face_tangent(int q) {
  const auto [a, b] = quarter_face_half_edges(q);
  return (half_edge_direction(a) + half_edge_direction(b)).normalized();
}

Vec3 octant_direction(int o) {
  if (o < 0 || o >= kOctants) throw InvalidInput(fmt::format("node graph: octant {} is not in 0..7", o));
  return Vec3(octant_sign(o, 0), octant_sign(o, 1), octant_sign(o, 2)) / std::sqrt(3.0);
}

std::vector<int> path_faces(std::span<const int> path, bool closed) {
  std::vector<int> out;
  const std::size_t n = path.size();
  const std::size_t steps = closed ? n : (n == 0 ? 0 : n - 1);
  out.reserve(steps);
  for (std::size_t i = 0; i < steps; ++i) {
    const int q = quarter_face_index(path[i], path[(i + 1) % n]);
    if (q < 0) {
      throw InvalidInput(fmt::format("node graph: half-edges {} and {} are not perpendicular", path[i], path[(i + 1) % n]));
    }
    out.push_back(q);
  }
  return out;
}

std::vector<HalfEdgePath> simple_paths(int from, int to, HalfEdgeMask blocked_half_edges, FaceMask blocked_faces) {
  check_half_edge(from, "path start");
  check_half_edge(to, "path end");
  std::vector<HalfEdgePath> out;
  PathSearch s{to, blocked_half_edges, blocked_faces, &out, {from}, static_cast<HalfEdgeMask>(1u << from)};
  s.extend(from);
  return out;
}

int left_octant_of_arc(int a, int b) {
  const int q = quarter_face_index(a, b);
  if (q < 0) throw InvalidInput(fmt::format("node graph: arc {} -> {} is not a quarter face", a, b));
  const Vec3 left = half_edge_direction(a).cross(half_edge_direction(b));
  const auto oct = quarter_face_octants(q);
  return left[quarter_face_normal_axis(q)] > 0 ? oct[1] : oct[0];
}

CycleSplit split_cycle(std::span<const int> cycle) {
  CycleSplit out;
  const std::size_t n = cycle.size();
  if (n < 3) return out;
  // Step 1: simple, consecutive perpendicular.
  HalfEdgeMask seen = 0;
  for (int h : cycle) {
    if (h < 0 || h >= kHalfEdges || (seen & (1u << h))) return out;
    seen = static_cast<HalfEdgeMask>(seen | (1u << h));
  }
  FaceMask faces = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int q = quarter_face_index(cycle[i], cycle[(i + 1) % n]);
    if (q < 0) return out;
    faces = static_cast<FaceMask>(faces | (1u << q));
  }
  // Step 2: components of the octant graph without the cycle's faces (flood fill from octant 0).
  auto component = [&](int start) {
    OctantMask comp = static_cast<OctantMask>(1u << start);
    for (bool grew = true; grew;) {
      grew = false;
      for (int q = 0; q < kQuarterFaces; ++q) {
        if (faces & (1u << q)) continue;
        const auto [o0, o1] = quarter_face_octants(q);
        const bool in0 = comp & (1u << o0), in1 = comp & (1u << o1);
        if (in0 != in1) {
          comp = static_cast<OctantMask>(comp | (1u << o0) | (1u << o1));
          grew = true;
        }
      }
    }
    return comp;
  };
  const OctantMask side0 = component(0);
  if (side0 == 0xFF) return out;  // cannot happen for a simple cycle on the sphere
  int other = 0;
  while (side0 & (1u << other)) ++other;
  const OctantMask side1 = component(other);
  if (static_cast<OctantMask>(side0 | side1) != 0xFF) return out;  // more than two sides
  // Step 3: the left side holds every arc's left octant.
  OctantMask lefts = 0;
  for (std::size_t i = 0; i < n; ++i) {
    lefts = static_cast<OctantMask>(lefts | (1u << left_octant_of_arc(cycle[i], cycle[(i + 1) % n])));
  }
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

// --- grid ids --------------------------------------------------------------------------------------

Int3 half_edge_far_node(const Int3& node, int h) {
  Int3 c = node;
  c[static_cast<std::size_t>(half_edge_axis(h))] += half_edge_sign(h);
  return c;
}

GridIndex half_edge_grid_edge(const Grid& grid, const Int3& node, int h) {
  check_half_edge(h, "grid edge of");
  const Int3 far = half_edge_far_node(node, h);
  if (!grid.node_in_range(node) || !grid.node_in_range(far)) return kNoGrid;
  const Int3& base = half_edge_sign(h) > 0 ? node : far;
  return Grid::edge_id(grid.node_id(base), half_edge_axis(h));
}

GridIndex quarter_face_grid_face(const Grid& grid, const Int3& node, int q) {
  const auto [a, b] = quarter_face_half_edges(q);
  const Int3 far = half_edge_far_node(half_edge_far_node(node, a), b);
  if (!grid.node_in_range(node) || !grid.node_in_range(far)) return kNoGrid;
  Int3 base = node;
  for (int h : {a, b}) {
    if (half_edge_sign(h) < 0) base[static_cast<std::size_t>(half_edge_axis(h))] -= 1;
  }
  return Grid::face_id(grid.node_id(base), quarter_face_normal_axis(q));
}

GridIndex octant_grid_cell(const Grid& grid, const Int3& node, int o) {
  if (o < 0 || o >= kOctants) throw InvalidInput(fmt::format("node graph: octant {} is not in 0..7", o));
  Int3 c = node;
  for (int a = 0; a < 3; ++a) {
    if (octant_sign(o, a) < 0) c[static_cast<std::size_t>(a)] -= 1;
  }
  return grid.cell_in_range(c) ? grid.cell_id(c) : kNoGrid;
}

}  // namespace hexembed::nodegraph
