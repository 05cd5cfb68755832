#include "hexembed/mesh/structured.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <utility>

namespace hexembed {

namespace {

using I3 = std::array<std::int64_t, 3>;

/// Builds the structured mesh of a labelled lattice (see `structured_lattice_mesh`). "Lattice"
/// addresses the labelled cells and their planes, "fine" the hexes each lattice cell is split into.
class LatticeMesher {
 public:
  LatticeMesher(const std::array<std::vector<double>, 3>& planes, const std::vector<Index>& labels,
                std::array<int, 3> n, std::string source)
      : planes_(planes), labels_(labels), n_(n), src_(std::move(source)) {}

  HexMesh build() {
    check_inputs();
    find_surfaces();
    number_curves_and_vertices();
    make_nodes();
    make_elements();
    make_topology();
    return std::move(m_);
  }

 private:
  // Step 1: inputs (the same rules as lattice_brep, plus the subdivisions).
  void check_inputs() {
    std::int64_t cells = 1, fine_nodes = 1;
    for (int a = 0; a < 3; ++a) {
      if (n_[a] < 1) throw InvalidInput(fmt::format("{}: {} hexes per cell along axis {}; needs at least 1", src_, n_[a], a));
      if (planes_[a].size() < 2) throw InvalidInput(fmt::format("{}: axis {} needs at least 2 planes", src_, a));
      for (std::size_t i = 0; i + 1 < planes_[a].size(); ++i) {
        if (!std::isfinite(planes_[a][i]) || !std::isfinite(planes_[a][i + 1]) || !(planes_[a][i] < planes_[a][i + 1])) {
          throw InvalidInput(fmt::format("{}: the planes of axis {} must be finite and strictly increasing", src_, a));
        }
      }
      lat_[a] = static_cast<std::int64_t>(planes_[a].size()) - 1;
      fine_[a] = lat_[a] * n_[a];
      cells *= lat_[a];
      fine_nodes *= fine_[a] + 1;
      if (fine_nodes > (std::int64_t{1} << 28)) throw InvalidInput(fmt::format("{}: too many nodes for a test mesh", src_));
    }
    if (static_cast<std::int64_t>(labels_.size()) != cells) {
      throw InvalidInput(fmt::format("{}: {} cell labels for {} cells", src_, labels_.size(), cells));
    }
    Index max_label = kNone;
    for (Index l : labels_) {
      if (l < kNone) throw InvalidInput(fmt::format("{}: invalid cell label {}", src_, l));
      max_label = std::max(max_label, l);
    }
    if (max_label == kNone) throw InvalidInput(fmt::format("{}: no cell is labelled with a volume", src_));
    std::vector<bool> used(static_cast<std::size_t>(max_label) + 1, false);
    for (Index l : labels_) {
      if (l != kNone) used[static_cast<std::size_t>(l)] = true;
    }
    for (std::size_t v = 0; v < used.size(); ++v) {
      if (!used[v]) throw InvalidInput(fmt::format("{}: volume label {} is not used by any cell", src_, v));
    }
    num_volumes_ = max_label + 1;
  }

  /// Label of lattice cell c (kNone outside the lattice).
  [[nodiscard]] Index label(const I3& c) const {
    for (int a = 0; a < 3; ++a) {
      if (c[a] < 0 || c[a] >= lat_[a]) return kNone;
    }
    return labels_[static_cast<std::size_t>(c[0] + lat_[0] * (c[1] + lat_[1] * c[2]))];
  }
  /// Label of the fine cell f (kNone outside).
  [[nodiscard]] Index fine_label(const I3& f) const {
    for (int a = 0; a < 3; ++a) {
      if (f[a] < 0 || f[a] >= fine_[a]) return kNone;
    }
    return label({f[0] / n_[0], f[1] / n_[1], f[2] / n_[2]});
  }
  /// Lattice node id, i fastest.
  [[nodiscard]] std::int64_t lattice_node(const I3& l) const { return l[0] + (lat_[0] + 1) * (l[1] + (lat_[1] + 1) * l[2]); }
  /// Fine node id, i fastest.
  [[nodiscard]] std::int64_t fine_node(const I3& f) const { return f[0] + (fine_[0] + 1) * (f[1] + (fine_[1] + 1) * f[2]); }
  /// Coordinate of fine index f along axis a.
  [[nodiscard]] double coord(int a, std::int64_t f) const {
    const std::int64_t c = f / n_[a], r = f % n_[a];
    const auto& p = planes_[a];
    if (r == 0) return p[static_cast<std::size_t>(c)];
    const double lo = p[static_cast<std::size_t>(c)], hi = p[static_cast<std::size_t>(c + 1)];
    return lo + (hi - lo) * static_cast<double>(r) / static_cast<double>(n_[a]);
  }

  // Step 2: surfaces, one per lattice face between different labels (lattice_brep's order), and
  // the lattice edges bounding them.
  void find_surfaces() {
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      I3 count{lat_[0], lat_[1], lat_[2]};
      count[a] += 1;
      for (std::int64_t k = 0; k < count[2]; ++k) {
        for (std::int64_t j = 0; j < count[1]; ++j) {
          for (std::int64_t i = 0; i < count[0]; ++i) {
            const I3 node{i, j, k};
            I3 below = node;
            below[a] -= 1;
            const Index low = label(below), high = label(node);
            if (low == high) continue;
            SurfaceRec s;
            s.axis = a;
            s.node = node;
            s.plus = low != kNone && (high == kNone || low < high);  // normal +a out of the lower side
            s.inner = s.plus ? low : high;
            s.outer = s.plus ? high : low;
            face_surface_[{a, lattice_node(node)}] = static_cast<Index>(surfaces_.size());
            surfaces_.push_back(s);
            I3 nb = node, nc = node;
            nb[b] += 1;
            nc[c] += 1;
            edges_.insert({b, lattice_node(node)});
            edges_.insert({b, lattice_node(nc)});
            edges_.insert({c, lattice_node(node)});
            edges_.insert({c, lattice_node(nb)});
          }
        }
      }
    }
  }

  [[nodiscard]] I3 lattice_of(std::int64_t id) const {
    const std::int64_t sx = lat_[0] + 1, sy = lat_[1] + 1;
    return {id % sx, (id / sx) % sy, id / (sx * sy)};
  }

  // Step 3: curves in (axis, lower node) order; vertices at their ends in node order.
  void number_curves_and_vertices() {
    std::set<std::int64_t> ends;
    for (const auto& [a, id] : edges_) {
      I3 m = lattice_of(id);
      m[a] += 1;
      ends.insert(id);
      ends.insert(lattice_node(m));
    }
    for (std::int64_t id : ends) {
      node_vertex_[id] = static_cast<Index>(vertex_lattice_.size());
      vertex_lattice_.push_back(id);
    }
    for (const auto& e : edges_) {
      edge_curve_[e] = static_cast<Index>(curves_.size());
      curves_.push_back(e);
    }
  }

  // Step 4: the fine nodes of labelled cells, each owned by the lowest-dimensional entity it is on.
  void make_nodes() {
    const std::int64_t total = (fine_[0] + 1) * (fine_[1] + 1) * (fine_[2] + 1);
    node_index_.assign(static_cast<std::size_t>(total), kNone);
    for (std::int64_t k = 0; k <= fine_[2]; ++k) {
      for (std::int64_t j = 0; j <= fine_[1]; ++j) {
        for (std::int64_t i = 0; i <= fine_[0]; ++i) {
          const I3 f{i, j, k};
          // A labelled fine cell at this node (the lowest one in cell order), if any.
          Index volume = kNone;
          for (int d = 0; d < 8 && volume == kNone; ++d) volume = fine_label({i - 1 + (d & 1), j - 1 + ((d >> 1) & 1), k - 1 + ((d >> 2) & 1)});
          if (volume == kNone) continue;
          node_index_[static_cast<std::size_t>(fine_node(f))] = static_cast<Index>(m_.nodes.size());
          m_.nodes.emplace_back(coord(0, i), coord(1, j), coord(2, k));
          m_.node_owner.push_back(owner_of(f, volume));
        }
      }
    }
  }

  [[nodiscard]] EntityRef owner_of(const I3& f, Index volume) const {
    std::array<bool, 3> on{};
    I3 l{};
    int count = 0;
    for (int a = 0; a < 3; ++a) {
      on[a] = f[a] % n_[a] == 0;
      l[a] = f[a] / n_[a];  // the lattice node at or below
      count += on[a] ? 1 : 0;
    }
    if (count == 3) {
      const auto it = node_vertex_.find(lattice_node(l));
      if (it != node_vertex_.end()) return {Dim::Vertex, it->second};
    } else if (count == 2) {
      const int a = !on[0] ? 0 : (!on[1] ? 1 : 2);
      const auto it = edge_curve_.find({a, lattice_node(l)});
      if (it != edge_curve_.end()) return {Dim::Curve, it->second};
    } else if (count == 1) {
      const int a = on[0] ? 0 : (on[1] ? 1 : 2);
      const auto it = face_surface_.find({a, lattice_node(l)});
      if (it != face_surface_.end()) return {Dim::Surface, it->second};
    }
    // Not on an entity of lower dimension: every labelled cell around shares one label.
    return {Dim::Volume, volume};
  }

  [[nodiscard]] Index node_at(const I3& f) const { return node_index_[static_cast<std::size_t>(fine_node(f))]; }

  // Step 5: hexes, quads per surface, lines per curve, vertex nodes.
  void make_elements() {
    for (std::int64_t k = 0; k < fine_[2]; ++k) {
      for (std::int64_t j = 0; j < fine_[1]; ++j) {
        for (std::int64_t i = 0; i < fine_[0]; ++i) {
          const Index v = fine_label({i, j, k});
          if (v == kNone) continue;
          m_.hexes.push_back({node_at({i, j, k}), node_at({i + 1, j, k}), node_at({i + 1, j + 1, k}), node_at({i, j + 1, k}),
                              node_at({i, j, k + 1}), node_at({i + 1, j, k + 1}), node_at({i + 1, j + 1, k + 1}),
                              node_at({i, j + 1, k + 1})});
          m_.hex_volume.push_back(v);
        }
      }
    }
    for (std::size_t s = 0; s < surfaces_.size(); ++s) {
      const SurfaceRec& r = surfaces_[s];
      const int b = (r.axis + 1) % 3, c = (r.axis + 2) % 3;
      const int u = r.plus ? b : c, v = r.plus ? c : b;  // (u, v, normal) right-handed
      const I3 base{r.node[0] * n_[0], r.node[1] * n_[1], r.node[2] * n_[2]};
      for (int q = 0; q < n_[v]; ++q) {
        for (int p = 0; p < n_[u]; ++p) {
          auto at = [&](int du, int dv) {
            I3 f = base;
            f[u] += p + du;
            f[v] += q + dv;
            return node_at(f);
          };
          m_.quads.push_back({at(0, 0), at(1, 0), at(1, 1), at(0, 1)});
          m_.quad_surface.push_back(static_cast<Index>(s));
        }
      }
    }
    for (std::size_t ci = 0; ci < curves_.size(); ++ci) {
      const auto& [a, id] = curves_[ci];
      const I3 l = lattice_of(id);
      I3 f{l[0] * n_[0], l[1] * n_[1], l[2] * n_[2]};
      for (int t = 0; t < n_[a]; ++t) {
        I3 g = f;
        g[a] += 1;
        m_.lines.push_back({node_at(f), node_at(g)});
        m_.line_curve.push_back(static_cast<Index>(ci));
        f = g;
      }
    }
    for (std::int64_t id : vertex_lattice_) {
      const I3 l = lattice_of(id);
      m_.vertex_node.push_back(node_at({l[0] * n_[0], l[1] * n_[1], l[2] * n_[2]}));
    }
  }

  // Step 6: the topology (as topology_of(lattice_brep(...)) gives it: sorted bounding lists).
  void make_topology() {
    MeshTopology& t = m_.topology;
    t.num_vertices = static_cast<Index>(vertex_lattice_.size());
    for (std::int64_t id : vertex_lattice_) {
      const I3 l = lattice_of(id);
      t.vertex_points.emplace_back(planes_[0][static_cast<std::size_t>(l[0])], planes_[1][static_cast<std::size_t>(l[1])],
                                   planes_[2][static_cast<std::size_t>(l[2])]);
    }
    for (const auto& [a, id] : curves_) {
      I3 l = lattice_of(id);
      const Index start = node_vertex_.at(id);
      l[a] += 1;
      t.curve_vertices.push_back({start, node_vertex_.at(lattice_node(l))});
    }
    t.volume_surfaces.assign(static_cast<std::size_t>(num_volumes_), {});
    for (std::size_t s = 0; s < surfaces_.size(); ++s) {
      const SurfaceRec& r = surfaces_[s];
      const int b = (r.axis + 1) % 3, c = (r.axis + 2) % 3;
      I3 nb = r.node, nc = r.node;
      nb[b] += 1;
      nc[c] += 1;
      std::vector<Index> cs{edge_curve_.at({b, lattice_node(r.node)}), edge_curve_.at({b, lattice_node(nc)}),
                            edge_curve_.at({c, lattice_node(r.node)}), edge_curve_.at({c, lattice_node(nb)})};
      std::sort(cs.begin(), cs.end());
      t.surface_curves.push_back(std::move(cs));
      t.surface_volumes.push_back({r.inner, r.outer});
      t.volume_surfaces[static_cast<std::size_t>(r.inner)].push_back(static_cast<Index>(s));
      if (r.outer != kNone) t.volume_surfaces[static_cast<std::size_t>(r.outer)].push_back(static_cast<Index>(s));
    }
    t.vertex_names.assign(static_cast<std::size_t>(t.num_vertices), "");
    t.curve_names.assign(curves_.size(), "");
    t.surface_names.assign(surfaces_.size(), "");
    t.volume_names.assign(static_cast<std::size_t>(num_volumes_), "");
  }

  struct SurfaceRec {
    int axis = 0;
    I3 node{};  ///< the lattice node at the face's lower corner
    bool plus = true;
    Index inner = kNone, outer = kNone;
  };

  const std::array<std::vector<double>, 3>& planes_;
  const std::vector<Index>& labels_;
  const std::array<int, 3> n_;
  const std::string src_;
  I3 lat_{}, fine_{};
  Index num_volumes_ = 0;
  std::vector<SurfaceRec> surfaces_;
  std::map<std::pair<int, std::int64_t>, Index> face_surface_;  // (normal axis, lower lattice node) -> surface
  std::set<std::pair<int, std::int64_t>> edges_;                // (axis, lower lattice node), sorted
  std::vector<std::pair<int, std::int64_t>> curves_;            // curve id -> lattice edge
  std::map<std::pair<int, std::int64_t>, Index> edge_curve_;
  std::vector<std::int64_t> vertex_lattice_;                    // vertex id -> lattice node
  std::map<std::int64_t, Index> node_vertex_;
  std::vector<Index> node_index_;                               // fine node -> mesh node (kNone: unused)
  HexMesh m_;
};

}  // namespace

HexMesh structured_lattice_mesh(const std::array<std::vector<double>, 3>& planes, const std::vector<Index>& cell_volume,
                                std::array<int, 3> n) {
  return LatticeMesher(planes, cell_volume, n, "structured_lattice_mesh").build();
}

HexMesh structured_box_mesh(const Vec3& lo, const Vec3& hi, std::array<int, 3> n) {
  const std::array<std::vector<double>, 3> planes{std::vector<double>{lo.x(), hi.x()}, std::vector<double>{lo.y(), hi.y()},
                                                  std::vector<double>{lo.z(), hi.z()}};
  const std::vector<Index> labels{0};
  HexMesh m = LatticeMesher(planes, labels, n, "structured_box_mesh").build();
  m.topology.volume_names = {"box"};
  return m;
}

}  // namespace hexembed
