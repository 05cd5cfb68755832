#include "hexembed/complete/pillow.hpp"

#include "hexembed/complete/adjacency.hpp"

#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>

namespace hexembed {

namespace {

/// The hex between face f (oriented out of the hexes that keep the copies) and the copies of its
/// nodes: the copies as its bottom face, f as its top (VTK order, positive Jacobian).
template <class CopyMap>
std::array<Index, 8> hex_on_face(const std::array<Index, 4>& f, const CopyMap& copy) {
  std::array<Index, 8> hex{};
  for (std::size_t k = 0; k < 4; ++k) {
    hex[k] = copy.at(f[k]);
    hex[k + 4] = f[k];
  }
  return hex;
}

/// Where the copy of boundary node n for volume v starts: a quarter of the way from n to the mean
/// centre of v's hexes at n (among the first `hex_limit` hexes), so that the sheet has thickness.
Vec3 inward(const HexMesh& mesh, const Csr& hexes_of, Index n, Index v, std::size_t hex_limit) {
  const Vec3 p = mesh.nodes[static_cast<std::size_t>(n)];
  Vec3 centre = Vec3::Zero();
  int count = 0;
  if (n < hexes_of.rows()) {
    for (Index h : hexes_of.row(n)) {
      if (static_cast<std::size_t>(h) >= hex_limit || mesh.hex_volume[static_cast<std::size_t>(h)] != v) continue;
      Vec3 c = Vec3::Zero();
      for (Index k : mesh.hexes[static_cast<std::size_t>(h)]) c += mesh.nodes[static_cast<std::size_t>(k)];
      centre += c / 8.0;
      ++count;
    }
  }
  return count == 0 ? p : Vec3(p + 0.25 * (centre / count - p));
}

}  // namespace

PillowReport pillow_surfaces(HexMesh& mesh, const PillowOptions& options) {
  validate_arrays(mesh);
  PillowReport report;
  const MeshTopology& topo = mesh.topology;
  const Index nvol = topo.num_volumes();
  const auto old_hexes = static_cast<std::size_t>(mesh.num_hexes());
  report_progress(options.progress, "pillow", 0.0);

  // Step 1: per volume, the quads that bound it and on which side (inner: the quad's normal points
  // out of the volume).
  struct Side {
    Index quad;
    bool inner;
  };
  std::vector<std::vector<Side>> sides(static_cast<std::size_t>(nvol));
  for (std::size_t q = 0; q < mesh.quads.size(); ++q) {
    const auto sv = topo.surface_volumes[static_cast<std::size_t>(mesh.quad_surface[q])];
    if (sv[0] != kNone) sides[static_cast<std::size_t>(sv[0])].push_back({static_cast<Index>(q), true});
    if (sv[1] != kNone && sv[1] != sv[0])
      sides[static_cast<std::size_t>(sv[1])].push_back({static_cast<Index>(q), false});
  }

  const Csr hexes_of = node_hexes(mesh);  // of the old hexes (new ones are appended after them)
  for (Index v = 0; v < nvol; ++v) {
    report_progress(options.progress, "pillow", static_cast<double>(v) / std::max<Index>(nvol, 1));
    const auto& vs = sides[static_cast<std::size_t>(v)];
    if (vs.empty()) continue;
    // Step 2: the copies of v's boundary nodes, in node order.
    std::vector<Index> boundary;
    for (const Side& s : vs)
      for (Index n : mesh.quads[static_cast<std::size_t>(s.quad)]) boundary.push_back(n);
    std::sort(boundary.begin(), boundary.end());
    boundary.erase(std::unique(boundary.begin(), boundary.end()), boundary.end());
    std::unordered_map<Index, Index> copy;  // lookups only
    copy.reserve(boundary.size());
    for (Index n : boundary) {
      const auto c = static_cast<Index>(mesh.nodes.size());
      mesh.nodes.push_back(inward(mesh, hexes_of, n, v, old_hexes));
      mesh.node_owner.push_back({Dim::Volume, v});
      copy.emplace(n, c);
    }
    report.new_nodes += static_cast<Index>(boundary.size());
    // Step 3: v's old hexes move onto the copies.
    for (std::size_t h = 0; h < old_hexes; ++h) {
      if (mesh.hex_volume[h] != v) continue;
      for (Index& n : mesh.hexes[h]) {
        auto it = copy.find(n);
        if (it != copy.end()) n = it->second;
      }
    }
    // Step 4: one new hex per side, the copies as its bottom face and the quad as its top, with
    // the bottom face's normal towards the top (VTK order).
    for (const Side& s : vs) {
      auto q = mesh.quads[static_cast<std::size_t>(s.quad)];
      if (!s.inner) std::swap(q[1], q[3]);  // the quad's normal points into v: turn it outwards
      mesh.hexes.push_back(hex_on_face(q, copy));
      mesh.hex_volume.push_back(v);
      ++report.new_hexes;
    }
  }
  report_progress(options.progress, "pillow", 1.0);
  return report;
}

namespace {

using FaceKey = std::array<Index, 4>;

FaceKey face_key(std::array<Index, 4> f) {
  std::sort(f.begin(), f.end());
  return f;
}

/// True when two consecutive edges of `quad` lie on one curve; `edge_curve(a, b)` gives the curve
/// of mesh edge (a, b) or kNone.
template <class EdgeCurve>
bool folds_on_curve(const std::array<Index, 4>& quad, const EdgeCurve& edge_curve) {
  for (std::size_t k = 0; k < 4; ++k) {
    const Index c0 = edge_curve(quad[k], quad[(k + 1) % 4]);
    const Index c1 = edge_curve(quad[(k + 1) % 4], quad[(k + 2) % 4]);
    if (c0 != kNone && c0 == c1) return true;
  }
  return false;
}

}  // namespace

bool quad_folds_on_curve(const HexMesh& mesh, Index q) {
  // One quad: a scan of the lines is enough (pillow_curves builds a lookup for all of them).
  auto edge_curve = [&](Index a, Index b) {
    for (std::size_t l = 0; l < mesh.lines.size(); ++l)
      if (edge_key(mesh.lines[l][0], mesh.lines[l][1]) == edge_key(a, b)) return mesh.line_curve[l];
    return Index{kNone};
  };
  return folds_on_curve(mesh.quads[static_cast<std::size_t>(q)], edge_curve);
}

PillowReport pillow_curves(HexMesh& mesh, const PillowOptions& options, Index* surfaces) {
  validate_arrays(mesh);
  PillowReport report;
  Index pillowed = 0;
  const MeshTopology& topo = mesh.topology;
  report_progress(options.progress, "pillow curves", 0.0);

  // Step 1: which surfaces fold: a quad with two consecutive edges on one curve.
  std::unordered_map<std::uint64_t, Index> curve_of_edge;
  for (std::size_t l = 0; l < mesh.lines.size(); ++l)
    curve_of_edge.emplace(edge_key(mesh.lines[l][0], mesh.lines[l][1]), mesh.line_curve[l]);
  auto edge_curve = [&](Index a, Index b) {
    auto it = curve_of_edge.find(edge_key(a, b));
    return it == curve_of_edge.end() ? kNone : it->second;
  };
  std::vector<std::vector<Index>> quads_of(static_cast<std::size_t>(topo.num_surfaces()));
  for (std::size_t q = 0; q < mesh.quads.size(); ++q)
    quads_of[static_cast<std::size_t>(mesh.quad_surface[q])].push_back(static_cast<Index>(q));
  std::vector<bool> folds(static_cast<std::size_t>(topo.num_surfaces()), false);
  for (std::size_t q = 0; q < mesh.quads.size(); ++q)
    if (folds_on_curve(mesh.quads[q], edge_curve)) folds[static_cast<std::size_t>(mesh.quad_surface[q])] = true;

  // Step 2: the shrink sets, found before anything changes (the layers are disjoint): per surface
  // and side (volume), the hexes with a face on one of its quads.
  const Csr hexes_of = node_hexes(mesh);
  struct Layer {
    Index surface;
    Index volume;
    std::vector<Index> hexes;
    std::vector<Index> tops;  ///< the surface's quads on top of `hexes`
  };
  // A convex corner quad (two edges on two curves, meeting at a vertex node) stays out of the
  // layer: the sheet goes around it, and the vertex keeps one hex per surface instead of two.
  std::vector<char> is_vertex_node(mesh.nodes.size(), 0);
  for (Index n : mesh.vertex_node)
    if (n != kNone) is_vertex_node[static_cast<std::size_t>(n)] = 1;
  auto corner_quad = [&](Index q) {
    const auto& quad = mesh.quads[static_cast<std::size_t>(q)];
    for (std::size_t k = 0; k < 4; ++k) {
      const Index c0 = edge_curve(quad[(k + 3) % 4], quad[k]);
      const Index c1 = edge_curve(quad[k], quad[(k + 1) % 4]);
      if (is_vertex_node[static_cast<std::size_t>(quad[k])] && c0 != kNone && c1 != kNone && c0 != c1 &&
          edge_curve(quad[(k + 1) % 4], quad[(k + 2) % 4]) == kNone &&
          edge_curve(quad[(k + 2) % 4], quad[(k + 3) % 4]) == kNone)
        return true;
    }
    return false;
  };
  std::vector<Layer> layers;
  for (Index s = 0; s < topo.num_surfaces(); ++s) {
    if (!folds[static_cast<std::size_t>(s)]) continue;
    const auto& sv = topo.surface_volumes[static_cast<std::size_t>(s)];
    // An interface gets one layer made of both sides' hexes (key kNone): its quads are then inside
    // the layer, and the sheet around it crosses the interface along the rim. A layer on one side
    // would move the quads onto that side's copies and tear them from the other side's hexes.
    const bool interface = sv[0] != kNone && sv[1] != kNone && sv[0] != sv[1];
    std::map<Index, std::pair<std::vector<Index>, std::vector<Index>>> by_volume;  // volume -> hexes, tops
    for (Index q : quads_of[static_cast<std::size_t>(s)]) {
      if (corner_quad(q)) continue;
      const FaceKey qk = face_key(mesh.quads[static_cast<std::size_t>(q)]);
      for (Index h : hexes_of.row(mesh.quads[static_cast<std::size_t>(q)][0])) {
        const auto& hex = mesh.hexes[static_cast<std::size_t>(h)];
        for (const auto& f : kHexFaces) {
          if (face_key({hex[static_cast<std::size_t>(f[0])], hex[static_cast<std::size_t>(f[1])],
                        hex[static_cast<std::size_t>(f[2])], hex[static_cast<std::size_t>(f[3])]}) == qk) {
            auto& [hs, ts] = by_volume[interface ? kNone : mesh.hex_volume[static_cast<std::size_t>(h)]];
            hs.push_back(h);
            ts.push_back(q);
          }
        }
      }
    }
    for (auto& [v, ht] : by_volume) {
      auto& [hs, ts] = ht;
      std::sort(hs.begin(), hs.end());
      hs.erase(std::unique(hs.begin(), hs.end()), hs.end());
      std::sort(ts.begin(), ts.end());
      ts.erase(std::unique(ts.begin(), ts.end()), ts.end());
      layers.push_back({s, v, std::move(hs), std::move(ts)});
    }
  }

  // Step 3: one sheet per layer.
  for (std::size_t li = 0; li < layers.size(); ++li) {
    report_progress(options.progress, "pillow curves", static_cast<double>(li) / static_cast<double>(layers.size()));
    const Layer& L = layers[li];
    const Index s = L.surface;
    const Index v = L.volume;  // kNone: an interface's two-sided layer
    const bool inner = topo.surface_volumes[static_cast<std::size_t>(s)][0] == v;
    const Index first_side = topo.surface_volumes[static_cast<std::size_t>(s)][0];
    // The layer's top quads (not in the sheet), their nodes and how often each of their edges occurs.
    std::set<FaceKey> tops;
    std::set<Index> rim_nodes;
    std::map<std::uint64_t, int> quad_edge_count;
    for (Index q : L.tops) {
      const auto& quad = mesh.quads[static_cast<std::size_t>(q)];
      tops.insert(face_key(quad));
      for (std::size_t k = 0; k < 4; ++k) {
        rim_nodes.insert(quad[k]);
        ++quad_edge_count[edge_key(quad[k], quad[(k + 1) % 4])];
      }
    }
    // Faces of the layer: those met twice are inside it; the rest, minus the tops, are the sheet.
    std::map<FaceKey, int> count;
    for (Index h : L.hexes) {
      const auto& hex = mesh.hexes[static_cast<std::size_t>(h)];
      for (const auto& f : kHexFaces)
        ++count[face_key({hex[static_cast<std::size_t>(f[0])], hex[static_cast<std::size_t>(f[1])],
                          hex[static_cast<std::size_t>(f[2])], hex[static_cast<std::size_t>(f[3])]})];
    }
    struct SheetFace {
      std::array<Index, 4> face;  ///< oriented out of the layer
      Index volume;               ///< of the layer hex it bounds
    };
    std::vector<SheetFace> sheet;
    std::map<Index, Index> volume_at;  // sheet node -> volume of a layer hex at it (rim nodes aside)
    for (Index h : L.hexes) {
      const auto& hex = mesh.hexes[static_cast<std::size_t>(h)];
      const Index hv = mesh.hex_volume[static_cast<std::size_t>(h)];
      for (const auto& f : kHexFaces) {
        const std::array<Index, 4> face{hex[static_cast<std::size_t>(f[0])], hex[static_cast<std::size_t>(f[1])],
                                        hex[static_cast<std::size_t>(f[2])], hex[static_cast<std::size_t>(f[3])]};
        const FaceKey k = face_key(face);
        if (count[k] != 1 || tops.count(k)) continue;
        sheet.push_back({face, hv});
        for (Index n : face) volume_at.emplace(n, hv);
      }
    }
    if (sheet.empty()) continue;
    // Copies of the sheet's nodes: rim nodes become the surface's, the others interior.
    std::map<Index, Index> copy;
    for (const auto& sf : sheet)
      for (Index n : sf.face) copy.emplace(n, kNone);
    std::map<Index, std::pair<Vec3, int>> layer_centre;  // node -> sum of layer hex centres at it, count
    for (Index h : L.hexes) {
      Vec3 c = Vec3::Zero();
      for (Index k : mesh.hexes[static_cast<std::size_t>(h)]) c += mesh.nodes[static_cast<std::size_t>(k)];
      for (Index k : mesh.hexes[static_cast<std::size_t>(h)]) {
        auto it = layer_centre.try_emplace(k, Vec3::Zero(), 0).first;
        it->second.first += c / 8.0;
        ++it->second.second;
      }
    }
    // Two-sided: the layer's hexes lie on both sides of a rim node, so their mean centre is about
    // the node itself; its copy moves along the surface instead, towards the centres of the
    // surface's quads at it.
    std::map<Index, std::pair<Vec3, int>> top_centre;  // rim node -> sum of top quad centres at it, count
    if (v == kNone)
      for (Index q : L.tops) {
        const auto& quad = mesh.quads[static_cast<std::size_t>(q)];
        Vec3 c = Vec3::Zero();
        for (Index k : quad) c += mesh.nodes[static_cast<std::size_t>(k)];
        for (Index k : quad) {
          auto it = top_centre.try_emplace(k, Vec3::Zero(), 0).first;
          it->second.first += c / 4.0;
          ++it->second.second;
        }
      }
    for (auto& [n, c] : copy) {
      c = static_cast<Index>(mesh.nodes.size());
      const Vec3 p = mesh.nodes[static_cast<std::size_t>(n)];
      const auto& centres = v == kNone && rim_nodes.count(n) ? top_centre : layer_centre;
      const auto it = centres.find(n);
      mesh.nodes.push_back(it == centres.end() ? p : Vec3(p + 0.25 * (it->second.first / it->second.second - p)));
      // Off the rim a sheet node is inside one volume (only the surface's own nodes are on both sides).
      mesh.node_owner.push_back(rim_nodes.count(n) ? EntityRef{Dim::Surface, s}
                                                   : EntityRef{Dim::Volume, volume_at.at(n)});
    }
    report.new_nodes += static_cast<Index>(copy.size());
    // The layer and the surface's quads move onto the copies.
    for (Index h : L.hexes)
      for (Index& n : mesh.hexes[static_cast<std::size_t>(h)]) {
        auto it = copy.find(n);
        if (it != copy.end()) n = it->second;
      }
    for (Index q : L.tops)
      for (Index& n : mesh.quads[static_cast<std::size_t>(q)]) {
        auto it = copy.find(n);
        if (it != copy.end()) n = it->second;
      }
    // New hexes between each sheet face and its copy; their side faces on the rim's curve edges
    // (edges of exactly one top quad of the layer) are new quads of the surface.
    for (const auto& [f, hv] : sheet) {
      const std::array<Index, 8> hex = hex_on_face(f, copy);
      mesh.hexes.push_back(hex);
      mesh.hex_volume.push_back(hv);
      ++report.new_hexes;
      // Two-sided: the rim quad between the new hexes of both sides is written once, from the side
      // whose outward normal the surface's quads carry.
      if (v == kNone && hv != first_side) continue;
      for (std::size_t k = 0; k < 4; ++k) {
        const Index a = f[k], b = f[(k + 1) % 4];
        if (!rim_nodes.count(a) || !rim_nodes.count(b)) continue;
        auto it = quad_edge_count.find(edge_key(a, b));
        if (it == quad_edge_count.end() || it->second != 1) continue;
        // The side face (a, b, b*, a*) of the new hex, oriented out of it (kHexFaces order).
        for (const auto& hf : kHexFaces) {
          const std::array<Index, 4> face{hex[static_cast<std::size_t>(hf[0])], hex[static_cast<std::size_t>(hf[1])],
                                          hex[static_cast<std::size_t>(hf[2])], hex[static_cast<std::size_t>(hf[3])]};
          if (face_key(face) != face_key({a, b, copy.at(b), copy.at(a)})) continue;
          std::array<Index, 4> quad = face;
          if (v != kNone && !inner) std::swap(quad[1], quad[3]);
          mesh.quads.push_back(quad);
          mesh.quad_surface.push_back(s);
        }
      }
    }
    ++pillowed;
  }
  if (surfaces) *surfaces = pillowed;
  report_progress(options.progress, "pillow curves", 1.0);
  return report;
}

}  // namespace hexembed
