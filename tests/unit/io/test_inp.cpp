// Tests of io/inp.cpp: the deck parsed here by a small independent reader (keywords, data lines)
// has every node and C3D8 element, an element set per volume, a surface per CAD surface whose
// (element, face) lines are exactly its quads by Abaqus' C3D8 face table, and node sets per curve
// and vertex. meshio (an independent reader) reads the nodes and hexes back.

#include "hexembed/io/inp.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/mesh/structured.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

namespace hexembed {
namespace {

namespace fs = std::filesystem;

struct Deck {
  std::map<int, Vec3> nodes;
  std::map<int, std::array<int, 8>> elements;
  std::map<std::string, std::vector<int>> elsets;                     // ELSET of *ELEMENT
  std::map<std::string, std::vector<std::pair<int, int>>> surfaces;   // (element, face number)
  std::map<std::string, std::vector<int>> nsets;
};

Deck parse(const fs::path& p) {
  Deck d;
  std::ifstream in(p);
  std::string line, kw, name;
  auto param = [](const std::string& l, const std::string& key) {
    const auto at = l.find(key + "=");
    if (at == std::string::npos) return std::string();
    auto end = l.find(',', at);
    return l.substr(at + key.size() + 1, end == std::string::npos ? std::string::npos : end - at - key.size() - 1);
  };
  while (std::getline(in, line)) {
    if (line.rfind("**", 0) == 0) continue;
    if (line[0] == '*') {
      kw = line.substr(0, line.find(','));
      name = kw == "*ELEMENT" ? param(line, "ELSET") : kw == "*SURFACE" ? param(line, "NAME") : param(line, "NSET");
      continue;
    }
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream ls(line);
    if (kw == "*NODE") {
      int id;
      Vec3 x;
      ls >> id >> x[0] >> x[1] >> x[2];
      d.nodes[id] = x;
    } else if (kw == "*ELEMENT") {
      int id;
      std::array<int, 8> n{};
      ls >> id;
      for (int& k : n) ls >> k;
      d.elements[id] = n;
      d.elsets[name].push_back(id);
    } else if (kw == "*SURFACE") {
      int e;
      std::string face;
      ls >> e >> face;
      d.surfaces[name].push_back({e, std::stoi(face.substr(1))});
    } else if (kw == "*NSET") {
      int n;
      while (ls >> n) d.nsets[name].push_back(n);
    }
  }
  return d;
}

TEST(Inp, DeckHoldsTheMeshAndItsOwnership) {
  const HexMesh m = structured_lattice_mesh({std::vector<double>{0, 1, 2}, {0, 1}, {0, 1}}, {0, 1}, {2, 3, 2});
  const fs::path dir = test::temp_dir("inp");
  write_inp(m, dir / "m.inp");
  const Deck d = parse(dir / "m.inp");
  ASSERT_EQ(d.nodes.size(), m.nodes.size());
  for (std::size_t i = 0; i < m.nodes.size(); ++i) EXPECT_EQ(d.nodes.at(static_cast<int>(i) + 1), m.nodes[i]);
  ASSERT_EQ(d.elements.size(), m.hexes.size());
  EXPECT_EQ(d.elsets.size(), 2u);
  EXPECT_EQ(d.elsets.at("volume_1").size() + d.elsets.at("volume_2").size(), m.hexes.size());
  // C3D8 faces (1-based corners), written out independently of the writer.
  const std::map<int, std::array<int, 4>> face{{1, {1, 2, 3, 4}}, {2, {5, 8, 7, 6}}, {3, {1, 5, 6, 2}},
                                               {4, {2, 6, 7, 3}}, {5, {3, 7, 8, 4}}, {6, {4, 8, 5, 1}}};
  ASSERT_EQ(d.surfaces.size(), static_cast<std::size_t>(m.topology.num_surfaces()));
  for (Index s = 0; s < m.topology.num_surfaces(); ++s) {
    std::multiset<std::set<int>> want, got;
    for (std::size_t q = 0; q < m.quads.size(); ++q)
      if (m.quad_surface[q] == s) want.insert({m.quads[q][0] + 1, m.quads[q][1] + 1, m.quads[q][2] + 1, m.quads[q][3] + 1});
    for (const auto& [e, f] : d.surfaces.at("surface_" + std::to_string(s + 1))) {
      std::set<int> k;
      for (int c : face.at(f)) k.insert(d.elements.at(e)[static_cast<std::size_t>(c - 1)]);
      got.insert(k);
    }
    EXPECT_EQ(got, want) << "surface " << s;
  }
  EXPECT_EQ(d.nsets.size(), static_cast<std::size_t>(m.topology.num_curves() + m.topology.num_vertices));
  EXPECT_EQ(d.nsets.at("vertex_1"), std::vector<int>{m.vertex_node[0] + 1});
}

TEST(Inp, ElementTypeAndSurfaceNodeSets) {
  HexMesh m = structured_lattice_mesh({std::vector<double>{0, 1, 2}, {0, 1}, {0, 1}}, {0, 1}, {2, 3, 2});
  m.topology.surface_names.assign(static_cast<std::size_t>(m.topology.num_surfaces()), "");
  m.topology.curve_names.assign(static_cast<std::size_t>(m.topology.num_curves()), "");
  m.topology.surface_names[0] = "clamp";
  m.topology.curve_names[0] = "clamp";  // a curve's node set of that name: the surface's gets "_nodes"
  const fs::path dir = test::temp_dir("inp_options");
  InpOptions o;
  o.element = InpElement::C3D8I;
  o.surface_node_sets = true;
  write_inp(m, dir / "m.inp", o);
  const Deck d = parse(dir / "m.inp");
  std::ifstream in(dir / "m.inp");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text.find("TYPE=C3D8,"), std::string::npos);
  EXPECT_NE(text.find("*ELEMENT, TYPE=C3D8I, ELSET=volume_1"), std::string::npos);
  EXPECT_NE(text.find(" C3D8I elements\n"), std::string::npos);
  ASSERT_EQ(d.elements.size(), m.hexes.size());
  // A node set per surface: the nodes of its quads.
  for (Index s = 0; s < m.topology.num_surfaces(); ++s) {
    std::set<int> want;
    for (std::size_t q = 0; q < m.quads.size(); ++q)
      if (m.quad_surface[q] == s)
        for (Index n : m.quads[q]) want.insert(n + 1);
    const std::string name = s == 0 ? "clamp_nodes" : "surface_" + std::to_string(s + 1);
    ASSERT_TRUE(d.nsets.count(name)) << name;
    const auto& got = d.nsets.at(name);
    EXPECT_EQ(std::set<int>(got.begin(), got.end()), want) << name;
    EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
  }
  EXPECT_TRUE(d.nsets.count("clamp"));  // the curve's
  EXPECT_EQ(d.nsets.size(),
            static_cast<std::size_t>(m.topology.num_curves() + m.topology.num_vertices + m.topology.num_surfaces()));
  // The default deck is unchanged: C3D8, no surface node sets.
  write_inp(m, dir / "plain.inp");
  EXPECT_EQ(parse(dir / "plain.inp").nsets.size(),
            static_cast<std::size_t>(m.topology.num_curves() + m.topology.num_vertices));
}

TEST(Inp, ElementNames) {
  for (InpElement e : {InpElement::C3D8, InpElement::C3D8I, InpElement::C3D8R})
    EXPECT_EQ(parse_inp_element(inp_element_name(e)), e);
  EXPECT_EQ(parse_inp_element("c3d8i"), InpElement::C3D8I);
  EXPECT_THROW(parse_inp_element("C3D20"), InvalidInput);
}

TEST(Inp, MeshioReadsNodesAndHexes) {
  if (test::run_command("/usr/bin/python3 -c 'import meshio'") != 0) GTEST_SKIP() << "/usr/bin/python3 cannot import meshio";
  const HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(2, 1, 1), {4, 2, 2});
  const fs::path dir = test::temp_dir("inp_meshio");
  write_inp(m, dir / "m.inp");
  std::string out;
  const int rc = test::run_command(
      "/usr/bin/python3 -c \"import meshio; m = meshio.read('" + (dir / "m.inp").string() +
          "'); print(len(m.points), sum(len(c.data) for c in m.cells if c.type == 'hexahedron'))\"",
      &out);
  ASSERT_EQ(rc, 0) << out;
  EXPECT_NE(out.find(std::to_string(m.nodes.size()) + " " + std::to_string(m.hexes.size())), std::string::npos) << out;
}

}  // namespace
}  // namespace hexembed
