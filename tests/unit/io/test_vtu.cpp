// Tests of io/vtu.cpp: the VTU file is well-formed XML that an independent reader (meshio, through
// /usr/bin/python3) reads back with the mesh's points, cells per type and owner arrays.

#include "hexembed/io/vtu.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/mesh/structured.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iterator>
#include <string>

namespace hexembed {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// meshio's view of a VTU file as JSON: points, cell blocks (type, connectivity), cell and point data.
const char* kMeshioDump = R"PY(
import json, sys
import meshio
m = meshio.read(sys.argv[1])
out = {"points": m.points.tolist(),
       "blocks": [[c.type, c.data.tolist()] for c in m.cells],
       "cell_data": {k: [b.tolist() for b in v] for k, v in m.cell_data.items()},
       "point_data": {k: v.tolist() for k, v in m.point_data.items()}}
json.dump(out, open(sys.argv[2], "w"))
)PY";

/// Structure of the XML (any reader): the element names in order, as Python's xml.etree sees them.
const char* kXmlDump = R"PY(
import json, sys
import xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
piece = root.find("UnstructuredGrid/Piece")
arrays = {}
for section in ("Points", "Cells", "CellData", "PointData"):
    for a in piece.find(section).findall("DataArray"):
        arrays[section + "/" + a.get("Name", "")] = [a.get("type"), len(a.text.split()) if a.text else 0]
json.dump({"type": root.get("type"), "points": int(piece.get("NumberOfPoints")),
           "cells": int(piece.get("NumberOfCells")), "arrays": arrays}, open(sys.argv[2], "w"))
)PY";

bool python_has(const std::string& module) {
  return test::run_command("/usr/bin/python3 -c 'import " + module + "'") == 0;
}

json run_dump(const fs::path& dir, const char* script, const fs::path& file, std::string& out) {
  const fs::path py = dir / "dump.py", js = dir / "dump.json";
  std::ofstream(py) << script;
  const int rc = test::run_command("/usr/bin/python3 " + py.string() + " " + file.string() + " " + js.string(), &out);
  if (rc != 0) return json();
  return json::parse(read_text(js));
}

HexMesh test_box() { return structured_box_mesh(Vec3(0, 0, 0), Vec3(1, 2, 3), {2, 3, 1}); }

TEST(Vtu, XmlStructureHoldsEveryArray) {
  if (!python_has("xml.etree.ElementTree")) GTEST_SKIP() << "/usr/bin/python3 is missing";
  const fs::path dir = test::temp_dir("vtu_xml");
  const HexMesh m = test_box();
  VtuOptions o;
  o.hex_arrays.push_back({"quality <sj>", std::vector<double>(m.hexes.size(), 0.5)});
  write_vtu(m, dir / "box.vtu", o);
  std::string out;
  const json x = run_dump(dir, kXmlDump, dir / "box.vtu", out);
  ASSERT_FALSE(x.is_null()) << out;
  const std::size_t cells = m.hexes.size() + m.quads.size() + m.lines.size() + 8;
  EXPECT_EQ(x["type"], "UnstructuredGrid");
  EXPECT_EQ(x["points"].get<std::size_t>(), m.nodes.size());
  EXPECT_EQ(x["cells"].get<std::size_t>(), cells);
  const auto& a = x["arrays"];
  EXPECT_EQ(a["Points/"][1].get<std::size_t>(), 3 * m.nodes.size());
  EXPECT_EQ(a["Cells/connectivity"][1].get<std::size_t>(), 8 * m.hexes.size() + 4 * m.quads.size() + 2 * m.lines.size() + 8);
  EXPECT_EQ(a["Cells/offsets"][1].get<std::size_t>(), cells);
  EXPECT_EQ(a["Cells/types"][1].get<std::size_t>(), cells);
  EXPECT_EQ(a["CellData/owner_dim"][0], "Int32");
  EXPECT_EQ(a["CellData/owner_id"][1].get<std::size_t>(), cells);
  EXPECT_EQ(a["CellData/quality <sj>"][0], "Float64");
  EXPECT_EQ(a["CellData/quality <sj>"][1].get<std::size_t>(), cells);
  EXPECT_EQ(a["PointData/owner_dim"][1].get<std::size_t>(), m.nodes.size());
  EXPECT_EQ(a["PointData/owner_id"][0], "Int32");
}

TEST(Vtu, MeshioReadsPointsCellsAndOwners) {
  if (!python_has("meshio")) GTEST_SKIP() << "/usr/bin/python3 cannot import meshio (apt-get install python3-meshio)";
  const fs::path dir = test::temp_dir("vtu_meshio");
  const HexMesh m = test_box();
  VtuOptions o;
  std::vector<double> q;
  for (std::size_t i = 0; i < m.hexes.size(); ++i) q.push_back(0.25 * static_cast<double>(i));
  o.hex_arrays.push_back({"q", q});
  write_vtu(m, dir / "box.vtu", o);
  std::string out;
  const json g = run_dump(dir, kMeshioDump, dir / "box.vtu", out);
  ASSERT_FALSE(g.is_null()) << out;
  ASSERT_EQ(g["points"].size(), m.nodes.size());
  for (std::size_t n = 0; n < m.nodes.size(); ++n)
    for (int a = 0; a < 3; ++a) EXPECT_EQ(g["points"][n][a].get<double>(), m.nodes[n][a]);
  // Cell blocks in order: hexahedron, quad, line, vertex, with the mesh's connectivity.
  std::vector<std::string> types;
  std::vector<std::vector<Index>> hexes, quads, lines, verts;
  for (const auto& b : g["blocks"]) {
    const std::string type = b[0];
    if (types.empty() || types.back() != type) types.push_back(type);
    for (const auto& c : b[1]) {
      const auto v = c.get<std::vector<Index>>();
      if (type == "hexahedron") hexes.push_back(v);
      if (type == "quad") quads.push_back(v);
      if (type == "line") lines.push_back(v);
      if (type == "vertex") verts.push_back(v);
    }
  }
  EXPECT_EQ(types, (std::vector<std::string>{"hexahedron", "quad", "line", "vertex"}));
  ASSERT_EQ(hexes.size(), m.hexes.size());
  for (std::size_t i = 0; i < hexes.size(); ++i) EXPECT_EQ(hexes[i], std::vector<Index>(m.hexes[i].begin(), m.hexes[i].end()));
  ASSERT_EQ(quads.size(), m.quads.size());
  for (std::size_t i = 0; i < quads.size(); ++i) EXPECT_EQ(quads[i], std::vector<Index>(m.quads[i].begin(), m.quads[i].end()));
  ASSERT_EQ(lines.size(), m.lines.size());
  ASSERT_EQ(verts.size(), 8u);
  for (std::size_t v = 0; v < 8; ++v) EXPECT_EQ(verts[v], std::vector<Index>{m.vertex_node[v]});
  // Cell data, flattened over the blocks.
  auto flat = [&](const char* name) {
    std::vector<double> f;
    for (const auto& b : g["cell_data"][name])
      for (const auto& x : b) f.push_back(x.get<double>());
    return f;
  };
  const std::vector<double> dim = flat("owner_dim"), id = flat("owner_id"), qq = flat("q");
  const std::size_t nh = m.hexes.size(), nq = m.quads.size(), nl = m.lines.size();
  ASSERT_EQ(dim.size(), nh + nq + nl + 8);
  for (std::size_t i = 0; i < nh; ++i) {
    EXPECT_EQ(dim[i], 3);
    EXPECT_EQ(id[i], m.hex_volume[i]);
    EXPECT_EQ(qq[i], q[i]);
  }
  for (std::size_t i = 0; i < nq; ++i) {
    EXPECT_EQ(dim[nh + i], 2);
    EXPECT_EQ(id[nh + i], m.quad_surface[i]);
    EXPECT_EQ(qq[nh + i], 0.0);
  }
  for (std::size_t i = 0; i < nl; ++i) {
    EXPECT_EQ(dim[nh + nq + i], 1);
    EXPECT_EQ(id[nh + nq + i], m.line_curve[i]);
  }
  for (std::size_t v = 0; v < 8; ++v) {
    EXPECT_EQ(dim[nh + nq + nl + v], 0);
    EXPECT_EQ(id[nh + nq + nl + v], static_cast<double>(v));
  }
  const auto& pd = g["point_data"];
  for (std::size_t n = 0; n < m.nodes.size(); ++n) {
    EXPECT_EQ(pd["owner_dim"][n].get<int>(), static_cast<int>(m.node_owner[n].dim));
    EXPECT_EQ(pd["owner_id"][n].get<int>(), m.node_owner[n].id);
  }
}

TEST(Vtu, HexesOnlyAndDeterministic) {
  const fs::path dir = test::temp_dir("vtu_hexes_only");
  VtuOptions o;
  o.include_boundary_cells = false;
  write_vtu(test_box(), dir / "a.vtu", o);
  write_vtu(test_box(), dir / "b.vtu", o);
  const std::string a = read_text(dir / "a.vtu");
  EXPECT_EQ(a, read_text(dir / "b.vtu"));
  EXPECT_NE(a.find("NumberOfCells=\"6\""), std::string::npos);
}

TEST(Vtu, BadArraysAndFoldersAreRefused) {
  const fs::path dir = test::temp_dir("vtu_bad");
  VtuOptions o;
  o.hex_arrays.push_back({"short", {1.0}});
  EXPECT_THROW(write_vtu(test_box(), dir / "a.vtu", o), std::logic_error);
  EXPECT_FALSE(fs::exists(dir / "a.vtu"));
  EXPECT_THROW(write_vtu(test_box(), dir / "none" / "a.vtu"), IOError);
}

}  // namespace
}  // namespace hexembed
