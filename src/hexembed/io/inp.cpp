#include "hexembed/io/inp.hpp"

#include "hexembed/core/atomic_file.hpp"
#include "hexembed/io/ownership_sets.hpp"

#include <fmt/format.h>

#include <array>
#include <string>

namespace hexembed {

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

}  // namespace

void write_inp(const HexMesh& mesh, const std::filesystem::path& path) {
  const OwnershipSets sets = ownership_sets(mesh);
  const MeshTopology& t = mesh.topology;
  AtomicFile file(path);
  auto& out = file.stream();
  out << "*HEADING\nhexembed all-hex mesh, " << mesh.num_hexes() << " C3D8 elements\n";
  // Step 1: nodes.
  out << "*NODE\n";
  for (std::size_t i = 0; i < mesh.nodes.size(); ++i)
    out << fmt::format("{}, {:.17g}, {:.17g}, {:.17g}\n", i + 1, mesh.nodes[i].x(), mesh.nodes[i].y(), mesh.nodes[i].z());
  // Step 2: elements by volume, each volume an element set.
  for (Index v = 0; v < t.num_volumes(); ++v) {
    const auto& hexes = sets.block_hexes[static_cast<std::size_t>(v)];
    if (hexes.empty()) continue;
    out << "*ELEMENT, TYPE=C3D8, ELSET=" << sets.volume_names[static_cast<std::size_t>(v)] << "\n";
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
  file.commit();
}

}  // namespace hexembed
