// Tests of io/exodus.cpp: the file read back by an independent reader (python3-netcdf4 through
// /usr/bin/python3, which knows nothing of libexodus) holds one block per volume, one side set per
// surface whose (element, side) pairs are exactly the surface's quads, one node set per curve and
// per vertex, and the names; the bytes do not change between runs.

#include "hexembed/io/exodus.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/mesh/structured.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fstream>
#include <iterator>

namespace hexembed {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// The Exodus file as netCDF4 sees it, with each side turned into its sorted 0-based node ids by
/// the Exodus HEX8 side table (written out here, independently of the writer).
const char* kDump = R"PY(
import json, sys
import netCDF4, numpy as np
d = netCDF4.Dataset(sys.argv[1])
names = lambda v: [str(s) for s in netCDF4.chartostring(d.variables[v][:])] if v in d.variables else []
side_nodes = {1: (0, 1, 5, 4), 2: (1, 2, 6, 5), 3: (2, 3, 7, 6), 4: (0, 4, 7, 3), 5: (0, 3, 2, 1), 6: (4, 5, 6, 7)}
nblk = d.dimensions["num_el_blk"].size
conn = np.concatenate([np.asarray(d.variables["connect%d" % (b + 1)][:]) for b in range(nblk)]) - 1
blocks = [int(d.dimensions["num_el_in_blk%d" % (b + 1)].size) for b in range(nblk)]
sides = []
for s in range(d.dimensions["num_side_sets"].size if "num_side_sets" in d.dimensions else 0):
    el = np.asarray(d.variables["elem_ss%d" % (s + 1)][:]) - 1
    sd = np.asarray(d.variables["side_ss%d" % (s + 1)][:])
    sides.append(sorted(sorted(int(conn[e][k]) for k in side_nodes[int(t)]) for e, t in zip(el, sd)))
nodesets = [sorted(int(x) - 1 for x in d.variables["node_ns%d" % (i + 1)][:])
            for i in range(d.dimensions["num_node_sets"].size if "num_node_sets" in d.dimensions else 0)]
out = {"nodes": int(d.dimensions["num_nodes"].size), "elems": int(d.dimensions["num_elem"].size),
       "blocks": blocks, "block_ids": [int(x) for x in d.variables["eb_prop1"][:]],
       "x0": float(d.variables["coordx"][0]), "sides": sides, "nodesets": nodesets,
       "eb_names": names("eb_names"), "ss_names": names("ss_names"), "ns_names": names("ns_names")}
json.dump(out, open(sys.argv[2], "w"))
)PY";

json read_back(const fs::path& exo) {
  const fs::path py = exo.parent_path() / "dump.py", js = exo.parent_path() / "dump.json";
  std::ofstream(py) << kDump;
  std::string out;
  const int rc = test::run_command("/usr/bin/python3 " + py.string() + " " + exo.string() + " " + js.string(), &out);
  EXPECT_EQ(rc, 0) << out;
  std::ifstream in(js);
  return json::parse(in);
}

bool have_netcdf4() { return test::run_command("/usr/bin/python3 -c 'import netCDF4, numpy'") == 0; }

std::vector<std::vector<Index>> sorted_quads_of(const HexMesh& m, Index s) {
  std::vector<std::vector<Index>> out;
  for (std::size_t q = 0; q < m.quads.size(); ++q) {
    if (m.quad_surface[q] != s) continue;
    std::vector<Index> k(m.quads[q].begin(), m.quads[q].end());
    std::sort(k.begin(), k.end());
    out.push_back(k);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void expect_matches(const HexMesh& m, const json& j) {
  EXPECT_EQ(j["nodes"].get<Index>(), m.num_nodes());
  EXPECT_EQ(j["elems"].get<Index>(), m.num_hexes());
  ASSERT_EQ(j["blocks"].size(), static_cast<std::size_t>(m.topology.num_volumes()));
  for (Index v = 0; v < m.topology.num_volumes(); ++v)
    EXPECT_EQ(j["blocks"][static_cast<std::size_t>(v)].get<Index>(),
              std::count(m.hex_volume.begin(), m.hex_volume.end(), v));
  ASSERT_EQ(j["sides"].size(), static_cast<std::size_t>(m.topology.num_surfaces()));
  for (Index s = 0; s < m.topology.num_surfaces(); ++s) {
    const auto got = j["sides"][static_cast<std::size_t>(s)].get<std::vector<std::vector<Index>>>();
    EXPECT_EQ(got, sorted_quads_of(m, s)) << "side set " << s + 1 << " is not surface " << s << "'s quads";
  }
  ASSERT_EQ(j["nodesets"].size(), static_cast<std::size_t>(m.topology.num_curves() + m.topology.num_vertices));
  for (Index c = 0; c < m.topology.num_curves(); ++c) {
    std::set<Index> want;
    for (std::size_t l = 0; l < m.lines.size(); ++l)
      if (m.line_curve[l] == c) want.insert(m.lines[l].begin(), m.lines[l].end());
    const auto got = j["nodesets"][static_cast<std::size_t>(c)].get<std::vector<Index>>();
    EXPECT_EQ(std::set<Index>(got.begin(), got.end()), want) << "curve " << c;
  }
  for (Index v = 0; v < m.topology.num_vertices; ++v)
    EXPECT_EQ(j["nodesets"][static_cast<std::size_t>(m.topology.num_curves() + v)].get<std::vector<Index>>(),
              std::vector<Index>{m.vertex_node[static_cast<std::size_t>(v)]});
}

TEST(Exodus, BoxReadsBackWithBlocksSideSetsAndNodeSets) {
  if (!have_netcdf4()) GTEST_SKIP() << "/usr/bin/python3 cannot import netCDF4 (apt-get install python3-netcdf4)";
  const HexMesh m = structured_box_mesh(Vec3(-1, 0, 2), Vec3(1, 3, 3), {4, 5, 3});
  const fs::path dir = test::temp_dir("exodus_box");
  write_exodus(m, dir / "box.exo");
  const json j = read_back(dir / "box.exo");
  expect_matches(m, j);
  EXPECT_EQ(j["eb_names"], json::array({"box"}));
  EXPECT_EQ(j["ss_names"][0], "surface_1");
  EXPECT_EQ(j["ns_names"][0], "curve_1");
  EXPECT_EQ(j["ns_names"][12], "vertex_1");
  EXPECT_DOUBLE_EQ(j["x0"].get<double>(), m.nodes[0].x());
}

TEST(Exodus, TwoVolumesGiveTwoBlocksAndAnInterfaceSideSet) {
  if (!have_netcdf4()) GTEST_SKIP() << "/usr/bin/python3 cannot import netCDF4";
  const HexMesh m = structured_lattice_mesh({std::vector<double>{0, 1, 2}, {0, 1}, {0, 1}}, {0, 1}, {2, 2, 2});
  const fs::path dir = test::temp_dir("exodus_two");
  write_exodus(m, dir / "two.exo");
  const json j = read_back(dir / "two.exo");
  expect_matches(m, j);
  EXPECT_EQ(j["block_ids"], json::array({1, 2}));
}

TEST(Exodus, SameBytesTwiceAndNoFileOnFailure) {
  const HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), {3, 3, 3});
  const fs::path dir = test::temp_dir("exodus_bytes");
  write_exodus(m, dir / "a.exo");
  write_exodus(m, dir / "b.exo");
  auto bytes = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(bytes(dir / "a.exo"), bytes(dir / "b.exo"));
  EXPECT_THROW(write_exodus(m, dir / "missing" / "c.exo"), IOError);
  EXPECT_FALSE(fs::exists(dir / "missing"));
  EXPECT_EQ(exodus_side_of_face(2), 1);  // face {0,1,5,4} is Exodus side 1
}

}  // namespace
}  // namespace hexembed
