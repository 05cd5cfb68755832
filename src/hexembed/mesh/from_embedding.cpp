#include "hexembed/mesh/from_embedding.hpp"

#include <algorithm>
#include <unordered_map>
#include <utility>

namespace hexembed {

namespace {

/// Sorted, duplicate-free copy of `v`.
std::vector<Index> sorted_unique(std::vector<Index> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

/// Rank of a dimension for "lowest-dimensional owner wins" (an unset owner ranks last).
int dim_rank(Dim d) { return d == Dim::None ? 4 : static_cast<int>(d); }

/// Lowers `cur` to `cand` when `cand` is of a lower dimension, or of the same one with a lower id.
void lower_owner(EntityRef& cur, const EntityRef& cand) {
  const int rc = dim_rank(cur.dim), rn = dim_rank(cand.dim);
  if (rn < rc || (rn == rc && cand.id < cur.id)) cur = cand;
}

}  // namespace

MeshTopology topology_of(const BRep& brep) {
  MeshTopology t;
  t.num_vertices = brep.num_vertices();
  // Curves: their end vertices (a closed curve with a vertex lists it once).
  t.curve_vertices.resize(brep.curves.size());
  t.curve_names.resize(brep.curves.size());
  for (std::size_t c = 0; c < brep.curves.size(); ++c) {
    const Curve& cu = brep.curves[c];
    std::vector<Index>& out = t.curve_vertices[c];
    if (cu.start != kNone) out.push_back(cu.start);
    if (cu.end != kNone && cu.end != cu.start) out.push_back(cu.end);
    t.curve_names[c] = cu.name;
  }
  // Surfaces: bounding curves from the loops and from Curve::surfaces (sorted, no repeats).
  t.surface_curves.resize(brep.surfaces.size());
  t.surface_volumes.resize(brep.surfaces.size());
  t.surface_names.resize(brep.surfaces.size());
  for (std::size_t c = 0; c < brep.curves.size(); ++c)
    for (SurfaceId s : brep.curves[c].surfaces)
      if (s >= 0 && s < brep.num_surfaces()) t.surface_curves[static_cast<std::size_t>(s)].push_back(static_cast<Index>(c));
  for (std::size_t s = 0; s < brep.surfaces.size(); ++s) {
    const Surface& su = brep.surfaces[s];
    for (const auto& loop : su.loops)
      for (const CurveUse& use : loop) t.surface_curves[s].push_back(use.curve);
    t.surface_curves[s] = sorted_unique(std::move(t.surface_curves[s]));
    t.surface_volumes[s] = {su.inner, su.outer};
    t.surface_names[s] = su.name;
  }
  // Volumes: their bounding surfaces (sorted, no repeats).
  t.volume_surfaces.resize(brep.volumes.size());
  t.volume_names.resize(brep.volumes.size());
  for (std::size_t v = 0; v < brep.volumes.size(); ++v) {
    std::vector<Index> ids;
    for (const SurfaceUse& use : brep.volumes[v].surfaces) ids.push_back(use.surface);
    t.volume_surfaces[v] = sorted_unique(std::move(ids));
    t.volume_names[v] = brep.volumes[v].name;
  }
  // Vertices: positions and names.
  t.vertex_points.resize(brep.vertices.size());
  t.vertex_names.resize(brep.vertices.size());
  for (std::size_t v = 0; v < brep.vertices.size(); ++v) {
    t.vertex_points[v] = brep.vertex_point(static_cast<VertexId>(v));
    t.vertex_names[v] = brep.vertices[v].name;
  }
  return t;
}

namespace {

/// The corner order of the hexes: a mirroring transform (never produced by make_grid, but a Grid
/// accepts any matrix) would turn every element inside out; the corners are swapped then.
const std::array<int, 8>& corner_order(const BaseGrid& grid) {
  static constexpr std::array<int, 8> kStraight{0, 1, 2, 3, 4, 5, 6, 7}, kFlipped{4, 5, 6, 7, 0, 1, 2, 3};
  return grid.transform().rotation.determinant() < 0 ? kFlipped : kStraight;
}

/// Hexes and their nodes on the uniform grid, cell layer by cell layer (two dense per-layer maps,
/// no grid-sized map). `requests` (sorted grid node ids) are resolved to mesh nodes as the layers
/// go by (kNone: no hex uses the node).
void hexes_by_layers(const Embedding& embedding, const std::vector<GridIndex>& requests, HexMesh& mesh,
                     std::vector<GridIndex>& node_grid, std::vector<Index>& request_node,
                     const MeshFromEmbeddingOptions& options) {
  const Grid& grid = embedding.grid().uniform();
  const auto& dims = grid.cells();
  const std::int64_t nx = dims[0], ny = dims[1], nz = dims[2];
  const std::int64_t layer_nodes = (nx + 1) * (ny + 1);
  const std::int64_t layer_cells = nx * ny;
  const std::array<int, 8>& order = corner_order(embedding.grid());
  std::size_t next_request = 0;
  std::vector<Index> lower(static_cast<std::size_t>(layer_nodes), kNone), upper(lower);
  std::vector<std::int64_t> lower_touched, upper_touched;
  const auto& owners = embedding.cell_owners();
  auto finish_layer = [&](std::int64_t k, const std::vector<Index>& map) {
    const GridIndex base = k * layer_nodes, end = base + layer_nodes;
    while (next_request < requests.size() && requests[next_request] < end) {
      request_node[next_request] = map[static_cast<std::size_t>(requests[next_request] - base)];
      ++next_request;
    }
  };
  for (std::int64_t k = 0; k < nz; ++k) {
    const GridIndex first = k * layer_cells;
    for (GridIndex c = first; c < first + layer_cells; ++c) {
      const VolumeId v = owners[static_cast<std::size_t>(c)];
      if (v < 0) continue;  // kNone (undecided) or kExcluded (outside)
      const auto corners = grid.cell_nodes(c);
      std::array<Index, 8> hex{};
      for (int q = 0; q < 8; ++q) {
        const int corner = order[q];
        const bool top = corner >= 4;
        auto& map = top ? upper : lower;
        auto& touched = top ? upper_touched : lower_touched;
        const auto local = static_cast<std::size_t>(corners[corner] - (k + (top ? 1 : 0)) * layer_nodes);
        Index& slot = map[local];
        if (slot == kNone) {
          slot = static_cast<Index>(node_grid.size());
          node_grid.push_back(corners[corner]);
          mesh.node_owner.push_back({Dim::Volume, v});
          touched.push_back(static_cast<std::int64_t>(local));
        } else {
          lower_owner(mesh.node_owner[static_cast<std::size_t>(slot)], {Dim::Volume, v});
        }
        hex[q] = slot;
      }
      mesh.hexes.push_back(hex);
      mesh.hex_volume.push_back(v);
    }
    // Node layer k is complete: resolve its requests, then recycle its map for layer k+2.
    finish_layer(k, lower);
    for (std::int64_t local : lower_touched) lower[static_cast<std::size_t>(local)] = kNone;
    lower_touched.clear();
    std::swap(lower, upper);
    std::swap(lower_touched, upper_touched);
    if (k % 16 == 15) report_progress(options.progress, "mesh", 0.9 * static_cast<double>(k + 1) / static_cast<double>(nz));
  }
  finish_layer(nz, lower);
}

/// The same on any grid (an adaptive one): cells in id order, nodes through a hash map.
void hexes_by_map(const Embedding& embedding, const std::vector<GridIndex>& requests, HexMesh& mesh,
                  std::vector<GridIndex>& node_grid, std::vector<Index>& request_node,
                  const MeshFromEmbeddingOptions& options) {
  const BaseGrid& grid = embedding.grid();
  const std::array<int, 8>& order = corner_order(grid);
  std::unordered_map<GridIndex, Index> node_of;
  node_of.reserve(mesh.hexes.capacity() + mesh.hexes.capacity() / 8 + 64);
  const auto& owners = embedding.cell_owners();
  const GridIndex ncell = grid.num_cells();
  for (GridIndex c = 0; c < ncell; ++c) {
    const VolumeId v = owners[static_cast<std::size_t>(c)];
    if (v < 0) continue;
    const auto corners = grid.cell_nodes(c);
    std::array<Index, 8> hex{};
    for (int q = 0; q < 8; ++q) {
      const GridIndex n = corners[static_cast<std::size_t>(order[q])];
      auto [it, fresh] = node_of.try_emplace(n, static_cast<Index>(node_grid.size()));
      if (fresh) {
        node_grid.push_back(n);
        mesh.node_owner.push_back({Dim::Volume, v});
      } else {
        lower_owner(mesh.node_owner[static_cast<std::size_t>(it->second)], {Dim::Volume, v});
      }
      hex[q] = it->second;
    }
    mesh.hexes.push_back(hex);
    mesh.hex_volume.push_back(v);
    if (c % 65536 == 65535)
      report_progress(options.progress, "mesh", 0.9 * static_cast<double>(c + 1) / static_cast<double>(ncell));
  }
  for (std::size_t i = 0; i < requests.size(); ++i) {
    auto it = node_of.find(requests[i]);
    if (it != node_of.end()) request_node[i] = it->second;
  }
}

}  // namespace

HexMesh mesh_from_embedding(const BRep& brep, const Embedding& embedding, const MeshFromEmbeddingOptions& options) {
  const BaseGrid& grid = embedding.grid();
  const bool mirrored = grid.transform().rotation.determinant() < 0;

  HexMesh mesh;
  mesh.topology = topology_of(brep);
  std::vector<GridIndex> node_grid;  // per mesh node: its grid node id

  const auto face_entries = embedding.sorted_faces();
  const auto edge_entries = embedding.sorted_edges();
  const auto node_entries = embedding.sorted_nodes();

  // Step 1: the grid nodes the sparse owners refer to (sorted), resolved to mesh nodes while the
  // hexes are numbered, so no grid-sized map is ever needed.
  std::vector<GridIndex> requests;
  requests.reserve(4 * face_entries.size() + 2 * edge_entries.size() + node_entries.size());
  for (const auto& [f, s] : face_entries)
    for (GridIndex n : grid.face_nodes(f)) requests.push_back(n);
  for (const auto& [e, c] : edge_entries)
    for (GridIndex n : grid.edge_nodes(e)) requests.push_back(n);
  for (const auto& [n, v] : node_entries) requests.push_back(n);
  std::sort(requests.begin(), requests.end());
  requests.erase(std::unique(requests.begin(), requests.end()), requests.end());
  std::vector<Index> request_node(requests.size(), kNone);

  // Step 2: hexes in cell-id order, their corner nodes numbered in order of first use.
  const auto num_hexes = static_cast<std::size_t>(embedding.count_owned_cells());
  mesh.hexes.reserve(num_hexes);
  mesh.hex_volume.reserve(num_hexes);
  // Nodes: about one per hex for a chunky model (exact count unknown until the end).
  node_grid.reserve(num_hexes + num_hexes / 8 + 64);
  mesh.node_owner.reserve(node_grid.capacity());
  if (grid.adaptive())
    hexes_by_map(embedding, requests, mesh, node_grid, request_node, options);
  else
    hexes_by_layers(embedding, requests, mesh, node_grid, request_node, options);
  const auto& owners = embedding.cell_owners();
  // Mesh node of a requested grid node; grid nodes no hex uses (an owned face or edge away from the
  // owned cells: the verifier reports it) are appended in order of first use.
  auto mesh_node = [&](GridIndex n) -> Index {
    const auto pos = static_cast<std::size_t>(std::lower_bound(requests.begin(), requests.end(), n) - requests.begin());
    Index& slot = request_node[pos];
    if (slot == kNone) {
      slot = static_cast<Index>(node_grid.size());
      node_grid.push_back(n);
      mesh.node_owner.push_back({});
    }
    return slot;
  };

  // Step 3: quads for owned faces, the normal out of the surface's inner volume.
  auto cell_volume = [&](GridIndex c) {  // kNone off the grid, undecided or excluded
    if (c == kNoGrid) return kNone;
    const VolumeId v = owners[static_cast<std::size_t>(c)];
    return v < 0 ? kNone : v;
  };
  mesh.quads.reserve(face_entries.size());
  mesh.quad_surface.reserve(face_entries.size());
  for (const auto& [f, s] : face_entries) {
    const auto gn = grid.face_nodes(f);  // the face's normal: towards face_cells[1]
    std::array<Index, 4> q{};
    for (int i = 0; i < 4; ++i) q[i] = mesh_node(gn[i]);
    // The quad keeps the face's orientation when the inner volume is on the face_cells[0] side.
    const auto cells = grid.face_cells(f);
    const VolumeId below = cell_volume(cells[0]), above = cell_volume(cells[1]);
    VolumeId inner = kNone, outer = kNone;
    if (s >= 0 && s < brep.num_surfaces()) {
      inner = brep.surfaces[static_cast<std::size_t>(s)].inner;
      outer = brep.surfaces[static_cast<std::size_t>(s)].outer;
    }
    bool plus_axis = true;
    if (below == inner && above != inner) plus_axis = true;
    else if (above == inner && below != inner) plus_axis = false;
    else if (above == outer && below != outer) plus_axis = true;
    else if (below == outer && above != outer) plus_axis = false;
    if (plus_axis == mirrored) q = {q[0], q[3], q[2], q[1]};
    mesh.quads.push_back(q);
    mesh.quad_surface.push_back(s);
    for (Index n : q) lower_owner(mesh.node_owner[static_cast<std::size_t>(n)], {Dim::Surface, s});
  }
  report_progress(options.progress, "mesh", 0.93);

  // Step 4: lines for owned edges (in the edge's node order).
  mesh.lines.reserve(edge_entries.size());
  mesh.line_curve.reserve(edge_entries.size());
  for (const auto& [e, c] : edge_entries) {
    const auto gn = grid.edge_nodes(e);
    const std::array<Index, 2> l{mesh_node(gn[0]), mesh_node(gn[1])};
    mesh.lines.push_back(l);
    mesh.line_curve.push_back(c);
    for (Index n : l) lower_owner(mesh.node_owner[static_cast<std::size_t>(n)], {Dim::Curve, c});
  }

  // Step 5: vertex nodes (a vertex owning several nodes keeps the lowest grid id's).
  mesh.vertex_node.assign(static_cast<std::size_t>(brep.num_vertices()), kNone);
  for (const auto& [n, v] : node_entries) {
    const Index m = mesh_node(n);
    lower_owner(mesh.node_owner[static_cast<std::size_t>(m)], {Dim::Vertex, v});
    if (v >= 0 && v < brep.num_vertices() && mesh.vertex_node[static_cast<std::size_t>(v)] == kNone)
      mesh.vertex_node[static_cast<std::size_t>(v)] = m;
  }

  // Step 6: positions, grid space -> model space.
  mesh.nodes.resize(node_grid.size());
  for (std::size_t i = 0; i < node_grid.size(); ++i)
    mesh.nodes[i] = grid.transform().to_model(grid.node_position(node_grid[i]));
  report_progress(options.progress, "mesh", 1.0);
  return mesh;
}

}  // namespace hexembed
