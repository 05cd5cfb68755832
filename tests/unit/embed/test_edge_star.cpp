#include "hexembed/embed/edge_star.hpp"

#include <gtest/gtest.h>

#include <set>

using namespace hexembed;

TEST(EdgeStar, FacesLieBetweenConsecutiveCellsAndContainTheEdge) {
  const Grid grid(Vec3(0.5, -1, 2), 0.25, {5, 6, 7});
  for (int axis = 0; axis < 3; ++axis) {
    const GridIndex e = Grid::edge_id(grid.node_id(2, 3, 3), axis);
    const auto cells = grid.edge_cells(e);
    const auto faces = edge_faces(grid, e);
    for (int k = 0; k < 4; ++k) {
      const GridIndex f = faces[static_cast<std::size_t>(k)];
      ASSERT_NE(f, kNoGrid);
      // The face separates quadrant k-1 from quadrant k.
      const auto fc = grid.face_cells(f);
      const std::set<GridIndex> got(fc.begin(), fc.end());
      const std::set<GridIndex> want{cells[static_cast<std::size_t>((k + 3) % 4)], cells[static_cast<std::size_t>(k)]};
      EXPECT_EQ(got, want) << "axis " << axis << " face " << k;
      // The edge is one of the face's four edges, found back by index.
      const auto fe = face_edges(grid, f);
      EXPECT_NE(std::find(fe.begin(), fe.end(), e), fe.end());
      EXPECT_EQ(face_index_at_edge(grid, e, f), k);
      // Face k points from the edge at angle 90k degrees about +axis, starting at +b.
      const int b = (axis + 1) % 3, c = (axis + 2) % 3;
      const Vec3 d = grid.face_center(f) - grid.edge_midpoint(e);
      const double expect_b[4] = {1, 0, -1, 0}, expect_c[4] = {0, 1, 0, -1};
      EXPECT_NEAR(d[b], 0.5 * grid.spacing() * expect_b[k], 1e-12);
      EXPECT_NEAR(d[c], 0.5 * grid.spacing() * expect_c[k], 1e-12);
    }
  }
}

TEST(EdgeStar, FacesOffTheGridAreNone) {
  const Grid grid(Vec3::Zero(), 1.0, {2, 2, 2});
  const GridIndex e = Grid::edge_id(grid.node_id(0, 0, 0), 0);
  const auto faces = edge_faces(grid, e);
  EXPECT_NE(faces[0], kNoGrid);
  EXPECT_NE(faces[1], kNoGrid);
  EXPECT_EQ(faces[2], kNoGrid);
  EXPECT_EQ(faces[3], kNoGrid);
}
