// Tests of grid/adaptive_grid.cpp: without refinement the complex is the base grid; with refinement
// (one request, an L of two, three levels, requests on the domain boundary, concave request sets:
// a concave edge and corner, a diagonal band, a curved wall; random boxes) it is a conforming,
// positively oriented hex complex of the box: face pairing, consistent adjacency in every direction,
// the Euler characteristic, the volume, strong balance, coverage of the requests, the scaled
// Jacobian per template kind; determinism; point queries against brute force; the hex count.

#include "hexembed/core/errors.hpp"
#include "hexembed/grid/adaptive_grid.hpp"
#include "hexembed/quality/metrics.hpp"

#include "expect_error.hpp"
#include "hex_checks.hpp"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>

namespace hexembed {
namespace {

using Kind = AdaptiveGrid::CellKind;

const Grid kBase(Vec3(0.25, -1.0, 2.0), 0.5, {5, 4, 3});

std::array<Vec3, 8> corners(const AdaptiveGrid& g, GridIndex c) {
  std::array<Vec3, 8> x;
  const auto n = g.cell_nodes(c);
  for (int i = 0; i < 8; ++i) x[i] = g.node_position(n[i]);
  return x;
}

Vec3 domain_lo(const Grid& b) { return b.origin(); }
Vec3 domain_hi(const Grid& b) {
  return b.origin() + b.spacing() * Vec3(static_cast<double>(b.cells()[0]), static_cast<double>(b.cells()[1]),
                                         static_cast<double>(b.cells()[2]));
}

bool on_domain_boundary(const Grid& b, const std::vector<Vec3>& pts) {
  const Vec3 lo = domain_lo(b), hi = domain_hi(b);
  for (int a = 0; a < 3; ++a)
    for (double s : {lo[a], hi[a]})
      if (std::all_of(pts.begin(), pts.end(), [&](const Vec3& p) { return std::abs(p[a] - s) < 1e-12; })) return true;
  return false;
}

// Faces: pairing, boundary on the box, consistent with cell_faces (orientation) and face_edges.
void check_faces(const AdaptiveGrid& g) {
  std::vector<int> seen(static_cast<std::size_t>(g.num_faces()), 0);
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    const auto nodes = g.cell_nodes(c);
    const auto faces = g.cell_faces(c);
    for (int lf = 0; lf < 6; ++lf) {
      const GridIndex f = faces[lf];
      ASSERT_GE(f, 0);
      ++seen[f];
      std::array<GridIndex, 4> out{};
      for (int i = 0; i < 4; ++i) out[i] = nodes[kHexLocalFaces[lf][i]];
      const auto fn = g.face_nodes(f);
      ASSERT_EQ(std::set<GridIndex>(out.begin(), out.end()), std::set<GridIndex>(fn.begin(), fn.end()));
      // Same cyclic direction as the outward order: c lies on the negative side (slot 0).
      std::rotate(out.begin(), std::find(out.begin(), out.end(), fn[0]), out.end());
      const int side = out[1] == fn[1] ? 0 : 1;
      ASSERT_EQ(g.face_cells(f)[side], c) << "face " << f;
    }
  }
  for (GridIndex f = 0; f < g.num_faces(); ++f) {
    const auto fc = g.face_cells(f);
    const auto fn = g.face_nodes(f);
    ASSERT_EQ(seen[f], (fc[0] != kNoGrid) + (fc[1] != kNoGrid));
    EXPECT_EQ(fn[0], *std::min_element(fn.begin(), fn.end()));
    std::vector<Vec3> pts;
    for (GridIndex n : fn) pts.push_back(g.node_position(n));
    // Every interior face has two cells; a face with one lies on the box.
    if (fc[0] == kNoGrid || fc[1] == kNoGrid)
      EXPECT_TRUE(on_domain_boundary(g.base(), pts)) << "unpaired face " << f << " inside the domain";
    else
      EXPECT_FALSE(on_domain_boundary(g.base(), pts));
    const auto fe = g.face_edges(f);
    for (int i = 0; i < 4; ++i) {
      const auto en = g.edge_nodes(fe[i]);
      EXPECT_EQ(std::set<GridIndex>(en.begin(), en.end()), (std::set<GridIndex>{fn[i], fn[(i + 1) % 4]}));
    }
  }
}

// Edges: cell_edges, and the cyclic faces and cells around each edge (topology and geometry).
void check_edges(const AdaptiveGrid& g) {
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    const auto nodes = g.cell_nodes(c);
    const auto edges = g.cell_edges(c);
    for (int le = 0; le < 12; ++le) {
      const auto en = g.edge_nodes(edges[le]);
      EXPECT_LT(en[0], en[1]);
      EXPECT_EQ(std::set<GridIndex>(en.begin(), en.end()),
                (std::set<GridIndex>{nodes[kHexLocalEdges[le][0]], nodes[kHexLocalEdges[le][1]]}));
    }
  }
  const auto perp = [&](const Vec3& p, const Vec3& a, const Vec3& d) {
    const Vec3 v = p - a;
    return Vec3(v - d * d.dot(v) / d.squaredNorm());
  };
  const auto centroid = [&](auto nodes) {
    Vec3 s = Vec3::Zero();
    for (GridIndex n : nodes) s += g.node_position(n);
    return Vec3(s / static_cast<double>(nodes.size()));
  };
  for (GridIndex e = 0; e < g.num_edges(); ++e) {
    const auto faces = g.edge_faces(e);
    const auto cells = g.edge_cells(e);
    ASSERT_EQ(faces.size(), cells.size());
    ASSERT_GE(faces.size(), 2u);
    const auto en = g.edge_nodes(e);
    const Vec3 a = g.node_position(en[0]), d = g.node_position(en[1]) - a;
    const std::size_t m = faces.size();
    int gaps = 0;
    for (std::size_t k = 0; k < m; ++k) {
      const auto fe = g.face_edges(faces[k]);
      EXPECT_NE(std::find(fe.begin(), fe.end(), e), fe.end());
      if (cells[k] == kNoGrid) {
        ++gaps;
        EXPECT_EQ(k + 1, m) << "the gap is last";
        continue;
      }
      // The cell between faces k and k+1 has both, and lies counter-clockwise after face k.
      const GridIndex next = faces[(k + 1) % m];
      for (GridIndex f : {static_cast<GridIndex>(faces[k]), next}) {
        const auto fc = g.face_cells(f);
        EXPECT_TRUE(fc[0] == cells[k] || fc[1] == cells[k]);
      }
      const Vec3 u0 = perp(centroid(g.face_nodes(faces[k])), a, d), uc = perp(centroid(g.cell_nodes(cells[k])), a, d),
                 u1 = perp(centroid(g.face_nodes(next)), a, d);
      EXPECT_GT(u0.cross(uc).dot(d), 0.0) << "edge " << e;
      EXPECT_GT(uc.cross(u1).dot(d), 0.0) << "edge " << e;
    }
    // A gap exactly at the edges on the domain boundary.
    EXPECT_EQ(gaps, on_domain_boundary(g.base(), {a, a + d}) ? 1 : 0) << "edge " << e;
  }
}

// Node lists: ascending, and exactly the incident entities.
void check_node_lists(const AdaptiveGrid& g) {
  std::vector<std::set<GridIndex>> edges(g.num_nodes()), faces(g.num_nodes()), cells(g.num_nodes());
  for (GridIndex e = 0; e < g.num_edges(); ++e)
    for (GridIndex n : g.edge_nodes(e)) edges[n].insert(e);
  for (GridIndex f = 0; f < g.num_faces(); ++f)
    for (GridIndex n : g.face_nodes(f)) faces[n].insert(f);
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    const auto nodes = g.cell_nodes(c);
    ASSERT_EQ(std::set<GridIndex>(nodes.begin(), nodes.end()).size(), 8u);
    for (GridIndex n : nodes) cells[n].insert(c);
  }
  for (GridIndex n = 0; n < g.num_nodes(); ++n) {
    for (const auto& [list, want] : {std::pair(g.node_edges(n), &edges[n]), std::pair(g.node_faces(n), &faces[n]),
                                     std::pair(g.node_cells(n), &cells[n])}) {
      EXPECT_TRUE(std::is_sorted(list.begin(), list.end()));
      EXPECT_EQ(std::set<GridIndex>(list.begin(), list.end()), *want) << "node " << n;
    }
  }
}

// Geometry: volume, orientation and the minimum scaled Jacobian per template kind; strong balance.
std::map<Kind, double> check_geometry(const AdaptiveGrid& g) {
  double volume = 0.0;
  std::map<Kind, double> worst;
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    const auto x = corners(g, c);
    volume += test::hex_volume(x);
    const double sj = hex_scaled_jacobian(x);
    const Kind k = g.cell_kind(c);
    worst[k] = worst.count(k) ? std::min(worst[k], sj) : sj;
    EXPECT_DOUBLE_EQ(g.cell_size(c), g.base().spacing() / std::pow(3.0, g.cell_level(c)));
  }
  const Vec3 size = domain_hi(g.base()) - domain_lo(g.base());
  EXPECT_NEAR(volume / (size[0] * size[1] * size[2]), 1.0, 1e-12);
  // The bounds: 1 for regular cells, the templates' own minima (test_refinement_templates) for the
  // transition cells: refinement only translates and scales them.
  if (worst.count(Kind::Regular)) EXPECT_GT(worst[Kind::Regular], 1.0 - 1e-9);
  if (worst.count(Kind::EdgeTemplate)) EXPECT_GT(worst[Kind::EdgeTemplate], 0.4264 - 1e-4);
  if (worst.count(Kind::FaceTemplate)) EXPECT_GT(worst[Kind::FaceTemplate], 0.3076);
  if (worst.count(Kind::CornerTemplate)) EXPECT_GT(worst[Kind::CornerTemplate], 0.2364);
  if (worst.count(Kind::CompositeTemplate)) EXPECT_GT(worst[Kind::CompositeTemplate], 0.2126);
  for (GridIndex n = 0; n < g.num_nodes(); ++n) {
    int lo = 99, hi = -1;
    for (GridIndex c : g.node_cells(n)) {
      lo = std::min(lo, g.cell_level(c));
      hi = std::max(hi, g.cell_level(c));
    }
    EXPECT_LE(hi - lo, 1) << "strong balance at node " << n;
  }
  return worst;
}

void check_complex(const AdaptiveGrid& g, const char* name) {
  SCOPED_TRACE(name);
  EXPECT_EQ(g.num_nodes() - g.num_edges() + g.num_faces() - g.num_cells(), 1) << "Euler characteristic of a ball";
  check_faces(g);
  check_edges(g);
  check_node_lists(g);
  const auto worst = check_geometry(g);
  std::map<Kind, int> count;
  for (GridIndex c = 0; c < g.num_cells(); ++c) ++count[g.cell_kind(c)];
  const auto w = [&](Kind k) { return worst.count(k) ? worst.at(k) : 1.0; };
  std::printf(
      "%s: %lld cells (%d regular, %d edge, %d face, %d corner, %d composite), levels %d..%d; min scaled "
      "Jacobian regular %.4f, edge %.4f, face %.4f, corner %.4f, composite %.4f\n",
      name, static_cast<long long>(g.num_cells()), count[Kind::Regular], count[Kind::EdgeTemplate],
      count[Kind::FaceTemplate], count[Kind::CornerTemplate], count[Kind::CompositeTemplate],
      static_cast<int>(std::log(g.base().spacing() / g.max_cell_size()) / std::log(3.0) + 0.5), g.deepest_level(),
      w(Kind::Regular), w(Kind::EdgeTemplate), w(Kind::FaceTemplate), w(Kind::CornerTemplate),
      w(Kind::CompositeTemplate));
}

// Every cell whose bounding box meets the request's box is at most the requested size (or the
// deepest level allowed).
void check_covered(const AdaptiveGrid& g, const RefineRequest& r, int max_level) {
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
    for (const Vec3& p : corners(g, c)) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if ((lo.array() <= r.hi.array()).all() && (hi.array() >= r.lo.array()).all())
      EXPECT_TRUE(g.cell_size(c) <= r.size * (1 + 1e-9) || g.cell_level(c) == max_level) << "cell " << c;
  }
}

TEST(AdaptiveGrid, WithoutRefinementItIsTheBaseGrid) {
  const AdaptiveGrid g = AdaptiveGrid::build(kBase, {}, {});
  ASSERT_EQ(g.num_nodes(), kBase.num_nodes());
  ASSERT_EQ(g.num_cells(), kBase.num_cells());
  const auto& n = kBase.cells();
  EXPECT_EQ(g.num_edges(),
            (n[0]) * (n[1] + 1) * (n[2] + 1) + (n[0] + 1) * n[1] * (n[2] + 1) + (n[0] + 1) * (n[1] + 1) * n[2]);
  EXPECT_EQ(g.num_faces(), (n[0] + 1) * n[1] * n[2] + n[0] * (n[1] + 1) * n[2] + n[0] * n[1] * (n[2] + 1));
  for (GridIndex i = 0; i < g.num_nodes(); ++i) EXPECT_EQ(g.node_position(i), kBase.node_position(i)) << i;
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    EXPECT_EQ(g.cell_nodes(c), kBase.cell_nodes(c));
    EXPECT_EQ(g.cell_kind(c), Kind::Regular);
    EXPECT_EQ(g.cell_level(c), 0);
    // The faces are the grid's, oriented as Grid::face_nodes (counter-clockwise about +axis).
    const auto gf = kBase.cell_faces(c);
    const auto af = g.cell_faces(c);
    for (int lf = 0; lf < 6; ++lf) {
      EXPECT_EQ(g.face_nodes(af[lf]), kBase.face_nodes(gf[lf]));
      EXPECT_EQ(g.face_cells(af[lf]), kBase.face_cells(gf[lf]));
    }
  }
  EXPECT_EQ(g.min_cell_size(), kBase.spacing());
  EXPECT_EQ(g.max_cell_size(), kBase.spacing());
  check_complex(g, "uniform");
}

TEST(AdaptiveGrid, OneRequestInTheMiddle) {
  const RefineRequest r{Vec3(1.2, -0.3, 2.6), Vec3(1.4, -0.1, 2.8), 0.5 / 9.0};
  AdaptiveGridOptions o;
  o.grading_cells = 1.0;  // the default 2 would refine every base cell of this small grid
  const AdaptiveGrid g = AdaptiveGrid::build(kBase, {&r, 1}, o);
  EXPECT_EQ(g.deepest_level(), 2);
  EXPECT_DOUBLE_EQ(g.min_cell_size(), 0.5 / 9.0);
  EXPECT_DOUBLE_EQ(g.max_cell_size(), 0.5);
  check_complex(g, "one request");
  check_covered(g, r, 6);
  std::map<Kind, int> count;
  for (GridIndex c = 0; c < g.num_cells(); ++c) ++count[g.cell_kind(c)];
  EXPECT_GT(count[Kind::EdgeTemplate], 0);
  EXPECT_GT(count[Kind::FaceTemplate], 0);
  EXPECT_EQ(count_adaptive_cells(kBase, {&r, 1}, o), g.num_cells());
}

/// The node of `g` at `p` (which must be one).
GridIndex node_at(const AdaptiveGrid& g, const Vec3& p) {
  const GridIndex n = g.nearest_node(p);
  EXPECT_LT((g.node_position(n) - p).norm(), 1e-12);
  return n;
}

TEST(AdaptiveGrid, PillowedLeavesGiveTheirNodeADiagonalEdgeEach) {
  // Valence enrichment: a point on an interior node of the base grid, one on a node of the domain's
  // boundary (4 leaves around it), one outside (ignored).
  const Vec3 interior = kBase.origin() + 0.5 * Vec3(2, 2, 1);
  const Vec3 boundary = kBase.origin() + 0.5 * Vec3(0, 2, 1);
  AdaptiveGridOptions o;
  o.pillow_points = {interior + Vec3(0.1, -0.05, 0.02), boundary, Vec3(100, 100, 100)};
  const AdaptiveGrid g = AdaptiveGrid::build(kBase, {}, o);
  check_complex(g, "pillows");
  std::map<Kind, int> count;
  for (GridIndex c = 0; c < g.num_cells(); ++c) ++count[g.cell_kind(c)];
  EXPECT_EQ(count[Kind::PillowTemplate], 7 * (8 + 4)) << "8 leaves at the interior node, 4 at the boundary one";
  EXPECT_EQ(count[Kind::Regular], kBase.num_cells() - 12);
  EXPECT_EQ(g.node_edges(node_at(g, interior)).size(), 6u + 8u) << "6 grid edges and a diagonal per pillowed leaf";
  EXPECT_EQ(g.node_cells(node_at(g, interior)).size(), 8u * 3u) << "3 face hexes of each pillowed leaf";
  EXPECT_EQ(g.node_edges(node_at(g, boundary)).size(), 5u + 4u);
  EXPECT_EQ(count_adaptive_cells(kBase, {}, o), g.num_cells());
}

TEST(AdaptiveGrid, APillowOnARefinedNodeStaysConforming) {
  const RefineRequest r{Vec3(1.2, -0.3, 2.6), Vec3(1.4, -0.1, 2.8), 0.5 / 9.0};
  AdaptiveGridOptions o;
  o.grading_cells = 1.0;
  const AdaptiveGrid plain = AdaptiveGrid::build(kBase, {&r, 1}, o);
  // The deepest node nearest the request's centre.
  const Vec3 centre = 0.5 * (r.lo + r.hi);
  const GridIndex n0 = plain.nearest_node(centre);
  o.pillow_points = {plain.node_position(n0)};
  const AdaptiveGrid g = AdaptiveGrid::build(kBase, {&r, 1}, o);
  check_complex(g, "pillow on a refined node");
  const GridIndex n = node_at(g, plain.node_position(n0));
  EXPECT_EQ(g.node_edges(n).size(), plain.node_edges(n0).size() + 8u);
}

TEST(AdaptiveGrid, ConcaveMultiLevelAndBoundaryRequests) {
  // An L of two boxes, a three-level request, one on the domain's minimum corner and one along its
  // maximum x face.
  const std::vector<RefineRequest> rs = {{Vec3(0.6, -0.8, 2.2), Vec3(1.6, -0.7, 2.3), 0.5 / 3.0},
                                         {Vec3(0.6, -0.8, 2.2), Vec3(0.7, 0.5, 2.3), 0.5 / 3.0},
                                         {Vec3(1.9, 0.2, 2.7), Vec3(1.92, 0.22, 2.72), 0.5 / 27.0},
                                         {Vec3(0.0, -1.5, 1.5), Vec3(0.3, -0.9, 2.1), 0.5 / 9.0},
                                         {Vec3(2.75, -1.0, 2.0), Vec3(2.75, 1.0, 2.4), 0.5 / 3.0}};
  AdaptiveGridOptions o;
  o.grading_cells = 1.0;
  const AdaptiveGrid g = AdaptiveGrid::build(kBase, rs, o);
  EXPECT_EQ(g.deepest_level(), 3);
  check_complex(g, "concave, three levels, boundary");
  for (const RefineRequest& r : rs) check_covered(g, r, o.max_level);
  EXPECT_EQ(count_adaptive_cells(kBase, rs, o), g.num_cells());
}

// Request sets whose refined regions are concave: an L (a concave edge), three bars meeting at a
// corner (a concave corner and the tripods around it), a diagonal band (staircases along a slanted
// curve, two levels) and a thin curved wall; each complex conforming, with the corner and composite
// templates in it.
std::vector<RefineRequest> concave_requests() {
  std::vector<RefineRequest> rs = {// L in the plane z = 2.5: a concave edge along z at its inner corner.
                                   {Vec3(0.4, -0.9, 2.1), Vec3(1.9, -0.7, 2.9), 0.5 / 3.0},
                                   {Vec3(0.4, -0.9, 2.1), Vec3(0.6, 0.7, 2.9), 0.5 / 3.0},
                                   // Three bars along x, y, z from the corner (2.6, 0.6, 3.1).
                                   {Vec3(1.6, 0.5, 3.0), Vec3(2.6, 0.65, 3.15), 0.5 / 9.0},
                                   {Vec3(2.45, -0.4, 3.0), Vec3(2.6, 0.65, 3.15), 0.5 / 9.0},
                                   {Vec3(2.45, 0.5, 2.3), Vec3(2.6, 0.65, 3.15), 0.5 / 9.0}};
  // A slanted line of small boxes.
  for (int i = 0; i <= 20; ++i) {
    const Vec3 p = Vec3(0.5, 0.2, 2.2) + (Vec3(1.8, 0.8, 2.9) - Vec3(0.5, 0.2, 2.2)) * (i / 20.0);
    rs.push_back({p - Vec3::Constant(0.04), p + Vec3::Constant(0.04), 0.5 / 9.0});
  }
  // A quarter cylinder wall of radius 0.8 about the z axis through (1.5, -1, *).
  for (int i = 0; i <= 16; ++i) {
    const double phi = M_PI / 2 * i / 16.0;
    const Vec3 p(1.5 + 0.8 * std::cos(phi), -1.0 + 0.8 * std::sin(phi), 2.5);
    rs.push_back({p - Vec3(0.05, 0.05, 0.3), p + Vec3(0.05, 0.05, 0.3), 0.5 / 3.0});
  }
  return rs;
}

TEST(AdaptiveGrid, ConcaveRequestSetsAreConforming) {
  const std::vector<RefineRequest> rs = concave_requests();
  AdaptiveGridOptions o;
  o.grading_cells = 1.0;
  const AdaptiveGrid g = AdaptiveGrid::build(kBase, rs, o);
  EXPECT_EQ(g.deepest_level(), 2);
  check_complex(g, "concave request sets");
  for (const RefineRequest& r : rs) check_covered(g, r, o.max_level);
  std::map<Kind, int> count;
  for (GridIndex c = 0; c < g.num_cells(); ++c) ++count[g.cell_kind(c)];
  EXPECT_GT(count[Kind::CornerTemplate], 0);
  EXPECT_GT(count[Kind::CompositeTemplate], 0);
  EXPECT_EQ(count_adaptive_cells(kBase, rs, o), g.num_cells());
}

TEST(AdaptiveGrid, RandomRequestSetsAreConforming) {
  // Random boxes (some thin, some on the domain boundary) with random sizes down to level 3: mark
  // patterns of every kind, in every placement the tree happens to make, at several levels.
  std::map<Kind, int> total;
  for (const unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const Vec3 lo = domain_lo(kBase), hi = domain_hi(kBase);
    std::vector<RefineRequest> rs;
    for (int i = 0; i < 6; ++i) {
      Vec3 a, b;
      for (int k = 0; k < 3; ++k) {
        const double c = lo[k] + (hi[k] - lo[k]) * u(rng), half = 0.3 * u(rng) * u(rng);
        a[k] = c - half;
        b[k] = c + half;
      }
      rs.push_back({a, b, 0.5 / std::pow(3.0, 1 + static_cast<int>(3 * u(rng)))});
    }
    AdaptiveGridOptions o;
    o.grading_cells = 0.5;
    const AdaptiveGrid g = AdaptiveGrid::build(kBase, rs, o);
    check_complex(g, ("random requests, seed " + std::to_string(seed)).c_str());
    for (const RefineRequest& r : rs) check_covered(g, r, o.max_level);
    for (GridIndex c = 0; c < g.num_cells(); ++c) ++total[g.cell_kind(c)];
    EXPECT_EQ(count_adaptive_cells(kBase, rs, o), g.num_cells());
  }
  EXPECT_GT(total[Kind::CornerTemplate], 0);
  EXPECT_GT(total[Kind::CompositeTemplate], 0);
}

bool same(const AdaptiveGrid& a, const AdaptiveGrid& b) {
  if (a.num_nodes() != b.num_nodes() || a.num_cells() != b.num_cells() || a.num_faces() != b.num_faces() ||
      a.num_edges() != b.num_edges())
    return false;
  for (GridIndex n = 0; n < a.num_nodes(); ++n) {
    const auto eq = [](auto x, auto y) { return std::equal(x.begin(), x.end(), y.begin(), y.end()); };
    if (a.node_position(n) != b.node_position(n) || !eq(a.node_edges(n), b.node_edges(n)) ||
        !eq(a.node_faces(n), b.node_faces(n)) || !eq(a.node_cells(n), b.node_cells(n)))
      return false;
  }
  for (GridIndex c = 0; c < a.num_cells(); ++c)
    if (a.cell_nodes(c) != b.cell_nodes(c) || a.cell_faces(c) != b.cell_faces(c) || a.cell_edges(c) != b.cell_edges(c))
      return false;
  for (GridIndex f = 0; f < a.num_faces(); ++f)
    if (a.face_nodes(f) != b.face_nodes(f) || a.face_cells(f) != b.face_cells(f) || a.face_edges(f) != b.face_edges(f))
      return false;
  for (GridIndex e = 0; e < a.num_edges(); ++e) {
    const auto fa = a.edge_faces(e), fb = b.edge_faces(e), ca = a.edge_cells(e), cb = b.edge_cells(e);
    if (!std::equal(fa.begin(), fa.end(), fb.begin(), fb.end()) ||
        !std::equal(ca.begin(), ca.end(), cb.begin(), cb.end()))
      return false;
  }
  return true;
}

TEST(AdaptiveGrid, DeterministicForAnyThreadCount) {
  std::vector<RefineRequest> rs = {{Vec3(0.5, -0.5, 2.2), Vec3(2.0, 0.5, 2.4), 0.5 / 9.0},
                                   {Vec3(2.6, 0.8, 3.3), Vec3(2.7, 0.9, 3.5), 0.5 / 27.0}};
  const std::vector<RefineRequest> concave = concave_requests();
  rs.insert(rs.end(), concave.begin(), concave.end());
  const auto build = [&](int threads) {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
    return AdaptiveGrid::build(kBase, rs, {});
  };
  const AdaptiveGrid a = build(1), b = build(2), c = build(2);
  std::map<Kind, int> count;
  for (GridIndex k = 0; k < a.num_cells(); ++k) ++count[a.cell_kind(k)];
  EXPECT_GT(count[Kind::CompositeTemplate], 0);
  EXPECT_TRUE(same(a, b));
  EXPECT_TRUE(same(b, c));
}

TEST(AdaptiveGrid, PointQueriesAgreeWithBruteForce) {
  const std::vector<RefineRequest> rs = {{Vec3(1.0, -0.6, 2.4), Vec3(1.3, -0.2, 2.6), 0.5 / 9.0},
                                         {Vec3(2.0, 0.6, 3.0), Vec3(2.1, 0.7, 3.1), 0.5 / 27.0}};
  const AdaptiveGrid g = AdaptiveGrid::build(kBase, rs, {});
  std::mt19937 rng(14);
  const Vec3 lo = domain_lo(kBase), hi = domain_hi(kBase);
  // Points in the domain, concentrated in the refined boxes, and a few outside it (clamped).
  std::vector<Vec3> pts;
  std::uniform_real_distribution<double> t(0.0, 1.0);
  for (int i = 0; i < 300; ++i) {
    const Vec3 a = i % 3 == 0 ? lo : rs[i % 2].lo, b = i % 3 == 0 ? hi : rs[i % 2].hi;
    pts.push_back(a + (b - a).cwiseProduct(Vec3(t(rng), t(rng), t(rng))));
  }
  for (int i = 0; i < 20; ++i)
    pts.push_back(lo - Vec3::Constant(1.0) +
                  (hi - lo + Vec3::Constant(2.0)).cwiseProduct(Vec3(t(rng), t(rng), t(rng))));
  std::vector<std::pair<Vec3, Vec3>> boxes;  // the cells' bounding boxes, to skip most Newton solves
  for (GridIndex k = 0; k < g.num_cells(); ++k) {
    const auto x = corners(g, k);
    Vec3 a = x[0], b = x[0];
    for (const Vec3& v : x) {
      a = a.cwiseMin(v);
      b = b.cwiseMax(v);
    }
    boxes.emplace_back(a, b);
  }
  for (const Vec3& p : pts) {
    Vec3 q = p.cwiseMax(lo).cwiseMin(hi);
    const GridIndex c = g.containing_cell(p);
    int holders = 0;
    for (GridIndex k = 0; k < g.num_cells(); ++k)
      if ((q.array() >= boxes[k].first.array() - 1e-12).all() && (q.array() <= boxes[k].second.array() + 1e-12).all())
        holders += test::hex_contains(corners(g, k), q);
    EXPECT_GE(holders, 1);
    EXPECT_TRUE(test::hex_contains(corners(g, c), q)) << "point " << p.transpose();
    GridIndex best = kNoGrid;
    double best_d = 1e300;
    for (GridIndex n = 0; n < g.num_nodes(); ++n) {
      const double d = (g.node_position(n) - q).squaredNorm();
      if (d < best_d) {
        best_d = d;
        best = n;
      }
    }
    EXPECT_EQ(g.nearest_node(p), best) << "point " << p.transpose();
  }
  EXPECT_EQ(g.nearest_node(Vec3(std::nan(""), 0.0, 0.0)), g.nearest_node(Vec3(lo[0], 0.0, 0.0)));
}

TEST(AdaptiveGrid, CellLimitsAndErrors) {
  const RefineRequest r{Vec3(1.2, -0.3, 2.6), Vec3(1.4, -0.1, 2.8), 0.5 / 9.0};
  const std::int64_t hexes = count_adaptive_cells(kBase, {&r, 1}, {});
  AdaptiveGridOptions o;
  o.max_cells = hexes - 1;
  // The leaves fit, the hexes do not: the count reports them, build refuses.
  if (RefinementTree::build(kBase, {&r, 1}, {}).num_leaves() <= o.max_cells) {
    EXPECT_EQ(count_adaptive_cells(kBase, {&r, 1}, o), hexes);
    test::expect_error<ResourceError>([&] { AdaptiveGrid::build(kBase, {&r, 1}, o); }, {"hexes", "max_cells"});
  }
  o.max_cells = 100;
  EXPECT_THROW(AdaptiveGrid::build(kBase, {&r, 1}, o), ResourceError);
  const RefineRequest bad{Vec3(1, 1, 1), Vec3(0, 1, 1), 0.1};
  EXPECT_THROW(AdaptiveGrid::build(kBase, {&bad, 1}, {}), InvalidInput);
  AdaptiveGridOptions c;
  int calls = 0;
  c.progress = [&](std::string_view stage, double f) {
    EXPECT_EQ(stage, "adaptive grid");
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
    return ++calls < 3;
  };
  EXPECT_THROW(AdaptiveGrid::build(kBase, {&r, 1}, c), Cancelled);
}

}  // namespace
}  // namespace hexembed
