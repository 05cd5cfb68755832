#pragma once
/// @file adjacency.hpp
/// Compressed adjacency lists of a hex mesh used by projection and smoothing: node -> nodes along
/// hex edges, node -> incident hexes, and per surface the node -> nodes along its quads' edges.

#include "hexembed/mesh/hex_mesh.hpp"

#include <array>
#include <span>
#include <vector>

namespace hexembed {

/// A CSR list: the items of row i are items[offsets[i] .. offsets[i+1]), sorted and unique.
struct Csr {
  std::vector<std::int64_t> offsets{0};
  std::vector<Index> items;
  [[nodiscard]] std::span<const Index> row(Index i) const {
    const auto a = static_cast<std::size_t>(offsets[static_cast<std::size_t>(i)]);
    const auto b = static_cast<std::size_t>(offsets[static_cast<std::size_t>(i) + 1]);
    return {items.data() + a, b - a};
  }
  [[nodiscard]] Index rows() const { return static_cast<Index>(offsets.size()) - 1; }
};

/// Node -> nodes joined to it by a hex edge.
Csr node_edge_neighbours(const HexMesh& mesh);
/// Node -> hexes using it.
Csr node_hexes(const HexMesh& mesh);
/// Node -> nodes joined to it by an edge of a quad (the boundary graph; rows of interior nodes are
/// empty).
Csr node_quad_neighbours(const HexMesh& mesh);

/// The 8 corner positions of hex h (model units), in the mesh's corner order.
std::array<Vec3, 8> hex_points(const HexMesh& mesh, Index h);

}  // namespace hexembed
