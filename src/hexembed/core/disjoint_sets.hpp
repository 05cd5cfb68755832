#pragma once
/// @file disjoint_sets.hpp
/// Union-find over the integers 0..n-1 (path halving). The smaller root wins a union, so a set's
/// root is its smallest member and results built from roots do not depend on the order of unions.

#include "hexembed/core/types.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

namespace hexembed {

/// Disjoint sets of 0..n-1, each starting alone.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), Index{0}); }
  /// The root of x's set: its smallest member.
  Index find(Index x) {
    while (parent_[static_cast<std::size_t>(x)] != x) {
      const Index p = parent_[static_cast<std::size_t>(parent_[static_cast<std::size_t>(x)])];
      parent_[static_cast<std::size_t>(x)] = p;
      x = p;
    }
    return x;
  }
  /// Joins the sets of a and b.
  void unite(Index a, Index b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
  }

 private:
  std::vector<Index> parent_;
};

}  // namespace hexembed
