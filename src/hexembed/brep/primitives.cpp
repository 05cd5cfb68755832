#include "hexembed/brep/primitives.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/core/errors.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <string>
#include <unordered_map>
#include <utility>

namespace hexembed {

namespace {

/// Builds the faceted B-Rep of a labelled lattice (see `lattice_brep`). Coordinates are addressed
/// on the "fine" lattice (each cell split into `d` steps per axis).
class LatticeBuilder {
 public:
  LatticeBuilder(const std::array<std::vector<double>, 3>& planes, const std::vector<VolumeId>& labels, int d)
      : planes_(planes), labels_(labels), d_(d) {
    for (int a = 0; a < 3; ++a) n_[a] = static_cast<std::int64_t>(planes[a].size()) - 1;
  }

  BRep build(const std::string& source) {
    check_inputs(source);
    make_surfaces();
    make_curves_and_vertices();
    make_volumes();
    brep_.info.source = source;
    brep_.info.format = "generated";
    FinalizeOptions options;
    options.source = source;
    finalize_brep(brep_, options);
    return std::move(brep_);
  }

 private:
  using Node = std::array<std::int64_t, 3>;

  // Step 1: sizes, planes and labels.
  void check_inputs(const std::string& source) const {
    if (d_ < 1) throw InvalidInput(fmt::format("{}: divisions must be at least 1 (got {})", source, d_));
    std::int64_t cells = 1;
    for (int a = 0; a < 3; ++a) {
      if (n_[a] < 1) throw InvalidInput(fmt::format("{}: axis {} needs at least 2 planes", source, a));
      for (std::size_t i = 0; i + 1 < planes_[a].size(); ++i) {
        if (!(planes_[a][i] < planes_[a][i + 1]) || !std::isfinite(planes_[a][i]) ||
            !std::isfinite(planes_[a][i + 1])) {
          throw InvalidInput(fmt::format("{}: planes of axis {} must be finite and strictly increasing", source, a));
        }
      }
      cells *= n_[a];
    }
    if (static_cast<std::int64_t>(labels_.size()) != cells) {
      throw InvalidInput(fmt::format("{}: {} cell labels given for {} cells", source, labels_.size(), cells));
    }
    VolumeId max_label = kNone;
    for (VolumeId l : labels_) {
      if (l < kNone) throw InvalidInput(fmt::format("{}: invalid cell label {}", source, l));
      max_label = std::max(max_label, l);
    }
    if (max_label == kNone) throw InvalidInput(fmt::format("{}: no cell is labelled with a volume", source));
    std::vector<bool> used(static_cast<std::size_t>(max_label) + 1, false);
    for (VolumeId l : labels_) {
      if (l != kNone) used[static_cast<std::size_t>(l)] = true;
    }
    for (std::size_t v = 0; v < used.size(); ++v) {
      if (!used[v]) throw InvalidInput(fmt::format("{}: volume label {} is not used by any cell", source, v));
    }
  }

  /// Label of cell (i, j, k), kNone outside the lattice.
  [[nodiscard]] VolumeId label(std::int64_t i, std::int64_t j, std::int64_t k) const {
    if (i < 0 || j < 0 || k < 0 || i >= n_[0] || j >= n_[1] || k >= n_[2]) return kNone;
    return labels_[static_cast<std::size_t>(i + n_[0] * (j + n_[1] * k))];
  }

  /// Coordinate of fine index f along axis a.
  [[nodiscard]] double coord(int a, std::int64_t f) const {
    const std::int64_t c = f / d_, r = f % d_;
    const auto& p = planes_[a];
    if (r == 0) return p[static_cast<std::size_t>(c)];
    const double lo = p[static_cast<std::size_t>(c)], hi = p[static_cast<std::size_t>(c + 1)];
    return lo + (hi - lo) * static_cast<double>(r) / static_cast<double>(d_);
  }

  /// Pool index of the fine node f (created on first use).
  Index point(const Node& f) {
    const std::int64_t key = f[0] + (n_[0] * d_ + 1) * (f[1] + (n_[1] * d_ + 1) * f[2]);
    auto [it, inserted] = pool_.try_emplace(key, static_cast<Index>(brep_.points.size()));
    if (inserted) brep_.points.emplace_back(coord(0, f[0]), coord(1, f[1]), coord(2, f[2]));
    return it->second;
  }

  /// Lattice node id, i fastest.
  [[nodiscard]] std::int64_t node_id(const Node& n) const { return n[0] + (n_[0] + 1) * (n[1] + (n_[1] + 1) * n[2]); }

  // Step 2: one surface per lattice face between different labels, triangulated d x d.
  void make_surfaces() {
    const auto side = static_cast<std::size_t>(d_) + 1;
    pool_.reserve(6 * side * side);  // exact for a single box
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3, c = (a + 2) % 3;
      Node hi_count{n_[0], n_[1], n_[2]};
      hi_count[a] += 1;  // face planes along a: 0..n_a
      for (std::int64_t k = 0; k < hi_count[2]; ++k) {
        for (std::int64_t j = 0; j < hi_count[1]; ++j) {
          for (std::int64_t i = 0; i < hi_count[0]; ++i) {
            Node node{i, j, k};
            Node below = node;
            below[a] -= 1;
            const VolumeId low = label(below[0], below[1], below[2]);
            const VolumeId high = label(i, j, k);
            if (low == high) continue;
            Surface s;
            // Normal +a when it points out of the lower side's volume (the inner one).
            const bool plus = low != kNone && (high == kNone || low < high);
            s.inner = plus ? low : high;
            s.outer = plus ? high : low;
            const int u = plus ? b : c, v = plus ? c : b;  // (u, v, normal) right-handed
            for (int q = 0; q < d_; ++q) {
              for (int p = 0; p < d_; ++p) {
                auto fine = [&](int du, int dv) {
                  Node f{node[0] * d_, node[1] * d_, node[2] * d_};
                  f[u] += p + du;
                  f[v] += q + dv;
                  return point(f);
                };
                const Index p00 = fine(0, 0), p10 = fine(1, 0), p11 = fine(1, 1), p01 = fine(0, 1);
                s.triangles.push_back({p00, p10, p11});
                s.triangles.push_back({p00, p11, p01});
              }
            }
            brep_.surfaces.push_back(std::move(s));
            // The face's four lattice edges bound curves.
            Node nb = node, nc = node;
            nb[b] += 1;
            nc[c] += 1;
            edges_.insert({b, node_id(node)});
            edges_.insert({b, node_id(nc)});
            edges_.insert({c, node_id(node)});
            edges_.insert({c, node_id(nb)});
          }
        }
      }
    }
  }

  [[nodiscard]] Node node_of(std::int64_t id) const {
    const std::int64_t sx = n_[0] + 1, sy = n_[1] + 1;
    return {id % sx, (id / sx) % sy, id / (sx * sy)};
  }

  // Step 3: one curve per lattice edge on a surface (lower to higher node); vertices at their ends.
  void make_curves_and_vertices() {
    std::set<std::int64_t> vertex_nodes;
    for (const auto& [a, id] : edges_) {
      Node n = node_of(id);
      vertex_nodes.insert(id);
      Node m = n;
      m[a] += 1;
      vertex_nodes.insert(node_id(m));
    }
    std::unordered_map<std::int64_t, VertexId> vertex_of;
    for (std::int64_t id : vertex_nodes) {
      const Node n = node_of(id);
      Vertex v;
      v.point = point({n[0] * d_, n[1] * d_, n[2] * d_});
      vertex_of[id] = static_cast<VertexId>(brep_.vertices.size());
      brep_.vertices.push_back(std::move(v));
    }
    for (const auto& [a, id] : edges_) {
      const Node n = node_of(id);
      Node m = n;
      m[a] += 1;
      Curve c;
      for (int s = 0; s <= d_; ++s) {
        Node f{n[0] * d_, n[1] * d_, n[2] * d_};
        f[a] += s;
        c.points.push_back(point(f));
      }
      c.start = vertex_of.at(id);
      c.end = vertex_of.at(node_id(m));
      brep_.curves.push_back(std::move(c));
    }
  }

  // Step 4: volumes 0..n-1 (labels checked in step 1) with their surface uses in surface order.
  void make_volumes() {
    VolumeId max_label = kNone;
    for (VolumeId l : labels_) max_label = std::max(max_label, l);
    brep_.volumes.resize(static_cast<std::size_t>(max_label) + 1);
    for (SurfaceId s = 0; s < brep_.num_surfaces(); ++s) {
      const Surface& surf = brep_.surfaces[s];
      brep_.volumes[surf.inner].surfaces.push_back({s, false});
      if (surf.outer != kNone) brep_.volumes[surf.outer].surfaces.push_back({s, true});
    }
  }

  const std::array<std::vector<double>, 3>& planes_;
  const std::vector<VolumeId>& labels_;
  const int d_;
  std::array<std::int64_t, 3> n_{};
  std::unordered_map<std::int64_t, Index> pool_;
  std::set<std::pair<int, std::int64_t>> edges_;  // (axis, lower node id), sorted: axis-major
  BRep brep_;
};

}  // namespace

BRep lattice_brep(const std::array<std::vector<double>, 3>& planes, const std::vector<VolumeId>& cell_volume,
                  int divisions) {
  return LatticeBuilder(planes, cell_volume, divisions).build("lattice");
}

BRep box_brep(const Vec3& lo, const Vec3& hi, int divisions) {
  const std::array<std::vector<double>, 3> planes{
      std::vector<double>{lo.x(), hi.x()}, std::vector<double>{lo.y(), hi.y()}, std::vector<double>{lo.z(), hi.z()}};
  const std::vector<VolumeId> labels{0};
  BRep b = LatticeBuilder(planes, labels, divisions).build("box");
  b.volumes[0].name = "box";
  return b;
}

BRep two_box_brep(int divisions) {
  const std::array<std::vector<double>, 3> planes{std::vector<double>{0.0, 1.0, 2.0}, std::vector<double>{0.0, 1.0},
                                                  std::vector<double>{0.0, 1.0}};
  const std::vector<VolumeId> labels{0, 1};
  return LatticeBuilder(planes, labels, divisions).build("two_box");
}

}  // namespace hexembed
