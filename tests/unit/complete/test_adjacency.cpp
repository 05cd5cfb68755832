// Tests of complete/adjacency.cpp: the CSR lists of a structured box against counts known by hand.
#include "hexembed/complete/adjacency.hpp"
#include "hexembed/mesh/structured.hpp"

#include <gtest/gtest.h>

namespace hexembed {
namespace {

TEST(Adjacency, StructuredBoxCounts) {
  const HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(2, 2, 2), {2, 2, 2});  // 27 nodes
  const Csr e = node_edge_neighbours(m), h = node_hexes(m), q = node_quad_neighbours(m);
  ASSERT_EQ(e.rows(), 27);
  // Node (i, j, k) is i + 3 (j + 3 k): a corner has 3 edge neighbours and 1 hex, the centre 6 and 8.
  EXPECT_EQ(e.row(0).size(), 3u);
  EXPECT_EQ(h.row(0).size(), 1u);
  EXPECT_EQ(e.row(13).size(), 6u);
  EXPECT_EQ(h.row(13).size(), 8u);
  // Boundary graph: a face-centre node has 4 quad neighbours, the centre none, a corner 3.
  EXPECT_EQ(q.row(4).size(), 4u);  // (1,1,0)
  EXPECT_EQ(q.row(13).size(), 0u);
  EXPECT_EQ(q.row(0).size(), 3u);
  // Rows are sorted and symmetric.
  for (Index n = 0; n < e.rows(); ++n) {
    const auto r = e.row(n);
    EXPECT_TRUE(std::is_sorted(r.begin(), r.end()));
    for (Index o : r) {
      const auto back = e.row(o);
      EXPECT_TRUE(std::binary_search(back.begin(), back.end(), n));
    }
  }
}

}  // namespace
}  // namespace hexembed
