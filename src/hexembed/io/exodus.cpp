#include "hexembed/io/exodus.hpp"

#include "hexembed/core/atomic_file.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/io/ownership_sets.hpp"

#include <exodusII.h>
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <mutex>
#include <string>
#include <vector>

namespace hexembed {

int exodus_side_of_face(int f) {
  // kHexFaces (0-based corners): {0,3,2,1} {4,5,6,7} {0,1,5,4} {1,2,6,5} {2,3,7,6} {3,0,4,7}.
  // Exodus HEX8 sides: 1 = {1,2,6,5}, 2 = {2,3,7,6}, 3 = {3,4,8,7}, 4 = {1,5,8,4}, 5 = {1,4,3,2},
  // 6 = {5,6,7,8} (1-based corners).
  static constexpr std::array<int, 6> kSide = {5, 6, 1, 2, 3, 4};
  return kSide.at(static_cast<std::size_t>(f));
}

namespace {

/// Throws IOError naming the file and the Exodus call when `status` reports an error.
void check(int status, const char* what, const std::filesystem::path& path) {
  if (status < 0) throw IOError(fmt::format("{}: cannot write Exodus II ({} failed, status {})", path.string(), what, status));
}

std::vector<char*> name_pointers(std::vector<std::string>& names) {
  std::vector<char*> out;
  for (auto& n : names) out.push_back(n.data());
  return out;
}

}  // namespace

void write_exodus(const HexMesh& mesh, const std::filesystem::path& path) {
  OwnershipSets sets = ownership_sets(mesh);
  const MeshTopology& t = mesh.topology;
  AtomicFile file(path);
  file.close_stream();
  const std::string tmp = file.temp_path().string();

  // libexodus keeps global state (error options); one writer at a time.
  static std::mutex exodus_mutex;
  std::lock_guard<std::mutex> lock(exodus_mutex);
  ex_opts(0);  // errors are returned, never printed or fatal
  int cpu_ws = 8, io_ws = 8;
  const int exo = ex_create(tmp.c_str(), EX_CLOBBER, &cpu_ws, &io_ws);
  if (exo < 0) throw IOError(fmt::format("{}: cannot create the Exodus II file", path.string()));
  try {
    // Step 1: sizes.
    Index nblocks = 0;
    for (const auto& b : sets.block_hexes) nblocks += b.empty() ? 0 : 1;
    Index nnodesets = 0;
    for (const auto& c : sets.curve_nodes) nnodesets += c.empty() ? 0 : 1;
    for (Index n : sets.vertex_node) nnodesets += n == kNone ? 0 : 1;
    Index nsidesets = 0;
    for (const auto& s : sets.surface_sides) nsidesets += s.empty() ? 0 : 1;
    check(ex_put_init(exo, "hexembed all-hex mesh", 3, mesh.num_nodes(), mesh.num_hexes(), nblocks, nnodesets, nsidesets),
          "ex_put_init", path);
    // Step 2: coordinates.
    std::vector<double> x(mesh.nodes.size()), y(mesh.nodes.size()), z(mesh.nodes.size());
    for (std::size_t i = 0; i < mesh.nodes.size(); ++i) x[i] = mesh.nodes[i].x(), y[i] = mesh.nodes[i].y(), z[i] = mesh.nodes[i].z();
    check(ex_put_coord(exo, x.data(), y.data(), z.data()), "ex_put_coord", path);
    std::vector<std::string> coord_names{"x", "y", "z"};
    auto cp = name_pointers(coord_names);
    check(ex_put_coord_names(exo, cp.data()), "ex_put_coord_names", path);
    // Step 3: one HEX8 block per volume (1-based node numbers).
    for (Index v = 0; v < t.num_volumes(); ++v) {
      const auto& hexes = sets.block_hexes[static_cast<std::size_t>(v)];
      if (hexes.empty()) continue;
      check(ex_put_block(exo, EX_ELEM_BLOCK, v + 1, "HEX8", static_cast<int64_t>(hexes.size()), 8, 0, 0, 0), "ex_put_block", path);
      std::vector<int> conn;
      conn.reserve(hexes.size() * 8);
      for (Index h : hexes)
        for (Index n : mesh.hexes[static_cast<std::size_t>(h)]) conn.push_back(n + 1);
      check(ex_put_conn(exo, EX_ELEM_BLOCK, v + 1, conn.data(), nullptr, nullptr), "ex_put_conn", path);
      check(ex_put_name(exo, EX_ELEM_BLOCK, v + 1, sets.volume_names[static_cast<std::size_t>(v)].c_str()), "ex_put_name", path);
    }
    // Step 4: a side set per surface.
    for (Index s = 0; s < t.num_surfaces(); ++s) {
      const auto& sides = sets.surface_sides[static_cast<std::size_t>(s)];
      if (sides.empty()) continue;
      std::vector<int> elems, side_numbers;
      for (const auto& hf : sides) {
        elems.push_back(sets.element_of_hex[static_cast<std::size_t>(hf[0])] + 1);
        side_numbers.push_back(exodus_side_of_face(hf[1]));
      }
      check(ex_put_set_param(exo, EX_SIDE_SET, s + 1, static_cast<int64_t>(sides.size()), 0), "ex_put_set_param", path);
      check(ex_put_set(exo, EX_SIDE_SET, s + 1, elems.data(), side_numbers.data()), "ex_put_set", path);
      check(ex_put_name(exo, EX_SIDE_SET, s + 1, sets.surface_names[static_cast<std::size_t>(s)].c_str()), "ex_put_name", path);
    }
    // Step 5: node sets per curve, then per vertex.
    auto put_nodeset = [&](Index id, const std::vector<Index>& nodes, const std::string& name) {
      std::vector<int> list;
      for (Index n : nodes) list.push_back(n + 1);
      check(ex_put_set_param(exo, EX_NODE_SET, id, static_cast<int64_t>(list.size()), 0), "ex_put_set_param", path);
      check(ex_put_set(exo, EX_NODE_SET, id, list.data(), nullptr), "ex_put_set", path);
      check(ex_put_name(exo, EX_NODE_SET, id, name.c_str()), "ex_put_name", path);
    };
    for (Index c = 0; c < t.num_curves(); ++c)
      if (!sets.curve_nodes[static_cast<std::size_t>(c)].empty())
        put_nodeset(c + 1, sets.curve_nodes[static_cast<std::size_t>(c)], sets.curve_names[static_cast<std::size_t>(c)]);
    for (Index v = 0; v < t.num_vertices; ++v)
      if (sets.vertex_node[static_cast<std::size_t>(v)] != kNone)
        put_nodeset(t.num_curves() + v + 1, {sets.vertex_node[static_cast<std::size_t>(v)]},
                    sets.vertex_names[static_cast<std::size_t>(v)]);
    check(ex_close(exo), "ex_close", path);
  } catch (...) {
    ex_close(exo);
    throw;
  }
  file.commit();
}

}  // namespace hexembed
