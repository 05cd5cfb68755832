// The grid view the embedding runs on (grid/base_grid.hpp), on the uniform grid: its adjacency
// against Grid's own ids and positions.
#include "hexembed/grid/base_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

using namespace hexembed;

TEST(BaseGrid, EdgeFacesLieBetweenConsecutiveCellsAndContainTheEdge) {
  const Grid grid(Vec3(0.5, -1, 2), 0.25, {5, 6, 7});
  const BaseGrid base(grid);
  for (int axis = 0; axis < 3; ++axis) {
    const GridIndex e = Grid::edge_id(grid.node_id(2, 3, 3), axis);
    const EdgeRing cells = base.edge_cells(e);
    const EdgeRing faces = base.edge_faces(e);
    ASSERT_EQ(cells.size(), 4u);
    ASSERT_EQ(faces.size(), 4u);
    for (std::size_t k = 0; k < 4; ++k) {
      const GridIndex f = faces[k];
      ASSERT_NE(f, kNoGrid);
      // The face separates cell k-1 from cell k.
      const auto fc = base.face_cells(f);
      const std::set<GridIndex> got(fc.begin(), fc.end());
      const std::set<GridIndex> want{cells[(k + 3) % 4], cells[k]};
      EXPECT_EQ(got, want) << "axis " << axis << " face " << k;
      // The edge is one of the face's four edges.
      const auto fe = base.face_edges(f);
      EXPECT_NE(std::find(fe.begin(), fe.end(), e), fe.end());
      // Face k points from the edge at angle 90k degrees about +axis, starting at +b.
      const int b = (axis + 1) % 3, c = (axis + 2) % 3;
      const Vec3 d = base.face_center(f) - base.edge_midpoint(e);
      const double expect_b[4] = {1, 0, -1, 0}, expect_c[4] = {0, 1, 0, -1};
      EXPECT_NEAR(d[b], 0.5 * grid.spacing() * expect_b[k], 1e-12);
      EXPECT_NEAR(d[c], 0.5 * grid.spacing() * expect_c[k], 1e-12);
    }
  }
}

TEST(BaseGrid, FacesOffTheGridAreNone) {
  const Grid grid(Vec3::Zero(), 1.0, {2, 2, 2});
  const BaseGrid base(grid);
  const GridIndex e = Grid::edge_id(grid.node_id(0, 0, 0), 0);
  const EdgeRing faces = base.edge_faces(e);
  EXPECT_NE(faces[0], kNoGrid);
  EXPECT_NE(faces[1], kNoGrid);
  EXPECT_EQ(faces[2], kNoGrid);
  EXPECT_EQ(faces[3], kNoGrid);
}

TEST(BaseGrid, FaceEdgesJoinTheFaceNodes) {
  const Grid grid(Vec3::Zero(), 1.0, {3, 3, 3});
  const BaseGrid base(grid);
  for (int axis = 0; axis < 3; ++axis) {
    const GridIndex f = Grid::face_id(grid.node_id(1, 1, 1), axis);
    const auto fn = base.face_nodes(f);
    std::set<std::set<GridIndex>> want;
    for (std::size_t i = 0; i < 4; ++i) want.insert({fn[i], fn[(i + 1) % 4]});
    std::set<std::set<GridIndex>> got;
    for (GridIndex e : base.face_edges(f)) {
      const auto en = base.edge_nodes(e);
      got.insert({en[0], en[1]});
    }
    EXPECT_EQ(got, want);
    EXPECT_NEAR((base.face_normal(f) - Vec3::Unit(axis)).norm(), 0.0, 0.0);
  }
}

TEST(BaseGrid, NodeEdgesCellsAndTravelCodes) {
  const Grid grid(Vec3(1, 2, 3), 0.5, {3, 4, 5});
  const BaseGrid base(grid);
  const GridIndex n = grid.node_id(1, 2, 3);
  const NodeEdges edges = base.node_edges(n);
  ASSERT_EQ(edges.size(), 6u);
  for (std::size_t d = 0; d < 6; ++d) {
    const GridIndex e = edges[d];
    const GridIndex m = base.other_node(e, n);
    // Direction d: +x, -x, +y, -y, +z, -z.
    Vec3 want = Vec3::Zero();
    want[static_cast<int>(d / 2)] = d % 2 == 0 ? 1.0 : -1.0;
    EXPECT_EQ(base.edge_direction(e, n), want);
    EXPECT_NEAR((base.node_position(m) - base.node_position(n) - 0.5 * want).norm(), 0.0, 1e-12);
    EXPECT_EQ(base.edge_between(n, m), e);
    EXPECT_EQ(base.edge_between(m, n), e);
    // Arriving at m along e is travelling in direction d; arriving at n, the opposite one.
    EXPECT_EQ(base.travel_code(e, m), static_cast<int>(d));
    EXPECT_EQ(base.travel_code(e, n), static_cast<int>(d ^ 1));
  }
  EXPECT_EQ(base.edge_between(n, grid.node_id(2, 3, 3)), kNoGrid);
  // The corner node has the 3 positive edges only.
  EXPECT_EQ(base.node_edges(grid.node_id(0, 0, 0)).size(), 3u);
  // Cells at a node: octant order, bit a = positive side of axis a.
  const NodeCells cells = base.node_cells(n);
  ASSERT_EQ(cells.size(), 8u);
  for (std::size_t o = 0; o < 8; ++o) {
    const Vec3 d = base.cell_center(cells[o]) - base.node_position(n);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(d[a] > 0, ((o >> a) & 1) == 1);
  }
  const NodeCells corner = base.node_cells(grid.node_id(0, 0, 0));
  EXPECT_EQ(std::count(corner.begin(), corner.end(), kNoGrid), 7);
}

TEST(BaseGrid, NodesAroundIsTheClampedLatticeBox) {
  const Grid grid(Vec3::Zero(), 1.0, {4, 4, 4});
  const BaseGrid base(grid);
  bool whole = true;
  const auto around = base.nodes_around(grid.node_id(2, 2, 2), 1, &whole);
  EXPECT_EQ(around.size(), 27u);
  EXPECT_FALSE(whole);
  EXPECT_TRUE(std::is_sorted(around.begin(), around.end()));
  for (GridIndex m : around)
    EXPECT_LE((base.node_position(m) - base.node_position(grid.node_id(2, 2, 2))).lpNorm<Eigen::Infinity>(), 1.0);
  const auto edge = base.nodes_around(grid.node_id(0, 0, 0), 1, &whole);
  EXPECT_EQ(edge.size(), 8u);
  (void)base.nodes_around(grid.node_id(2, 2, 2), 2, &whole);
  EXPECT_TRUE(whole);
  EXPECT_EQ(base.nearest_node(Vec3(1.2, 2.7, 0.4)), grid.node_id(1, 3, 0));
  EXPECT_EQ(base.containing_cell(Vec3(1.2, 2.7, 0.4)), grid.cell_id(1, 2, 0));
}
