#include "hexembed/io/inp.hpp"

#include "hexembed/core/atomic_file.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/io/ownership_sets.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <set>
#include <string>

namespace hexembed {

namespace {

constexpr std::array<std::pair<InpElement, std::string_view>, 3> kElements = {
    {{InpElement::C3D8, "C3D8"}, {InpElement::C3D8I, "C3D8I"}, {InpElement::C3D8R, "C3D8R"}}};

}  // namespace

std::string_view inp_element_name(InpElement element) {
  for (const auto& [e, name] : kElements)
    if (e == element) return name;
  return "C3D8";
}

InpElement parse_inp_element(std::string_view name) {
  std::string upper(name);
  std::transform(upper.begin(), upper.end(), upper.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  for (const auto& [e, n] : kElements)
    if (n == upper) return e;
  throw InvalidInput(fmt::format("INP element type '{}': not one of C3D8, C3D8I, C3D8R", name));
}

int abaqus_face_of_face(int f) {
  // kHexFaces (0-based corners): {0,3,2,1} {4,5,6,7} {0,1,5,4} {1,2,6,5} {2,3,7,6} {3,0,4,7}.
  // C3D8 faces (1-based corners): S1 = 1-2-3-4, S2 = 5-8-7-6, S3 = 1-5-6-2, S4 = 2-6-7-3,
  // S5 = 3-7-8-4, S6 = 4-8-5-1.
  static constexpr std::array<int, 6> kFace = {1, 2, 3, 4, 5, 6};
  return kFace.at(static_cast<std::size_t>(f));
}

namespace {

/// Writes `ids` (1-based) 16 per line, as Abaqus recommends.
void write_list(std::ofstream& out, const std::vector<Index>& ids) {
  for (std::size_t i = 0; i < ids.size(); ++i) {
    out << ids[i] + 1 << ((i + 1) % 16 == 0 || i + 1 == ids.size() ? "\n" : ", ");
  }
}

/// Step 5 (optional): a node set per surface, the nodes of its quads, sorted; named as the surface unless a
/// curve or vertex node set has that name.
void write_surface_node_sets(std::ofstream& out, const HexMesh& mesh, const OwnershipSets& sets) {
  const MeshTopology& t = mesh.topology;
  std::set<std::string> taken(sets.curve_names.begin(), sets.curve_names.end());
  taken.insert(sets.vertex_names.begin(), sets.vertex_names.end());
  std::vector<std::vector<Index>> nodes(static_cast<std::size_t>(t.num_surfaces()));
  for (std::size_t q = 0; q < mesh.quads.size(); ++q) {
    auto& list = nodes[static_cast<std::size_t>(mesh.quad_surface[q])];
    list.insert(list.end(), mesh.quads[q].begin(), mesh.quads[q].end());
  }
  for (Index s = 0; s < t.num_surfaces(); ++s) {
    auto& list = nodes[static_cast<std::size_t>(s)];
    if (list.empty()) continue;
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    const std::string& name = sets.surface_names[static_cast<std::size_t>(s)];
    out << "*NSET, NSET=" << (taken.count(name) ? name + "_nodes" : name) << "\n";
    write_list(out, list);
  }
}

}  // namespace

void write_inp(const HexMesh& mesh, const std::filesystem::path& path, const InpOptions& options) {
  const OwnershipSets sets = ownership_sets(mesh);
  const MeshTopology& t = mesh.topology;
  const std::string_view element = inp_element_name(options.element);
  AtomicFile file(path);
  auto& out = file.stream();
  out << "*HEADING\nhexembed all-hex mesh, " << mesh.num_hexes() << " " << element << " elements\n";
  // Step 1: nodes.
  out << "*NODE\n";
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    out << fmt::format("{}, {:.17g}, {:.17g}, {:.17g}\n", i + 1, mesh.nodes[i].x(), mesh.nodes[i].y(), mesh.nodes[i].z());
  // Step 2: elements by volume, each volume an element set.
  for (Index v = 0; v < t.num_volumes(); ++v) {
    const auto& hexes = sets.block_hexes[static_cast<std::size_t>(v)];
    if (hexes.empty()) continue;
    out << "*ELEMENT, TYPE=" << element << ", ELSET=" << sets.volume_names[static_cast<std::size_t>(v)] << "\n";
    for (Index h : hexes) {
      const auto& n = mesh.hexes[static_cast<std::size_t>(h)];
      out << fmt::format("{}, {}, {}, {}, {}, {}, {}, {}, {}\n", sets.element_of_hex[static_cast<std::size_t>(h)] + 1,
                         n[0] + 1, n[1] + 1, n[2] + 1, n[3] + 1, n[4] + 1, n[5] + 1, n[6] + 1, n[7] + 1);
    }
  }
  // Step 3: a surface per CAD surface (element, face identifier).
  for (Index s = 0; s < t.num_surfaces(); ++s) {
    const auto& sides = sets.surface_sides[static_cast<std::size_t>(s)];
    if (sides.empty()) continue;
    out << "*SURFACE, TYPE=ELEMENT, NAME=" << sets.surface_names[static_cast<std::size_t>(s)] << "\n";
    for (const auto& hf : sides)
      out << sets.element_of_hex[static_cast<std::size_t>(hf[0])] + 1 << ", S" << abaqus_face_of_face(hf[1]) << "\n";
  }
  // Step 4: node sets per curve and per vertex.
  for (Index c = 0; c < t.num_curves(); ++c) {
    const auto& nodes = sets.curve_nodes[static_cast<std::size_t>(c)];
    if (nodes.empty()) continue;
    out << "*NSET, NSET=" << sets.curve_names[static_cast<std::size_t>(c)] << "\n";
    write_list(out, nodes);
  }
  for (Index v = 0; v < t.num_vertices; ++v) {
    const Index n = sets.vertex_node[static_cast<std::size_t>(v)];
    if (n == kNone) continue;
    out << "*NSET, NSET=" << sets.vertex_names[static_cast<std::size_t>(v)] << "\n" << n + 1 << "\n";
  }
  if (options.surface_node_sets) write_surface_node_sets(out, mesh, sets);
  file.commit();
}

}  // namespace hexembed
