// Tests of core/disjoint_sets.hpp: unions join sets, the smallest member is the root whatever the
// order of the unions.

#include "hexembed/core/disjoint_sets.hpp"

#include <gtest/gtest.h>

namespace hexembed {
namespace {

TEST(DisjointSets, TheSmallestMemberIsTheRootWhateverTheOrder) {
  DisjointSets a(6), b(6);
  a.unite(4, 5);
  a.unite(5, 2);
  a.unite(0, 1);
  b.unite(2, 5);
  b.unite(1, 0);
  b.unite(5, 4);
  for (Index i = 0; i < 6; ++i) EXPECT_EQ(a.find(i), b.find(i)) << i;
  EXPECT_EQ(a.find(5), 2);
  EXPECT_EQ(a.find(4), 2);
  EXPECT_EQ(a.find(1), 0);
  EXPECT_EQ(a.find(3), 3);  // untouched: alone
  a.unite(3, 1);
  EXPECT_EQ(a.find(3), 0);
  a.unite(2, 2);  // a set with itself: nothing changes
  EXPECT_EQ(a.find(4), 2);
}

}  // namespace
}  // namespace hexembed
