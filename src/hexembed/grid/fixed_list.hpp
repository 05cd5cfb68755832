#pragma once
/// @file fixed_list.hpp
/// A list of at most N trivially copyable items held inline (no allocation): what the grid's
/// adjacency queries return for the variable-length neighbourhoods of a node or an edge (6 edges at
/// a Cartesian node, more or fewer at a transition node of an adaptive grid).

#include <array>
#include <cstddef>
#include <stdexcept>

namespace hexembed {

/// Up to N items of T in insertion order. Throws std::logic_error when more than N are pushed (a
/// grid whose neighbourhoods exceed the capacity the queries were declared with: a bug).
template <class T, std::size_t N>
class FixedList {
 public:
  void push_back(const T& x) {
    if (size_ == N) throw std::logic_error("FixedList: capacity exceeded (a grid neighbourhood larger than supported)");
    items_[size_++] = x;
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  [[nodiscard]] const T& operator[](std::size_t i) const { return items_[i]; }
  [[nodiscard]] T& operator[](std::size_t i) { return items_[i]; }
  [[nodiscard]] const T* begin() const { return items_.data(); }
  [[nodiscard]] const T* end() const { return items_.data() + size_; }
  [[nodiscard]] T* begin() { return items_.data(); }
  [[nodiscard]] T* end() { return items_.data() + size_; }
  [[nodiscard]] const T& back() const { return items_[size_ - 1]; }

 private:
  std::array<T, N> items_{};
  std::size_t size_ = 0;
};

}  // namespace hexembed
