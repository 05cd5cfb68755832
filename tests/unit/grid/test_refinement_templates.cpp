// Tests of grid/refinement_templates.cpp: the mark classification against the rules, and every
// template (all 19 placements) conforming inside, tiling the cube, positively oriented, showing the
// right pattern on each cube face; the minimum scaled Jacobian per template kind.

#include "hexembed/grid/refinement_templates.hpp"
#include "hexembed/quality/metrics.hpp"

#include "hex_checks.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <set>
#include <vector>

namespace hexembed {
namespace {

using Point = std::array<int, 3>;

Point corner_point(int b) { return {12 * (b & 1), 12 * ((b >> 1) & 1), 12 * ((b >> 2) & 1)}; }

std::vector<LeafPattern> all_patterns() {
  std::vector<LeafPattern> out;
  for (int c = 0; c < kNumLeafPatterns; ++c) out.push_back(LeafPattern::from_code(static_cast<std::uint8_t>(c)));
  return out;
}

std::array<Vec3, 8> hex_points(const LeafTemplate& t, int h) {
  std::array<Vec3, 8> x;
  for (int i = 0; i < 8; ++i) {
    const TemplatePoint& p = t.nodes[t.hexes[h][i]];
    x[i] = Vec3(p[0], p[1], p[2]) / 12.0;
  }
  return x;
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
    if (n == 1 && std::all_of(q.begin(), q.end(), [&](const Point& p) { return p[a] == 12 * s; })) out.insert(q);
  return out;
}

// Expected quads on a face spanned by corner points o (origin), o + U, o + V (U along the split edge
// for a transition), in twelfths: whole, 3x3, or the 2D 1->4 transition with its interior points at
// half height above the 1/3 and 2/3 points of the edge from o to o + U.
enum class FacePattern { Whole, Split, Transition };
std::set<std::set<Point>> expected_quads(const Point& o, const Point& U, const Point& V, FacePattern kind) {
  const auto at = [&](int u, int v) {  // u, v in twelfths along U, V
    Point p;
    for (int a = 0; a < 3; ++a) p[a] = o[a] + (U[a] * u + V[a] * v) / 12;
    return p;
  };
  std::vector<std::array<std::array<int, 2>, 4>> quads;
  if (kind == FacePattern::Whole) quads.push_back({{{0, 0}, {12, 0}, {12, 12}, {0, 12}}});
  if (kind == FacePattern::Split)
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        quads.push_back({{{4 * i, 4 * j}, {4 * i + 4, 4 * j}, {4 * i + 4, 4 * j + 4}, {4 * i, 4 * j + 4}}});
  if (kind == FacePattern::Transition) {
    // A, a1, a2, B along the edge; D, C opposite; p1, p2 at half height above a1, a2.
    const std::array<int, 2> A{0, 0}, a1{4, 0}, a2{8, 0}, B{12, 0}, C{12, 12}, D{0, 12}, p1{4, 6}, p2{8, 6};
    quads = {{{A, a1, p1, D}}, {{a1, a2, p2, p1}}, {{a2, B, C, p2}}, {{p1, p2, C, D}}};
  }
  std::set<std::set<Point>> out;
  for (const auto& q : quads) {
    std::set<Point> s;
    for (const auto& uv : q) s.insert(at(uv[0], uv[1]));
    out.insert(s);
  }
  return out;
}

Point minus(const Point& p, const Point& q) { return {p[0] - q[0], p[1] - q[1], p[2] - q[2]}; }

TEST(RefinementTemplates, ClassificationFollowsTheRules) {
  int valid = 0;
  for (int m = 0; m < 256; ++m) {
    // Split edges: pairs of marked corners one unit apart.
    std::vector<std::pair<int, int>> split;
    for (int b = 0; b < 8; ++b)
      for (int a = 0; a < 3; ++a)
        if (!(b >> a & 1) && (m >> b & 1) && (m >> (b | 1 << a) & 1)) split.emplace_back(b, b | 1 << a);
    const auto got = classify_marks(static_cast<std::uint8_t>(m));
    if (split.empty()) {
      ASSERT_TRUE(got) << m;
      EXPECT_EQ(got->kind, TemplateKind::Regular) << m;
    } else if (split.size() == 1) {
      ASSERT_TRUE(got) << m;
      ASSERT_EQ(got->kind, TemplateKind::Edge) << m;
      const auto c = local_edge_corners(got->index);
      EXPECT_EQ(std::make_pair(c[0], c[1]), split[0]) << m;
    } else {
      // Valid only as the 4 corners of one face: 4 marks sharing one coordinate.
      bool face = false;
      if (__builtin_popcount(static_cast<unsigned>(m)) == 4)
        for (int a = 0; a < 3; ++a)
          for (int s = 0; s < 2; ++s) {
            bool all = true;
            for (int b = 0; b < 8; ++b)
              if ((m >> b & 1) && (b >> a & 1) != s) all = false;
            face = face || all;
          }
      EXPECT_EQ(static_cast<bool>(got), face) << m;
      if (got) {
        EXPECT_EQ(got->kind, TemplateKind::Face) << m;
        for (int c : local_face_corners(got->index)) EXPECT_TRUE(m >> c & 1) << m;
      }
    }
    valid += got ? 1 : 0;
  }
  // No split edge: the 35 independent sets of the cube graph (1 + 8 + 16 + 8 + 2). One split edge: 12
  // edges times the 3 independent subsets of the two corners adjacent to neither end. Face: 6.
  EXPECT_EQ(valid, 35 + 12 * 3 + 6);
}

TEST(RefinementTemplates, CodesRoundTrip) {
  for (const LeafPattern& p : all_patterns()) EXPECT_EQ(LeafPattern::from_code(p.code()), p);
  EXPECT_EQ(template_hex_count(TemplateKind::Regular), 1);
  EXPECT_EQ(template_hex_count(TemplateKind::Edge), 5);
  EXPECT_EQ(template_hex_count(TemplateKind::Face), 13);
}

TEST(RefinementTemplates, EveryTemplateTilesTheCubeConformingly) {
  static constexpr int kFaces[6][4] = {{0, 4, 7, 3}, {1, 2, 6, 5}, {0, 1, 5, 4},
                                       {3, 7, 6, 2}, {0, 3, 2, 1}, {4, 5, 6, 7}};
  for (const LeafPattern& p : all_patterns()) {
    const LeafTemplate& t = leaf_template(p);
    ASSERT_EQ(static_cast<int>(t.hexes.size()), template_hex_count(p.kind));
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
        uses[{q.begin(), q.end()}].push_back(q);
      }
    }
    EXPECT_NEAR(volume, 1.0, 1e-14) << int(p.code());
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
          for (int s : {0, 12}) {
            bool all = true;
            for (int n : set) all = all && t.nodes[n][a] == s;
            on_cube = on_cube || all;
          }
        EXPECT_TRUE(on_cube) << "pattern " << int(p.code()) << ": an unmatched face inside the cube";
      }
    }
    // Nodes: sorted by (z, y, x), distinct, all within the cube.
    for (std::size_t i = 1; i < t.nodes.size(); ++i) {
      const auto& a = t.nodes[i - 1];
      const auto& b = t.nodes[i];
      EXPECT_TRUE(std::tie(a[2], a[1], a[0]) < std::tie(b[2], b[1], b[0]));
    }
  }
}

TEST(RefinementTemplates, CubeFacesShowTheExpectedPatterns) {
  for (const LeafPattern& p : all_patterns()) {
    const LeafTemplate& t = leaf_template(p);
    for (int f = 0; f < 6; ++f) {
      const int a = f / 2, s = f % 2;
      const auto fc = local_face_corners(f);
      std::set<int> face_corners(fc.begin(), fc.end());
      FacePattern kind = FacePattern::Whole;
      Point o = corner_point(fc[0]), U = minus(corner_point(fc[1]), o), V = minus(corner_point(fc[3]), o);
      if (p.kind == TemplateKind::Face && p.index == f) kind = FacePattern::Split;
      // A face holding the split edge, or (Face template) a side face meeting the split face.
      std::array<int, 2> edge{-1, -1};
      if (p.kind == TemplateKind::Edge) {
        const auto c = local_edge_corners(p.index);
        if (face_corners.count(c[0]) && face_corners.count(c[1])) edge = c;
      }
      if (p.kind == TemplateKind::Face && p.index / 2 != a) {
        const auto sc = local_face_corners(p.index);
        std::vector<int> common;
        for (int c : sc)
          if (face_corners.count(c)) common.push_back(c);
        ASSERT_EQ(common.size(), 2u);
        edge = {common[0], common[1]};
      }
      if (edge[0] >= 0) {
        kind = FacePattern::Transition;
        // U along the split edge, V from its first end to the opposite side of the face.
        o = corner_point(edge[0]);
        U = minus(corner_point(edge[1]), o);
        for (int c : fc)
          if (c != edge[0] && c != edge[1] && __builtin_popcount(static_cast<unsigned>(c ^ edge[0])) == 1)
            V = minus(corner_point(c), o);
      }
      EXPECT_EQ(face_quads(t, a, s), expected_quads(o, U, V, kind)) << "pattern " << int(p.code()) << " face " << f;
    }
  }
}

TEST(RefinementTemplates, MinimumScaledJacobianPerKind) {
  // Measured (Verdict's corners + centre): EDGE 0.4264 (= 1/sqrt(11/2), at the corners of H2/H3
  // against the far face), FACE 4/13 = 0.3077 (the corner hexes of the two sweeps).
  std::map<TemplateKind, double> worst;
  for (const LeafPattern& p : all_patterns()) {
    const LeafTemplate& t = leaf_template(p);
    double m = 1.0;
    for (std::size_t h = 0; h < t.hexes.size(); ++h)
      m = std::min(m, hex_scaled_jacobian(hex_points(t, static_cast<int>(h))));
    worst[p.kind] = worst.count(p.kind) ? std::min(worst[p.kind], m) : m;
  }
  std::printf("template minimum scaled Jacobian: regular %.4f, edge %.4f, face %.4f\n", worst[TemplateKind::Regular],
              worst[TemplateKind::Edge], worst[TemplateKind::Face]);
  EXPECT_NEAR(worst[TemplateKind::Regular], 1.0, 1e-12);
  EXPECT_NEAR(worst[TemplateKind::Edge], 1.0 / std::sqrt(5.5), 1e-9);
  EXPECT_NEAR(worst[TemplateKind::Face], 4.0 / 13.0, 1e-9);
}

}  // namespace
}  // namespace hexembed
