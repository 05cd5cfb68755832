// Tests of io/msh.cpp: MSH 4.1 written by write_msh is read back by an independent reader (gmsh's
// Python module) with the same nodes, entities, boundaries, ownership and elements; read_msh round
// trips our files exactly and reads files gmsh wrote itself; bad files are refused with InvalidInput.

#include "hexembed/io/msh.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/mesh/structured.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>
#include <string>

namespace hexembed {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void spit(const fs::path& p, const std::string& s) {
  std::ofstream out(p, std::ios::binary);
  out << s;
}

/// The test box: not a unit cube, different cell counts per axis, not at the origin.
HexMesh test_box() { return structured_box_mesh(Vec3(-1.0, 0.5, 2.0), Vec3(2.0, 1.75, 3.1), {3, 2, 4}); }

/// gmsh's view of an MSH file, through its Python module (an independent reader), as JSON.
const char* kGmshDump = R"PY(
import gmsh, json, sys
gmsh.initialize(["dump"], readConfigFiles=False)
gmsh.option.setNumber("General.Terminal", 0)
gmsh.open(sys.argv[1])
out = {"entities": {}, "boundary": {}, "elements": {}, "owned": {}, "names": {}, "nodes": {}}
tags, coords, _ = gmsh.model.mesh.getNodes()
out["num_nodes"] = len(tags)
for i, t in enumerate(tags):
    out["nodes"][str(int(t))] = [coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]]
for d in range(4):
    ents = [t for _, t in gmsh.model.getEntities(d)]
    out["entities"][str(d)] = ents
    for t in ents:
        key = "%d:%d" % (d, t)
        if d > 0:
            b = gmsh.model.getBoundary([(d, t)], combined=False, oriented=True, recursive=False)
            out["boundary"][key] = [bt for _, bt in b]
        types, _, enodes = gmsh.model.mesh.getElements(d, t)
        out["elements"][key] = {str(int(ty)): [int(x) for x in en] for ty, en in zip(types, enodes)}
        ntags, _, _ = gmsh.model.mesh.getNodes(d, t, includeBoundary=False, returnParametricCoord=False)
        out["owned"][key] = sorted(int(x) for x in ntags)
        phys = gmsh.model.getPhysicalGroupsForEntity(d, t)
        out["names"][key] = [gmsh.model.getPhysicalName(d, int(p)) for p in phys]
gmsh.finalize()
json.dump(out, open(sys.argv[2], "w"))
)PY";

/// Runs the gmsh dump on `file`; returns false (with the output in `error`) when it fails.
bool gmsh_dump(const fs::path& file, json& out, std::string& error) {
  const fs::path dir = file.parent_path();
  spit(dir / "dump.py", kGmshDump);
  const fs::path result = dir / (file.filename().string() + ".json");
  const int rc = test::run_command("/usr/bin/python3 " + (dir / "dump.py").string() + " " + file.string() + " " + result.string(), &error);
  if (rc != 0) return false;
  out = json::parse(slurp(result));
  return true;
}

/// Compares gmsh's view of a file with the mesh written to it.
void expect_gmsh_sees(const HexMesh& m, const json& g) {
  const MeshTopology& t = m.topology;
  ASSERT_EQ(g["num_nodes"].get<int>(), m.num_nodes());
  // Every node at its position (tag = index + 1), exactly: the text is the shortest round trip.
  for (Index n = 0; n < m.num_nodes(); ++n) {
    const auto& xyz = g["nodes"][std::to_string(n + 1)];
    for (int a = 0; a < 3; ++a) ASSERT_EQ(xyz[a].get<double>(), m.nodes[n][a]) << "node " << n;
  }
  const Index counts[4] = {t.num_vertices, t.num_curves(), t.num_surfaces(), t.num_volumes()};
  for (int d = 0; d < 4; ++d) {
    std::vector<int> want(counts[d]);
    for (Index i = 0; i < counts[d]; ++i) want[i] = i + 1;
    EXPECT_EQ(g["entities"][std::to_string(d)].get<std::vector<int>>(), want) << "dimension " << d;
  }
  // Boundaries: curves [start, end] in order; surfaces their curves; volumes signed surfaces.
  for (Index c = 0; c < t.num_curves(); ++c) {
    std::vector<int> want;
    for (Index v : t.curve_vertices[c]) want.push_back(v + 1);
    EXPECT_EQ(g["boundary"]["1:" + std::to_string(c + 1)].get<std::vector<int>>(), want) << "curve " << c;
  }
  for (Index s = 0; s < t.num_surfaces(); ++s) {
    std::vector<int> got = g["boundary"]["2:" + std::to_string(s + 1)].get<std::vector<int>>();
    std::vector<int> want;
    for (Index c : t.surface_curves[s]) want.push_back(c + 1);
    for (int& x : got) x = std::abs(x);
    EXPECT_EQ(std::set<int>(got.begin(), got.end()), std::set<int>(want.begin(), want.end())) << "surface " << s;
  }
  for (Index v = 0; v < t.num_volumes(); ++v) {
    std::vector<int> want;
    for (Index s : t.volume_surfaces[v]) want.push_back(t.surface_volumes[s][1] == v ? -(s + 1) : s + 1);
    EXPECT_EQ(g["boundary"]["3:" + std::to_string(v + 1)].get<std::vector<int>>(), want) << "volume " << v;
  }
  // Elements per entity, with their nodes; nodes owned per entity.
  std::map<std::string, std::vector<int>> lines, quads, hexes, owned;
  for (std::size_t i = 0; i < m.lines.size(); ++i)
    for (Index n : m.lines[i]) lines["1:" + std::to_string(m.line_curve[i] + 1)].push_back(n + 1);
  for (std::size_t i = 0; i < m.quads.size(); ++i)
    for (Index n : m.quads[i]) quads["2:" + std::to_string(m.quad_surface[i] + 1)].push_back(n + 1);
  for (std::size_t i = 0; i < m.hexes.size(); ++i)
    for (Index n : m.hexes[i]) hexes["3:" + std::to_string(m.hex_volume[i] + 1)].push_back(n + 1);
  for (Index n = 0; n < m.num_nodes(); ++n) {
    owned[fmt::format("{}:{}", static_cast<int>(m.node_owner[n].dim), m.node_owner[n].id + 1)].push_back(n + 1);
  }
  for (Index v = 0; v < t.num_vertices; ++v) {
    const std::string key = "0:" + std::to_string(v + 1);
    EXPECT_EQ(g["elements"][key]["15"].get<std::vector<int>>(), std::vector<int>{m.vertex_node[v] + 1}) << key;
  }
  auto check = [&](const std::map<std::string, std::vector<int>>& want, const char* type) {
    for (const auto& [key, nodes] : want) EXPECT_EQ(g["elements"][key][type].get<std::vector<int>>(), nodes) << key;
  };
  check(lines, "1");
  check(quads, "3");
  check(hexes, "5");
  for (const auto& [key, entity_owned] : g["owned"].items()) {
    const auto it = owned.find(key);
    EXPECT_EQ(entity_owned.get<std::vector<int>>(), it == owned.end() ? std::vector<int>{} : it->second) << key;
  }
  // One physical group per entity, named from the topology or "curve_3" style.
  EXPECT_EQ(g["names"]["3:1"].get<std::vector<std::string>>(), std::vector<std::string>{t.volume_names[0]});
  EXPECT_EQ(g["names"]["1:3"].get<std::vector<std::string>>(), std::vector<std::string>{"curve_3"});
  EXPECT_EQ(g["names"]["0:8"].get<std::vector<std::string>>(), std::vector<std::string>{"vertex_8"});
  EXPECT_EQ(g["names"]["2:5"].get<std::vector<std::string>>(), std::vector<std::string>{"surface_5"});
}

/// Field-by-field equality of two meshes (same element order).
void expect_same_mesh(const HexMesh& a, const HexMesh& b) {
  ASSERT_EQ(a.num_nodes(), b.num_nodes());
  for (Index n = 0; n < a.num_nodes(); ++n) {
    ASSERT_EQ(a.nodes[n], b.nodes[n]) << "node " << n;
    ASSERT_EQ(a.node_owner[n], b.node_owner[n]) << "node " << n;
  }
  EXPECT_EQ(a.hexes, b.hexes);
  EXPECT_EQ(a.hex_volume, b.hex_volume);
  EXPECT_EQ(a.quads, b.quads);
  EXPECT_EQ(a.quad_surface, b.quad_surface);
  EXPECT_EQ(a.lines, b.lines);
  EXPECT_EQ(a.line_curve, b.line_curve);
  EXPECT_EQ(a.vertex_node, b.vertex_node);
  const MeshTopology &s = a.topology, &t = b.topology;
  EXPECT_EQ(s.num_vertices, t.num_vertices);
  EXPECT_EQ(s.curve_vertices, t.curve_vertices);
  EXPECT_EQ(s.surface_curves, t.surface_curves);
  EXPECT_EQ(s.volume_surfaces, t.volume_surfaces);
  EXPECT_EQ(s.surface_volumes, t.surface_volumes);
  ASSERT_EQ(s.vertex_points.size(), t.vertex_points.size());
  for (std::size_t v = 0; v < s.vertex_points.size(); ++v) EXPECT_EQ(s.vertex_points[v], t.vertex_points[v]);
  EXPECT_EQ(s.vertex_names, t.vertex_names);
  EXPECT_EQ(s.curve_names, t.curve_names);
  EXPECT_EQ(s.surface_names, t.surface_names);
  EXPECT_EQ(s.volume_names, t.volume_names);
}

TEST(Msh, GmshReadsOurAsciiAndBinaryFiles) {
  if (!test::have_python_oracles()) GTEST_SKIP() << "/usr/bin/python3 cannot import gmsh (apt-get install python3-gmsh)";
  const fs::path dir = test::temp_dir("msh_gmsh_reads");
  HexMesh m = test_box();
  m.topology.surface_names[2] = "front \"face\"";  // a quote in a name must not break the file
  for (bool binary : {false, true}) {
    const fs::path f = dir / (binary ? "box_bin.msh" : "box_ascii.msh");
    write_msh(m, f, {binary});
    json g;
    std::string error;
    ASSERT_TRUE(gmsh_dump(f, g, error)) << error;
    SCOPED_TRACE(binary ? "binary" : "ascii");
    expect_gmsh_sees(m, g);
    EXPECT_EQ(g["names"]["2:3"].get<std::vector<std::string>>(), std::vector<std::string>{"front 'face'"});
  }
}

TEST(Msh, VolumeSignsAndEmptyEntitiesReachGmsh) {
  if (!test::have_python_oracles()) GTEST_SKIP() << "/usr/bin/python3 cannot import gmsh (apt-get install python3-gmsh)";
  const fs::path dir = test::temp_dir("msh_signs");
  HexMesh m = test_box();
  // Surface 1 seen from the other side (the volume its outer), and a 13th curve without elements.
  m.topology.surface_volumes[1] = {kNone, 0};
  m.topology.curve_vertices.push_back({0, 7});
  m.topology.curve_names.push_back("unused");
  const fs::path f = dir / "signs.msh";
  write_msh(m, f);
  json g;
  std::string error;
  ASSERT_TRUE(gmsh_dump(f, g, error)) << error;
  EXPECT_EQ(g["entities"]["1"].size(), 13u);
  EXPECT_TRUE(g["elements"]["1:13"].empty());
  EXPECT_EQ(g["boundary"]["1:13"].get<std::vector<int>>(), (std::vector<int>{1, 8}));
  EXPECT_EQ(g["boundary"]["3:1"].get<std::vector<int>>(), (std::vector<int>{1, -2, 3, 4, 5, 6}));
  // Our reader takes the negative sign as "the volume is the surface's outer".
  const HexMesh r = read_msh(f);
  EXPECT_EQ(r.topology.surface_volumes[1], (std::array<Index, 2>{kNone, 0}));
  EXPECT_EQ(r.topology.surface_volumes[0], (std::array<Index, 2>{0, kNone}));
  EXPECT_EQ(r.topology.num_curves(), 13);
  EXPECT_EQ(r.topology.curve_names[12], "unused");
}

TEST(Msh, RoundTripIsExact) {
  const fs::path dir = test::temp_dir("msh_round_trip");
  HexMesh m = test_box();
  m.topology.surface_names[4] = "bottom";
  m.topology.vertex_names[3] = "corner";
  for (bool binary : {false, true}) {
    SCOPED_TRACE(binary ? "binary" : "ascii");
    const fs::path f = dir / (binary ? "b.msh" : "a.msh");
    write_msh(m, f, {binary});
    expect_same_mesh(m, read_msh(f));
    // Deterministic bytes: writing the mesh read back gives the same file.
    const fs::path f2 = dir / (binary ? "b2.msh" : "a2.msh");
    write_msh(read_msh(f), f2, {binary});
    EXPECT_EQ(slurp(f), slurp(f2));
  }
  EXPECT_NE(slurp(dir / "a.msh"), slurp(dir / "b.msh"));
}

TEST(Msh, ClosedCurveThroughOneVertexRoundTrips) {
  const fs::path dir = test::temp_dir("msh_closed");
  HexMesh m = test_box();
  m.topology.curve_vertices[0] = {0};  // pretend curve 0 closes at vertex 0
  const fs::path f = dir / "closed.msh";
  write_msh(m, f);
  EXPECT_EQ(read_msh(f).topology.curve_vertices[0], std::vector<Index>{0});
  m.topology.curve_vertices[1] = {};  // a closed curve without vertices
  write_msh(m, f, {true});
  EXPECT_TRUE(read_msh(f).topology.curve_vertices[1].empty());
}

/// A 2x2x2 hex box meshed by gmsh itself (transfinite, recombined), written as MSH 4.1.
const char* kGmshBox = R"PY(
import gmsh, json, sys
gmsh.initialize(["box"], readConfigFiles=False)
gmsh.option.setNumber("General.Terminal", 0)
gmsh.model.occ.addBox(0, 0, 0, 1, 2, 3)
gmsh.model.occ.synchronize()
for _, t in gmsh.model.getEntities(1):
    gmsh.model.mesh.setTransfiniteCurve(t, 3)
for _, t in gmsh.model.getEntities(2):
    gmsh.model.mesh.setTransfiniteSurface(t)
    gmsh.model.mesh.setRecombine(2, t)
gmsh.model.mesh.setTransfiniteVolume(1)
gmsh.model.mesh.generate(3)
gmsh.model.addPhysicalGroup(3, [1], 7)
gmsh.model.setPhysicalName(3, 7, "solid")
gmsh.option.setNumber("Mesh.SaveAll", 1)
gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
gmsh.option.setNumber("Mesh.Binary", int(sys.argv[2]))
gmsh.option.setNumber("Mesh.SaveParametric", int(sys.argv[3]))
gmsh.write(sys.argv[1])
counts = {"nodes": len(gmsh.model.mesh.getNodes()[0])}
for d, ty in ((0, 15), (1, 1), (2, 3), (3, 5)):
    counts[str(ty)] = sum(len(gmsh.model.mesh.getElementsByType(ty, t)[0]) for _, t in gmsh.model.getEntities(d))
    counts["entities%d" % d] = len(gmsh.model.getEntities(d))
json.dump(counts, open(sys.argv[1] + ".json", "w"))
gmsh.finalize()
)PY";

TEST(Msh, ReadsFilesGmshWrote) {
  if (!test::have_python_oracles()) GTEST_SKIP() << "/usr/bin/python3 cannot import gmsh (apt-get install python3-gmsh)";
  const fs::path dir = test::temp_dir("msh_from_gmsh");
  spit(dir / "box.py", kGmshBox);
  // ASCII, binary, and with parametric node coordinates (which the reader skips).
  for (auto [binary, parametric] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{0, 1}, std::pair{1, 1}}) {
    SCOPED_TRACE(fmt::format("binary {} parametric {}", binary, parametric));
    const fs::path f = dir / fmt::format("g{}{}.msh", binary, parametric);
    std::string out;
    ASSERT_EQ(test::run_command(fmt::format("/usr/bin/python3 {} {} {} {}", (dir / "box.py").string(), f.string(), binary, parametric), &out), 0) << out;
    const json c = json::parse(slurp(fs::path(f.string() + ".json")));
    const HexMesh m = read_msh(f);
    EXPECT_NO_THROW(validate_arrays(m));
    EXPECT_EQ(m.num_nodes(), c["nodes"].get<int>());
    EXPECT_EQ(m.num_hexes(), c["5"].get<int>());
    EXPECT_EQ(static_cast<int>(m.quads.size()), c["3"].get<int>());
    EXPECT_EQ(static_cast<int>(m.lines.size()), c["1"].get<int>());
    EXPECT_EQ(m.topology.num_vertices, c["entities0"].get<int>());
    EXPECT_EQ(m.topology.num_curves(), c["entities1"].get<int>());
    EXPECT_EQ(m.topology.num_surfaces(), c["entities2"].get<int>());
    EXPECT_EQ(m.topology.num_volumes(), c["entities3"].get<int>());
    ASSERT_EQ(static_cast<int>(m.vertex_node.size()), c["entities0"].get<int>());
    // Each point element sits on a node owned by that vertex, at the vertex's position.
    for (Index v = 0; v < m.topology.num_vertices; ++v) {
      ASSERT_NE(m.vertex_node[v], kNone);
      EXPECT_EQ(m.node_owner[m.vertex_node[v]], (EntityRef{Dim::Vertex, v}));
      EXPECT_LT((m.nodes[m.vertex_node[v]] - m.topology.vertex_points[v]).norm(), 1e-12);
    }
    // A box: every curve has two distinct end vertices, every surface four curves, both sides set.
    for (const auto& cv : m.topology.curve_vertices) EXPECT_EQ(cv.size(), 2u);
    for (const auto& sc : m.topology.surface_curves) EXPECT_EQ(sc.size(), 4u);
    for (const auto& io : m.topology.surface_volumes) EXPECT_TRUE(io[0] == 0 || io[1] == 0);
    // The volume's name comes from its physical group.
    EXPECT_EQ(m.topology.volume_names, std::vector<std::string>{"solid"});
    // Node positions are what gmsh wrote (the parametric coordinates were skipped, not read).
    for (Index n = 0; n < m.num_nodes(); ++n) {
      for (int a = 0; a < 3; ++a) {
        EXPECT_GE(m.nodes[n][a], -1e-12);
        EXPECT_LE(m.nodes[n][a], a + 1 + 1e-12);
      }
    }
  }
}

// ----- bad inputs ---------------------------------------------------------------------------------

/// Expects read_msh to throw InvalidInput whose message contains `what` (and the file name).
void expect_invalid(const fs::path& f, const std::string& what) {
  try {
    (void)read_msh(f);
    ADD_FAILURE() << f << ": no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << f << ": wrong exception: " << e.what();
  }
}

TEST(Msh, TruncatedFilesAreInvalidInput) {
  const fs::path dir = test::temp_dir("msh_truncated");
  for (bool binary : {false, true}) {
    const fs::path f = dir / "whole.msh";
    write_msh(test_box(), f, {binary});
    const std::string whole = slurp(f);
    // Cut everywhere in steps (every cut but the end loses data or an end marker).
    const std::size_t step = std::max<std::size_t>(1, whole.size() / 97);
    for (std::size_t cut = 0; cut + 1 < whole.size(); cut += step) {
      const fs::path g = dir / "cut.msh";
      spit(g, whole.substr(0, cut));
      EXPECT_THROW((void)read_msh(g), InvalidInput) << (binary ? "binary" : "ascii") << " cut at " << cut;
    }
  }
}

TEST(Msh, WrongVersionIsRefused) {
  const fs::path dir = test::temp_dir("msh_version");
  const fs::path f = dir / "box.msh";
  write_msh(test_box(), f);
  std::string s = slurp(f);
  for (const char* v : {"2.2", "4.0", "41"}) {
    std::string t = s;
    t.replace(t.find("4.1 0 8"), 3, v);
    const fs::path g = dir / (std::string("v") + v + ".msh");
    spit(g, t);
    expect_invalid(g, "version");
  }
  spit(dir / "no_format.msh", "$Nodes\n0 0 0 0\n$EndNodes\n");
  expect_invalid(dir / "no_format.msh", "$MeshFormat");
  EXPECT_THROW((void)read_msh(dir / "missing.msh"), IOError);
}

TEST(Msh, GarbledCountsAreRefusedBeforeAllocating) {
  const fs::path dir = test::temp_dir("msh_counts");
  const fs::path f = dir / "box.msh";
  write_msh(test_box(), f);
  const std::string s = slurp(f);
  const HexMesh m = test_box();
  // The $Nodes header "blocks nodes 1 nodes" with an absurd node count.
  const std::size_t at = s.find("$Nodes\n");
  ASSERT_NE(at, std::string::npos);
  const std::size_t eol = s.find('\n', at + 7);
  const std::string line = s.substr(at + 7, eol - at - 7);
  std::istringstream words(line);
  std::string blocks, nodes;
  words >> blocks >> nodes;
  for (const std::string& bad : {std::string("999999999999"), std::string("18446744073709551615"), std::string("-3"), std::string("12x")}) {
    std::string t = s;
    t.replace(at + 7, line.size(), blocks + " " + bad + " 1 " + bad);
    spit(dir / "bad.msh", t);
    EXPECT_THROW((void)read_msh(dir / "bad.msh"), InvalidInput) << bad;
  }
  // A node count in the header that the blocks do not hold.
  std::string t = s;
  t.replace(at + 7, line.size(), blocks + " " + std::to_string(m.num_nodes() + 1) + " 1 " + nodes);
  spit(dir / "mismatch.msh", t);
  expect_invalid(dir / "mismatch.msh", "$Nodes");
  // A garbled entity count in binary.
  write_msh(test_box(), f, {true});
  std::string b = slurp(f);
  const std::size_t e = b.find("$Entities\n") + 10;
  for (int k = 0; k < 8; ++k) b[e + static_cast<std::size_t>(k)] = '\x7f';
  spit(dir / "bad_bin.msh", b);
  expect_invalid(dir / "bad_bin.msh", "$Entities");
}

TEST(Msh, UnsupportedElementsAndMissingOwnershipAreRefused) {
  const fs::path dir = test::temp_dir("msh_unsupported");
  const fs::path f = dir / "box.msh";
  write_msh(test_box(), f);
  const std::string s = slurp(f);
  // Make the volume's element block claim type 4 (tetrahedra).
  std::string t = s;
  const std::size_t hex_block = t.find("\n3 1 5 ");
  ASSERT_NE(hex_block, std::string::npos);
  t[hex_block + 5] = '4';
  spit(dir / "tets.msh", t);
  expect_invalid(dir / "tets.msh", "element type 4");
  // Without $Entities there is no ownership.
  t = s;
  const std::size_t b = t.find("$Entities"), e = t.find("$EndEntities\n");
  t.erase(b, e + 13 - b);
  spit(dir / "no_entities.msh", t);
  expect_invalid(dir / "no_entities.msh", "$Entities");
  // Unknown sections are skipped.
  t = s;
  t.insert(t.find("$Nodes"), "$Comments\nanything $Nodes 12\n$EndComments\n");
  spit(dir / "comments.msh", t);
  EXPECT_EQ(read_msh(dir / "comments.msh").num_nodes(), test_box().num_nodes());
  // An element refers to a node tag no block defines.
  t = s;
  const std::size_t line_block = t.find("\n1 1 1 ");
  const std::size_t first_line = t.find('\n', line_block + 1) + 1;
  const std::size_t first_sp = t.find(' ', first_line);
  t.replace(first_sp + 1, t.find(' ', first_sp + 1) - first_sp - 1, "100000");
  spit(dir / "bad_node.msh", t);
  expect_invalid(dir / "bad_node.msh", "node tag 100000");
}

TEST(Msh, WriteIsAtomicAndRefusesInconsistentMeshes) {
  const fs::path dir = test::temp_dir("msh_atomic");
  EXPECT_THROW(write_msh(test_box(), dir / "no_such_folder" / "x.msh"), IOError);
  HexMesh m = test_box();
  m.node_owner[5] = EntityRef{};
  EXPECT_THROW(write_msh(m, dir / "x.msh"), std::logic_error);
  EXPECT_FALSE(fs::exists(dir / "x.msh"));
  for (const auto& e : fs::directory_iterator(dir)) ADD_FAILURE() << "left behind: " << e.path();
}

}  // namespace
}  // namespace hexembed
