// Tests of grid/refinement_tree.cpp: refinement reaches the requested sizes, the tree is strongly
// balanced and every leaf valid (checked by brute force over all leaf pairs), marks are what the rule
// says, input errors, the cell limit, cancellation and determinism for any thread count.

#include "hexembed/core/errors.hpp"
#include "hexembed/grid/refinement_tree.hpp"

#include "expect_error.hpp"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

namespace hexembed {
namespace {

// A leaf's box on the lattice of the deepest level.
struct Box {
  Int3 lo, hi;
  int level;
};

std::vector<Box> leaf_boxes(const RefinementTree& t) {
  std::vector<Box> out;
  const int deepest = t.deepest_level();
  for (std::int32_t c : t.leaves_in_order()) {
    const std::int64_t s = RefinementTree::pow3(deepest - t.level(c));
    Box b{{}, {}, t.level(c)};
    for (int a = 0; a < 3; ++a) {
      b.lo[a] = t.coord(c)[a] * s;
      b.hi[a] = b.lo[a] + s;
    }
    out.push_back(b);
  }
  return out;
}

bool touch(const Box& a, const Box& b) {
  for (int k = 0; k < 3; ++k)
    if (a.lo[k] > b.hi[k] || b.lo[k] > a.hi[k]) return false;
  return true;
}

// Strong balance and the marks, by brute force over all pairs of leaves and all refined cells.
void check_tree(const RefinementTree& t) {
  std::vector<Box> boxes = leaf_boxes(t);
  ASSERT_EQ(static_cast<std::int64_t>(boxes.size()), t.num_leaves());
  // All touching pairs (sweep along x).
  std::sort(boxes.begin(), boxes.end(), [](const Box& a, const Box& b) { return a.lo[0] < b.lo[0]; });
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size() && boxes[j].lo[0] <= boxes[i].hi[0]; ++j)
      if (touch(boxes[i], boxes[j])) ASSERT_LE(std::abs(boxes[i].level - boxes[j].level), 1) << i << " " << j;
  // Marks: corners of a leaf that are corners of a refined cell of the same level.
  std::vector<std::int32_t> refined;
  for (std::int32_t c = 0; c < t.num_tree_cells(); ++c)
    if (!t.is_leaf(c)) refined.push_back(c);
  std::int64_t hexes = 0;
  for (std::int32_t c : t.leaves_in_order()) {
    std::uint8_t marks = 0;
    for (std::int32_t r : refined) {
      if (t.level(r) != t.level(c)) continue;
      for (int b = 0; b < 8; ++b) {
        const Int3 p{t.coord(c)[0] + (b & 1), t.coord(c)[1] + (b >> 1 & 1), t.coord(c)[2] + (b >> 2 & 1)};
        bool corner = true;
        for (int a = 0; a < 3; ++a) corner = corner && (p[a] == t.coord(r)[a] || p[a] == t.coord(r)[a] + 1);
        if (corner) marks = static_cast<std::uint8_t>(marks | 1u << b);
      }
    }
    ASSERT_EQ(t.marks(c), marks) << "leaf " << c;
    ASSERT_TRUE(classify_marks(marks)) << "invalid leaf " << c;
    hexes += template_hex_count(t.pattern(c));
  }
  EXPECT_EQ(t.num_hexes(), hexes);
}

// Every leaf whose closed box meets the request's closed box has an edge <= size (or the deepest
// allowed level).
void check_covered(const RefinementTree& t, const RefineRequest& r, int max_level) {
  const Grid& g = t.base();
  for (std::int32_t c : t.leaves_in_order()) {
    const double e = t.edge(t.level(c));
    bool meets = true;
    for (int a = 0; a < 3; ++a) {
      const double lo = g.origin()[a] + e * static_cast<double>(t.coord(c)[a]);
      meets = meets && lo <= r.hi[a] && lo + e >= r.lo[a];
    }
    if (meets) EXPECT_TRUE(e <= r.size * (1 + 1e-9) || t.level(c) == max_level) << "leaf " << c << " edge " << e;
  }
}

const Grid kBase(Vec3(-1.0, 0.0, 0.5), 1.0, {4, 3, 3});

TEST(RefinementTree, NoRequestIsTheBaseGrid) {
  const RefinementTree t = RefinementTree::build(kBase, {}, {});
  EXPECT_EQ(t.num_tree_cells(), 36);
  EXPECT_EQ(t.num_leaves(), 36);
  EXPECT_EQ(t.num_hexes(), 36);
  EXPECT_EQ(t.deepest_level(), 0);
  const auto leaves = t.leaves_in_order();
  for (std::int32_t i = 0; i < 36; ++i) EXPECT_EQ(leaves[i], i);
  // A request whose size is not below the base cell changes nothing.
  const RefineRequest big{Vec3(0, 0, 1), Vec3(1, 1, 2), 1.0};
  EXPECT_EQ(RefinementTree::build(kBase, {&big, 1}, {}).num_leaves(), 36);
}

TEST(RefinementTree, OneRequestIsRefinedBalancedAndValid) {
  const RefineRequest r{Vec3(0.4, 1.2, 1.6), Vec3(0.7, 1.5, 1.9), 1.0 / 9.0};
  AdaptiveGridOptions o;
  o.grading_cells = 1.0;
  const RefinementTree t = RefinementTree::build(kBase, {&r, 1}, o);
  EXPECT_EQ(t.deepest_level(), 2);
  EXPECT_EQ(t.shallowest_level(), 0);
  check_tree(t);
  check_covered(t, r, o.max_level);
  // Both transition templates occur.
  int edge = 0, face = 0;
  for (std::int32_t c : t.leaves_in_order()) {
    edge += t.pattern(c).kind == TemplateKind::Edge;
    face += t.pattern(c).kind == TemplateKind::Face;
  }
  EXPECT_GT(edge, 0);
  EXPECT_GT(face, 0);
}

TEST(RefinementTree, ConcaveUnionsAndBoundaryRequestsStayValid) {
  // An L of two boxes (a concave corner: leaves there see 3 marks on a face before convexification),
  // a three-level request, and one on the domain's corner.
  const std::vector<RefineRequest> rs = {{Vec3(-0.9, 0.1, 0.6), Vec3(0.9, 0.3, 0.8), 1.0 / 3.0},
                                         {Vec3(-0.9, 0.1, 0.6), Vec3(-0.7, 1.9, 0.8), 1.0 / 3.0},
                                         {Vec3(1.5, 1.5, 2.0), Vec3(1.55, 1.55, 2.05), 1.0 / 27.0},
                                         {Vec3(2.9, 2.9, 3.4), Vec3(3.5, 3.5, 4.0), 1.0 / 9.0}};
  AdaptiveGridOptions o;
  o.grading_cells = 0.5;
  const RefinementTree t = RefinementTree::build(kBase, rs, o);
  EXPECT_EQ(t.deepest_level(), 3);
  check_tree(t);
  for (const RefineRequest& r : rs) check_covered(t, r, o.max_level);
  // max_level caps the depth.
  o.max_level = 2;
  const RefinementTree capped = RefinementTree::build(kBase, rs, o);
  EXPECT_EQ(capped.deepest_level(), 2);
  check_tree(capped);
  for (const RefineRequest& r : rs) check_covered(capped, r, o.max_level);
}

TEST(RefinementTree, ConvexificationStaysNearACurvedShell) {
  // Small boxes on a sphere of radius 1.5 in a 12^3 grid, to level 1: nothing spreads beyond the
  // requests' bounding box dilated by the grading and the balance layers (less than grading + 2 base
  // cells). With only convex templates, refining all invalid leaves at once, lightest included,
  // refined every root here (46656 leaves); refining those with 5 or more marks first, 15040; with a
  // template for every pattern but all eight marks, 14806 (the grading alone refines most roots
  // within 3.5 cells of the centre here).
  const Grid base(Vec3::Zero(), 1.0, {12, 12, 12});
  const Vec3 centre = Vec3::Constant(6.1);
  std::vector<RefineRequest> rs;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), phi = 2.39996323 * i;
    const Vec3 p = centre + 1.5 * Vec3(r * std::cos(phi), r * std::sin(phi), z);
    rs.push_back({p - Vec3::Constant(0.1), p + Vec3::Constant(0.1), 1.0 / 3.0});
  }
  const RefinementTree t = RefinementTree::build(base, rs, {});
  std::printf("shell to level 1: %lld leaves\n", static_cast<long long>(t.num_leaves()));
  check_tree(t);
  for (const RefineRequest& r : rs) check_covered(t, r, 6);
  const double reach = 1.6 + AdaptiveGridOptions{}.grading_cells + 2.0;
  for (std::int32_t c = 0; c < t.num_tree_cells(); ++c) {
    if (t.is_leaf(c) || t.level(c) != 0) continue;
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(static_cast<double>(t.coord(c)[a]), centre[a] - reach) << "refined root " << c;
      EXPECT_LE(static_cast<double>(t.coord(c)[a] + 1), centre[a] + reach) << "refined root " << c;
    }
  }
}

// The cells of level - 1 that the request rule itself refines: their closed box meets a request's
// box dilated by the grading times their edge (the rule of refinement_tree.hpp, computed here by
// brute force over each request's range of cells).
std::set<std::array<std::int64_t, 3>> requested_parents(const RefinementTree& t, std::span<const RefineRequest> rs,
                                                        int level, double grading) {
  std::set<std::array<std::int64_t, 3>> out;
  const Grid& g = t.base();
  const double scale = std::pow(3.0, level - 1) / g.spacing();
  for (const RefineRequest& r : rs) {
    std::array<std::int64_t, 3> lo{}, hi{};
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::max<std::int64_t>(
          0, static_cast<std::int64_t>(std::floor((r.lo[a] - g.origin()[a]) * scale - grading)) - 1);
      hi[a] = std::min<std::int64_t>(t.extent(level - 1, a) - 1,
                                     static_cast<std::int64_t>(std::ceil((r.hi[a] - g.origin()[a]) * scale + grading)));
    }
    for (std::int64_t k = lo[2]; k <= hi[2]; ++k)
      for (std::int64_t j = lo[1]; j <= hi[1]; ++j)
        for (std::int64_t i = lo[0]; i <= hi[0]; ++i) {
          const std::array<std::int64_t, 3> c{i, j, k};
          bool meets = true;
          for (int a = 0; a < 3; ++a) {
            const auto ca = static_cast<double>(c[a]);
            meets = meets && ca <= (r.hi[a] - g.origin()[a]) * scale + grading &&
                    ca + 1.0 >= (r.lo[a] - g.origin()[a]) * scale - grading;
          }
          if (meets) out.insert(c);
        }
  }
  return out;
}

// The refined cells of `level`, as coordinates.
std::set<std::array<std::int64_t, 3>> refined_cells(const RefinementTree& t, int level) {
  std::set<std::array<std::int64_t, 3>> out;
  for (std::int32_t c = 0; c < t.num_tree_cells(); ++c)
    if (!t.is_leaf(c) && t.level(c) == level) out.insert({t.coord(c)[0], t.coord(c)[1], t.coord(c)[2]});
  return out;
}

TEST(RefinementTree, AShellRefinesOnlyWhatItsRequestsAsk) {
  // Small boxes over a sphere of radius 1.5 (half-width 2/9, every 2/9) in a 12^3 grid, to level 2.
  // With a template for every pattern but all eight corners marked, convexification refines only
  // leaves whose eight corners are all corners of refined cells: pockets that a smooth shell hardly
  // makes. So the refined level-1 cells are those the requests ask for (they all are: coverage)
  // plus at most 2 %. Before the corner and composite templates the shell's box was filled: at
  // level 3 (bench_adaptive_grid, BM_Shell) 1,061,210 leaves at level 3 where the requests ask for
  // 580,878; now 581,310.
  const Grid base(Vec3::Zero(), 1.0, {12, 12, 12});
  const Vec3 centre = Vec3::Constant(6.1);
  const double size = 1.0 / 9.0, w = 2.0 * size;
  std::vector<RefineRequest> rs;
  const int n = static_cast<int>(std::ceil(4.0 * M_PI * 1.5 * 1.5 / (w * w)));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), phi = 2.39996323 * i;
    const Vec3 p = centre + 1.5 * Vec3(r * std::cos(phi), r * std::sin(phi), z);
    rs.push_back({p - Vec3::Constant(w), p + Vec3::Constant(w), size});
  }
  const RefinementTree t = RefinementTree::build(base, rs, {});
  check_tree(t);
  const auto asked = requested_parents(t, rs, 2, AdaptiveGridOptions{}.grading_cells);
  const auto refined = refined_cells(t, 1);
  for (const auto& c : asked) EXPECT_TRUE(refined.count(c)) << "requested cell not refined";
  std::printf("shell to level 2: %zu level-1 cells refined, %zu asked for by the requests\n", refined.size(),
              asked.size());
  EXPECT_LE(static_cast<double>(refined.size()), 1.02 * static_cast<double>(asked.size()));
  EXPECT_EQ(t.deepest_level(), 2);
}

TEST(RefinementTree, ADiagonalBandDoesNotFillItsBoundingBox) {
  // Boxes of half-width 0.1 every 0.1 along the segment (2, 2, 2) -> (10, 8, 6), level 2: a slanted
  // curve. Its level-2 leaves are those the requests ask for (27 per requested level-1 cell), far
  // fewer than the level-2 cells of its bounding box (before the concave templates, 349,920 leaves
  // for a box of 155,662 cells; now 49,248).
  const Grid base(Vec3::Zero(), 1.0, {12, 12, 12});
  std::vector<RefineRequest> rs;
  const Vec3 a(2, 2, 2), b(10, 8, 6);
  const int n = static_cast<int>((b - a).norm() / 0.1);
  for (int i = 0; i <= n; ++i) {
    const Vec3 p = a + (b - a) * (static_cast<double>(i) / n);
    rs.push_back({p - Vec3::Constant(0.1), p + Vec3::Constant(0.1), 1.0 / 9.0});
  }
  const RefinementTree t = RefinementTree::build(base, rs, {});
  check_tree(t);
  const auto asked = requested_parents(t, rs, 2, AdaptiveGridOptions{}.grading_cells);
  const auto refined = refined_cells(t, 1);
  for (const auto& c : asked) EXPECT_TRUE(refined.count(c)) << "requested cell not refined";
  EXPECT_LE(static_cast<double>(refined.size()), 1.02 * static_cast<double>(asked.size()));
  std::int64_t leaves2 = 0;
  for (std::int32_t c : t.leaves_in_order()) leaves2 += t.level(c) == 2;
  const double box = (8.2 * 9) * (6.2 * 9) * (4.2 * 9);
  std::printf("diagonal band: %lld level-2 leaves, %zu level-1 cells asked for, bounding box %.0f level-2 cells\n",
              static_cast<long long>(leaves2), asked.size(), box);
  EXPECT_LT(static_cast<double>(leaves2), 0.5 * box);
}

TEST(RefinementTree, FindReturnsTheDeepestCellContaining) {
  const RefineRequest r{Vec3(0.0, 1.0, 1.5), Vec3(0.2, 1.2, 1.7), 1.0 / 9.0};
  const RefinementTree t = RefinementTree::build(kBase, {&r, 1}, {});
  for (std::int32_t c = 0; c < t.num_tree_cells(); ++c) {
    const int l = t.level(c);
    EXPECT_EQ(t.find(l, t.coord(c)), c);
    if (!t.is_leaf(c) || l == 0) continue;
    // A finer cell inside a leaf finds the leaf.
    const Int3 inner{3 * t.coord(c)[0] + 2, 3 * t.coord(c)[1], 3 * t.coord(c)[2] + 1};
    EXPECT_EQ(t.find(l + 1, inner), c);
  }
}

TEST(RefinementTree, DeterministicForAnyThreadCount) {
  const std::vector<RefineRequest> rs = {{Vec3(-0.5, 0.5, 1.0), Vec3(1.5, 1.0, 1.2), 1.0 / 9.0},
                                         {Vec3(2.0, 2.0, 2.0), Vec3(2.1, 2.9, 3.4), 1.0 / 27.0}};
  const auto build = [&](int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    return RefinementTree::build(kBase, rs, {});
  };
  const RefinementTree a = build(1), b = build(2), c = build(2);
  for (const RefinementTree* x : {&b, &c}) {
    ASSERT_EQ(a.num_tree_cells(), x->num_tree_cells());
    for (std::int32_t i = 0; i < a.num_tree_cells(); ++i) {
      ASSERT_EQ(a.first_child(i), x->first_child(i));
      ASSERT_EQ(a.level(i), x->level(i));
      ASSERT_EQ(a.coord(i), x->coord(i));
      ASSERT_EQ(a.marks(i), x->marks(i));
    }
  }
}

TEST(RefinementTree, BadInputIsRejected) {
  const RefineRequest ok{Vec3(0, 0, 1), Vec3(1, 1, 2), 0.2};
  const auto with = [](auto f) {
    AdaptiveGridOptions o;
    f(o);
    return o;
  };
  using test::expect_error;
  expect_error<InvalidInput>(
      [&] {
        RefinementTree::build(kBase, {&ok, 1}, with([](auto& o) { o.max_level = -1; }));
      },
      {"max_level -1"});
  expect_error<InvalidInput>(
      [&] {
        RefinementTree::build(kBase, {&ok, 1}, with([](auto& o) { o.max_level = 13; }));
      },
      {"max_level 13"});
  expect_error<InvalidInput>(
      [&] {
        RefinementTree::build(kBase, {&ok, 1}, with([](auto& o) { o.grading_cells = -1.0; }));
      },
      {"grading_cells"});
  expect_error<InvalidInput>(
      [&] {
        RefinementTree::build(kBase, {&ok, 1}, with([](auto& o) { o.max_cells = 0; }));
      },
      {"max_cells 0"});
  const std::vector<RefineRequest> bad = {ok, {Vec3(0, 0, 1), Vec3(1, -1, 2), 0.2}};
  expect_error<InvalidInput>([&] { RefinementTree::build(kBase, bad, {}); }, {"request 1", "hi < lo"});
  const RefineRequest zero{Vec3(0, 0, 1), Vec3(1, 1, 2), 0.0};
  expect_error<InvalidInput>([&] { RefinementTree::build(kBase, {&zero, 1}, {}); }, {"request 0", "size 0"});
  const RefineRequest nan{Vec3(0, std::nan(""), 1), Vec3(1, 1, 2), 0.2};
  expect_error<InvalidInput>([&] { RefinementTree::build(kBase, {&nan, 1}, {}); }, {"request 0", "non-finite"});
}

TEST(RefinementTree, CellLimitAndCancellation) {
  const RefineRequest everywhere{Vec3(-1, 0, 0.5), Vec3(3, 3, 3.5), 1e-3};
  AdaptiveGridOptions o;
  o.max_cells = 100'000;
  test::expect_error<ResourceError>([&] { RefinementTree::build(kBase, {&everywhere, 1}, o); }, {"max_cells = 100000"});
  o.max_cells = 10;
  test::expect_error<ResourceError>([&] { RefinementTree::build(kBase, {}, o); }, {"base grid alone has 36 cells"});
  AdaptiveGridOptions c;
  c.progress = [](std::string_view, double) { return false; };
  EXPECT_THROW(RefinementTree::build(kBase, {}, c), Cancelled);
}

}  // namespace
}  // namespace hexembed
