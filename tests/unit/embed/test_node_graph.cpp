#include "hexembed/embed/node_graph.hpp"

#include "hexembed/core/errors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <set>
#include <vector>

namespace hexembed {
namespace {

using namespace nodegraph;

/// Independent direction of half-edge h (by the documented numbering, not the code under test).
Vec3 dir_of(int h) {
  static const Vec3 dirs[6] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0, 0, 1), Vec3(0, 0, -1)};
  return dirs[h];
}
bool perp(int a, int b) { return std::abs(dir_of(a).dot(dir_of(b))) < 0.5; }

TEST(NodeGraph, HalfEdges) {
  for (int h = 0; h < 6; ++h) {
    EXPECT_EQ(half_edge_direction(h), dir_of(h));
    EXPECT_EQ(half_edge_direction(opposite_half_edge(h)), -dir_of(h));
    EXPECT_EQ(half_edge_of(half_edge_axis(h), half_edge_sign(h)), h);
    // The 4 octants at a half-edge: distinct, all on its side of its axis.
    const auto oct = half_edge_octants(h);
    EXPECT_EQ(std::set<int>(oct.begin(), oct.end()).size(), 4u);
    for (int o : oct) EXPECT_GT(octant_direction(o).dot(dir_of(h)), 0.0);
  }
  // Every octant is incident to exactly 3 half-edges.
  for (int o = 0; o < 8; ++o) {
    int count = 0;
    for (int h = 0; h < 6; ++h) {
      const auto oct = half_edge_octants(h);
      count += static_cast<int>(std::count(oct.begin(), oct.end(), o));
    }
    EXPECT_EQ(count, 3);
  }
  EXPECT_THROW((void)half_edge_direction(6), InvalidInput);
}

TEST(NodeGraph, QuarterFaces) {
  std::set<std::pair<int, int>> seen;
  for (int q = 0; q < kQuarterFaces; ++q) {
    const auto [a, b] = quarter_face_half_edges(q);
    EXPECT_LT(a, b);
    EXPECT_TRUE(perp(a, b));
    seen.insert({a, b});
    EXPECT_EQ(quarter_face_index(a, b), q);
    EXPECT_EQ(quarter_face_index(b, a), q);
    // Normal axis: perpendicular to both half-edges.
    const int n = quarter_face_normal_axis(q);
    EXPECT_EQ(dir_of(a)[n], 0.0);
    EXPECT_EQ(dir_of(b)[n], 0.0);
    // The two separated octants differ in exactly one sign (along the normal), and both touch a and b.
    const auto [o0, o1] = quarter_face_octants(q);
    EXPECT_EQ(std::popcount(static_cast<unsigned>(o0 ^ o1)), 1);
    EXPECT_EQ(o0 ^ o1, 1 << n);
    EXPECT_LT(octant_direction(o0)[n], 0.0);
    EXPECT_GT(octant_direction(o1)[n], 0.0);
    for (int o : {o0, o1}) {
      EXPECT_GT(octant_direction(o).dot(dir_of(a)), 0.0);
      EXPECT_GT(octant_direction(o).dot(dir_of(b)), 0.0);
    }
    EXPECT_NEAR((quarter_face_tangent(q) - (dir_of(a) + dir_of(b)).normalized()).norm(), 0.0, 1e-15);
  }
  // All 12 perpendicular pairs, none twice.
  EXPECT_EQ(seen.size(), 12u);
  for (int a = 0; a < 6; ++a) {
    EXPECT_EQ(quarter_face_index(a, a), -1);
    EXPECT_EQ(quarter_face_index(a, opposite_half_edge(a)), -1);
  }
  // Every octant is bounded by exactly 3 quarter faces.
  for (int o = 0; o < 8; ++o) {
    int count = 0;
    for (int q = 0; q < 12; ++q) {
      const auto oct = quarter_face_octants(q);
      count += (oct[0] == o) + (oct[1] == o);
    }
    EXPECT_EQ(count, 3);
  }
}

/// Brute force: every ordered selection of distinct intermediate half-edges (all subsets, all
/// permutations) between `from` and `to`, kept when consecutive half-edges are perpendicular.
std::set<std::vector<int>> brute_paths(int from, int to, unsigned blocked_h, unsigned blocked_f) {
  std::set<std::vector<int>> out;
  std::vector<int> others;
  for (int h = 0; h < 6; ++h) {
    if (h != from && h != to) others.push_back(h);
  }
  const unsigned n = static_cast<unsigned>(others.size());
  for (unsigned subset = 0; subset < (1u << n); ++subset) {
    std::vector<int> mid;
    for (unsigned i = 0; i < n; ++i) {
      if (subset & (1u << i)) mid.push_back(others[i]);
    }
    std::sort(mid.begin(), mid.end());
    do {
      std::vector<int> p{from};
      p.insert(p.end(), mid.begin(), mid.end());
      p.push_back(to);
      if (from == to && p.size() < 4) continue;  // a cycle needs >= 3 faces
      bool ok = true;
      for (std::size_t i = 0; i + 1 < p.size() && ok; ++i) {
        if (!perp(p[i], p[i + 1])) ok = false;
        if (ok) {
          // Faces by the documented lexicographic numbering of perpendicular pairs.
          int a = std::min(p[i], p[i + 1]), b = std::max(p[i], p[i + 1]);
          int q = 0;
          for (int x = 0; x < 6; ++x)
            for (int y = x + 1; y < 6; ++y) {
              if (!perp(x, y)) continue;
              if (x == a && y == b) goto found;
              ++q;
            }
        found:
          if (blocked_f & (1u << q)) ok = false;
        }
      }
      for (std::size_t i = 1; i + 1 < p.size() && ok; ++i) {
        if (blocked_h & (1u << p[i])) ok = false;
      }
      if (ok) out.insert(p);
    } while (std::next_permutation(mid.begin(), mid.end()));
  }
  return out;
}

TEST(NodeGraph, SimplePathsMatchBruteForce) {
  for (int from = 0; from < 6; ++from) {
    for (int to = 0; to < 6; ++to) {
      const auto paths = simple_paths(from, to);
      const std::set<std::vector<int>> got(paths.begin(), paths.end());
      EXPECT_EQ(got.size(), paths.size()) << "duplicates " << from << "->" << to;
      EXPECT_EQ(got, brute_paths(from, to, 0, 0)) << from << "->" << to;
      // Lexicographic order as documented.
      EXPECT_TRUE(std::is_sorted(paths.begin(), paths.end()));
    }
  }
  // Same counts for every opposite / every perpendicular pair (symmetry of the octahedron).
  const std::size_t opposite = brute_paths(0, 1, 0, 0).size();
  const std::size_t perpendicular_count = brute_paths(0, 2, 0, 0).size();
  EXPECT_GT(opposite, 0u);
  EXPECT_GT(perpendicular_count, 0u);
  for (int a = 0; a < 6; ++a) {
    EXPECT_EQ(simple_paths(a, opposite_half_edge(a)).size(), opposite);
    for (int b = 0; b < 6; ++b) {
      if (perp(a, b)) {
        EXPECT_EQ(simple_paths(a, b).size(), perpendicular_count);
      }
    }
  }
}

TEST(NodeGraph, SimplePathsWithBlocks) {
  // A few blocked sets, against brute force.
  const unsigned hs[] = {0u, 0b000100u, 0b110000u, 0b001100u};
  const unsigned fs[] = {0u, 1u << 0, (1u << 2) | (1u << 8), 0b101010101010u};
  for (unsigned bh : hs) {
    for (unsigned bf : fs) {
      for (auto [from, to] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{4, 3}, std::pair{2, 2}}) {
        const auto paths = simple_paths(from, to, static_cast<HalfEdgeMask>(bh), static_cast<FaceMask>(bf));
        const std::set<std::vector<int>> got(paths.begin(), paths.end());
        EXPECT_EQ(got, brute_paths(from, to, bh, bf)) << from << "->" << to << " h " << bh << " f " << bf;
      }
    }
  }
  // Blocking the end points does not matter.
  EXPECT_EQ(simple_paths(0, 2, 0b000101).size(), simple_paths(0, 2, 0).size());
}

TEST(NodeGraph, PathFaces) {
  const std::vector<int> p{0, 2, 1};
  const auto f = path_faces(p);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0], quarter_face_index(0, 2));
  EXPECT_EQ(f[1], quarter_face_index(2, 1));
  EXPECT_EQ(path_faces(std::vector<int>{0, 2, 4}, true).size(), 3u);
  EXPECT_THROW((void)path_faces(std::vector<int>{0, 1}), InvalidInput);
}

/// Octants with a given sign along an axis.
OctantMask half_space(int axis, int sign) {
  OctantMask m = 0;
  for (int o = 0; o < 8; ++o) {
    if (octant_direction(o)[axis] * sign > 0) m = static_cast<OctantMask>(m | (1u << o));
  }
  return m;
}

TEST(NodeGraph, EquatorSplitsFourFour) {
  // +x -> +y -> -x -> -y: counter-clockwise about +z seen from above; the left is z > 0.
  const std::vector<int> equator{0, 2, 1, 3};
  const CycleSplit s = split_cycle(equator);
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(std::popcount(static_cast<unsigned>(s.left)), 4);
  EXPECT_EQ(std::popcount(static_cast<unsigned>(s.right)), 4);
  EXPECT_EQ(s.left, half_space(2, +1));
  EXPECT_EQ(s.right, half_space(2, -1));
  EXPECT_EQ(std::popcount(static_cast<unsigned>(s.faces)), 4);
  // Reversed: sides swap.
  const std::vector<int> reversed{3, 1, 2, 0};
  const CycleSplit r = split_cycle(reversed);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.left, s.right);
  EXPECT_EQ(r.right, s.left);
}

TEST(NodeGraph, TriangleSplitsOneSeven) {
  // +x -> +y -> +z about the (+,+,+) octant: seen from outside along (1,1,1) this runs
  // counter-clockwise, so the lone octant is on the left.
  const CycleSplit s = split_cycle(std::vector<int>{0, 2, 4});
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(s.left, OctantMask{1u << 7});
  EXPECT_EQ(std::popcount(static_cast<unsigned>(s.right)), 7);
  // Independent orientation check: (e1 - e0) x (e2 - e0) points into the lone octant.
  const Vec3 n = (dir_of(2) - dir_of(0)).cross(dir_of(4) - dir_of(0));
  EXPECT_GT(n.dot(octant_direction(7)), 0.0);
  const CycleSplit r = split_cycle(std::vector<int>{0, 4, 2});
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.right, OctantMask{1u << 7});
  EXPECT_EQ(left_octant_of_arc(0, 2), 7);
  EXPECT_EQ(left_octant_of_arc(2, 0), octant_of(1, 1, -1));
}

TEST(NodeGraph, InvalidCycles) {
  EXPECT_FALSE(split_cycle(std::vector<int>{0, 2}).valid);           // too short
  EXPECT_FALSE(split_cycle(std::vector<int>{0, 1, 2}).valid);        // +x, -x not perpendicular
  EXPECT_FALSE(split_cycle(std::vector<int>{0, 2, 0, 4}).valid);     // repeated half-edge
  EXPECT_FALSE(split_cycle(std::vector<int>{0, 2, 7}).valid);        // out of range
}

TEST(NodeGraph, EverySimpleCycleSplitsInTwo) {
  // All simple cycles through +x (both directions): complementary, non-empty sides; every cycle
  // face has its left octant on the left side and the other on the right.
  const auto cycles = simple_paths(0, 0);
  EXPECT_FALSE(cycles.empty());
  for (const auto& c : cycles) {
    const std::vector<int> cyc(c.begin(), c.end() - 1);
    const CycleSplit s = split_cycle(cyc);
    ASSERT_TRUE(s.valid);
    EXPECT_EQ(s.left & s.right, 0);
    EXPECT_EQ(static_cast<unsigned>(s.left | s.right), 0xFFu);
    EXPECT_NE(s.left, 0);
    EXPECT_NE(s.right, 0);
    for (std::size_t i = 0; i < cyc.size(); ++i) {
      const int a = cyc[i], b = cyc[(i + 1) % cyc.size()];
      const auto oct = quarter_face_octants(quarter_face_index(a, b));
      const int lo = left_octant_of_arc(a, b);
      const int ro = oct[0] == lo ? oct[1] : oct[0];
      EXPECT_TRUE(s.left & (1u << lo));
      EXPECT_TRUE(s.right & (1u << ro));
      // Independent: the left octant is on the side of a x b.
      EXPECT_GT(octant_direction(lo).dot(dir_of(a).cross(dir_of(b))), 0.0);
    }
  }
}

TEST(NodeGraph, GridIds) {
  const Grid grid(Vec3(0, 0, 0), 1.0, {3, 4, 5});
  const Int3 node{1, 2, 3};
  const GridIndex nid = grid.node_id(node);
  for (int h = 0; h < 6; ++h) {
    const GridIndex e = half_edge_grid_edge(grid, node, h);
    ASSERT_NE(e, kNoGrid);
    EXPECT_EQ(Grid::axis_of(e), half_edge_axis(h));
    const auto en = grid.edge_nodes(e);
    Int3 far = node;
    far[static_cast<std::size_t>(h / 2)] += (h % 2 == 0) ? 1 : -1;
    const std::set<GridIndex> want{nid, grid.node_id(far)};
    EXPECT_EQ(std::set<GridIndex>(en.begin(), en.end()), want);
  }
  for (int q = 0; q < 12; ++q) {
    const GridIndex f = quarter_face_grid_face(grid, node, q);
    ASSERT_NE(f, kNoGrid);
    const auto fn = grid.face_nodes(f);
    const std::set<GridIndex> nodes(fn.begin(), fn.end());
    const auto [a, b] = quarter_face_half_edges(q);
    // The face holds the node and the far ends of both half-edges.
    for (const Vec3& off : {Vec3(0, 0, 0), dir_of(a), dir_of(b), Vec3(dir_of(a) + dir_of(b))}) {
      const Int3 c{node[0] + static_cast<std::int64_t>(off.x()), node[1] + static_cast<std::int64_t>(off.y()),
                   node[2] + static_cast<std::int64_t>(off.z())};
      EXPECT_TRUE(nodes.count(grid.node_id(c))) << "face " << q;
    }
    // Its two cells are the cells of the octants it separates.
    const auto fc = grid.face_cells(f);
    const auto oct = quarter_face_octants(q);
    EXPECT_EQ(fc[0], octant_grid_cell(grid, node, oct[0]));
    EXPECT_EQ(fc[1], octant_grid_cell(grid, node, oct[1]));
  }
  for (int o = 0; o < 8; ++o) {
    const GridIndex c = octant_grid_cell(grid, node, o);
    ASSERT_NE(c, kNoGrid);
    const auto cn = grid.cell_nodes(c);
    EXPECT_TRUE(std::count(cn.begin(), cn.end(), nid));
    const Vec3 d = grid.cell_center(c) - grid.node_position(node);
    EXPECT_GT(d.dot(octant_direction(o)), 0.8);
  }
  // At the grid's corner node (0,0,0) only the positive directions exist.
  const Int3 corner{0, 0, 0};
  for (int h = 0; h < 6; ++h) EXPECT_EQ(half_edge_grid_edge(grid, corner, h) == kNoGrid, h % 2 == 1);
  int faces_on = 0;
  for (int q = 0; q < 12; ++q) faces_on += quarter_face_grid_face(grid, corner, q) != kNoGrid;
  EXPECT_EQ(faces_on, 3);
  int cells_on = 0;
  for (int o = 0; o < 8; ++o) cells_on += octant_grid_cell(grid, corner, o) != kNoGrid;
  EXPECT_EQ(cells_on, 1);
  EXPECT_NE(octant_grid_cell(grid, corner, 7), kNoGrid);
  // The far corner (3,4,5): only negative directions.
  const Int3 top{3, 4, 5};
  for (int h = 0; h < 6; ++h) EXPECT_EQ(half_edge_grid_edge(grid, top, h) == kNoGrid, h % 2 == 0);
}

}  // namespace
}  // namespace hexembed
