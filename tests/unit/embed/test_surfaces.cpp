// Front rules of the surface stage (paper 4.3, Fig. 11) and the manifold criterion of the repair.
#include "hexembed/embed/surfaces.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <bitset>

using namespace hexembed;

namespace {

/// Face-connected components of a set of octants, counted independently of the library.
int components(unsigned mask) {
  int count = 0;
  unsigned seen = 0;
  for (int s = 0; s < 8; ++s) {
    if (!(mask >> s & 1u) || (seen >> s & 1u)) continue;
    ++count;
    unsigned frontier = 1u << s;
    seen |= frontier;
    while (frontier) {
      unsigned next = 0;
      for (int o = 0; o < 8; ++o)
        if (frontier >> o & 1u)
          for (int a = 0; a < 3; ++a) {
            const int p = o ^ (1 << a);
            if ((mask >> p & 1u) && !(seen >> p & 1u)) next |= 1u << p;
          }
      seen |= next;
      frontier = next;
    }
  }
  return count;
}

Grid small_grid() { return Grid(Vec3::Zero(), 1.0, {4, 4, 4}); }

}  // namespace

/// The manifold test on the block of an interior node of the uniform grid.
bool manifold_octants(unsigned mask) {
  const Grid grid = small_grid();
  return manifold_block(cell_block(BaseGrid(grid), grid.node_id(2, 2, 2)), mask);
}

TEST(ManifoldOctants, MatchesConnectivityOfBothSidesForAll256Blocks) {
  for (unsigned m = 0; m < 256; ++m) {
    const bool expected = m == 0 || m == 255 || (components(m) == 1 && components(~m & 0xFFu) == 1);
    EXPECT_EQ(manifold_octants(m), expected) << std::bitset<8>(m);
  }
}

TEST(ManifoldOctants, BlockCellsAreTheOctantsAndTheirFaceNeighbours) {
  const Grid grid = small_grid();
  const BaseGrid base(grid);
  const CellBlock b = cell_block(base, grid.node_id(2, 2, 2));
  ASSERT_EQ(b.cells.size(), 8u);
  for (std::size_t i = 0; i < 8; ++i)
    for (std::size_t j = 0; j < 8; ++j) {
      // Independent: two cells share a face when exactly 4 of their corners agree.
      const auto ci = grid.cell_nodes(b.cells[i]), cj = grid.cell_nodes(b.cells[j]);
      int shared = 0;
      for (GridIndex x : ci) shared += static_cast<int>(std::count(cj.begin(), cj.end(), x));
      EXPECT_EQ(((b.adjacency[i] >> j) & 1u) == 1u, i != j && shared == 4) << i << " " << j;
    }
}

TEST(ManifoldOctants, ThePapersForbiddenConfigurations) {
  // Two cells diagonal about a grid edge (M0 and M1 only): a non-manifold edge.
  EXPECT_FALSE(manifold_octants(0b00001001));  // octants 0 (---) and 3 (++-)
  // Two cells touching at the node only: a non-manifold node.
  EXPECT_FALSE(manifold_octants(0b10000001));  // octants 0 (---) and 7 (+++)
  // One cell, a slab, a corner of three: all manifold.
  EXPECT_TRUE(manifold_octants(0b00000001));
  EXPECT_TRUE(manifold_octants(0b00001111));
  EXPECT_TRUE(manifold_octants(0b00001011));
  // Seven of eight (a concave corner) is manifold; the complement of a diagonal pair is not.
  EXPECT_TRUE(manifold_octants(0b01111111));
  EXPECT_FALSE(manifold_octants(~0b10000001u & 0xFFu));
}

TEST(FrontStep, DownForwardUpAsTheCellsAroundTheEdgeImply) {
  const Grid grid = small_grid();
  const GridIndex edge = Grid::edge_id(grid.node_id(1, 2, 2), 0);  // along x at y = z = 2
  const auto cells = grid.edge_cells(edge);                        // quadrants (+y+z), (-y+z), (-y-z), (+y-z)
  const EdgeRing faces = BaseGrid(grid).edge_faces(edge);          // face k between quadrants k-1 and k
  // The current face: face 0 (towards +y), between quadrant 3 (outside) and quadrant 0 (inside).
  struct Case {
    std::array<bool, 4> in;
    FrontMove move;
    int next_face;
  };
  const Case cases[] = {
      {{true, false, false, false}, FrontMove::Down, 1},    // convex corner: no new cell
      {{true, true, false, false}, FrontMove::Forward, 2},  // plane: one more cell (quadrant 1)
      {{true, true, true, false}, FrontMove::Up, 3},        // concave corner: two more cells
  };
  for (const Case& c : cases) {
    Embedding emb(grid);
    for (int q = 0; q < 4; ++q)
      emb.set_cell_owner(cells[static_cast<std::size_t>(q)], c.in[static_cast<std::size_t>(q)] ? 0 : kExcluded);
    FrontMove move = FrontMove::None;
    const GridIndex next = front_step(emb, edge, faces[0], 0, &move);
    EXPECT_EQ(move, c.move);
    EXPECT_EQ(next, faces[static_cast<std::size_t>(c.next_face)]);
    // Walking the other way round gets back to the face we came from.
    FrontMove back = FrontMove::None;
    EXPECT_EQ(front_step(emb, edge, next, 0, &back), faces[0]);
    EXPECT_EQ(back, c.move);
  }
}

TEST(FrontStep, NotABoundaryFaceGivesNoMove) {
  const Grid grid = small_grid();
  const GridIndex edge = Grid::edge_id(grid.node_id(1, 2, 2), 0);
  Embedding emb(grid);
  for (GridIndex c : grid.edge_cells(edge)) emb.set_cell_owner(c, 0);
  FrontMove move = FrontMove::Up;
  EXPECT_EQ(front_step(emb, edge, BaseGrid(grid).edge_faces(edge)[0], 0, &move), kNoGrid);
  EXPECT_EQ(move, FrontMove::None);
}

TEST(BoundaryRun, OneToThreeContiguousCellsOnly) {
  const Grid grid = small_grid();
  const GridIndex edge = Grid::edge_id(grid.node_id(2, 2, 1), 2);  // along z
  const auto cells = grid.edge_cells(edge);
  for (unsigned m = 0; m < 16; ++m) {
    Embedding emb(grid);
    for (int q = 0; q < 4; ++q) emb.set_cell_owner(cells[static_cast<std::size_t>(q)], (m >> q & 1u) ? 0 : kExcluded);
    int first = -1, count = -1;
    const bool ok = boundary_run(emb, edge, 0, &first, &count);
    const int n = std::bitset<4>(m).count();
    const bool diagonal = m == 0b0101 || m == 0b1010;
    EXPECT_EQ(ok, n >= 1 && n <= 3 && !diagonal) << std::bitset<4>(m);
    if (ok) {
      EXPECT_EQ(count, n);
      for (int k = 0; k < count; ++k) EXPECT_TRUE(m >> ((first + k) % 4) & 1u) << "run starts at the first cell";
      EXPECT_FALSE(m >> ((first + 3) % 4) & 1u) << "the cell before the run is outside";
    }
  }
}
