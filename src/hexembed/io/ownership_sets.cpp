#include "hexembed/io/ownership_sets.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <map>
#include <set>
#include <stdexcept>

namespace hexembed {

namespace {

/// A CAD name made safe for solver decks, or the default "<kind>_<id+1>"; unique within its kind.
std::vector<std::string> safe_names(const std::vector<std::string>& cad, Index count, const char* kind) {
  std::vector<std::string> out(static_cast<std::size_t>(count));
  std::set<std::string> used;
  for (Index i = 0; i < count; ++i) {
    std::string n = static_cast<std::size_t>(i) < cad.size() ? cad[static_cast<std::size_t>(i)] : std::string();
    for (char& ch : n)
      if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
    if (!n.empty() && !std::isalpha(static_cast<unsigned char>(n[0]))) n = std::string(kind) + "_" + n;
    if (n.empty()) n = fmt::format("{}_{}", kind, i + 1);
    if (used.count(n)) n = fmt::format("{}_{}", n, i + 1);
    if (n.size() > 32) n = fmt::format("{}_{}", n.substr(0, 20), i + 1);  // Exodus' default name length
    used.insert(n);
    out[static_cast<std::size_t>(i)] = n;
  }
  return out;
}

}  // namespace

OwnershipSets ownership_sets(const HexMesh& mesh) {
  validate_arrays(mesh);
  const MeshTopology& t = mesh.topology;
  OwnershipSets out;
  // Step 1: blocks and element numbers.
  out.block_hexes.resize(static_cast<std::size_t>(t.num_volumes()));
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h)
    out.block_hexes[static_cast<std::size_t>(mesh.hex_volume[h])].push_back(static_cast<Index>(h));
  out.element_of_hex.assign(mesh.hexes.size(), kNone);
  Index next = 0;
  for (const auto& b : out.block_hexes)
    for (Index h : b) out.element_of_hex[static_cast<std::size_t>(h)] = next++;
  // Step 2: side pairs: each quad's hex on the chosen side, found by its sorted node key.
  std::map<std::array<Index, 4>, std::vector<std::array<Index, 2>>> face_of;  // key -> (hex, face)
  std::vector<char> boundary_nodes(mesh.nodes.size(), 0);
  for (const auto& q : mesh.quads)
    for (Index n : q) boundary_nodes[static_cast<std::size_t>(n)] = 1;
  for (std::size_t h = 0; h < mesh.hexes.size(); ++h) {
    const auto& hex = mesh.hexes[h];
    for (std::size_t f = 0; f < 6; ++f) {
      std::array<Index, 4> k{};
      bool on = true;
      for (std::size_t c = 0; c < 4; ++c) {
        k[c] = hex[static_cast<std::size_t>(kHexFaces[f][c])];
        on = on && boundary_nodes[static_cast<std::size_t>(k[c])];
      }
      if (!on) continue;
      std::sort(k.begin(), k.end());
      face_of[k].push_back({static_cast<Index>(h), static_cast<Index>(f)});
    }
  }
  out.surface_sides.resize(static_cast<std::size_t>(t.num_surfaces()));
  for (std::size_t q = 0; q < mesh.quads.size(); ++q) {
    const Index s = mesh.quad_surface[q];
    const auto sv = t.surface_volumes[static_cast<std::size_t>(s)];
    const Index side = sv[0] != kNone ? sv[0] : sv[1];
    std::array<Index, 4> k = mesh.quads[q];
    std::sort(k.begin(), k.end());
    auto it = face_of.find(k);
    bool found = false;
    if (it != face_of.end())
      for (const auto& hf : it->second)
        if (mesh.hex_volume[static_cast<std::size_t>(hf[0])] == side) {
          out.surface_sides[static_cast<std::size_t>(s)].push_back(hf);
          found = true;
          break;
        }
    if (!found) throw std::logic_error(fmt::format("ownership_sets: quad {} of surface {} is no face of a hex of volume {}", q, s, side));
  }
  // Step 3: node sets.
  out.curve_nodes.resize(static_cast<std::size_t>(t.num_curves()));
  for (std::size_t l = 0; l < mesh.lines.size(); ++l) {
    auto& v = out.curve_nodes[static_cast<std::size_t>(mesh.line_curve[l])];
    v.push_back(mesh.lines[l][0]);
    v.push_back(mesh.lines[l][1]);
  }
  for (auto& v : out.curve_nodes) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  out.vertex_node = mesh.vertex_node;
  out.vertex_node.resize(static_cast<std::size_t>(t.num_vertices), kNone);
  // Step 4: names.
  out.volume_names = safe_names(t.volume_names, t.num_volumes(), "volume");
  out.surface_names = safe_names(t.surface_names, t.num_surfaces(), "surface");
  out.curve_names = safe_names(t.curve_names, t.num_curves(), "curve");
  out.vertex_names = safe_names(t.vertex_names, t.num_vertices, "vertex");
  return out;
}

}  // namespace hexembed
