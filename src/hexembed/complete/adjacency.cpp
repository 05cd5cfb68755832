#include "hexembed/complete/adjacency.hpp"

#include <algorithm>

namespace hexembed {

namespace {

/// Builds a CSR from (row, item) pairs: sorted, duplicates removed.
Csr build(Index rows, std::vector<std::pair<Index, Index>>& pairs) {
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  Csr out;
  out.offsets.assign(static_cast<std::size_t>(rows) + 1, 0);
  for (const auto& [r, i] : pairs) ++out.offsets[static_cast<std::size_t>(r) + 1];
  for (std::size_t r = 0; r < static_cast<std::size_t>(rows); ++r) out.offsets[r + 1] += out.offsets[r];
  out.items.reserve(pairs.size());
  for (const auto& pr : pairs) out.items.push_back(pr.second);
  return out;
}

}  // namespace

Csr node_edge_neighbours(const HexMesh& mesh) {
  std::vector<std::pair<Index, Index>> pairs;
  pairs.reserve(mesh.hexes.size() * 24);
  for (const auto& h : mesh.hexes)
    for (const auto& e : kHexEdges) {
      const Index a = h[static_cast<std::size_t>(e[0])], b = h[static_cast<std::size_t>(e[1])];
      pairs.emplace_back(a, b);
      pairs.emplace_back(b, a);
    }
  return build(mesh.num_nodes(), pairs);
}

Csr node_hexes(const HexMesh& mesh) {
  std::vector<std::pair<Index, Index>> pairs;
  pairs.reserve(mesh.hexes.size() * 8);
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h)
    for (Index n : mesh.hexes[h]) pairs.emplace_back(n, static_cast<Index>(h));
  return build(mesh.num_nodes(), pairs);
}

Csr node_quad_neighbours(const HexMesh& mesh) {
  std::vector<std::pair<Index, Index>> pairs;
  pairs.reserve(mesh.quads.size() * 8);
  for (const auto& q : mesh.quads)
    for (std::size_t k = 0; k < 4; ++k) {
      const Index a = q[k], b = q[(k + 1) % 4];
      pairs.emplace_back(a, b);
      pairs.emplace_back(b, a);
    }
  return build(mesh.num_nodes(), pairs);
}

std::array<Vec3, 8> hex_points(const HexMesh& mesh, Index h) {
  std::array<Vec3, 8> p;
  const auto& hx = mesh.hexes[static_cast<std::size_t>(h)];
  for (std::size_t k = 0; k < 8; ++k) p[k] = mesh.nodes[static_cast<std::size_t>(hx[k])];
  return p;
}

}  // namespace hexembed
