// Tests of embed/embedding.cpp: dense cell storage, collision-free sparse claims, sorted views.

#include "hexembed/core/errors.hpp"
#include "hexembed/embed/embedding.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace hexembed {
namespace {

Grid grid_4() { return Grid(Vec3::Zero(), 1.0, {4, 3, 2}); }

TEST(Embedding, CellsStartUnowned) {
  Embedding e(grid_4());
  EXPECT_EQ(e.cell_owners().size(), 24u);
  EXPECT_EQ(e.count_owned_cells(), 0);
  EXPECT_TRUE(std::all_of(e.cell_owners().begin(), e.cell_owners().end(), [](VolumeId v) { return v == kNone; }));
  e.set_cell_owner(5, 2);
  e.set_cell_owner(7, 0);
  EXPECT_EQ(e.cell_owner(5), 2);
  EXPECT_EQ(e.count_owned_cells(), 2);
  e.cell_owners()[7] = kNone;
  EXPECT_EQ(e.count_owned_cells(), 1);
  EXPECT_EQ(e.grid().num_cells(), 24);
}

TEST(Embedding, ClaimsAreCollisionFree) {
  Embedding e(grid_4());
  EXPECT_TRUE(e.claim_node(10, 3));
  EXPECT_TRUE(e.claim_node(10, 3));   // same owner again: fine
  EXPECT_FALSE(e.claim_node(10, 4));  // another owner: refused, unchanged
  EXPECT_EQ(e.node_owner(10), 3);
  EXPECT_EQ(e.node_owner(11), kNone);
  EXPECT_TRUE(e.claim_edge(30, 1));
  EXPECT_FALSE(e.claim_edge(30, 2));
  EXPECT_EQ(e.edge_owner(30), 1);
  EXPECT_TRUE(e.claim_face(30, 7));  // faces and edges are separate id spaces
  EXPECT_EQ(e.face_owner(30), 7);
  EXPECT_FALSE(e.claim_face(30, 0));
  e.release_face(30);
  EXPECT_EQ(e.face_owner(30), kNone);
  EXPECT_TRUE(e.claim_face(30, 0));
  e.release_node(10);
  EXPECT_TRUE(e.claim_node(10, 4));
  e.release_edge(30);
  EXPECT_TRUE(e.edge_owners().empty());
}

TEST(Embedding, SortedViewsAreSortedAndComplete) {
  Embedding e(grid_4());
  const std::vector<GridIndex> ids = {57, 3, 88, 12, 0, 41};
  for (std::size_t i = 0; i < ids.size(); ++i) {
    e.claim_node(ids[i], static_cast<Index>(i));
    e.claim_edge(ids[i], static_cast<Index>(i));
    e.claim_face(ids[i], static_cast<Index>(i));
  }
  for (const auto& view : {e.sorted_nodes(), e.sorted_edges(), e.sorted_faces()}) {
    ASSERT_EQ(view.size(), ids.size());
    EXPECT_TRUE(std::is_sorted(view.begin(), view.end()));
    for (const auto& [id, owner] : view) EXPECT_EQ(ids[static_cast<std::size_t>(owner)], id);
  }
}

TEST(Embedding, RefusesAGridTheMachineCannotHold) {
  // 10^12 cells * 4 bytes: far beyond any test machine.
  EXPECT_THROW(Embedding(Grid(Vec3::Zero(), 1.0, {10000, 10000, 10000})), ResourceError);
}

}  // namespace
}  // namespace hexembed
