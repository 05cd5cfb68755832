// Tests of grid/refinement_templates.cpp: the mark classification against the rules (all 256 mark
// bytes), and every template (all placements) conforming inside, tiling the cube, positively
// oriented, showing on each cube face exactly the pattern that face's marks imply (so that two leaves
// sharing a face make the same quads there); the minimum scaled Jacobian per template kind.

#include "hexembed/grid/refinement_templates.hpp"
#include "hexembed/quality/metrics.hpp"

#include "hex_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cstdio>
#include <map>
#include <set>
#include <vector>

namespace hexembed {
namespace {

using Point = std::array<int, 3>;
constexpr int kU = kTemplateUnits;

Point corner_point(int b) { return {kU * (b & 1), kU * ((b >> 1) & 1), kU * ((b >> 2) & 1)}; }

std::vector<LeafPattern> all_patterns() {
  std::vector<LeafPattern> out;
  for (int c = 0; c < kNumLeafPatterns; ++c) out.push_back(LeafPattern::from_code(static_cast<std::uint8_t>(c)));
  return out;
}

std::array<Vec3, 8> hex_points(const LeafTemplate& t, int h) {
  std::array<Vec3, 8> x;
  for (int i = 0; i < 8; ++i) {
    const TemplatePoint& p = t.nodes[t.hexes[h][i]];
    x[i] = Vec3(p[0], p[1], p[2]) / kU;
  }
  return x;
}

// Split edges of a mark byte, found here independently: pairs of marked corners one unit apart.
std::vector<std::pair<int, int>> split_pairs(int m) {
  std::vector<std::pair<int, int>> split;
  for (int b = 0; b < 8; ++b)
    for (int a = 0; a < 3; ++a)
      if (!(b >> a & 1) && (m >> b & 1) && (m >> (b | 1 << a) & 1)) split.emplace_back(b, b | 1 << a);
  return split;
}

// The quads of the cube face (axis a, side s) as sets of points: the boundary faces of the template.
std::set<std::set<Point>> face_quads(const LeafTemplate& t, int a, int s) {
  static constexpr int kFaces[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4},
                                       {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};
  std::map<std::set<Point>, int> uses;
  for (const auto& h : t.hexes)
    for (const auto& f : kFaces) {
      std::set<Point> q;
      for (int i : f) {
        const TemplatePoint& p = t.nodes[h[i]];
        q.insert({p[0], p[1], p[2]});
      }
      ++uses[q];
    }
  std::set<std::set<Point>> out;
  for (const auto& [q, n] : uses)
    if (n == 1 && std::all_of(q.begin(), q.end(), [&](const Point& p) { return p[a] == kU * s; })) out.insert(q);
  return out;
}

// Expected quads on a face spanned from corner point o by U and V (corner points minus o), in 24ths
// of the face along U and V: whole, 3x3, the 2D 1->4 transition of the edge from o to o + U (interior
// points at half height above its 1/3 and 2/3 points), or the corner transition of the split edges
// o -> o + U (the primary one) and o -> o + V: the 1->4 transition of the first whose quad at o is
// split by the 1->4 transition of the second (interior points half way to the opposite side).
enum class FacePattern { Whole, Split, Transition, Corner };
std::set<std::set<Point>> expected_quads(const Point& o, const Point& U, const Point& V, FacePattern kind) {
  const auto at = [&](int u, int v) {
    Point p;
    for (int a = 0; a < 3; ++a) p[a] = o[a] + (U[a] * u + V[a] * v) / 24;
    return p;
  };
  using Q = std::array<std::array<int, 2>, 4>;
  std::vector<Q> quads;
  if (kind == FacePattern::Whole) quads.push_back({{{0, 0}, {24, 0}, {24, 24}, {0, 24}}});
  if (kind == FacePattern::Split)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        quads.push_back({{{8 * i, 8 * j}, {8 * i + 8, 8 * j}, {8 * i + 8, 8 * j + 8}, {8 * i, 8 * j + 8}}});
  if (kind == FacePattern::Transition)
    quads = {Q{{{0, 0}, {8, 0}, {8, 12}, {0, 24}}}, Q{{{8, 0}, {16, 0}, {16, 12}, {8, 12}}},
             Q{{{16, 0}, {24, 0}, {24, 24}, {16, 12}}}, Q{{{8, 12}, {16, 12}, {24, 24}, {0, 24}}}};
  if (kind == FacePattern::Corner)
    quads = {Q{{{8, 0}, {16, 0}, {16, 12}, {8, 12}}},   Q{{{16, 0}, {24, 0}, {24, 24}, {16, 12}}},
             Q{{{8, 12}, {16, 12}, {24, 24}, {0, 24}}}, Q{{{0, 0}, {0, 8}, {4, 6}, {8, 0}}},
             Q{{{0, 8}, {0, 16}, {4, 12}, {4, 6}}},     Q{{{0, 16}, {0, 24}, {8, 12}, {4, 12}}},
             Q{{{4, 6}, {4, 12}, {8, 12}, {8, 0}}}};
  std::set<std::set<Point>> out;
  for (const auto& q : quads) {
    std::set<Point> s;
    for (const auto& uv : q) s.insert(at(uv[0], uv[1]));
    out.insert(s);
  }
  return out;
}

Point minus(const Point& p, const Point& q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }

// The pattern that the marks on local face f alone imply, as quads on that face.
std::set<std::set<Point>> implied_quads(int m, int f) {
  const int a = f / 2;
  const auto fc = local_face_corners(f);
  const std::set<int> on(fc.begin(), fc.end());
  std::vector<std::pair<int, int>> split;
  for (const auto& e : split_pairs(m))
    if (on.count(e.first) && on.count(e.second)) split.push_back(e);
  const Point o0 = corner_point(fc[0]);
  if (split.empty())
    return expected_quads(o0, minus(corner_point(fc[1]), o0), minus(corner_point(fc[3]), o0), FacePattern::Whole);
  if (split.size() == 4)
    return expected_quads(o0, minus(corner_point(fc[1]), o0), minus(corner_point(fc[3]), o0), FacePattern::Split);
  if (split.size() == 1) {
    // U along the split edge, V from its first end to the opposite side of the face.
    const auto [c0, c1] = split[0];
    const Point o = corner_point(c0);
    Point V{};
    for (int c : fc)
      if (c != c0 && c != c1 && std::popcount(static_cast<unsigned>(c ^ c0)) == 1) V = minus(corner_point(c), o);
    return expected_quads(o, minus(corner_point(c1), o), V, FacePattern::Transition);
  }
  EXPECT_EQ(split.size(), 2u);
  // The corner both edges share; U along the one on the lower axis (the primary edge).
  const int c =
      (split[0].first == split[1].first || split[0].first == split[1].second) ? split[0].first : split[0].second;
  std::vector<Point> dirs;
  for (const auto& [p, q] : split) dirs.push_back(minus(corner_point(p == c ? q : p), corner_point(c)));
  const auto axis = [](const Point& d) { return d[0] != 0 ? 0 : d[1] != 0 ? 1 : 2; };
  if (axis(dirs[1]) < axis(dirs[0])) std::swap(dirs[0], dirs[1]);
  EXPECT_NE(axis(dirs[0]), a);
  return expected_quads(corner_point(c), dirs[0], dirs[1], FacePattern::Corner);
}

TEST(RefinementTemplates, ClassificationFollowsTheRules) {
  int valid = 0;
  std::map<TemplateKind, int> kinds;
  for (int m = 0; m < 256; ++m) {
    const auto split = split_pairs(m);
    int ends = 0;
    for (const auto& [p, q] : split) ends |= 1 << p | 1 << q;
    const auto got = classify_marks(static_cast<std::uint8_t>(m));
    if (m == 255) {
      EXPECT_FALSE(got) << "all corners marked: the leaf is refined";
      continue;
    }
    ASSERT_TRUE(got) << m;
    ++valid;
    ++kinds[got->kind];
    bool face = false;
    for (int f = 0; f < 6 && split.size() == 4; ++f) {
      int fm = 0;
      for (int c : local_face_corners(f)) fm |= 1 << c;
      if (fm == ends) {
        face = true;
        EXPECT_EQ(*got, (LeafPattern{TemplateKind::Face, static_cast<std::int16_t>(f)})) << m;
      }
    }
    if (split.empty()) {
      EXPECT_EQ(got->kind, TemplateKind::Regular) << m;
    } else if (split.size() == 1) {
      ASSERT_EQ(got->kind, TemplateKind::Edge) << m;
      const auto c = local_edge_corners(got->index);
      EXPECT_EQ(std::make_pair(c[0], c[1]), split[0]) << m;
    } else if (split.size() == 2 && std::popcount(static_cast<unsigned>(ends)) == 3) {
      // Two edges meeting at corner c, spanning the face normal to the third axis.
      const int a = 3 - std::countr_zero(static_cast<unsigned>(split[0].first ^ split[0].second)) -
                    std::countr_zero(static_cast<unsigned>(split[1].first ^ split[1].second));
      int shared = -1;
      for (int x : {split[0].first, split[0].second})
        if (x == split[1].first || x == split[1].second) shared = x;
      EXPECT_EQ(*got, (LeafPattern{TemplateKind::Corner, static_cast<std::int16_t>(3 * shared + a)})) << m;
    } else if (!face) {
      EXPECT_EQ(*got, (LeafPattern{TemplateKind::Composite, static_cast<std::int16_t>(ends)})) << m;
    }
  }
  // Every byte but 255 is templated. No split edge: the 35 independent sets of the cube graph (1 + 8
  // + 16 + 8 + 2); one split edge: 12 edges times the 3 independent subsets of the two corners
  // adjacent to neither end; one face: 6; two edges at a corner: 24 placements times the 2 ways of
  // marking the corner opposite their shared one on the cube (the only corner adjacent to none of
  // the three), the rest composites.
  EXPECT_EQ(valid, 255);
  EXPECT_EQ(kinds[TemplateKind::Regular], 35);
  EXPECT_EQ(kinds[TemplateKind::Edge], 36);
  EXPECT_EQ(kinds[TemplateKind::Face], 6);
  EXPECT_EQ(kinds[TemplateKind::Corner], 48);
  EXPECT_EQ(kinds[TemplateKind::Composite], 255 - 35 - 36 - 6 - 48);
}

TEST(RefinementTemplates, CodesRoundTrip) {
  std::set<int> composite_ends;
  for (const LeafPattern& p : all_patterns()) {
    EXPECT_EQ(LeafPattern::from_code(p.code()), p);
    const int n = template_hex_count(p);
    EXPECT_EQ(n, static_cast<int>(leaf_template(p).hexes.size()));
    switch (p.kind) {
      case TemplateKind::Regular:
        EXPECT_EQ(n, 1);
        break;
      case TemplateKind::Edge:
        EXPECT_EQ(n, 5);
        break;
      case TemplateKind::Face:
        EXPECT_EQ(n, 13);
        break;
      case TemplateKind::Corner:
        EXPECT_EQ(n, 9);
        break;
      case TemplateKind::Composite:
        EXPECT_GE(n, 23);
        EXPECT_LE(n, 67);
        composite_ends.insert(p.index);
        break;
      case TemplateKind::Pillow:
        EXPECT_EQ(n, 7) << "a core and one hex per face";
        break;
    }
  }
  EXPECT_EQ(static_cast<int>(composite_ends.size()), kNumCompositePatterns);
  // Every classified byte's pattern has a code.
  for (int m = 0; m < 255; ++m) EXPECT_LT(classify_marks(static_cast<std::uint8_t>(m))->code(), kNumLeafPatterns);
}

TEST(RefinementTemplates, EveryTemplateTilesTheCubeConformingly) {
  static constexpr int kFaces[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4},
                                       {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};
  for (const LeafPattern& p : all_patterns()) {
    const LeafTemplate& t = leaf_template(p);
    double volume = 0.0;
    // Each oriented face once; an interior face is used twice with opposite orientations.
    std::map<std::set<int>, std::vector<std::array<int, 4>>> uses;
    for (std::size_t h = 0; h < t.hexes.size(); ++h) {
      const auto x = hex_points(t, static_cast<int>(h));
      EXPECT_GT(hex_scaled_jacobian(x), 0.0) << "pattern " << int(p.code()) << " hex " << h;
      volume += test::hex_volume(x);
      for (const auto& f : kFaces) {
        std::array<int, 4> q{};
        for (int i = 0; i < 4; ++i) q[i] = t.hexes[h][f[i]];
        ASSERT_EQ(std::set<int>(q.begin(), q.end()).size(), 4u) << "pattern " << int(p.code());
        uses[{q.begin(), q.end()}].push_back(q);
      }
    }
    EXPECT_NEAR(volume, 1.0, 1e-13) << int(p.code());
    for (const auto& [set, list] : uses) {
      ASSERT_LE(list.size(), 2u);
      if (list.size() == 2) {
        // Opposite orientation: the second is the first reversed (up to rotation).
        std::array<int, 4> r = {list[1][0], list[1][3], list[1][2], list[1][1]};
        std::rotate(r.begin(), std::find(r.begin(), r.end(), list[0][0]), r.end());
        EXPECT_EQ(r, list[0]) << int(p.code());
      } else {
        bool on_cube = false;
        for (int a = 0; a < 3; ++a)
          for (int s : {0, kU}) {
            bool all = true;
            for (int n : set) all = all && t.nodes[n][a] == s;
            on_cube = on_cube || all;
          }
        EXPECT_TRUE(on_cube) << "pattern " << int(p.code()) << ": an unmatched face inside the cube";
      }
    }
    // Nodes: sorted by (z, y, x), distinct, all within the cube, each used by a hex.
    std::vector<int> used(t.nodes.size(), 0);
    for (const auto& h : t.hexes)
      for (int i : h) used[i] = 1;
    EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0) << int(p.code());
    for (std::size_t i = 0; i < t.nodes.size(); ++i) {
      for (int a = 0; a < 3; ++a) EXPECT_TRUE(t.nodes[i][a] >= 0 && t.nodes[i][a] <= kU);
      if (i == 0) continue;
      const auto& a = t.nodes[i - 1];
      const auto& b = t.nodes[i];
      EXPECT_TRUE(std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]));
    }
  }
}

TEST(RefinementTemplates, CubeFacesShowThePatternTheirMarksImply) {
  // For every mark byte with a template, each face shows the quads its own four marks imply.
  for (int m = 0; m < 255; ++m) {
    const LeafTemplate& t = leaf_template(*classify_marks(static_cast<std::uint8_t>(m)));
    for (int f = 0; f < 6; ++f)
      EXPECT_EQ(face_quads(t, f / 2, f % 2), implied_quads(m, f)) << "marks " << m << " face " << f;
  }
}

TEST(RefinementTemplates, NeighboursMakeTheSameQuadsOnTheirSharedFace) {
  // Leaf 1 at the minimum side of axis a, leaf 2 beyond it: whenever leaf 1's marks on its face
  // (a, 1) are leaf 2's on (a, 0), the two templates make the same quads there.
  std::vector<std::array<std::set<std::set<Point>>, 6>> quads(255);
  for (int m = 0; m < 255; ++m)
    for (int f = 0; f < 6; ++f)
      quads[m][f] = face_quads(leaf_template(*classify_marks(static_cast<std::uint8_t>(m))), f / 2, f % 2);
  int pairs = 0;
  for (int a = 0; a < 3; ++a)
    for (int m1 = 0; m1 < 255; ++m1)
      for (int m2 = 0; m2 < 255; ++m2) {
        bool same = true;
        for (int b = 0; b < 8; ++b)
          if (b >> a & 1) same = same && ((m1 >> b & 1) == (m2 >> (b ^ (1 << a)) & 1));
        if (!same) continue;
        std::set<std::set<Point>> moved;
        for (const auto& q : quads[m1][2 * a + 1]) {
          std::set<Point> s;
          for (Point p : q) {
            p[a] -= kU;
            s.insert(p);
          }
          moved.insert(s);
        }
        ASSERT_EQ(moved, quads[m2][2 * a]) << "marks " << m1 << " and " << m2 << " across axis " << a;
        ++pairs;
      }
  EXPECT_GT(pairs, 3 * 255 * 15);
}

TEST(RefinementTemplates, MinimumScaledJacobianPerKind) {
  // Measured (Verdict's corners + centre): EDGE 0.4264 (= 1/sqrt(11/2), at the corners of H2/H3
  // against the far face), FACE 4/13 = 0.3077 (the corner hexes of the two sweeps), CORNER 0.2365
  // (the mapped EDGE's hex at the far end of the second edge), COMPOSITE 0.2127 (the concave corner
  // and one placement of the concave edge), PILLOW 1/sqrt(3) (the face hexes, at every corner);
  // every template is at least 0.2.
  std::map<TemplateKind, double> worst;
  for (const LeafPattern& p : all_patterns()) {
    const LeafTemplate& t = leaf_template(p);
    double m = 1.0;
    for (std::size_t h = 0; h < t.hexes.size(); ++h)
      m = std::min(m, hex_scaled_jacobian(hex_points(t, static_cast<int>(h))));
    EXPECT_GE(m, 0.2) << "pattern " << int(p.code());
    worst[p.kind] = worst.count(p.kind) ? std::min(worst[p.kind], m) : m;
  }
  std::printf(
      "template minimum scaled Jacobian: regular %.4f, edge %.4f, face %.4f, corner %.4f, composite %.4f, pillow "
      "%.4f\n",
      worst[TemplateKind::Regular], worst[TemplateKind::Edge], worst[TemplateKind::Face], worst[TemplateKind::Corner],
      worst[TemplateKind::Composite], worst[TemplateKind::Pillow]);
  EXPECT_NEAR(worst[TemplateKind::Regular], 1.0, 1e-12);
  EXPECT_NEAR(worst[TemplateKind::Edge], 1.0 / std::sqrt(5.5), 1e-9);
  EXPECT_NEAR(worst[TemplateKind::Face], 4.0 / 13.0, 1e-9);
  EXPECT_NEAR(worst[TemplateKind::Corner], 0.2365, 1e-4);
  EXPECT_NEAR(worst[TemplateKind::Composite], 0.2127, 1e-4);
  EXPECT_NEAR(worst[TemplateKind::Pillow], 1.0 / std::sqrt(3.0), 1e-9);
}

TEST(RefinementTemplates, CompositeClassesHexesAndMinimumScaledJacobian) {
  // Per class of split-edge sets (told apart by their edge count and the degrees of their corners),
  // the hexes of its composite and the smallest minimum scaled Jacobian over its placements, as
  // measured and tabulated in docs/enrichment.md ("COMPOSITE templates").
  struct Expect {
    const char* name;
    int hexes;
    double min_sj;
  };
  const std::map<std::vector<int>, Expect> classes = {{{2, 1, 1, 1, 1}, {"two opposite edges", 23, 0.3465}},
                                                      {{3, 3, 1, 1, 1}, {"tripod", 31, 0.3254}},
                                                      {{3, 2, 2, 1, 1}, {"path of three", 31, 0.2919}},
                                                      {{4, 2, 2, 2, 1, 1}, {"path of four", 39, 0.2854}},
                                                      {{5, 3, 2, 2, 2, 1}, {"face and edge", 43, 0.2449}},
                                                      {{6, 3, 3, 2, 2, 1, 1}, {"face and two edges", 51, 0.2449}},
                                                      {{6, 2, 2, 2, 2, 2, 2}, {"hexagon", 55, 0.2742}},
                                                      {{7, 3, 3, 2, 2, 2, 2}, {"concave edge", 55, 0.2127}},
                                                      {{9, 3, 3, 3, 3, 2, 2, 2}, {"concave corner", 67, 0.2127}}};
  std::map<std::vector<int>, double> worst;
  for (const LeafPattern& p : all_patterns()) {
    if (p.kind != TemplateKind::Composite) continue;
    const auto split = split_pairs(p.index);
    std::vector<int> degree(8, 0);
    for (const auto& [a, b] : split) ++degree[a], ++degree[b];
    std::sort(degree.rbegin(), degree.rend());
    std::vector<int> key = {static_cast<int>(split.size())};
    for (int d : degree)
      if (d > 0) key.push_back(d);
    ASSERT_TRUE(classes.count(key)) << "composite " << p.index << " of no known class";
    const LeafTemplate& t = leaf_template(p);
    EXPECT_EQ(static_cast<int>(t.hexes.size()), classes.at(key).hexes) << classes.at(key).name;
    double m = 1.0;
    for (std::size_t h = 0; h < t.hexes.size(); ++h)
      m = std::min(m, hex_scaled_jacobian(hex_points(t, static_cast<int>(h))));
    worst[key] = worst.count(key) ? std::min(worst[key], m) : m;
  }
  EXPECT_EQ(worst.size(), classes.size());
  for (const auto& [key, m] : worst) {
    std::printf("composite %-18s %2d hexes, min scaled Jacobian %.4f\n", classes.at(key).name, classes.at(key).hexes,
                m);
    EXPECT_NEAR(m, classes.at(key).min_sj, 5e-5) << classes.at(key).name;
  }
}

TEST(RefinementTemplates, ExistingTemplatesKeepTheirNodes) {
  // The EDGE and FACE templates in twelfths, as before the corner and composite templates: the
  // canonical placements' node sets.
  const auto twelfths = [](const LeafTemplate& t) {
    std::set<Point> out;
    for (const TemplatePoint& p : t.nodes) {
      EXPECT_EQ(p[0] % (kU / 12) + p[1] % (kU / 12) + p[2] % (kU / 12), 0);
      out.insert({p[0] / (kU / 12), p[1] / (kU / 12), p[2] / (kU / 12)});
    }
    return out;
  };
  const std::set<Point> edge = {{0, 0, 0},  {4, 0, 0},   {8, 0, 0},   {12, 0, 0},  {4, 6, 0}, {8, 6, 0},
                                {0, 12, 0}, {12, 12, 0}, {4, 0, 6},   {8, 0, 6},   {4, 6, 6}, {8, 6, 6},
                                {0, 0, 12}, {12, 0, 12}, {0, 12, 12}, {12, 12, 12}};
  EXPECT_EQ(twelfths(leaf_template({TemplateKind::Edge, 0})), edge);
  const std::set<Point> face_nodes = twelfths(leaf_template({TemplateKind::Face, 4}));
  EXPECT_EQ(face_nodes.size(), 32u);
  for (int x : {0, 4, 8, 12})
    for (int y : {0, 4, 8, 12}) EXPECT_TRUE(face_nodes.count({x, y, 0}));
  for (const Point& p : {Point{4, 4, 3}, Point{8, 8, 3}, Point{0, 4, 6}, Point{12, 8, 6}, Point{4, 0, 6},
                         Point{8, 12, 6}, Point{4, 12, 6}})
    EXPECT_TRUE(face_nodes.count(p));
}

}  // namespace
}  // namespace hexembed
