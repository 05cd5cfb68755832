// Tests of embed/inout.cpp: the in-out base grids of paper section 3 (cell classification, the
// intersected cells, the traditional ownership), against analytic counts and geometric oracles.

#include "hexembed/brep/primitives.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/cad/generate.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/embed/inout.hpp"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <map>
#include <set>

namespace hexembed {
namespace {

/// Number of cells of `g` (axis a) whose centres lie strictly inside (lo, hi), and the first one.
std::pair<std::int64_t, std::int64_t> centre_range(const Grid& g, int a, double lo, double hi) {
  std::int64_t first = -1, count = 0;
  for (std::int64_t i = 0; i < g.cells()[a]; ++i) {
    const double c = g.origin()[a] + g.spacing() * (static_cast<double>(i) + 0.5);
    if (c > lo && c < hi) {
      if (first < 0) first = i;
      ++count;
    }
  }
  return {first, count};
}

/// The surface of a box B-Rep lying in the plane x_axis = value (found from its triangles).
SurfaceId surface_on_plane(const BRep& b, int axis, double value) {
  for (SurfaceId s = 0; s < b.num_surfaces(); ++s) {
    bool all = true;
    for (const Triangle& t : b.surfaces[s].triangles)
      for (Index p : t) all = all && std::abs(b.points[p][axis] - value) < 1e-12;
    if (all) return s;
  }
  return kNone;
}

/// The expected label of every cell: `label(centre in model space)`.
template <class Label>
std::vector<VolumeId> analytic_labels(const Grid& g, const Label& label) {
  std::vector<VolumeId> out(static_cast<std::size_t>(g.num_cells()));
  for (GridIndex c = 0; c < g.num_cells(); ++c) out[c] = label(g.transform().to_model(g.cell_center(c)));
  return out;
}

/// The volume of cell c, kNone off the grid or when not in a volume (kNone or kExcluded).
VolumeId volume_of(const Embedding& e, GridIndex c) {
  if (c == kNoGrid) return kNone;
  return e.cell_owner(c) < 0 ? kNone : e.cell_owner(c);
}

/// The faces between cells of different owners (or owned vs off the grid), sorted.
std::vector<GridIndex> boundary_faces(const Embedding& e) {
  const Grid& g = e.grid().uniform();
  std::set<GridIndex> out;
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    if (volume_of(e, c) == kNone) continue;
    for (GridIndex f : g.cell_faces(c)) {
      const auto fc = g.face_cells(f);
      const VolumeId a = volume_of(e, fc[0]);
      const VolumeId b = volume_of(e, fc[1]);
      if (a != b) out.insert(f);
    }
  }
  return {out.begin(), out.end()};
}

TEST(ClassifyCells, BoxOnLatticePlanesWithEdgesOnGridLines) {
  // The faces are on lattice planes and the facet subdivision matches the cells, so every ray
  // through cell centres would pass exactly through a triangle diagonal without the offset.
  const Vec3 lo(0.5, 0.5, 0.5), hi(2.0, 2.0, 2.0);
  const BRep b = box_brep(lo, hi, 6);
  const BRepQuery q(b);
  const Grid g(Vec3::Zero(), 0.25, {10, 11, 12});
  std::vector<VolumeId> out;
  classify_cells(q, g, out);
  const auto expect = analytic_labels(g, [&](const Vec3& p) {
    return (p.array() > lo.array()).all() && (p.array() < hi.array()).all() ? 0 : kNone;
  });
  EXPECT_EQ(out, expect);
  EXPECT_EQ(std::count(out.begin(), out.end(), 0), 6 * 6 * 6);
}

TEST(ClassifyCells, BoxBetweenLatticePlanes) {
  const Vec3 lo(0.6, 0.35, 0.8), hi(2.1, 1.4, 2.6);
  const BRep b = box_brep(lo, hi, 3);
  const BRepQuery q(b);
  const Grid g(Vec3(0.0, 0.0, 0.0), 0.25, {12, 12, 12});
  std::vector<VolumeId> out;
  classify_cells(q, g, out);
  std::int64_t expect = 1;
  for (int a = 0; a < 3; ++a) expect *= centre_range(g, a, lo[a], hi[a]).second;
  EXPECT_EQ(expect, 6 * 5 * 7);
  EXPECT_EQ(std::count(out.begin(), out.end(), 0), expect);
  EXPECT_EQ(out, analytic_labels(g, [&](const Vec3& p) {
              return (p.array() > lo.array()).all() && (p.array() < hi.array()).all() ? 0 : kNone;
            }));
}

TEST(ClassifyCells, RotatedBoxWithAndWithoutGridTransform) {
  const Vec3 lo(0.3, 0.2, 0.1), hi(1.7, 1.2, 0.9);
  const BRep base = box_brep(lo, hi, 4);
  GridTransform xf;
  xf.rotation = Eigen::AngleAxisd(0.6, Vec3(1, 2, -1).normalized()).toRotationMatrix();
  xf.translation = Vec3(0.5, -2, 1);
  BRep moved = base;
  for (Vec3& p : moved.points) p = xf.to_model(p);
  const BRepQuery q(moved);
  auto inside_model = [&](const Vec3& p) {
    const Vec3 r = xf.to_grid(p);
    return (r.array() > lo.array()).all() && (r.array() < hi.array()).all() ? 0 : kNone;
  };
  // Aligned through the transform: the same cells as the unrotated box.
  const Grid aligned(Vec3::Zero(), 0.1, {20, 14, 11}, xf);
  std::vector<VolumeId> out;
  classify_cells(q, aligned, out);
  EXPECT_EQ(out, analytic_labels(aligned, inside_model));
  std::int64_t expect = 1;
  for (int a = 0; a < 3; ++a) expect *= centre_range(aligned, a, lo[a], hi[a]).second;
  EXPECT_EQ(std::count(out.begin(), out.end(), 0), expect);
  // Not aligned: a plain grid around the rotated box.
  const Box3 box = bounding_box(moved);
  const Grid plain(box.lo - Vec3::Constant(0.2), 0.07, {40, 40, 40});
  classify_cells(q, plain, out);
  EXPECT_EQ(out, analytic_labels(plain, inside_model));
}

TEST(ClassifyCells, MajorityOutvotesARayThroughAHole) {
  // A box with facets missing from its top face: the z rays through the hole never leave the box
  // and label the cells above it inside; the x and y rays (parallel to the top) outvote them.
  const Vec3 lo(0.5, 0.5, 0.5), hi(2.0, 2.0, 2.0);
  BRep b = box_brep(lo, hi, 4);
  const SurfaceId top = surface_on_plane(b, 2, hi[2]);
  ASSERT_NE(top, kNone);
  auto& tris = b.surfaces[top].triangles;
  const Triangle gone = tris.front();
  tris.erase(tris.begin(), tris.begin() + 6);
  const BRepQuery q(b);
  // A single upward ray through the hole indeed ends inside.
  const Vec3 centroid = (b.points[gone[0]] + b.points[gone[1]] + b.points[gone[2]]) / 3.0;
  std::vector<RayHit> hits;
  q.ray_hits(Vec3(centroid[0], centroid[1], -1.0), Vec3::UnitZ(), hits);
  ASSERT_FALSE(hits.empty());
  EXPECT_EQ(q.volume_after(hits.back()), 0);
  const Grid g(Vec3(0.01, 0.02, 0.03), 0.125, {20, 20, 20});
  std::vector<VolumeId> out;
  classify_cells(q, g, out);
  EXPECT_EQ(out, analytic_labels(g, [&](const Vec3& p) {
              return (p.array() > lo.array()).all() && (p.array() < hi.array()).all() ? 0 : kNone;
            }));
}

TEST(ClassifyCells, TwoVolumes) {
  const BRep b = two_box_brep(2);
  const BRepQuery q(b);
  const Grid g(Vec3(-0.3, -0.2, -0.1), 0.1, {26, 14, 13});
  std::vector<VolumeId> out;
  classify_cells(q, g, out);
  EXPECT_EQ(out, analytic_labels(g, [](const Vec3& p) -> VolumeId {
              if ((p.array() <= 0).any() || p[1] >= 1 || p[2] >= 1 || p[0] >= 2) return kNone;
              return p[0] < 1 ? 0 : 1;
            }));
}

TEST(ClassifyCells, AgreesWithLocateOnCurvedModels) {
  for (const char* name : {"torus", "sphere", "cshape"}) {
    const BRep b = generate_model(name);
    const BRepQuery q(b);
    GridOptions o;
    o.cells = 24;
    const Grid g = make_grid(b.points, {}, o);
    std::vector<VolumeId> out;
    classify_cells(q, g, out);
    std::int64_t mismatches = 0, inside = 0;
    for (GridIndex c = 0; c < g.num_cells(); ++c) {
      mismatches += out[c] != q.locate(g.transform().to_model(g.cell_center(c)));
      inside += out[c] != kNone;
    }
    EXPECT_EQ(mismatches, 0) << name;
    EXPECT_GT(inside, 0) << name;
  }
}

TEST(ClassifyCells, SameResultForAnyThreadCount) {
  const BRep b = generate_model("torus");
  const BRepQuery q(b);
  GridOptions o;
  o.cells = 40;
  const Grid g = make_grid(b.points, {}, o);
  std::vector<VolumeId> one, two, again;
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    classify_cells(q, g, one);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    classify_cells(q, g, two);
    classify_cells(q, g, again);
  }
  EXPECT_EQ(one, two);
  EXPECT_EQ(two, again);
}

TEST(ClassifyCells, ProgressAndCancel) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const BRepQuery q(b);
  const Grid g(Vec3::Constant(-0.25), 0.1, {15, 15, 15});
  std::vector<VolumeId> out;
  double last = -1;
  classify_cells(q, g, out, [&](std::string_view, double f) {
    EXPECT_GE(f, last);
    last = f;
    return true;
  });
  EXPECT_DOUBLE_EQ(last, 1.0);
  EXPECT_THROW(classify_cells(q, g, out, [](std::string_view, double) { return false; }), Cancelled);
}

// --- mark_intersected_cells ----------------------------------------------------------------------

BRep one_triangle(const Vec3& a, const Vec3& b, const Vec3& c) {
  BRep r;
  r.points = {a, b, c};
  r.surfaces.resize(1);
  r.surfaces[0].triangles = {{0, 1, 2}};
  r.surfaces[0].inner = 0;
  return r;
}

TEST(MarkIntersectedCells, BoxSurfaceOnLatticePlanesTouchesNoCellInterior) {
  const BRep b = box_brep(Vec3(0.5, 0.5, 0.5), Vec3(2.0, 1.5, 1.0), 3);
  const Grid g(Vec3::Zero(), 0.25, {10, 8, 6});
  std::vector<std::uint8_t> hit;
  mark_intersected_cells(b, g, hit);
  EXPECT_EQ(std::count(hit.begin(), hit.end(), 1), 0);
}

TEST(MarkIntersectedCells, BoxBetweenLatticePlanes) {
  // A cell is crossed by the surface of a box strictly between lattice planes iff its open box
  // meets the closed box and is not contained in the box's interior.
  const Vec3 lo(0.6, 0.35, 0.8), hi(2.1, 1.4, 2.6);
  const BRep b = box_brep(lo, hi, 2);
  const Grid g(Vec3::Zero(), 0.25, {12, 12, 12});
  std::vector<std::uint8_t> hit;
  mark_intersected_cells(b, g, hit);
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    const Int3 x = g.cell_coord(c);
    bool meets = true, contained = true;
    for (int a = 0; a < 3; ++a) {
      const double c0 = 0.25 * static_cast<double>(x[a]), c1 = c0 + 0.25;
      meets = meets && c1 > lo[a] && c0 < hi[a];
      contained = contained && c0 > lo[a] && c1 < hi[a];
    }
    EXPECT_EQ(hit[c], meets && !contained ? 1 : 0) << "cell " << c;
  }
}

TEST(MarkIntersectedCells, TiltedTriangleAgainstSampling) {
  const Vec3 a(0.13, 0.21, 0.37), bb(1.71, 0.52, 1.13), c(0.44, 1.63, 0.92);
  const BRep b = one_triangle(a, bb, c);
  const Grid g(Vec3::Zero(), 0.1, {20, 20, 15});
  std::vector<std::uint8_t> hit;
  mark_intersected_cells(b, g, hit);
  // Every cell holding a sampled point of the triangle strictly inside is marked.
  std::set<GridIndex> sampled;
  const int n = 400;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; i + j <= n; ++j) {
      const Vec3 p = a + (bb - a) * (double(i) / n) + (c - a) * (double(j) / n);
      const Vec3 u = p / 0.1;
      if (((u.array() - u.array().round()).abs() < 1e-9).any()) continue;  // on a lattice plane
      sampled.insert(g.cell_id(g.containing_cell(p)));
    }
  for (GridIndex s : sampled) EXPECT_EQ(hit[s], 1) << "cell " << s;
  // Every marked cell is within reach of the triangle's plane and its box (a necessary condition).
  const Vec3 nrm = (bb - a).cross(c - a).normalized();
  for (GridIndex x = 0; x < g.num_cells(); ++x) {
    if (!hit[x]) continue;
    const Vec3 centre = g.cell_center(x);
    EXPECT_LE(std::abs(nrm.dot(centre - a)), 0.05 * nrm.cwiseAbs().sum() + 1e-12);
  }
  // Sampling finds most of them (the rest are cut at a corner).
  EXPECT_GE(sampled.size(), static_cast<std::size_t>(0.8 * std::count(hit.begin(), hit.end(), 1)));
}

TEST(MarkIntersectedCells, TriangleJustOffAPlaneMarksOneSide) {
  const double z = 0.5 + 1e-9;
  const BRep b = one_triangle(Vec3(0.05, 0.05, z), Vec3(0.95, 0.05, z), Vec3(0.05, 0.95, z));
  const Grid g(Vec3::Zero(), 0.25, {4, 4, 4});
  std::vector<std::uint8_t> hit;
  mark_intersected_cells(b, g, hit);
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    const Int3 x = g.cell_coord(c);
    const bool expect = x[2] == 2 && x[0] + x[1] <= 3;  // below the hypotenuse x + y = 1
    EXPECT_EQ(hit[c] == 1, expect) << "cell " << c;
  }
}

// --- embed_inout ---------------------------------------------------------------------------------

struct BoxCase {
  Vec3 lo, hi;
  int divisions;
  bool close;  ///< the box's faces are nearer to the block's faces than to the block's other sides
};

class EmbedInoutBox : public ::testing::TestWithParam<BoxCase> {};

TEST_P(EmbedInoutBox, InsideOwnsSixPatchesEightVerticesTwelveEdges) {
  const BoxCase bc = GetParam();
  const BRep b = box_brep(bc.lo, bc.hi, bc.divisions);
  const BRepQuery q(b);
  const Grid g(Vec3::Zero(), 0.25, {12, 12, 12});
  Embedding e(g);
  const EmbedReport r = embed_inout(q, e, {});
  EXPECT_TRUE(r.ok());
  // Every cell is decided: a volume's or excluded.
  for (VolumeId v : e.cell_owners()) EXPECT_TRUE(v == 0 || v == kExcluded);
  // Kept cells: the block of cells whose centres are in the box.
  std::array<std::pair<std::int64_t, std::int64_t>, 3> range;
  for (int a = 0; a < 3; ++a) range[a] = centre_range(g, a, bc.lo[a], bc.hi[a]);
  EXPECT_EQ(e.count_owned_cells(), range[0].second * range[1].second * range[2].second);
  // Faces: exactly the block's boundary, each owned by its nearest surface (an analytic distance
  // to the box's six rectangles); when the box is close to the block, that is the side it faces.
  const auto expect_faces = boundary_faces(e);
  const auto owned = e.sorted_faces();
  ASSERT_EQ(owned.size(), expect_faces.size());
  for (std::size_t i = 0; i < owned.size(); ++i) {
    ASSERT_EQ(owned[i].first, expect_faces[i]);
    const GridIndex f = owned[i].first;
    const Vec3 p = g.face_center(f);
    std::vector<std::pair<double, SurfaceId>> dist;
    for (int a = 0; a < 3; ++a)
      for (bool low : {true, false}) {
        Vec3 r_lo = bc.lo, r_hi = bc.hi;
        r_lo[a] = r_hi[a] = low ? bc.lo[a] : bc.hi[a];
        dist.emplace_back((p.cwiseMax(r_lo).cwiseMin(r_hi) - p).norm(), surface_on_plane(b, a, r_lo[a]));
      }
    std::sort(dist.begin(), dist.end());
    if (dist[1].first - dist[0].first > 1e-9) {  // unless two sides are (nearly) equally near
      EXPECT_EQ(owned[i].second, dist[0].second) << "face " << f;
    } else {
      EXPECT_TRUE(owned[i].second == dist[0].second || owned[i].second == dist[1].second) << "face " << f;
    }
    if (bc.close) {
      const int a = Grid::axis_of(f);
      const auto fc = g.face_cells(f);
      const bool low_side = fc[1] != kNoGrid && e.cell_owner(fc[1]) == 0;  // the block is on the +a side
      EXPECT_EQ(owned[i].second, surface_on_plane(b, a, low_side ? bc.lo[a] : bc.hi[a])) << "face " << f;
    }
  }
  std::set<SurfaceId> patches;
  for (const auto& [f, s] : owned) patches.insert(s);
  EXPECT_EQ(patches.size(), 6u);
  // Vertices: 8 distinct nodes, the block corners nearest to them.
  const auto nodes = e.sorted_nodes();
  ASSERT_EQ(nodes.size(), 8u);
  for (const auto& [n, v] : nodes) {
    const Int3 x = g.node_coord(n);
    const Vec3 p = b.vertex_point(v);
    for (int a = 0; a < 3; ++a) {
      const bool low = std::abs(p[a] - bc.lo[a]) < 1e-12;
      EXPECT_EQ(x[a], low ? range[a].first : range[a].first + range[a].second) << "vertex " << v;
    }
  }
  // Curves: each owned edge lies between owned faces of two different surfaces.
  const auto edges = e.sorted_edges();
  for (const auto& [edge, c] : edges) {
    std::set<SurfaceId> around;
    const int a = Grid::axis_of(edge);
    const Int3 x = g.node_coord(Grid::base_node(edge));
    for (int other : {(a + 1) % 3, (a + 2) % 3})
      for (int step : {-1, 0}) {
        Int3 y = x;
        y[other] += step;
        if (!g.node_in_range(y)) continue;
        const SurfaceId s = e.face_owner(Grid::face_id(g.node_id(y), 3 - a - other));
        if (s != kNone) around.insert(s);
      }
    EXPECT_GE(around.size(), 2u) << "edge " << edge;
  }
  if (!bc.close) return;
  // Close to the block: the 12 block edges, along the curve's direction.

  EXPECT_EQ(edges.size(), static_cast<std::size_t>(4 * (range[0].second + range[1].second + range[2].second)));
  for (const auto& [edge, c] : edges) {
    const Curve& cu = b.curves[c];
    const Vec3 d = b.points[cu.points.back()] - b.points[cu.points.front()];
    EXPECT_GT(std::abs(d[Grid::axis_of(edge)]), 0.99 * d.norm());
    const Vec3 mid = g.edge_midpoint(edge);
    // Within one cell of the curve's line.
    Vec3 off = mid - b.points[cu.points.front()];
    off[Grid::axis_of(edge)] = 0;
    EXPECT_LT(off.norm(), 0.25 * std::sqrt(2.0));
  }
}

INSTANTIATE_TEST_SUITE_P(Boxes, EmbedInoutBox,
                         ::testing::Values(BoxCase{Vec3(0.48, 0.27, 0.73), Vec3(2.02, 1.48, 2.52), 1, true},
                                           BoxCase{Vec3(0.48, 0.27, 0.73), Vec3(2.02, 1.48, 2.52), 4, true},
                                           BoxCase{Vec3(0.5, 0.25, 0.75), Vec3(2.0, 1.5, 2.5), 6, true},
                                           // Farther off: faces near the block's edges go to the
                                           // neighbouring side (the traditional rule's weakness).
                                           BoxCase{Vec3(0.6, 0.35, 0.8), Vec3(2.1, 1.4, 2.6), 1, false},
                                           BoxCase{Vec3(0.6, 0.35, 0.8), Vec3(2.1, 1.4, 2.6), 5, false}));

TEST(EmbedInout, InsideOrIntersectedContainsInside) {
  const Vec3 lo(0.6, 0.35, 0.8), hi(2.1, 1.4, 2.6);
  const BRep b = box_brep(lo, hi, 2);
  const BRepQuery q(b);
  const Grid g(Vec3::Zero(), 0.25, {12, 12, 12});
  Embedding inside(g), both(g);
  embed_inout(q, inside, {});
  InOutOptions o;
  o.mode = InOutMode::InsideOrIntersected;
  embed_inout(q, both, o);
  GridIndex expect = 1;
  for (int a = 0; a < 3; ++a) {
    std::int64_t n = 0;
    for (std::int64_t i = 0; i < 12; ++i) n += (0.25 * double(i + 1) > lo[a] && 0.25 * double(i) < hi[a]);
    expect *= n;
  }
  EXPECT_EQ(both.count_owned_cells(), expect);  // every cell the closed box reaches into
  EXPECT_GT(both.count_owned_cells(), inside.count_owned_cells());
  for (GridIndex c = 0; c < g.num_cells(); ++c)
    if (inside.cell_owner(c) >= 0) EXPECT_EQ(both.cell_owner(c), inside.cell_owner(c));
  // Every boundary face is owned by a surface; every vertex has a node.
  const auto faces = boundary_faces(both);
  EXPECT_EQ(both.face_owners().size(), faces.size());
  for (GridIndex f : faces) EXPECT_NE(both.face_owner(f), kNone);
  EXPECT_EQ(both.node_owners().size(), 8u);
}

TEST(EmbedInout, BoxOnLatticePlanesBothModesAgree) {
  const BRep b = box_brep(Vec3(0.5, 0.25, 0.75), Vec3(2.0, 1.5, 2.5), 3);
  const BRepQuery q(b);
  const Grid g(Vec3::Zero(), 0.25, {10, 8, 12});
  Embedding e1(g), e2(g);
  embed_inout(q, e1, {});
  InOutOptions o;
  o.mode = InOutMode::InsideOrIntersected;
  embed_inout(q, e2, o);
  EXPECT_EQ(e1.count_owned_cells(), 6 * 5 * 7);
  EXPECT_EQ(e1.cell_owners(), e2.cell_owners());
  EXPECT_EQ(e1.sorted_faces(), e2.sorted_faces());
  EXPECT_EQ(e1.sorted_edges(), e2.sorted_edges());
  EXPECT_EQ(e1.sorted_nodes(), e2.sorted_nodes());
}

TEST(EmbedInout, TwoVolumesInterfaceOwnedByTheSharedSurface) {
  const BRep b = two_box_brep(2);
  const BRepQuery q(b);
  const Grid g(Vec3(-0.5, -0.5, -0.5), 0.25, {12, 8, 8});
  Embedding e(g);
  embed_inout(q, e, {});
  SurfaceId shared = kNone;
  for (SurfaceId s = 0; s < b.num_surfaces(); ++s)
    if (b.surfaces[s].outer != kNone) shared = s;
  ASSERT_NE(shared, kNone);
  Index interface = 0;
  for (const auto& [f, s] : e.sorted_faces()) {
    const auto fc = g.face_cells(f);
    const VolumeId a = volume_of(e, fc[0]);
    const VolumeId c = volume_of(e, fc[1]);
    ASSERT_NE(a, c);
    // Each face's surface lies between the face's two volumes.
    const Surface& su = b.surfaces[s];
    EXPECT_EQ(std::minmax(su.inner, su.outer), std::minmax(a, c)) << "face " << f;
    interface += s == shared;
  }
  EXPECT_EQ(interface, 16);
  EXPECT_EQ(e.face_owners().size(), boundary_faces(e).size());
  EXPECT_EQ(e.node_owners().size(), 12u);
}

TEST(EmbedInout, PyramidApexIsNotCapturedButNothingThrows) {
  // Paper Fig. 1: the in-out grid of a pyramid cannot give the apex its four curves. The baseline
  // still produces owners everywhere without throwing.
  const BRep b = generate_model("pyramid4");
  const BRepQuery q(b);
  GridOptions go;
  go.cells = 16;
  const Grid g = make_grid(b.points, {}, go);
  for (InOutMode mode : {InOutMode::Inside, InOutMode::InsideOrIntersected}) {
    Embedding e(g);
    InOutOptions o;
    o.mode = mode;
    EmbedReport r;
    ASSERT_NO_THROW(r = embed_inout(q, e, o));
    EXPECT_GT(e.count_owned_cells(), 0);
    EXPECT_EQ(e.face_owners().size(), boundary_faces(e).size());
    std::set<GridIndex> nodes;
    for (const auto& [n, v] : e.sorted_nodes()) nodes.insert(n);
    EXPECT_EQ(nodes.size(), static_cast<std::size_t>(b.num_vertices()));
    // Owned edges are edges of owned faces.
    std::set<GridIndex> face_edges;
    for (const auto& [f, s] : e.sorted_faces()) {
      const auto fn = g.face_nodes(f);
      for (int i = 0; i < 4; ++i) {
        const GridIndex m0 = std::min(fn[i], fn[(i + 1) % 4]), m1 = std::max(fn[i], fn[(i + 1) % 4]);
        const Int3 x0 = g.node_coord(m0), x1 = g.node_coord(m1);
        for (int a = 0; a < 3; ++a)
          if (x0[a] != x1[a]) face_edges.insert(Grid::edge_id(m0, a));
      }
    }
    for (const auto& [edge, c] : e.sorted_edges()) EXPECT_TRUE(face_edges.count(edge)) << edge;
  }
}

TEST(EmbedInout, DeterministicAcrossRunsAndThreads) {
  const BRep b = generate_model("cshape");
  const BRepQuery q(b);
  GridOptions go;
  go.cells = 30;
  const Grid g = make_grid(b.points, {}, go);
  InOutOptions o;
  o.mode = InOutMode::InsideOrIntersected;
  Embedding e1(g), e2(g), e3(g);
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 1);
    embed_inout(q, e1, o);
  }
  {
    tbb::global_control c(tbb::global_control::max_allowed_parallelism, 2);
    embed_inout(q, e2, o);
    embed_inout(q, e3, o);
  }
  for (const Embedding* e : {&e2, &e3}) {
    EXPECT_EQ(e1.cell_owners(), e->cell_owners());
    EXPECT_EQ(e1.sorted_faces(), e->sorted_faces());
    EXPECT_EQ(e1.sorted_edges(), e->sorted_edges());
    EXPECT_EQ(e1.sorted_nodes(), e->sorted_nodes());
  }
}

TEST(EmbedInout, VerticesTakeTheNearestFreeBoundaryNodeInOrder) {
  // A block with a plate thinner than the cell centres' height: the plate keeps no cell, so its far
  // vertices map to the block's boundary (far away: the exhaustive search), colliding in turn.
  const std::array<std::vector<double>, 3> planes{std::vector<double>{0, 1, 5}, std::vector<double>{0, 1},
                                                  std::vector<double>{0, 0.1, 1}};
  const BRep b = lattice_brep(planes, {0, 0, 0, kNone});
  const BRepQuery q(b);
  const Grid g(Vec3(-0.5, -0.5, -0.5), 0.25, {24, 8, 8});
  Embedding e(g);
  EmbedReport r;
  ASSERT_NO_THROW(r = embed_inout(q, e, {}));
  // Oracle: in vertex order, the nearest boundary node not yet taken (ties: lower id).
  std::set<GridIndex> nodes;
  for (GridIndex f : boundary_faces(e))
    for (GridIndex m : g.face_nodes(f)) nodes.insert(m);
  std::set<GridIndex> taken;
  std::map<GridIndex, VertexId> expect;
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    GridIndex best = kNoGrid;
    double best_d = 1e300;
    for (GridIndex m : nodes) {
      if (taken.count(m)) continue;
      const double d = (g.node_position(m) - b.vertex_point(v)).squaredNorm();
      if (d < best_d) best_d = d, best = m;
    }
    taken.insert(best);
    expect[best] = v;
  }
  const auto got = e.sorted_nodes();
  const std::vector<std::pair<GridIndex, Index>> want(expect.begin(), expect.end());
  EXPECT_EQ(want, got);
  Index collisions = 0;
  for (const auto& d : r.failures) collisions += d.kind == "collision";
  EXPECT_GT(collisions, 0);
}

TEST(EmbedInout, RefusesAnUsedEmbedding) {
  const BRep b = box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const BRepQuery q(b);
  Embedding e(Grid(Vec3::Constant(-0.5), 0.5, {4, 4, 4}));
  e.set_cell_owner(0, 0);
  EXPECT_THROW(embed_inout(q, e, {}), InvalidInput);
  Embedding f(Grid(Vec3::Constant(-0.5), 0.5, {4, 4, 4}));
  f.claim_face(3, 0);
  EXPECT_THROW(embed_inout(q, f, {}), InvalidInput);
  Embedding x(Grid(Vec3::Constant(-0.5), 0.5, {4, 4, 4}));
  x.set_cell_owner(5, kExcluded);
  EXPECT_THROW(embed_inout(q, x, {}), InvalidInput);
}

TEST(EmbedInout, ModelOutsideTheGridGivesAnEmptyBaseGridAndDiagnostics) {
  const BRep b = box_brep(Vec3(10, 10, 10), Vec3(11, 11, 11));
  const BRepQuery q(b);
  Embedding e(Grid(Vec3::Zero(), 0.5, {4, 4, 4}));
  EmbedReport r;
  ASSERT_NO_THROW(r = embed_inout(q, e, {}));
  EXPECT_EQ(e.count_owned_cells(), 0);
  EXPECT_EQ(r.failures.size(), 8u);  // no boundary node for any vertex
}

}  // namespace
}  // namespace hexembed
