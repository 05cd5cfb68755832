#include "hexembed/quality/inverted_regions.hpp"

#include "hexembed/core/disjoint_sets.hpp"

#include <algorithm>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace hexembed {

namespace {

/// The regions of the hexes for which `bad(scaled Jacobian)` holds; `what` names the caller.
template <class Bad>
std::vector<InvertedRegion> regions_of(const HexMesh& mesh, const std::vector<double>& scaled_jacobian, Bad is_bad,
                                       const char* what) {
  if (scaled_jacobian.size() != mesh.hexes.size())
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(scaled_jacobian.size()) +
                                " scaled Jacobians for " + std::to_string(mesh.hexes.size()) + " hexes");
  // Step 1: the bad hexes, joined when they share a node.
  std::vector<Index> bad;
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h)
    if (is_bad(scaled_jacobian[h])) bad.push_back(static_cast<Index>(h));
  DisjointSets sets(bad.size());
  std::unordered_map<Index, Index> first_at;  // node -> first inverted hex (position in `bad`) using it
  for (std::size_t i = 0; i < bad.size(); ++i)
    for (Index n : mesh.hexes[static_cast<std::size_t>(bad[i])]) {
      auto [it, fresh] = first_at.emplace(n, static_cast<Index>(i));
      if (!fresh) sets.unite(static_cast<Index>(i), it->second);
    }

  // Step 2: per region its hexes (in index order), then its figures.
  std::map<Index, std::vector<Index>> members;  // root -> hexes
  for (std::size_t i = 0; i < bad.size(); ++i) members[sets.find(static_cast<Index>(i))].push_back(bad[i]);
  std::vector<InvertedRegion> out;
  std::vector<Index> first;  // per region its smallest hex, for the order of equal sizes
  for (const auto& [r, hexes] : members) {
    InvertedRegion reg;
    reg.hexes = static_cast<std::int64_t>(hexes.size());
    reg.worst = 1.0;
    std::map<Index, int> volumes;
    std::map<std::pair<Dim, Index>, int> owners;  // B-Rep owner (vertices first) -> node count
    for (Index h : hexes) {
      if (reg.worst_hex == kNone || scaled_jacobian[static_cast<std::size_t>(h)] < reg.worst) {
        reg.worst = scaled_jacobian[static_cast<std::size_t>(h)];
        reg.worst_hex = h;
      }
      ++volumes[mesh.hex_volume[static_cast<std::size_t>(h)]];
      Vec3 c = Vec3::Zero();
      for (Index n : mesh.hexes[static_cast<std::size_t>(h)]) {
        c += mesh.nodes[static_cast<std::size_t>(n)];
        const EntityRef o = mesh.node_owner[static_cast<std::size_t>(n)];
        if (o.dim == Dim::Vertex || o.dim == Dim::Curve || o.dim == Dim::Surface) ++owners[{o.dim, o.id}];
      }
      reg.centre += c / 8.0;
    }
    reg.centre /= static_cast<double>(hexes.size());
    reg.volume = std::max_element(volumes.begin(), volumes.end(), [](const auto& a, const auto& b) {
                   return a.second < b.second;  // the first of the largest: the smallest id on a tie
                 })->first;
    reg.at = EntityRef{Dim::Volume, reg.volume};
    if (!owners.empty()) {
      const Dim lowest = owners.begin()->first.first;  // Dim's order: vertex, curve, surface
      int best = -1;
      for (const auto& [key, count] : owners)
        if (key.first == lowest && count > best) {
          best = count;
          reg.at = EntityRef{lowest, key.second};
        }
    }
    out.push_back(reg);
    first.push_back(hexes.front());
  }

  // Step 3: largest first, then by smallest hex.
  std::vector<std::size_t> order(out.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return out[a].hexes != out[b].hexes ? out[a].hexes > out[b].hexes : first[a] < first[b];
  });
  std::vector<InvertedRegion> sorted;
  sorted.reserve(order.size());
  for (std::size_t i : order) sorted.push_back(out[i]);
  return sorted;
}

}  // namespace

std::vector<InvertedRegion> inverted_regions(const HexMesh& mesh, const std::vector<double>& scaled_jacobian) {
  return regions_of(
      mesh, scaled_jacobian, [](double v) { return v <= 0.0; }, "inverted_regions");
}

std::vector<InvertedRegion> low_quality_regions(const HexMesh& mesh, const std::vector<double>& scaled_jacobian,
                                                double below) {
  return regions_of(
      mesh, scaled_jacobian, [below](double v) { return v < below; }, "low_quality_regions");
}

}  // namespace hexembed
