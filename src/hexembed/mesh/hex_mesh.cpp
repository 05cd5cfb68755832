#include "hexembed/mesh/hex_mesh.hpp"

#include <fmt/format.h>

#include <stdexcept>

namespace hexembed {

namespace {

[[noreturn]] void fail(const std::string& what) { throw std::logic_error("mesh arrays: " + what); }

bool in_range(Index id, Index n) { return id >= 0 && id < n; }

/// Step helper: every id list of an entity kind refers to entities of the kind below it.
void check_lists(const std::vector<std::vector<Index>>& lists, Index bound, const char* owner, const char* kind) {
  for (std::size_t i = 0; i < lists.size(); ++i)
    for (Index id : lists[i])
      if (!in_range(id, bound)) fail(fmt::format("{} {} refers to {} {} of {}", owner, i, kind, id, bound));
}

void check_names(const std::vector<std::string>& names, Index count, const char* kind) {
  if (!names.empty() && static_cast<Index>(names.size()) != count)
    fail(fmt::format("{} {} names for {} {}s", names.size(), kind, count, kind));
}

}  // namespace

void validate_arrays(const HexMesh& mesh) {
  const MeshTopology& t = mesh.topology;
  const Index nv = t.num_vertices, nc = t.num_curves(), ns = t.num_surfaces(), nvol = t.num_volumes();

  // Step 1: the topology is self-consistent.
  if (nv < 0) fail("negative vertex count");
  check_lists(t.curve_vertices, nv, "curve", "vertex");
  check_lists(t.surface_curves, nc, "surface", "curve");
  check_lists(t.volume_surfaces, ns, "volume", "surface");
  if (static_cast<Index>(t.surface_volumes.size()) != ns)
    fail(fmt::format("{} surface volume pairs for {} surfaces", t.surface_volumes.size(), ns));
  for (std::size_t s = 0; s < t.surface_volumes.size(); ++s)
    for (Index v : t.surface_volumes[s])
      if (v != kNone && !in_range(v, nvol)) fail(fmt::format("surface {} refers to volume {} of {}", s, v, nvol));
  if (!t.vertex_points.empty() && static_cast<Index>(t.vertex_points.size()) != nv)
    fail(fmt::format("{} vertex points for {} vertices", t.vertex_points.size(), nv));
  check_names(t.vertex_names, nv, "vertex");
  check_names(t.curve_names, nc, "curve");
  check_names(t.surface_names, ns, "surface");
  check_names(t.volume_names, nvol, "volume");

  // Step 2: nodes and their owners.
  const Index nn = mesh.num_nodes();
  if (mesh.node_owner.size() != mesh.nodes.size())
    fail(fmt::format("{} node owners for {} nodes", mesh.node_owner.size(), mesh.nodes.size()));
  for (Index i = 0; i < nn; ++i) {
    if (!mesh.nodes[static_cast<std::size_t>(i)].allFinite()) fail(fmt::format("node {} has a non-finite coordinate", i));
    const EntityRef& o = mesh.node_owner[static_cast<std::size_t>(i)];
    Index bound = 0;
    switch (o.dim) {
      case Dim::Vertex: bound = nv; break;
      case Dim::Curve: bound = nc; break;
      case Dim::Surface: bound = ns; break;
      case Dim::Volume: bound = nvol; break;
      case Dim::None: fail(fmt::format("node {} has no owner", i));
    }
    if (!in_range(o.id, bound)) fail(fmt::format("node {} is owned by {} {} of {}", i, dim_name(o.dim), o.id, bound));
  }

  // Step 3: elements: sizes, corner ranges, owners.
  auto check_elements = [&](const auto& elems, const std::vector<Index>& owner, Index bound, const char* kind,
                            const char* owner_kind) {
    if (owner.size() != elems.size())
      fail(fmt::format("{} {} owners for {} {}s", owner.size(), owner_kind, elems.size(), kind));
    for (std::size_t e = 0; e < elems.size(); ++e) {
      for (Index n : elems[e])
        if (!in_range(n, nn)) fail(fmt::format("{} {} refers to node {} of {}", kind, e, n, nn));
      if (!in_range(owner[e], bound))
        fail(fmt::format("{} {} is owned by {} {} of {}", kind, e, owner_kind, owner[e], bound));
    }
  };
  check_elements(mesh.hexes, mesh.hex_volume, nvol, "hex", "volume");
  check_elements(mesh.quads, mesh.quad_surface, ns, "quad", "surface");
  check_elements(mesh.lines, mesh.line_curve, nc, "line", "curve");

  // Step 4: vertex nodes (empty, or one entry per vertex).
  if (!mesh.vertex_node.empty() && static_cast<Index>(mesh.vertex_node.size()) != nv)
    fail(fmt::format("{} vertex nodes for {} vertices", mesh.vertex_node.size(), nv));
  for (std::size_t v = 0; v < mesh.vertex_node.size(); ++v) {
    const Index n = mesh.vertex_node[v];
    if (n != kNone && !in_range(n, nn)) fail(fmt::format("vertex {} refers to node {} of {}", v, n, nn));
  }
}

}  // namespace hexembed
