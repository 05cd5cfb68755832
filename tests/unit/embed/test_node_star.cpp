#include "hexembed/embed/node_star.hpp"
#include "hexembed/grid/base_grid.hpp"

#include "hexembed/core/errors.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <set>
#include <vector>

namespace hexembed {
namespace {

const NodeStar& oct() {
  static const NodeStar s = NodeStar::octahedron();
  return s;
}
int opposite_of(int h) { return h ^ 1; }

/// Independent direction of half-edge h (by the documented numbering, not the code under test).
Vec3 dir_of(int h) {
  static const Vec3 dirs[6] = {Vec3(1, 0, 0),  Vec3(-1, 0, 0), Vec3(0, 1, 0),
                               Vec3(0, -1, 0), Vec3(0, 0, 1),  Vec3(0, 0, -1)};
  return dirs[h];
}
bool perp(int a, int b) { return std::abs(dir_of(a).dot(dir_of(b))) < 0.5; }

TEST(NodeStar, HalfEdgesAndOctantsOfTheOctahedron) {
  const NodeStar& st = oct();
  ASSERT_EQ(st.num_half_edges(), 6);
  ASSERT_EQ(st.num_faces(), 12);
  ASSERT_EQ(st.num_octants(), 8);
  for (int h = 0; h < 6; ++h) EXPECT_EQ(st.half_edges()[static_cast<std::size_t>(h)].direction, dir_of(h));
  // Octant o lies on the positive side of axis a exactly when bit a is set.
  for (int o = 0; o < 8; ++o)
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(st.octants()[static_cast<std::size_t>(o)].direction[a] > 0, ((o >> a) & 1) == 1);
  // Every octant is bounded by exactly 3 quarter faces and touches 3 half-edges.
  for (int o = 0; o < 8; ++o) {
    int faces = 0;
    for (const auto& q : st.faces()) faces += (q.octants[0] == o) + (q.octants[1] == o);
    EXPECT_EQ(faces, 3);
    int edges = 0;
    for (int h = 0; h < 6; ++h) edges += st.octants()[static_cast<std::size_t>(o)].direction.dot(dir_of(h)) > 0;
    EXPECT_EQ(edges, 3);
  }
  EXPECT_THROW((void)st.face_index(6, 0), InvalidInput);
}

TEST(NodeStar, QuarterFaces) {
  const NodeStar& st = oct();
  std::set<std::pair<int, int>> seen;
  auto odir = [&](int o) { return st.octants()[static_cast<std::size_t>(o)].direction; };
  for (int q = 0; q < st.num_faces(); ++q) {
    const auto& face = st.faces()[static_cast<std::size_t>(q)];
    const auto [a, b] = face.half_edges;
    EXPECT_LT(a, b);
    EXPECT_TRUE(perp(a, b));
    seen.insert({a, b});
    EXPECT_EQ(st.face_index(a, b), q);
    EXPECT_EQ(st.face_index(b, a), q);
    // The normal is perpendicular to both half-edges.
    EXPECT_EQ(face.normal.dot(dir_of(a)), 0.0);
    EXPECT_EQ(face.normal.dot(dir_of(b)), 0.0);
    // The two separated octants differ in exactly one sign (along the normal), and both touch a and b.
    const auto [o0, o1] = face.octants;
    EXPECT_EQ(std::popcount(static_cast<unsigned>(o0 ^ o1)), 1);
    EXPECT_LT(odir(o0).dot(face.normal), 0.0);
    EXPECT_GT(odir(o1).dot(face.normal), 0.0);
    for (int o : {o0, o1}) {
      EXPECT_GT(odir(o).dot(dir_of(a)), 0.0);
      EXPECT_GT(odir(o).dot(dir_of(b)), 0.0);
    }
    EXPECT_NEAR((face.tangent - (dir_of(a) + dir_of(b)).normalized()).norm(), 0.0, 1e-15);
  }
  // All 12 perpendicular pairs, none twice, in lexicographic order.
  EXPECT_EQ(seen.size(), 12u);
  for (int q = 1; q < st.num_faces(); ++q)
    EXPECT_LT(st.faces()[static_cast<std::size_t>(q - 1)].half_edges,
              st.faces()[static_cast<std::size_t>(q)].half_edges);
  for (int a = 0; a < 6; ++a) {
    EXPECT_EQ(st.face_index(a, a), -1);
    EXPECT_EQ(st.face_index(a, opposite_of(a)), -1);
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

TEST(NodeStar, SimplePathsMatchBruteForce) {
  const NodeStar& st = oct();
  for (int from = 0; from < 6; ++from) {
    for (int to = 0; to < 6; ++to) {
      const auto paths = st.simple_paths(from, to);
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
    EXPECT_EQ(st.simple_paths(a, opposite_of(a)).size(), opposite);
    for (int b = 0; b < 6; ++b) {
      if (perp(a, b)) {
        EXPECT_EQ(st.simple_paths(a, b).size(), perpendicular_count);
      }
    }
  }
}

TEST(NodeStar, SimplePathsWithBlocks) {
  const NodeStar& st = oct();
  // A few blocked sets, against brute force.
  const unsigned hs[] = {0u, 0b000100u, 0b110000u, 0b001100u};
  const unsigned fs[] = {0u, 1u << 0, (1u << 2) | (1u << 8), 0b101010101010u};
  for (unsigned bh : hs) {
    for (unsigned bf : fs) {
      for (auto [from, to] : {std::pair{0, 1}, std::pair{0, 2}, std::pair{4, 3}, std::pair{2, 2}}) {
        const auto paths = st.simple_paths(from, to, bh, bf);
        const std::set<std::vector<int>> got(paths.begin(), paths.end());
        EXPECT_EQ(got, brute_paths(from, to, bh, bf)) << from << "->" << to << " h " << bh << " f " << bf;
      }
    }
  }
  // Blocking the end points does not matter.
  EXPECT_EQ(st.simple_paths(0, 2, 0b000101).size(), st.simple_paths(0, 2, 0).size());
}

TEST(NodeStar, PathFaces) {
  const NodeStar& st = oct();
  const std::vector<int> p{0, 2, 1};
  const auto f = st.path_faces(p);
  ASSERT_EQ(f.size(), 2u);
  EXPECT_EQ(f[0], st.face_index(0, 2));
  EXPECT_EQ(f[1], st.face_index(2, 1));
  EXPECT_EQ(st.path_faces(std::vector<int>{0, 2, 4}, true).size(), 3u);
  EXPECT_THROW((void)st.path_faces(std::vector<int>{0, 1}), InvalidInput);
}

TEST(NodeStar, PathTangentIsTheNormalisedMeanOfTheFaceTangents) {
  const NodeStar& st = oct();
  const std::vector<int> one{st.face_index(0, 2)};
  EXPECT_NEAR((st.path_tangent(one) - Vec3(1, 1, 0).normalized()).norm(), 0.0, 1e-15);
  const std::vector<int> two{st.face_index(0, 2), st.face_index(2, 1)};
  EXPECT_NEAR((st.path_tangent(two) - Vec3(0, 1, 0)).norm(), 0.0, 1e-15);
  const std::vector<int> cancel{st.face_index(0, 2), st.face_index(1, 3)};
  EXPECT_EQ(st.path_tangent(cancel), Vec3::Zero());
  EXPECT_EQ(st.path_tangent({}), Vec3::Zero());
}

/// Octants with a given sign along an axis.
StarMask half_space(int axis, int sign) {
  StarMask m = 0;
  for (int o = 0; o < 8; ++o) {
    if (oct().octants()[static_cast<std::size_t>(o)].direction[axis] * sign > 0) m |= StarMask{1} << o;
  }
  return m;
}

TEST(NodeStar, EquatorSplitsFourFour) {
  const NodeStar& st = oct();
  // +x -> +y -> -x -> -y: counter-clockwise about +z seen from above; the left is z > 0.
  const std::vector<int> equator{0, 2, 1, 3};
  const CycleSplit s = st.split_cycle(equator);
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(std::popcount(static_cast<unsigned>(s.left)), 4);
  EXPECT_EQ(std::popcount(static_cast<unsigned>(s.right)), 4);
  EXPECT_EQ(s.left, half_space(2, +1));
  EXPECT_EQ(s.right, half_space(2, -1));
  EXPECT_EQ(std::popcount(static_cast<unsigned>(s.faces)), 4);
  // Reversed: sides swap.
  const std::vector<int> reversed{3, 1, 2, 0};
  const CycleSplit r = st.split_cycle(reversed);
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.left, s.right);
  EXPECT_EQ(r.right, s.left);
}

TEST(NodeStar, TriangleSplitsOneSeven) {
  const NodeStar& st = oct();
  // +x -> +y -> +z about the (+,+,+) octant: seen from outside along (1,1,1) this runs
  // counter-clockwise, so the lone octant is on the left.
  const CycleSplit s = st.split_cycle(std::vector<int>{0, 2, 4});
  ASSERT_TRUE(s.valid);
  EXPECT_EQ(s.left, StarMask{1u << 7});
  EXPECT_EQ(std::popcount(static_cast<unsigned>(s.right)), 7);
  // Independent orientation check: (e1 - e0) x (e2 - e0) points into the lone octant.
  const Vec3 n = (dir_of(2) - dir_of(0)).cross(dir_of(4) - dir_of(0));
  EXPECT_GT(n.dot(st.octants()[7].direction), 0.0);
  const CycleSplit r = st.split_cycle(std::vector<int>{0, 4, 2});
  ASSERT_TRUE(r.valid);
  EXPECT_EQ(r.right, StarMask{1u << 7});
  EXPECT_EQ(st.left_octant_of_arc(0, 2), 7);
  EXPECT_EQ(st.left_octant_of_arc(2, 0), 3);  // (+x, +y, -z)
}

TEST(NodeStar, InvalidCycles) {
  const NodeStar& st = oct();
  EXPECT_FALSE(st.split_cycle(std::vector<int>{0, 2}).valid);        // too short
  EXPECT_FALSE(st.split_cycle(std::vector<int>{0, 1, 2}).valid);     // +x, -x bound no face
  EXPECT_FALSE(st.split_cycle(std::vector<int>{0, 2, 0, 4}).valid);  // repeated half-edge
  EXPECT_FALSE(st.split_cycle(std::vector<int>{0, 2, 7}).valid);     // out of range
}

TEST(NodeStar, EverySimpleCycleSplitsInTwo) {
  const NodeStar& st = oct();
  // All simple cycles through +x (both directions): complementary, non-empty sides; every cycle
  // face has its left octant on the left side and the other on the right.
  const auto cycles = st.simple_paths(0, 0);
  EXPECT_FALSE(cycles.empty());
  for (const auto& c : cycles) {
    const std::vector<int> cyc(c.begin(), c.end() - 1);
    const CycleSplit s = st.split_cycle(cyc);
    ASSERT_TRUE(s.valid);
    EXPECT_EQ(s.left & s.right, 0u);
    EXPECT_EQ(s.left | s.right, 0xFFu);
    EXPECT_NE(s.left, 0u);
    EXPECT_NE(s.right, 0u);
    for (std::size_t i = 0; i < cyc.size(); ++i) {
      const int a = cyc[i], b = cyc[(i + 1) % cyc.size()];
      const auto sep = st.faces()[static_cast<std::size_t>(st.face_index(a, b))].octants;
      const int lo = st.left_octant_of_arc(a, b);
      const int ro = sep[0] == lo ? sep[1] : sep[0];
      EXPECT_TRUE(s.left & (StarMask{1} << lo));
      EXPECT_TRUE(s.right & (StarMask{1} << ro));
      // Independent: the left octant is on the side of a x b.
      EXPECT_GT(st.octants()[static_cast<std::size_t>(lo)].direction.dot(dir_of(a).cross(dir_of(b))), 0.0);
    }
  }
}

TEST(NodeStar, GridIdsOnTheUniformGrid) {
  const Grid grid(Vec3(0, 0, 0), 1.0, {3, 4, 5});
  const BaseGrid base(grid);
  const Int3 node{1, 2, 3};
  const GridIndex nid = grid.node_id(node);
  const NodeStar st(base, nid);
  for (int h = 0; h < 6; ++h) {
    const auto& he = st.half_edges()[static_cast<std::size_t>(h)];
    ASSERT_NE(he.edge, kNoGrid);
    const auto en = grid.edge_nodes(he.edge);
    Int3 far = node;
    far[static_cast<std::size_t>(h / 2)] += (h % 2 == 0) ? 1 : -1;
    EXPECT_EQ(he.far, grid.node_id(far));
    const std::set<GridIndex> want{nid, grid.node_id(far)};
    EXPECT_EQ(std::set<GridIndex>(en.begin(), en.end()), want);
  }
  for (int q = 0; q < 12; ++q) {
    const auto& face = st.faces()[static_cast<std::size_t>(q)];
    ASSERT_NE(face.face, kNoGrid);
    const auto fn = grid.face_nodes(face.face);
    const std::set<GridIndex> nodes(fn.begin(), fn.end());
    const auto [a, b] = face.half_edges;
    // The face holds the node and the far ends of both half-edges.
    for (const Vec3& off : {Vec3(0, 0, 0), dir_of(a), dir_of(b), Vec3(dir_of(a) + dir_of(b))}) {
      const Int3 c{node[0] + static_cast<std::int64_t>(off.x()), node[1] + static_cast<std::int64_t>(off.y()),
                   node[2] + static_cast<std::int64_t>(off.z())};
      EXPECT_TRUE(nodes.count(grid.node_id(c))) << "face " << q;
    }
    // Its two cells are the cells of the octants it separates.
    const auto fc = grid.face_cells(face.face);
    EXPECT_EQ(fc[0], st.octants()[static_cast<std::size_t>(face.octants[0])].cell);
    EXPECT_EQ(fc[1], st.octants()[static_cast<std::size_t>(face.octants[1])].cell);
  }
  for (int o = 0; o < 8; ++o) {
    const GridIndex c = st.octants()[static_cast<std::size_t>(o)].cell;
    ASSERT_NE(c, kNoGrid);
    const auto cn = grid.cell_nodes(c);
    EXPECT_TRUE(std::count(cn.begin(), cn.end(), nid));
    const Vec3 d = grid.cell_center(c) - grid.node_position(node);
    EXPECT_GT(d.normalized().dot(st.octants()[static_cast<std::size_t>(o)].direction), 0.99);
  }
  EXPECT_TRUE(st.complete());
  // At the grid's corner node (0,0,0) only the positive directions exist.
  const NodeStar corner(base, grid.node_id(0, 0, 0));
  for (int h = 0; h < 6; ++h) EXPECT_EQ(corner.half_edges()[static_cast<std::size_t>(h)].edge == kNoGrid, h % 2 == 1);
  int faces_on = 0;
  for (const auto& q : corner.faces()) faces_on += q.face != kNoGrid;
  EXPECT_EQ(faces_on, 3);
  int cells_on = 0;
  for (const auto& o : corner.octants()) cells_on += o.cell != kNoGrid;
  EXPECT_EQ(cells_on, 1);
  EXPECT_NE(corner.octants()[7].cell, kNoGrid);
  EXPECT_FALSE(corner.complete());
  // The far corner (3,4,5): only negative directions.
  const NodeStar top(base, grid.node_id(3, 4, 5));
  for (int h = 0; h < 6; ++h) EXPECT_EQ(top.half_edges()[static_cast<std::size_t>(h)].edge == kNoGrid, h % 2 == 0);
}

}  // namespace
}  // namespace hexembed
