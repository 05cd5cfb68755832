// Tests of grid/grid.cpp: id arithmetic, adjacency against positions, element orientation, sizing
// and alignment.

#include "hexembed/core/errors.hpp"
#include "hexembed/grid/grid.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <set>

namespace hexembed {
namespace {

constexpr double kTol = 1e-12;

Grid small_grid() { return Grid(Vec3(-1.0, 0.5, 2.0), 0.25, {3, 4, 5}); }

Vec3 unit(int a) {
  Vec3 e = Vec3::Zero();
  e[a] = 1.0;
  return e;
}

// Jacobian determinant of a VTK hexahedron at each corner (edges to its three neighbours in the
// right-handed order of the reference element).
std::array<double, 8> corner_jacobians(const std::array<Vec3, 8>& p) {
  static constexpr int nb[8][3] = {{1, 3, 4}, {2, 0, 5}, {3, 1, 6}, {0, 2, 7},
                                   {7, 5, 0}, {4, 6, 1}, {5, 7, 2}, {6, 4, 3}};
  std::array<double, 8> out{};
  for (int c = 0; c < 8; ++c) {
    Eigen::Matrix3d m;
    m.col(0) = p[nb[c][0]] - p[c];
    m.col(1) = p[nb[c][1]] - p[c];
    m.col(2) = p[nb[c][2]] - p[c];
    out[c] = m.determinant();
  }
  return out;
}

TEST(Grid, RejectsBadConstruction) {
  EXPECT_THROW(Grid(Vec3::Zero(), 0.0, {1, 1, 1}), InvalidInput);
  EXPECT_THROW(Grid(Vec3::Zero(), -1.0, {1, 1, 1}), InvalidInput);
  EXPECT_THROW(Grid(Vec3::Zero(), std::nan(""), {1, 1, 1}), InvalidInput);
  EXPECT_THROW(Grid(Vec3::Zero(), 1.0, {1, 0, 1}), InvalidInput);
}

TEST(Grid, CountsAndIdsRoundTrip) {
  const Grid g = small_grid();
  EXPECT_EQ(g.num_cells(), 3 * 4 * 5);
  EXPECT_EQ(g.num_nodes(), 4 * 5 * 6);
  std::set<GridIndex> seen;
  for (std::int64_t k = 0; k <= 5; ++k)
    for (std::int64_t j = 0; j <= 4; ++j)
      for (std::int64_t i = 0; i <= 3; ++i) {
        const GridIndex n = g.node_id(i, j, k);
        EXPECT_GE(n, 0);
        EXPECT_LT(n, g.num_nodes());
        EXPECT_TRUE(seen.insert(n).second);
        EXPECT_EQ(g.node_coord(n), (Int3{i, j, k}));
        EXPECT_TRUE(g.node_in_range({i, j, k}));
        // Position is origin + h * (i, j, k).
        EXPECT_NEAR((g.node_position(n) - (g.origin() + 0.25 * Vec3(double(i), double(j), double(k)))).norm(), 0, kTol);
      }
  seen.clear();
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    const Int3 x = g.cell_coord(c);
    EXPECT_TRUE(g.cell_in_range(x));
    EXPECT_EQ(g.cell_id(x), c);
    EXPECT_TRUE(seen.insert(c).second);
  }
  EXPECT_FALSE(g.node_in_range({4, 0, 0}));
  EXPECT_FALSE(g.node_in_range({0, -1, 0}));
  EXPECT_FALSE(g.cell_in_range({3, 0, 0}));
  EXPECT_FALSE(g.cell_in_range({0, 0, 5}));
  EXPECT_EQ(Grid::base_node(Grid::edge_id(17, 2)), 17);
  EXPECT_EQ(Grid::axis_of(Grid::face_id(17, 1)), 1);
}

TEST(Grid, EdgesAndFacesMatchPositions) {
  const Grid g = small_grid();
  const double h = g.spacing();
  for (GridIndex n = 0; n < g.num_nodes(); ++n) {
    const Int3 c = g.node_coord(n);
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, d = (a + 2) % 3;
      // Edge: exists when the far node is in range.
      Int3 far = c;
      far[a] += 1;
      if (g.node_in_range(far)) {
        const GridIndex e = Grid::edge_id(n, a);
        const auto en = g.edge_nodes(e);
        EXPECT_EQ(en[0], n);
        EXPECT_NEAR((g.node_position(en[1]) - g.node_position(en[0]) - h * unit(a)).norm(), 0, kTol);
        EXPECT_NEAR((g.edge_midpoint(e) - 0.5 * (g.node_position(en[0]) + g.node_position(en[1]))).norm(), 0, kTol);
        // Cells around the edge: each at distance h/sqrt(2) from the edge in the normal plane,
        // in counter-clockwise order about +a.
        const auto ec = g.edge_cells(e);
        double prev_angle = -10;
        int count = 0;
        for (int q = 0; q < 4; ++q) {
          if (ec[q] == kNoGrid) continue;
          ++count;
          const Vec3 r = g.cell_center(ec[q]) - g.edge_midpoint(e);
          EXPECT_NEAR(r[a], 0, kTol);
          EXPECT_NEAR(r.norm(), h / std::sqrt(2.0), kTol);
          // Quadrant q lies at angle 45 + 90 q degrees from +b towards +d.
          const double angle = std::atan2(r[d], r[b]);
          const double expect = (45.0 + 90.0 * q) * M_PI / 180.0;
          EXPECT_NEAR(std::remainder(angle - expect, 2 * M_PI), 0, 1e-9);
          EXPECT_GT(expect, prev_angle);
          prev_angle = expect;
        }
        // Interior edges have four cells.
        bool interior = true;
        for (int o : {b, d})
          if (c[o] == 0 || c[o] == g.cells()[o]) interior = false;
        if (interior) {
          EXPECT_EQ(count, 4);
        }
      }
      // Face: exists when the node is the minimum corner of a square in range.
      Int3 top = c;
      top[b] += 1;
      top[d] += 1;
      if (g.node_in_range(top)) {
        const GridIndex f = Grid::face_id(n, a);
        const auto fn = g.face_nodes(f);
        EXPECT_EQ(fn[0], n);
        std::array<Vec3, 4> p;
        for (int i = 0; i < 4; ++i) p[i] = g.node_position(fn[i]);
        Vec3 centre = Vec3::Zero();
        for (int i = 0; i < 4; ++i) {
          EXPECT_NEAR((p[(i + 1) % 4] - p[i]).norm(), h, kTol);  // a square of side h
          EXPECT_NEAR(p[i][a], p[0][a], kTol);                   // in the plane normal to a
          // Counter-clockwise about +a.
          EXPECT_GT((p[(i + 1) % 4] - p[i]).cross(p[(i + 2) % 4] - p[(i + 1) % 4]).dot(unit(a)), 0);
          centre += 0.25 * p[i];
        }
        EXPECT_NEAR((g.face_center(f) - centre).norm(), 0, kTol);
        // Cells on either side: [0] at -a, [1] at +a.
        const auto fc = g.face_cells(f);
        for (int side = 0; side < 2; ++side) {
          Int3 cell = c;
          if (side == 0) cell[a] -= 1;
          if (!g.cell_in_range(cell)) {
            EXPECT_EQ(fc[side], kNoGrid);
            continue;
          }
          ASSERT_NE(fc[side], kNoGrid);
          const Vec3 expect = centre + (side == 0 ? -0.5 : 0.5) * h * unit(a);
          EXPECT_NEAR((g.cell_center(fc[side]) - expect).norm(), 0, kTol);
        }
      }
    }
  }
}

TEST(Grid, CellNodesAndFaces) {
  const Grid g = small_grid();
  const double h = g.spacing();
  for (GridIndex c = 0; c < g.num_cells(); ++c) {
    const auto nodes = g.cell_nodes(c);
    std::array<Vec3, 8> p;
    for (int i = 0; i < 8; ++i) p[i] = g.node_position(nodes[i]);
    // The minimum corner is node (i,j,k) of the cell, the centre is h/2 further on every axis.
    EXPECT_EQ(g.node_coord(nodes[0]), g.cell_coord(c));
    Vec3 mean = Vec3::Zero();
    for (const Vec3& q : p) mean += q / 8.0;
    EXPECT_NEAR((mean - g.cell_center(c)).norm(), 0, kTol);
    // A cube of side h with positive Jacobian h^3 at every corner (VTK order).
    for (double j : corner_jacobians(p)) EXPECT_NEAR(j, h * h * h, 1e-12);
    // Faces -x, +x, -y, +y, -z, +z: centres at the cell centre -+ h/2 along the axis.
    const auto faces = g.cell_faces(c);
    for (int s = 0; s < 6; ++s) {
      const int a = s / 2;
      EXPECT_EQ(Grid::axis_of(faces[s]), a);
      const Vec3 expect = g.cell_center(c) + (s % 2 ? 0.5 : -0.5) * h * unit(a);
      EXPECT_NEAR((g.face_center(faces[s]) - expect).norm(), 0, kTol);
      const auto fc = g.face_cells(faces[s]);
      EXPECT_EQ(fc[s % 2 ? 0 : 1], c);  // the cell is on the other side of its +face
    }
  }
}

TEST(Grid, NearestNodeAndContainingCellClamp) {
  const Grid g = small_grid();  // origin (-1, .5, 2), h .25, 3x4x5 cells
  EXPECT_EQ(g.nearest_node(Vec3(-1.0 + 0.26, 0.5 + 0.12, 2.0 + 0.9)), (Int3{1, 0, 4}));
  EXPECT_EQ(g.nearest_node(Vec3(-100, 100, 2.0)), (Int3{0, 4, 0}));
  EXPECT_EQ(g.containing_cell(Vec3(-1.0 + 0.26, 0.5 + 0.12, 2.0 + 0.9)), (Int3{1, 0, 3}));
  EXPECT_EQ(g.containing_cell(Vec3(-100, 100, 2.0 + 1.25)), (Int3{0, 3, 4}));
  // Far-away and NaN coordinates clamp instead of overflowing the integer conversion.
  EXPECT_EQ(g.nearest_node(Vec3(1e300, -1e300, 2.0)), (Int3{3, 0, 0}));
  EXPECT_EQ(g.containing_cell(Vec3(1e300, -1e300, 1e300)), (Int3{2, 0, 4}));
  EXPECT_TRUE(g.node_in_range(g.nearest_node(Vec3(std::nan(""), 0, 0))));
  EXPECT_TRUE(g.cell_in_range(g.containing_cell(Vec3(0, std::nan(""), 0))));
}

// --- make_grid -----------------------------------------------------------------------------------

std::vector<Vec3> box_corners(const Vec3& lo, const Vec3& hi) {
  std::vector<Vec3> out;
  for (int c = 0; c < 8; ++c) out.emplace_back(c & 1 ? hi[0] : lo[0], c & 2 ? hi[1] : lo[1], c & 4 ? hi[2] : lo[2]);
  return out;
}

std::vector<Vec3> box_area_normals(const Vec3& size) {
  // Two triangles per face, each half the face area, normals outward.
  std::vector<Vec3> out;
  for (int a = 0; a < 3; ++a) {
    const double area = size[(a + 1) % 3] * size[(a + 2) % 3];
    for (double s : {-1.0, 1.0})
      for (int t = 0; t < 2; ++t) out.push_back(s * 0.5 * area * unit(a));
  }
  return out;
}

TEST(MakeGrid, SizesByCellCount) {
  const auto pts = box_corners(Vec3(0, 0, 0), Vec3(2.0, 1.5, 1.0));
  GridOptions o;
  o.cells = 20;
  o.padding_cells = 2;
  const Grid g = make_grid(pts, {}, o);
  EXPECT_NEAR(g.spacing(), 0.1, 1e-12);
  // Longest side: exactly 20 cells plus padding; the others rounded up, plus padding.
  EXPECT_EQ(g.cells()[0], 20 + 4);
  EXPECT_EQ(g.cells()[1], 15 + 4);
  EXPECT_EQ(g.cells()[2], 10 + 4);
  EXPECT_TRUE(g.transform().is_identity());
  // The model is centred with at least `padding` cells on every side.
  for (int a = 0; a < 3; ++a) {
    const double lo = g.origin()[a], hi = lo + g.spacing() * static_cast<double>(g.cells()[a]);
    const double model_lo = 0.0, model_hi = a == 0 ? 2.0 : a == 1 ? 1.5 : 1.0;
    EXPECT_NEAR(model_lo - lo, hi - model_hi, 1e-9);
    EXPECT_GE(model_lo - lo, 2 * g.spacing() - 1e-9);
  }
}

TEST(MakeGrid, SizesByCellSizeAndFractionalPadding) {
  const auto pts = box_corners(Vec3(-1, -1, -1), Vec3(1.05, 0.3, 2.0));
  GridOptions o;
  o.cell_size = 0.5;
  o.padding_cells = 1.5;  // rounded up to whole cells
  const Grid g = make_grid(pts, {}, o);
  EXPECT_DOUBLE_EQ(g.spacing(), 0.5);
  EXPECT_EQ(g.cells()[0], 5 + 4);  // ceil(2.05 / .5) = 5
  EXPECT_EQ(g.cells()[1], 3 + 4);  // ceil(1.3 / .5) = 3
  EXPECT_EQ(g.cells()[2], 6 + 4);  // 3 / .5 = 6 exactly
  // Every point is inside the grid by at least the padding.
  for (const Vec3& p : pts)
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(p[a] - g.origin()[a], 1.5 * 0.5 - 1e-9);
      EXPECT_GE(g.origin()[a] + 0.5 * static_cast<double>(g.cells()[a]) - p[a], 1.5 * 0.5 - 1e-9);
    }
}

TEST(MakeGrid, FlatModelGetsOneCellThick) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(1, 1, 0)};
  GridOptions o;
  o.cells = 10;
  o.padding_cells = 0;
  const Grid g = make_grid(pts, {}, o);
  EXPECT_EQ(g.cells()[2], 1);
  EXPECT_EQ(g.cells()[0], 10);
}

TEST(MakeGrid, RefusesBadOptionsAndAbsurdSizes) {
  const auto pts = box_corners(Vec3(0, 0, 0), Vec3(1, 1, 1));
  GridOptions none;
  EXPECT_THROW(make_grid(pts, {}, none), InvalidInput);  // neither
  GridOptions both;
  both.cells = 10;
  both.cell_size = 0.1;
  EXPECT_THROW(make_grid(pts, {}, both), InvalidInput);
  GridOptions tiny;
  tiny.cell_size = 1e-9;  // 1e9 cells along a side
  EXPECT_THROW(make_grid(pts, {}, tiny), InvalidInput);
  GridOptions over;
  over.cells = 2000;  // 2002^3 cells > the default limit
  over.padding_cells = 1;
  EXPECT_THROW(make_grid(pts, {}, over), InvalidInput);
  GridOptions limited;
  limited.cells = 100;
  limited.max_cells = 1000;
  EXPECT_THROW(make_grid(pts, {}, limited), InvalidInput);
  GridOptions negative;
  negative.cell_size = -0.5;
  EXPECT_THROW(make_grid(pts, {}, negative), InvalidInput);
  GridOptions pad;
  pad.cells = 4;
  pad.padding_cells = -1;
  EXPECT_THROW(make_grid(pts, {}, pad), InvalidInput);
  GridOptions ok;
  ok.cells = 4;
  EXPECT_THROW(make_grid({}, {}, ok), InvalidInput);
  EXPECT_THROW(make_grid({Vec3(0, 0, 0), Vec3(std::nan(""), 0, 0)}, {}, ok), InvalidInput);
  EXPECT_THROW(make_grid({Vec3(1, 2, 3), Vec3(1, 2, 3)}, {}, ok), InvalidInput);  // zero extent
}

TEST(MakeGrid, EstimateGrowsWithCells) {
  EXPECT_GE(estimate_grid_bytes(1000), 1000u * sizeof(Index));
  EXPECT_EQ(estimate_grid_bytes(2000), 2 * estimate_grid_bytes(1000));
}

// --- alignment -----------------------------------------------------------------------------------

TEST(AligningTransform, KeepsAnAxisAlignedBox) {
  const Vec3 size(2.0, 1.5, 1.0);
  const auto pts = box_corners(Vec3(0.3, -0.2, 1.0), Vec3(0.3, -0.2, 1.0) + size);
  const GridTransform t = aligning_transform(pts, box_area_normals(size));
  EXPECT_TRUE(t.is_identity());
  GridOptions o;
  o.cells = 10;
  o.align = true;
  EXPECT_TRUE(make_grid(pts, box_area_normals(size), o).transform().is_identity());
}

class AlignRotated : public ::testing::TestWithParam<std::tuple<double, double, double, double>> {};

TEST_P(AlignRotated, RecoversTheBox) {
  const auto [deg, ax, ay, az] = GetParam();
  const Vec3 size(2.0, 1.5, 1.0);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(deg * M_PI / 180.0, Vec3(ax, ay, az).normalized()).toRotationMatrix();
  std::vector<Vec3> pts;
  for (const Vec3& p : box_corners(Vec3(-1, 0.5, 2), Vec3(-1, 0.5, 2) + size)) pts.push_back(rot * p + Vec3(5, -3, 1));
  std::vector<Vec3> normals;
  for (const Vec3& n : box_area_normals(size)) normals.push_back(rot * n);

  const GridTransform t = aligning_transform(pts, normals);
  EXPECT_NEAR(t.rotation.determinant(), 1.0, 1e-12);
  EXPECT_NEAR((t.rotation * t.rotation.transpose() - Eigen::Matrix3d::Identity()).norm(), 0, 1e-12);
  Vec3 lo = Vec3::Constant(1e300), hi = -lo;
  for (const Vec3& p : pts) {
    const Vec3 q = t.to_grid(p);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
    EXPECT_NEAR((t.to_model(q) - p).norm(), 0, 1e-12);  // the inverse round-trips
  }
  // The aligned box has the original extents, along the world axes the box followed most.
  const Vec3 ext = hi - lo;
  EXPECT_NEAR(ext[0], size[0], 1e-6);
  EXPECT_NEAR(ext[1], size[1], 1e-6);
  EXPECT_NEAR(ext[2], size[2], 1e-6);
  // The box's faces lie on grid planes: every transformed face normal is a world axis.
  for (const Vec3& n : normals) {
    const Vec3 g = t.vector_to_grid(n).normalized();
    EXPECT_NEAR(g.cwiseAbs().maxCoeff(), 1.0, 1e-9);
  }
  // make_grid uses it: the padded grid holds the aligned box with whole cells along the longest side.
  GridOptions o;
  o.cells = 20;
  o.align = true;
  o.padding_cells = 1;
  const Grid g = make_grid(pts, normals, o);
  EXPECT_NEAR(g.spacing(), 0.1, 1e-6);
  EXPECT_EQ(g.cells()[0], 22);
  EXPECT_EQ(g.cells()[1], 17);
  EXPECT_EQ(g.cells()[2], 12);
}

TEST(AligningTransform, RotatedCubeUsesFaceNormals) {
  // A cube's corner covariance is isotropic (no principal axes): the facet normals decide.
  const Vec3 size(1.0, 1.0, 1.0);
  const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.5, Vec3(1, 1, 0).normalized()).toRotationMatrix();
  std::vector<Vec3> pts, normals;
  for (const Vec3& p : box_corners(Vec3::Zero(), size)) pts.push_back(rot * p);
  for (const Vec3& n : box_area_normals(size)) normals.push_back(rot * n);
  const GridTransform t = aligning_transform(pts, normals);
  Vec3 lo = Vec3::Constant(1e300), hi = -lo;
  for (const Vec3& p : pts) {
    lo = lo.cwiseMin(t.to_grid(p));
    hi = hi.cwiseMax(t.to_grid(p));
  }
  EXPECT_NEAR((hi - lo - size).norm(), 0, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(Rotations, AlignRotated,
                         ::testing::Values(std::make_tuple(25.0, 1.0, 2.0, 3.0), std::make_tuple(10.0, 0.0, 0.0, 1.0),
                                           std::make_tuple(33.0, -1.0, 0.5, 0.2),
                                           std::make_tuple(40.0, 0.3, 1.0, 0.0)));

// plane_snap_shift: the shift of the planes base + k h that puts the most coordinates on a plane.
TEST(PlaneSnapShift, TableOfCases) {
  struct Case {
    std::vector<double> coords;
    double base, h, expected;
  };
  const std::vector<Case> cases = {
      {{}, 0.0, 1.0, 0.0},                           // nothing to snap to
      {{0.3}, 0.0, 1.0, 0.0},                        // one coordinate: planes stay
      {{0.3, 1.3}, 0.0, 1.0, 0.3},                   // two agree modulo h
      {{0.8, 2.8, 0.1}, 0.0, 1.0, -0.2},             // 0.8 -> shift -0.2 (under half a cell)
      {{0.25, 1.25, 0.5, 1.5, 2.5}, 0.0, 1.0, 0.5},  // the offset shared by three wins over two
      {{1.0, 2.0, 0.4, 1.4}, 0.0, 1.0, 0.0},         // a tie: the smaller shift (0) wins
      {{0.35, 0.85, 1.35}, 0.1, 0.5, 0.25},          // base and h other than 0 and 1
      {{0.9999999999, 1.0000000001}, 0.0, 1.0, 0.0}  // the wrap at 1 -> 0 counts as one plane
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(::testing::PrintToString(c.coords));
    EXPECT_NEAR(plane_snap_shift(c.coords, c.base, c.h), c.expected, 1e-9);
  }
}

// points_on_planes / commensurate_cell_size: a cell size that divides the gaps between vertex planes.
TEST(CommensurateCellSize, TableOfCases) {
  struct Case {
    const char* what;
    std::vector<Vec3> points;
    double h_max, h_min, expected;
  };
  auto grid_of = [](std::vector<double> xs, std::vector<double> ys, std::vector<double> zs) {
    std::vector<Vec3> p;
    for (double x : xs)
      for (double y : ys)
        for (double z : zs) p.emplace_back(x, y, z);
    return p;
  };
  const std::vector<Case> cases = {
      {"empty", {}, 0.2, 0.16, 0.2},
      {"already commensurate", grid_of({0, 2, 4}, {0, 2}, {0, 2}), 0.2, 0.16, 0.2},
      {"two_boxes: y faces at 0.5 and 1.5 need 1/6", grid_of({0, 2, 4}, {0, 0.5, 1.5, 2}, {0, 2}), 0.2, 0.16, 1.0 / 6},
      {"no candidate in the range: unchanged", grid_of({0, 1}, {0, 0.37}, {0, 1}), 0.2, 0.19, 0.2},
      {"the largest of the sizes that put all on planes", grid_of({0, 3}, {0, 1.2}, {0, 0.6}), 0.35, 0.1, 0.3},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const CommensurateSize r = commensurate_cell_size(c.points, c.h_max, c.h_min);
    EXPECT_NEAR(r.cell_size, c.expected, 1e-12);
    EXPECT_EQ(r.on_planes, points_on_planes(c.points, r.cell_size));
    EXPECT_GE(r.on_planes, points_on_planes(c.points, c.h_max)) << "never fewer on planes than at h_max";
  }
  // Every vertex coordinate of two_boxes on a plane at 1/6, not at 0.2 (y = 0.5 sits half way).
  const auto tb = grid_of({0, 2, 4}, {0, 0.5, 1.5, 2}, {0, 2});
  EXPECT_EQ(points_on_planes(tb, 1.0 / 6), 3 * tb.size());
  EXPECT_LT(points_on_planes(tb, 0.2), 3 * tb.size());
  // The order of the points does not matter.
  std::vector<Vec3> rev(tb.rbegin(), tb.rend());
  EXPECT_EQ(commensurate_cell_size(rev, 0.2, 0.16).cell_size, commensurate_cell_size(tb, 0.2, 0.16).cell_size);
}

TEST(MakeGrid, PlanesPassThroughTheMostVertices) {
  // A box whose sides are not whole numbers of cells: per axis, one of its two faces (4 vertices
  // each) can lie on a grid plane; the centred grid puts neither there.
  const Vec3 lo(0.13, -0.41, 0.07);
  const auto pts = box_corners(lo, lo + Vec3(1.87, 1.43, 0.97));
  GridOptions o;
  o.cell_size = 0.3;
  auto on_plane = [](const Grid& g, double x, int a) {
    const double f = (x - g.origin()[a]) / g.spacing();
    return std::abs(f - std::round(f)) < 1e-9;
  };
  auto face_on_plane = [&](const Grid& g, int a) { return on_plane(g, lo[a], a) || on_plane(g, pts.back()[a], a); };
  const Grid centred = make_grid(pts, {}, o);
  for (int a = 0; a < 3; ++a) EXPECT_FALSE(face_on_plane(centred, a)) << "the test's box is on the centred planes";
  o.plane_points = pts;
  const Grid g = make_grid(pts, {}, o);
  for (int a = 0; a < 3; ++a) {
    EXPECT_TRUE(face_on_plane(g, a)) << "axis " << a;
    EXPECT_LT(std::abs(g.origin()[a] - centred.origin()[a]), 0.5 * o.cell_size + 1e-12);
  }
  for (const Vec3& p : pts) {  // still inside the grid with padding
    const Int3 n = g.nearest_node(p);
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(n[a], 1);
      EXPECT_LE(n[a], g.cells()[static_cast<std::size_t>(a)] - 1);
    }
  }
  // Without padding the grid grows by one cell where it shifts and still covers the box.
  o.padding_cells = 0;
  const Grid tight = make_grid(pts, {}, o);
  for (const Vec3& p : pts)
    for (int a = 0; a < 3; ++a) {
      EXPECT_GE(p[a] - tight.origin()[a], -1e-9);
      EXPECT_LE(p[a], tight.origin()[a] +
                          tight.spacing() * static_cast<double>(tight.cells()[static_cast<std::size_t>(a)]) + 1e-9);
    }
}

}  // namespace
}  // namespace hexembed
