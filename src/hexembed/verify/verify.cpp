// The independent verifier: a port of ../shared/tools/hexcheck.py (check_mesh and check_cad) over a
// HexMesh. It shares no code with embed/ (nor with the mesh builders): it reads only the mesh arrays,
// the mesh's own topology and, for the B-Rep checks, the B-Rep and its query structure.
#include "hexembed/verify/verify.hpp"

#include "hexembed/brep/half_turn.hpp"
#include "hexembed/core/disjoint_sets.hpp"
#include "hexembed/quality/metrics.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <span>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <set>
#include <tuple>
#include <utility>

namespace hexembed {

namespace {

// ------------------------------------------------------------------------------------------------
// Small helpers
// ------------------------------------------------------------------------------------------------


/// A quad's nodes sorted: the key of a face regardless of orientation.
using QuadKey = std::array<Index, 4>;
QuadKey quad_key(Index a, Index b, Index c, Index d) {
  QuadKey k{a, b, c, d};
  std::sort(k.begin(), k.end());
  return k;
}

/// Number of distinct values.
template <class T>
std::size_t count_distinct(std::vector<T> v) {
  std::sort(v.begin(), v.end());
  return static_cast<std::size_t>(std::unique(v.begin(), v.end()) - v.begin());
}

template <class T>
void sort_unique(std::vector<T>& v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
}

template <class T>
bool contains_sorted(const std::vector<T>& v, const T& x) {
  return std::binary_search(v.begin(), v.end(), x);
}

/// Median as numpy computes it (mean of the two middle values for an even count).
double median(std::vector<double> v) {
  if (v.empty()) return 1.0;
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  const double hi = v[m];
  if (v.size() % 2 == 1) return hi;
  const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m));
  return 0.5 * (lo + hi);
}

/// `v` rounded half to even and clamped into int64 (coincidence keys).
std::int64_t round_key(double v) {
  if (!(v == v)) return std::numeric_limits<std::int64_t>::min();
  const double r = std::nearbyint(v);
  if (r >= 9.2e18) return std::numeric_limits<std::int64_t>::max();
  if (r <= -9.2e18) return std::numeric_limits<std::int64_t>::min() + 1;
  return static_cast<std::int64_t>(r);
}

// ------------------------------------------------------------------------------------------------
// Mesh checks (hexcheck's check_mesh)
// ------------------------------------------------------------------------------------------------

/// What the mesh checks learn that the B-Rep checks use.
struct MeshFacts {
  double h = 1.0;                                  ///< median hex edge (0-1) length, model units
  std::vector<double> node_h;                      ///< per node: its longest hex edge (0 unused)
  std::vector<Index> point_node;                   ///< per vertex: its node or kNone
  std::vector<bool> curve_present;                 ///< per curve: has lines or owned nodes
  std::vector<std::vector<std::uint64_t>> curve_edges;  ///< per curve: sorted unique edge keys
  std::vector<std::vector<Index>> surface_nodes;   ///< per surface: sorted unique nodes of its quads
  std::vector<std::vector<Index>> surface_quads;   ///< per surface: its quads
  std::vector<int> surface_euler;                  ///< per surface: V - E + F
  double volume = 0.0;                             ///< sum of the hexes' volumes
};

class MeshChecker {
 public:
  MeshChecker(const HexMesh& mesh, const VerifyOptions& options, VerifyReport& report)
      : m_(mesh), t_(mesh.topology), opt_(options), rep_(report) {}

  /// Runs every check; false when the mesh is too broken for the B-Rep checks.
  bool run() {
    if (!check_arrays()) return false;
    rep_.figures["vertices"] = t_.num_vertices;
    rep_.figures["curves"] = t_.num_curves();
    rep_.figures["surfaces"] = t_.num_surfaces();
    rep_.figures["volumes"] = t_.num_volumes();
    if (t_.num_volumes() == 0) {
      fail("no volume entity");
      return false;
    }
    check_volumes_have_hexes();
    rep_.figures["hexes"] = static_cast<double>(m_.hexes.size());
    rep_.figures["nodes"] = static_cast<double>(m_.nodes.size());
    if (m_.hexes.empty()) return false;
    check_nodes_and_duplicates();
    check_volume_faces();
    check_surface_coverage();
    collect_curves();
    check_surface_patches();
    check_feature_edges();
    check_vertices_and_curves();
    check_classification();
    measure_volume();
    measure_quality();
    rep_.surface_euler = facts_.surface_euler;
    return true;
  }

  [[nodiscard]] const MeshFacts& facts() const { return facts_; }

 private:
  template <class... Args>
  void fail(fmt::format_string<Args...> f, Args&&... args) {
    rep_.failures.push_back(fmt::format(f, std::forward<Args>(args)...));
  }

  // Step 0: the arrays are consistent (index ranges), else nothing else can be checked safely.
  bool check_arrays() {
    const auto before = rep_.failures.size();
    const Index nn = m_.num_nodes(), nv = t_.num_vertices, nc = t_.num_curves(), ns = t_.num_surfaces(),
                nvol = t_.num_volumes();
    auto in = [](Index i, Index n) { return i >= 0 && i < n; };
    if (m_.node_owner.size() != m_.nodes.size()) fail("{} node owners for {} nodes", m_.node_owner.size(), m_.nodes.size());
    if (m_.hex_volume.size() != m_.hexes.size()) fail("{} hex volumes for {} hexahedra", m_.hex_volume.size(), m_.hexes.size());
    if (m_.quad_surface.size() != m_.quads.size()) fail("{} quad surfaces for {} quads", m_.quad_surface.size(), m_.quads.size());
    if (m_.line_curve.size() != m_.lines.size()) fail("{} line curves for {} lines", m_.line_curve.size(), m_.lines.size());
    if (!m_.vertex_node.empty() && static_cast<Index>(m_.vertex_node.size()) != nv) {
      fail("{} vertex nodes for {} vertices", m_.vertex_node.size(), nv);
    }
    if (static_cast<Index>(t_.surface_volumes.size()) != ns) fail("{} surface sides for {} surfaces", t_.surface_volumes.size(), ns);
    if (rep_.failures.size() != before) return false;
    std::size_t bad = 0;
    for (const auto& h : m_.hexes) for (Index n : h) bad += in(n, nn) ? 0 : 1;
    for (const auto& q : m_.quads) for (Index n : q) bad += in(n, nn) ? 0 : 1;
    for (const auto& l : m_.lines) for (Index n : l) bad += in(n, nn) ? 0 : 1;
    for (Index n : m_.vertex_node) bad += (n == kNone || in(n, nn)) ? 0 : 1;
    if (bad) fail("{} element corners refer to nodes that do not exist", bad);
    bad = 0;
    for (Index v : m_.hex_volume) bad += in(v, nvol) ? 0 : 1;
    for (Index s : m_.quad_surface) bad += in(s, ns) ? 0 : 1;
    for (Index c : m_.line_curve) bad += in(c, nc) ? 0 : 1;
    if (bad) fail("{} elements belong to entities the topology does not have", bad);
    bad = 0;
    for (const auto& vs : t_.curve_vertices) for (Index v : vs) bad += in(v, nv) ? 0 : 1;
    for (const auto& cs : t_.surface_curves) for (Index c : cs) bad += in(c, nc) ? 0 : 1;
    for (const auto& ss : t_.volume_surfaces) for (Index s : ss) bad += in(s, ns) ? 0 : 1;
    if (bad) fail("{} bounding-entity references of the topology are out of range", bad);
    bad = 0;
    const Index counts[4] = {nv, nc, ns, nvol};
    for (const EntityRef& o : m_.node_owner) {
      if (o.dim == Dim::None) continue;
      const int d = static_cast<int>(o.dim);
      bad += (d >= 0 && d <= 3 && in(o.id, counts[d])) ? 0 : 1;
    }
    if (bad) fail("{} nodes are owned by entities the topology does not have", bad);
    bad = 0;
    for (const Vec3& p : m_.nodes) bad += p.allFinite() ? 0 : 1;
    if (bad) fail("{} nodes have non-finite coordinates", bad);
    return rep_.failures.size() == before;
  }

  [[nodiscard]] EntityRef owner(Index n) const { return m_.node_owner[static_cast<std::size_t>(n)]; }

  // Step 1: every volume has hexes.
  void check_volumes_have_hexes() {
    hexes_of_.assign(static_cast<std::size_t>(t_.num_volumes()), 0);
    for (Index v : m_.hex_volume) ++hexes_of_[static_cast<std::size_t>(v)];
    for (Index v = 0; v < t_.num_volumes(); ++v) {
      if (hexes_of_[static_cast<std::size_t>(v)] == 0) fail("volume {}: no hexahedra", v);
    }
  }

  // Step 2: unused, duplicate hexes, coincident nodes; the median edge length.
  void check_nodes_and_duplicates() {
    std::vector<bool> used(m_.nodes.size(), false);
    for (const auto& h : m_.hexes) for (Index n : h) used[static_cast<std::size_t>(n)] = true;
    const auto unused = static_cast<std::size_t>(std::count(used.begin(), used.end(), false));
    if (unused) fail("{} nodes not used by any hexahedron", unused);

    std::vector<std::array<Index, 8>> keys = m_.hexes;
    for (auto& k : keys) std::sort(k.begin(), k.end());
    const std::size_t distinct = count_distinct(std::move(keys));
    if (distinct != m_.hexes.size()) fail("{} duplicate hexahedra", m_.hexes.size() - distinct);

    std::vector<double> len;
    len.reserve(m_.hexes.size());
    for (const auto& h : m_.hexes) len.push_back((node(h[1]) - node(h[0])).norm());
    double h = median(std::move(len));
    if (!(h > 0) || !std::isfinite(h)) h = 1.0;  // a degenerate mesh: keep the figures finite
    facts_.h = h;
    rep_.figures["median_edge"] = h;
    // The local cell size at each node: its longest hex edge (on a locally refined mesh the median
    // is the size of the most numerous, finest cells, not of those at a given entity).
    static constexpr std::array<std::array<int, 2>, 12> kEdges = {
        {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};
    facts_.node_h.assign(m_.nodes.size(), 0.0);
    for (const auto& hx : m_.hexes)
      for (const auto& [a, b] : kEdges) {
        const double l = (node(hx[static_cast<std::size_t>(a)]) - node(hx[static_cast<std::size_t>(b)])).norm();
        for (Index n : {hx[static_cast<std::size_t>(a)], hx[static_cast<std::size_t>(b)]}) {
          double& x = facts_.node_h[static_cast<std::size_t>(n)];
          x = std::max(x, l);
        }
      }

    std::vector<std::array<std::int64_t, 3>> rounded;
    for (std::size_t n = 0; n < m_.nodes.size(); ++n) {
      if (!used[n]) continue;
      const Vec3& p = m_.nodes[n];
      rounded.push_back({round_key(p.x() / (1e-6 * h)), round_key(p.y() / (1e-6 * h)), round_key(p.z() / (1e-6 * h))});
    }
    const std::size_t total = rounded.size();
    const std::size_t unique = count_distinct(std::move(rounded));
    if (unique != total) fail("{} coincident nodes (a mesh that is not connected where it looks connected)", total - unique);
  }

  [[nodiscard]] const Vec3& node(Index n) const { return m_.nodes[static_cast<std::size_t>(n)]; }

  // Step 3: per volume, face-connected hexes and a closed 2-manifold boundary (edges and node links).
  void check_volume_faces() {
    const std::size_t nh = m_.hexes.size(), nrows = 6 * nh;
    // 3a: the 6 oriented faces of every hex, grouped by their node set.
    rows_.resize(nrows);
    std::vector<QuadKey> keys(nrows);
    for (std::size_t h = 0; h < nh; ++h) {
      for (std::size_t f = 0; f < 6; ++f) {
        const auto& hf = kHexFaces[f];
        const auto& hx = m_.hexes[h];
        rows_[6 * h + f] = {hx[hf[0]], hx[hf[1]], hx[hf[2]], hx[hf[3]]};
        keys[6 * h + f] = quad_key(hx[hf[0]], hx[hf[1]], hx[hf[2]], hx[hf[3]]);
      }
    }
    std::vector<std::uint32_t> order(nrows);
    std::iota(order.begin(), order.end(), 0u);
    std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
      return keys[a] != keys[b] ? keys[a] < keys[b] : a < b;
    });
    std::vector<Index> partner(nrows, kNone);
    std::size_t over_two = 0;
    for (std::size_t i = 0; i < nrows;) {
      std::size_t j = i + 1;
      while (j < nrows && keys[order[j]] == keys[order[i]]) ++j;
      if (j - i > 2) ++over_two;
      if (j - i == 2) {
        partner[order[i]] = static_cast<Index>(order[i + 1] / 6);
        partner[order[i + 1]] = static_cast<Index>(order[i] / 6);
      }
      i = j;
    }
    if (over_two) fail("{} quad faces shared by more than two hexahedra", over_two);

    // 3b: hexes joined across faces within one volume; the rest of the faces bound the volume.
    DisjointSets hex_sets(nh);
    for (std::size_t r = 0; r < nrows; ++r) {
      const Index p = partner[r];
      const auto h = static_cast<Index>(r / 6);
      if (p != kNone && m_.hex_volume[static_cast<std::size_t>(p)] == m_.hex_volume[static_cast<std::size_t>(h)]) {
        hex_sets.unite(h, p);
      } else {
        boundary_rows_.push_back(static_cast<Index>(r));
      }
    }
    const std::size_t nb = boundary_rows_.size();
    auto row_volume = [&](std::size_t b) { return m_.hex_volume[static_cast<std::size_t>(boundary_rows_[b]) / 6]; };

    // 3c: boundary edges per volume: each in exactly two boundary faces.
    std::vector<std::pair<Index, std::uint64_t>> bedges;
    bedges.reserve(4 * nb);
    for (std::size_t b = 0; b < nb; ++b) {
      const auto& q = rows_[static_cast<std::size_t>(boundary_rows_[b])];
      for (int i = 0; i < 4; ++i) bedges.emplace_back(row_volume(b), edge_key(q[i], q[(i + 1) % 4]));
    }
    std::sort(bedges.begin(), bedges.end());
    std::vector<std::size_t> bad_edges(static_cast<std::size_t>(t_.num_volumes()), 0);
    for (std::size_t i = 0; i < bedges.size();) {
      std::size_t j = i + 1;
      while (j < bedges.size() && bedges[j] == bedges[i]) ++j;
      if (j - i != 2) ++bad_edges[static_cast<std::size_t>(bedges[i].first)];
      i = j;
    }

    // 3d: node links: the corners of boundary faces at a node, joined across the boundary edges
    // they share there, must form one cycle (one component) per node and volume.
    struct CornerArc {
      Index volume, node, other;
      Index corner;
      bool operator<(const CornerArc& o) const {
        return std::tie(volume, node, other, corner) < std::tie(o.volume, o.node, o.other, o.corner);
      }
      [[nodiscard]] bool same_key(const CornerArc& o) const { return volume == o.volume && node == o.node && other == o.other; }
    };
    std::vector<CornerArc> arcs;
    arcs.reserve(8 * nb);
    for (std::size_t b = 0; b < nb; ++b) {
      const auto& q = rows_[static_cast<std::size_t>(boundary_rows_[b])];
      for (int i = 0; i < 4; ++i) {
        const auto corner = static_cast<Index>(4 * b + static_cast<std::size_t>(i));
        arcs.push_back({row_volume(b), q[i], q[(i + 3) % 4], corner});
        arcs.push_back({row_volume(b), q[i], q[(i + 1) % 4], corner});
      }
    }
    std::sort(arcs.begin(), arcs.end());
    DisjointSets corners(4 * nb);
    for (std::size_t i = 0; i < arcs.size();) {
      std::size_t j = i + 1;
      while (j < arcs.size() && arcs[j].same_key(arcs[i])) ++j;
      if (j - i == 2) corners.unite(arcs[i].corner, arcs[i + 1].corner);
      i = j;
    }
    std::vector<std::tuple<Index, Index, Index>> links;  // (volume, node, corner set)
    links.reserve(4 * nb);
    for (std::size_t b = 0; b < nb; ++b) {
      const auto& q = rows_[static_cast<std::size_t>(boundary_rows_[b])];
      for (int i = 0; i < 4; ++i) {
        links.emplace_back(row_volume(b), q[i], corners.find(static_cast<Index>(4 * b + static_cast<std::size_t>(i))));
      }
    }
    sort_unique(links);
    std::vector<std::size_t> bad_nodes(static_cast<std::size_t>(t_.num_volumes()), 0);
    for (std::size_t i = 0; i < links.size();) {
      std::size_t j = i + 1;
      while (j < links.size() && std::get<0>(links[j]) == std::get<0>(links[i]) && std::get<1>(links[j]) == std::get<1>(links[i])) ++j;
      if (j - i > 1) ++bad_nodes[static_cast<std::size_t>(std::get<0>(links[i]))];
      i = j;
    }

    // 3e: the verdict per volume.
    std::vector<std::vector<Index>> roots(static_cast<std::size_t>(t_.num_volumes()));
    for (std::size_t h = 0; h < nh; ++h) roots[static_cast<std::size_t>(m_.hex_volume[h])].push_back(hex_sets.find(static_cast<Index>(h)));
    for (Index v = 0; v < t_.num_volumes(); ++v) {
      const std::size_t pieces = count_distinct(std::move(roots[static_cast<std::size_t>(v)]));
      if (pieces != 1) fail("volume {}: hexahedra form {} face-connected pieces", v, pieces);
      if (bad_edges[static_cast<std::size_t>(v)]) {
        fail("volume {}: {} boundary edges not shared by exactly two boundary faces", v, bad_edges[static_cast<std::size_t>(v)]);
      }
      if (bad_nodes[static_cast<std::size_t>(v)]) fail("volume {}: {} non-manifold boundary nodes", v, bad_nodes[static_cast<std::size_t>(v)]);
    }

    // The boundary face set and its nodes, for the surface checks.
    for (Index r : boundary_rows_) boundary_keys_.push_back(keys[static_cast<std::size_t>(r)]);
    sort_unique(boundary_keys_);
    boundary_node_.assign(m_.nodes.size(), false);
    for (const auto& k : boundary_keys_) for (Index n : k) boundary_node_[static_cast<std::size_t>(n)] = true;
  }

  // Step 4: every boundary/interface face is a quad of exactly one surface and vice versa.
  void check_surface_coverage() {
    const auto ns = static_cast<std::size_t>(t_.num_surfaces());
    facts_.surface_quads.assign(ns, {});
    for (std::size_t q = 0; q < m_.quads.size(); ++q) facts_.surface_quads[static_cast<std::size_t>(m_.quad_surface[q])].push_back(static_cast<Index>(q));
    for (std::size_t s = 0; s < ns; ++s) {
      if (facts_.surface_quads[s].empty()) fail("surface {}: no quads", s);
    }
    std::vector<std::pair<QuadKey, Index>> owned;
    owned.reserve(m_.quads.size());
    for (std::size_t q = 0; q < m_.quads.size(); ++q) {
      const auto& x = m_.quads[q];
      owned.emplace_back(quad_key(x[0], x[1], x[2], x[3]), m_.quad_surface[q]);
    }
    std::sort(owned.begin(), owned.end());
    std::size_t twice = 0;
    std::string first;
    std::vector<QuadKey> quad_keys;
    quad_keys.reserve(owned.size());
    for (std::size_t i = 0; i < owned.size(); ++i) {
      if (i > 0 && owned[i].first == owned[i - 1].first) {
        if (twice++ == 0) {
          first = fmt::format("quad ({}) belongs to surfaces {} and {}", fmt::join(owned[i].first, ", "), owned[i - 1].second, owned[i].second);
        }
      } else {
        quad_keys.push_back(owned[i].first);
      }
    }
    if (twice == 1) fail("{}", first);
    if (twice > 1) fail("{} (and {} more quads of two surfaces or twice in one)", first, twice - 1);
    std::vector<QuadKey> missing, extra;
    std::set_difference(boundary_keys_.begin(), boundary_keys_.end(), quad_keys.begin(), quad_keys.end(), std::back_inserter(missing));
    std::set_difference(quad_keys.begin(), quad_keys.end(), boundary_keys_.begin(), boundary_keys_.end(), std::back_inserter(extra));
    if (!missing.empty()) fail("{} boundary/interface faces of the hex mesh belong to no surface", missing.size());
    if (!extra.empty()) fail("{} surface quads are not boundary/interface faces of the hex mesh", extra.size());
  }

  // Step 5: curve edges; an element-less curve without nodes is tolerated (a degenerate edge).
  void collect_curves() {
    const auto nc = static_cast<std::size_t>(t_.num_curves());
    facts_.curve_edges.assign(nc, {});
    facts_.curve_present.assign(nc, false);
    std::vector<bool> owns_node(nc, false);
    for (const EntityRef& o : m_.node_owner) {
      if (o.dim == Dim::Curve) owns_node[static_cast<std::size_t>(o.id)] = true;
    }
    for (std::size_t l = 0; l < m_.lines.size(); ++l) {
      facts_.curve_edges[static_cast<std::size_t>(m_.line_curve[l])].push_back(edge_key(m_.lines[l][0], m_.lines[l][1]));
    }
    std::size_t empty = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      auto& es = facts_.curve_edges[c];
      if (es.empty() && !owns_node[c]) {
        ++empty;
        continue;
      }
      facts_.curve_present[c] = true;
      if (es.empty()) fail("curve {}: owns nodes but has no line elements", c);
      sort_unique(es);
    }
    rep_.figures["empty_curves"] = static_cast<double>(empty);
    std::vector<std::pair<std::uint64_t, Index>> owner;
    for (std::size_t c = 0; c < nc; ++c) {
      for (std::uint64_t e : facts_.curve_edges[c]) owner.emplace_back(e, static_cast<Index>(c));
    }
    std::sort(owner.begin(), owner.end());
    std::size_t twice = 0;
    std::string first;
    for (std::size_t i = 0; i < owner.size(); ++i) {
      if (i > 0 && owner[i].first == owner[i - 1].first) {
        if (twice++ == 0) {
          first = fmt::format("edge ({}, {}) belongs to curves {} and {}", edge_key_lo(owner[i].first), edge_key_hi(owner[i].first),
                              owner[i - 1].second, owner[i].second);
        }
      } else {
        all_curve_edges_.push_back(owner[i].first);
      }
    }
    if (twice == 1) fail("{}", first);
    if (twice > 1) fail("{} (and {} more edges on two curves)", first, twice - 1);
  }

  /// The distinct bounding entities of a list (the topology may repeat a seam curve).
  static std::vector<Index> distinct(const std::vector<Index>& v) {
    std::vector<Index> out;
    for (Index x : v) {
      if (std::find(out.begin(), out.end(), x) == out.end()) out.push_back(x);
    }
    return out;
  }

  // Step 6: each surface patch: edge-connected, rim on its bounding curves, each bounding curve along it.
  void check_surface_patches() {
    const auto ns = static_cast<std::size_t>(t_.num_surfaces());
    facts_.surface_euler.assign(ns, 0);
    facts_.surface_nodes.assign(ns, {});
    for (std::size_t s = 0; s < ns; ++s) {
      const auto& qs = facts_.surface_quads[s];
      // (edge, local quad) pairs of the patch.
      std::vector<std::pair<std::uint64_t, Index>> eq;
      eq.reserve(4 * qs.size());
      std::vector<Index> nodes;
      nodes.reserve(4 * qs.size());
      for (std::size_t i = 0; i < qs.size(); ++i) {
        const auto& q = m_.quads[static_cast<std::size_t>(qs[i])];
        for (int k = 0; k < 4; ++k) {
          eq.emplace_back(edge_key(q[k], q[(k + 1) % 4]), static_cast<Index>(i));
          nodes.push_back(q[k]);
        }
      }
      std::sort(eq.begin(), eq.end());
      DisjointSets patch(qs.size());
      std::vector<std::uint64_t> edges, rim;
      std::size_t nonmanifold = 0;
      for (std::size_t i = 0; i < eq.size();) {
        std::size_t j = i + 1;
        while (j < eq.size() && eq[j].first == eq[i].first) ++j;
        for (std::size_t k = i + 1; k < j; ++k) patch.unite(eq[i].second, eq[k].second);
        edges.push_back(eq[i].first);
        if (j - i == 1) rim.push_back(eq[i].first);
        if (j - i > 2) ++nonmanifold;
        i = j;
      }
      std::vector<Index> roots;
      for (std::size_t i = 0; i < qs.size(); ++i) roots.push_back(patch.find(static_cast<Index>(i)));
      const std::size_t pieces = count_distinct(std::move(roots));
      if (pieces != 1) fail("surface {}: quads form {} edge-connected pieces", s, pieces);
      if (nonmanifold) fail("surface {}: {} edges shared by more than two of its quads", s, nonmanifold);

      const std::vector<Index> bounds = distinct(t_.surface_curves[s]);
      std::vector<std::uint64_t> allowed;
      for (Index c : bounds) {
        const auto& ce = facts_.curve_edges[static_cast<std::size_t>(c)];
        allowed.insert(allowed.end(), ce.begin(), ce.end());
      }
      sort_unique(allowed);
      std::size_t stray = 0;
      for (std::uint64_t e : rim) stray += contains_sorted(allowed, e) ? 0 : 1;
      if (stray) fail("surface {}: {} rim edges are not on curves that bound it", s, stray);
      for (Index c : bounds) {
        const auto& ce = facts_.curve_edges[static_cast<std::size_t>(c)];
        const bool along = std::all_of(ce.begin(), ce.end(), [&](std::uint64_t e) { return contains_sorted(edges, e); });
        if (!along) fail("surface {}: bounding curve {} is not fully along its quads", s, c);
      }
      sort_unique(nodes);
      facts_.surface_euler[s] = static_cast<int>(static_cast<std::int64_t>(nodes.size()) - static_cast<std::int64_t>(edges.size()) +
                                                 static_cast<std::int64_t>(qs.size()));
      facts_.surface_nodes[s] = std::move(nodes);
    }
  }

  // Step 7: where quads of two different surfaces meet there must be a curve.
  void check_feature_edges() {
    std::vector<std::pair<std::uint64_t, Index>> es;
    es.reserve(4 * m_.quads.size());
    for (std::size_t q = 0; q < m_.quads.size(); ++q) {
      const auto& x = m_.quads[q];
      for (int k = 0; k < 4; ++k) es.emplace_back(edge_key(x[k], x[(k + 1) % 4]), m_.quad_surface[q]);
    }
    sort_unique(es);
    std::size_t unlabelled = 0;
    for (std::size_t i = 0; i < es.size();) {
      std::size_t j = i + 1;
      while (j < es.size() && es[j].first == es[i].first) ++j;
      if (j - i > 1 && !contains_sorted(all_curve_edges_, es[i].first)) ++unlabelled;
      i = j;
    }
    if (unlabelled) fail("{} edges where different surfaces meet lie on no curve", unlabelled);
  }

  // Step 8: one node per vertex; each curve one simple path between its vertex nodes, or a cycle.
  void check_vertices_and_curves() {
    const auto nv = static_cast<std::size_t>(t_.num_vertices);
    facts_.point_node.assign(nv, kNone);
    is_point_node_.assign(m_.nodes.size(), false);
    for (std::size_t v = 0; v < nv; ++v) {
      const Index n = v < m_.vertex_node.size() ? m_.vertex_node[v] : kNone;
      if (n == kNone) {
        fail("vertex {}: no node, expected one", v);
        continue;
      }
      facts_.point_node[v] = n;
      is_point_node_[static_cast<std::size_t>(n)] = true;
    }
    for (std::size_t c = 0; c < facts_.curve_edges.size(); ++c) {
      const auto& es = facts_.curve_edges[c];
      if (!facts_.curve_present[c] || es.empty()) continue;
      // Degrees and pieces of the curve's edge graph.
      std::vector<Index> ends_of;
      ends_of.reserve(2 * es.size());
      for (std::uint64_t e : es) {
        ends_of.push_back(edge_key_lo(e));
        ends_of.push_back(edge_key_hi(e));
      }
      std::sort(ends_of.begin(), ends_of.end());
      std::vector<Index> adj_nodes, ends;
      std::size_t branch = 0;
      for (std::size_t i = 0; i < ends_of.size();) {
        std::size_t j = i + 1;
        while (j < ends_of.size() && ends_of[j] == ends_of[i]) ++j;
        adj_nodes.push_back(ends_of[i]);
        if (j - i == 1) ends.push_back(ends_of[i]);
        if (j - i > 2) ++branch;
        i = j;
      }
      DisjointSets pieces_uf(adj_nodes.size());
      auto local = [&](Index n) {
        return static_cast<Index>(std::lower_bound(adj_nodes.begin(), adj_nodes.end(), n) - adj_nodes.begin());
      };
      for (std::uint64_t e : es) pieces_uf.unite(local(edge_key_lo(e)), local(edge_key_hi(e)));
      std::vector<Index> roots;
      for (std::size_t i = 0; i < adj_nodes.size(); ++i) roots.push_back(pieces_uf.find(static_cast<Index>(i)));
      const std::size_t pieces = count_distinct(std::move(roots));
      if (pieces != 1) fail("curve {}: its edges form {} pieces", c, pieces);
      if (branch) fail("curve {}: branches at {} nodes", c, branch);
      const std::vector<Index> bounds = distinct(t_.curve_vertices[c]);
      std::vector<Index> bp;
      for (Index v : bounds) {
        if (facts_.point_node[static_cast<std::size_t>(v)] != kNone) bp.push_back(facts_.point_node[static_cast<std::size_t>(v)]);
      }
      std::sort(bp.begin(), bp.end());
      if (bounds.size() >= 2) {
        if (bp != ends) fail("curve {}: path ends [{}] are not the nodes of its vertices [{}]", c, fmt::join(ends, ", "), fmt::join(bp, ", "));
      } else {
        if (!ends.empty()) fail("curve {}: closed curve whose edges do not close", c);
        for (Index n : bp) {
          if (!contains_sorted(adj_nodes, n)) fail("curve {}: its vertex node {} is not on its edges", c, n);
        }
      }
    }
  }

  // Step 9: node classification agrees with the entity each node lies on.
  void check_classification() {
    std::size_t wrong = 0;
    // 9a: a node owned by a vertex is that vertex's node.
    for (std::size_t n = 0; n < m_.nodes.size(); ++n) {
      const EntityRef o = m_.node_owner[n];
      if (o.dim == Dim::Vertex) wrong += facts_.point_node[static_cast<std::size_t>(o.id)] != static_cast<Index>(n) ? 1 : 0;
    }
    // 9b: the interior nodes of a curve are the curve's.
    for (std::size_t c = 0; c < facts_.curve_edges.size(); ++c) {
      if (!facts_.curve_present[c]) continue;
      std::vector<Index> nodes;
      for (std::uint64_t e : facts_.curve_edges[c]) {
        nodes.push_back(edge_key_lo(e));
        nodes.push_back(edge_key_hi(e));
      }
      sort_unique(nodes);
      const EntityRef want{Dim::Curve, static_cast<Index>(c)};
      for (Index n : nodes) {
        if (!is_point_node_[static_cast<std::size_t>(n)] && !(owner(n) == want)) ++wrong;
      }
    }
    // 9c: nodes of a surface off its bounding curves are the surface's (or some curve's).
    for (std::size_t s = 0; s < facts_.surface_nodes.size(); ++s) {
      std::vector<Index> on_curve;
      for (Index c : t_.surface_curves[s]) {
        for (std::uint64_t e : facts_.curve_edges[static_cast<std::size_t>(c)]) {
          on_curve.push_back(edge_key_lo(e));
          on_curve.push_back(edge_key_hi(e));
        }
      }
      sort_unique(on_curve);
      const EntityRef want{Dim::Surface, static_cast<Index>(s)};
      for (Index n : facts_.surface_nodes[s]) {
        if (contains_sorted(on_curve, n) || is_point_node_[static_cast<std::size_t>(n)]) continue;
        const EntityRef o = owner(n);
        if (!(o == want) && o.dim != Dim::Curve) ++wrong;
      }
    }
    // 9d: a node owned by a volume is not on the boundary.
    for (std::size_t n = 0; n < m_.nodes.size(); ++n) {
      if (m_.node_owner[n].dim == Dim::Volume && boundary_node_[n]) ++wrong;
    }
    if (wrong) fail("{} nodes classified on an entity they do not lie on", wrong);
  }

  // Step 10: the mesh volume (six tetrahedra around the 0-6 diagonal of each hex).
  void measure_volume() {
    static constexpr int kTets[6][3] = {{1, 2, 6}, {2, 3, 6}, {3, 7, 6}, {7, 4, 6}, {4, 5, 6}, {5, 1, 6}};
    double vol = 0.0;
    for (const auto& h : m_.hexes) {
      const Vec3& p0 = node(h[0]);
      for (const auto& t : kTets) vol += (node(h[t[0]]) - p0).dot((node(h[t[1]]) - p0).cross(node(h[t[2]]) - p0)) / 6.0;
    }
    facts_.volume = vol;
    rep_.figures["volume"] = vol;
  }

  // Step 11: quality, the scaled Jacobian of every hex (computed in parallel, reduced in order).
  void measure_quality() {
    std::vector<double> sj(m_.hexes.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, sj.size(), 4096), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        std::array<Vec3, 8> p;
        for (int k = 0; k < 8; ++k) p[static_cast<std::size_t>(k)] = node(m_.hexes[i][static_cast<std::size_t>(k)]);
        sj[i] = hex_scaled_jacobian(p);
      }
    });
    double mn = std::numeric_limits<double>::infinity(), sum = 0.0;
    std::size_t inverted = 0, below = 0;
    for (double x : sj) {
      mn = std::min(mn, x);
      sum += x;
      inverted += x <= 0 ? 1 : 0;
      below += x < 0.2 ? 1 : 0;
    }
    rep_.figures["min_scaled_jacobian"] = mn;
    rep_.figures["mean_scaled_jacobian"] = sj.empty() ? 0.0 : sum / static_cast<double>(sj.size());
    rep_.figures["inverted"] = static_cast<double>(inverted);
    rep_.figures["below_0.2"] = static_cast<double>(below);
    if (mn < opt_.min_scaled_jacobian) fail("min scaled Jacobian {:.3f} below {}", mn, opt_.min_scaled_jacobian);
  }

  const HexMesh& m_;
  const MeshTopology& t_;
  const VerifyOptions& opt_;
  VerifyReport& rep_;
  MeshFacts facts_;
  std::vector<std::size_t> hexes_of_;
  std::vector<std::array<Index, 4>> rows_;   // 6 oriented faces per hex
  std::vector<Index> boundary_rows_;         // rows not shared with a hex of the same volume
  std::vector<QuadKey> boundary_keys_;       // sorted unique node sets of the boundary rows
  std::vector<bool> boundary_node_;
  std::vector<std::uint64_t> all_curve_edges_;  // sorted unique edges of every curve
  std::vector<bool> is_point_node_;
};

// ------------------------------------------------------------------------------------------------
// B-Rep checks (hexcheck's check_cad, against the faceted B-Rep)
// ------------------------------------------------------------------------------------------------

class BRepChecker {
 public:
  BRepChecker(const HexMesh& mesh, const MeshFacts& facts, const BRep& brep, const BRepQuery& query,
              const VerifyOptions& options, VerifyReport& report)
      : m_(mesh), f_(facts), b_(brep), q_(query), opt_(options), rep_(report), tol_(options.tolerance_cells * facts.h) {}

  void run() {
    classify_brep_curves();
    if (static_cast<Index>(m_.topology.num_volumes()) != b_.num_volumes()) {
      fail("volumes: {} in the mesh, {} in the B-Rep", m_.topology.num_volumes(), b_.num_volumes());
    }
    match_surfaces_and_curves();
    check_vertices();
    check_adjacency();
    check_euler();
    measure_distances();
    check_coverage();
    if (opt_.max_distance_cells > 0) check_finished();
  }

 private:
  template <class... Args>
  void fail(fmt::format_string<Args...> f, Args&&... args) {
    rep_.failures.push_back(fmt::format(f, std::forward<Args>(args)...));
  }

  [[nodiscard]] const Vec3& node(Index n) const { return m_.nodes[static_cast<std::size_t>(n)]; }

  /// The cell size the tolerances of an entity with these nodes scale with: matching by geometry,
  /// the median hex edge (as hexcheck); hexembed's own meshes, the mean local size of its nodes (on
  /// a locally refined mesh an entity is judged by the cells it lies in).
  [[nodiscard]] double scale_of(std::span<const Index> nodes) const {
    if (opt_.match_by_geometry || nodes.empty()) return f_.h;
    double sum = 0.0;
    for (Index n : nodes) sum += f_.node_h[static_cast<std::size_t>(n)];
    const double s = sum / static_cast<double>(nodes.size());
    return s > 0 ? s : f_.h;
  }

  // Step 1: per B-Rep surface its bounding curves (with repeats: a seam bounds its surface twice);
  // seam and degenerate curves are optional; feature vertices end a feature curve.
  void classify_brep_curves() {
    const auto ns = static_cast<std::size_t>(b_.num_surfaces()), nc = static_cast<std::size_t>(b_.num_curves());
    bounding_.assign(ns, {});
    for (std::size_t s = 0; s < ns; ++s) {
      for (const auto& loop : b_.surfaces[s].loops) {
        for (const CurveUse& u : loop) bounding_[s].push_back(u.curve);
      }
    }
    for (std::size_t c = 0; c < nc; ++c) {
      for (SurfaceId s : b_.curves[c].surfaces) {
        auto& bs = bounding_[static_cast<std::size_t>(s)];
        if (std::find(bs.begin(), bs.end(), static_cast<Index>(c)) == bs.end()) bs.push_back(static_cast<Index>(c));
      }
    }
    optional_.assign(nc, false);
    for (const auto& bs : bounding_) {
      for (Index c : bs) {
        if (std::count(bs.begin(), bs.end(), c) > 1) optional_[static_cast<std::size_t>(c)] = true;
      }
    }
    Box3 box;
    for (const Vec3& p : b_.points) box.extend(p);
    const double diag = box.size().norm();
    curve_length_.assign(nc, 0.0);
    for (std::size_t c = 0; c < nc; ++c) {
      const auto& pts = b_.curves[c].points;
      for (std::size_t i = 1; i < pts.size(); ++i) {
        curve_length_[c] += (b_.points[static_cast<std::size_t>(pts[i])] - b_.points[static_cast<std::size_t>(pts[i - 1])]).norm();
      }
      if (curve_length_[c] < 1e-9 * diag) optional_[c] = true;
    }
    std::set<Index> points;
    Index features = 0;
    for (std::size_t c = 0; c < nc; ++c) {
      if (optional_[c]) continue;
      ++features;
      if (b_.curves[c].start != kNone) points.insert(b_.curves[c].start);
      if (b_.curves[c].end != kNone) points.insert(b_.curves[c].end);
    }
    feature_points_.assign(points.begin(), points.end());
    rep_.figures["brep_vertices"] = static_cast<double>(feature_points_.size());
    rep_.figures["brep_curves"] = features;
    rep_.figures["brep_surfaces"] = b_.num_surfaces();
    rep_.figures["brep_volumes"] = b_.num_volumes();
  }

  /// Bounding box of a B-Rep surface (dim 2) or curve (dim 1).
  [[nodiscard]] Box3 entity_box(int dim, Index id) const {
    Box3 box;
    if (dim == 2) {
      for (const Triangle& t : b_.surfaces[static_cast<std::size_t>(id)].triangles) {
        for (Index p : t) box.extend(b_.points[static_cast<std::size_t>(p)]);
      }
    } else {
      for (Index p : b_.curves[static_cast<std::size_t>(id)].points) box.extend(b_.points[static_cast<std::size_t>(p)]);
    }
    return box;
  }

  /// Distance of `p` to B-Rep surface (dim 2) or curve (dim 1) `id`.
  [[nodiscard]] double distance(int dim, Index id, const Vec3& p) const {
    return dim == 2 ? q_.closest_on_surface(id, p).distance : q_.closest_on_curve(id, p).distance;
  }

  /// Distances of many nodes to one entity, in parallel; results in input order.
  [[nodiscard]] std::vector<double> distances(int dim, Index id, const std::vector<Index>& nodes) const {
    std::vector<double> d(nodes.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nodes.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) d[i] = distance(dim, id, node(nodes[i]));
    });
    return d;
  }

  /// Greedy one-to-one matching by mean distance (hexcheck's `match`): `items` maps each mesh
  /// entity to its nodes; every required B-Rep entity must be matched, optional ones may be.
  std::map<Index, Index> match(const std::map<Index, std::vector<Index>>& items, int dim, Index brep_count,
                               const std::vector<bool>& optional, const char* what) {
    std::vector<std::pair<Index, Box3>> candidates;
    for (Index id = 0; id < brep_count; ++id) candidates.emplace_back(id, entity_box(dim, id));
    std::vector<std::tuple<double, Index, Index>> score;
    for (const auto& [mt, nodes] : items) {
      if (nodes.empty()) continue;
      Box3 box;
      for (Index n : nodes) box.extend(node(n));
      const Vec3 lo = box.lo - Vec3::Constant(tol_), hi = box.hi + Vec3::Constant(tol_);
      std::vector<Index> pts = nodes;
      if (pts.size() > 200) {
        std::vector<Index> sample;
        for (std::size_t i = 0; i < 200; ++i) sample.push_back(pts[static_cast<std::size_t>(static_cast<double>(i) * static_cast<double>(pts.size() - 1) / 199.0)]);
        pts = std::move(sample);
      }
      for (const auto& [ct, cb] : candidates) {
        if ((cb.lo.array() > hi.array()).any() || (cb.hi.array() < lo.array()).any()) continue;
        const std::vector<double> d = distances(dim, ct, pts);
        double sum = 0.0;
        for (double x : d) sum += x;
        score.emplace_back(sum / static_cast<double>(d.size()), mt, ct);
      }
    }
    std::sort(score.begin(), score.end());
    std::map<Index, Index> m2c;
    std::vector<bool> used(static_cast<std::size_t>(brep_count), false);
    for (const auto& [sc, mt, ct] : score) {
      if (m2c.count(mt) || used[static_cast<std::size_t>(ct)] || sc > tol_) continue;
      m2c[mt] = ct;
      used[static_cast<std::size_t>(ct)] = true;
    }
    Index required = 0, hit = 0;
    for (Index id = 0; id < brep_count; ++id) {
      if (optional[static_cast<std::size_t>(id)]) continue;
      ++required;
      hit += used[static_cast<std::size_t>(id)] ? 1 : 0;
    }
    if (m2c.size() != items.size() || hit != required) {
      fail("{}: {} in the mesh, {} in the B-Rep, {} of those matched within {} cells, {} mesh ones unmatched", what, items.size(),
           required, hit, opt_.tolerance_cells, items.size() - m2c.size());
    }
    return m2c;
  }

  /// Identity matching (hexembed's own meshes): mesh entity i is B-Rep entity i; counts must agree.
  std::map<Index, Index> identity(const std::map<Index, std::vector<Index>>& items, Index mesh_count, Index brep_count,
                                  const char* what) {
    if (mesh_count != brep_count) fail("{}: {} in the mesh, {} in the B-Rep", what, mesh_count, brep_count);
    std::map<Index, Index> m2c;
    for (const auto& [mt, nodes] : items) {
      if (mt < brep_count) m2c[mt] = mt;
    }
    return m2c;
  }

  // Step 2: surfaces and curves matched one to one.
  void match_surfaces_and_curves() {
    for (Index s = 0; s < m_.topology.num_surfaces(); ++s) surface_items_[s] = f_.surface_nodes[static_cast<std::size_t>(s)];
    for (Index c = 0; c < m_.topology.num_curves(); ++c) {
      if (!f_.curve_present[static_cast<std::size_t>(c)]) continue;
      std::vector<Index> nodes;
      for (std::uint64_t e : f_.curve_edges[static_cast<std::size_t>(c)]) {
        nodes.push_back(edge_key_lo(e));
        nodes.push_back(edge_key_hi(e));
      }
      sort_unique(nodes);
      curve_items_[c] = std::move(nodes);
    }
    if (opt_.match_by_geometry) {
      s2c_ = match(surface_items_, 2, b_.num_surfaces(), std::vector<bool>(static_cast<std::size_t>(b_.num_surfaces()), false), "surfaces");
      c2c_ = match(curve_items_, 1, b_.num_curves(), optional_, "curves (seams optional)");
    } else {
      s2c_ = identity(surface_items_, m_.topology.num_surfaces(), b_.num_surfaces(), "surfaces");
      c2c_ = identity(curve_items_, m_.topology.num_curves(), b_.num_curves(), "curves");
    }
  }

  // Step 3: every feature vertex of the B-Rep has a mesh vertex node nearby (1.5 tolerances: a
  // collision may move a vertex to the next nearest node).
  void check_vertices() {
    std::vector<Index> targets = feature_points_;
    if (!opt_.match_by_geometry) {
      if (m_.topology.num_vertices != b_.num_vertices()) {
        fail("vertices: {} in the mesh, {} in the B-Rep", m_.topology.num_vertices, b_.num_vertices());
      }
      targets.clear();
      for (Index v = 0; v < b_.num_vertices(); ++v) targets.push_back(v);
    }
    std::size_t found = 0;
    double worst = 0.0;
    for (Index v : targets) {
      const Vec3& p = b_.vertex_point(v);
      double d = std::numeric_limits<double>::infinity();
      double tol = tol_;
      if (opt_.match_by_geometry) {
        for (Index n : f_.point_node) {
          if (n != kNone) d = std::min(d, (node(n) - p).norm());
        }
      } else if (v < static_cast<Index>(f_.point_node.size()) && f_.point_node[static_cast<std::size_t>(v)] != kNone) {
        const Index n = f_.point_node[static_cast<std::size_t>(v)];
        d = (node(n) - p).norm();
        tol = opt_.tolerance_cells * scale_of(std::span<const Index>(&n, 1));
      }
      found += d <= 1.5 * tol ? 1 : 0;
      worst = std::max(worst, d);
      if (std::isfinite(d)) rep_.distances.push_back({Dim::Vertex, v, d / f_.h, d / f_.h});
    }
    if (found != targets.size()) {
      fail("vertices: {} of {} B-Rep vertices have a mesh vertex node within {} cells", found, targets.size(), 1.5 * opt_.tolerance_cells);
    }
    rep_.figures["max_vertex_distance_cells"] = targets.empty() ? 0.0 : worst / f_.h;
  }

  // Step 4: mesh curve c bounds mesh surface s <=> the matched B-Rep curve bounds the matched surface.
  void check_adjacency() {
    std::size_t bad = 0;
    for (const auto& [s, cs] : s2c_) {
      std::set<Index> mesh_b, brep_b;
      for (Index c : m_.topology.surface_curves[static_cast<std::size_t>(s)]) {
        const auto it = c2c_.find(c);
        if (it != c2c_.end() && !optional_[static_cast<std::size_t>(it->second)]) mesh_b.insert(it->second);
      }
      for (Index c : bounding_[static_cast<std::size_t>(cs)]) {
        if (!optional_[static_cast<std::size_t>(c)]) brep_b.insert(c);
      }
      bad += mesh_b != brep_b ? 1 : 0;
    }
    if (bad) fail("{} surfaces whose bounding curves differ from the B-Rep surface's", bad);
  }

  // Step 5: the Euler characteristic of each surface patch equals its B-Rep surface's (triangles).
  void check_euler() {
    std::size_t bad = 0;
    for (const auto& [s, cs] : s2c_) {
      const auto& tris = b_.surfaces[static_cast<std::size_t>(cs)].triangles;
      std::vector<Index> pts;
      std::vector<std::uint64_t> edges;
      for (const Triangle& t : tris) {
        for (int k = 0; k < 3; ++k) {
          pts.push_back(t[static_cast<std::size_t>(k)]);
          edges.push_back(edge_key(t[static_cast<std::size_t>(k)], t[static_cast<std::size_t>((k + 1) % 3)]));
        }
      }
      const auto chi = static_cast<std::int64_t>(count_distinct(std::move(pts))) - static_cast<std::int64_t>(count_distinct(std::move(edges))) +
                       static_cast<std::int64_t>(tris.size());
      bad += chi != f_.surface_euler[static_cast<std::size_t>(s)] ? 1 : 0;
    }
    if (bad) fail("{} surfaces whose patch topology (Euler characteristic) differs from the B-Rep surface", bad);
  }

  // Step 6: distances of owned nodes to their matched entity, in median hex edges; the entities
  // farther than the tolerance on average (by B-Rep id, curves then surfaces).
  void measure_distances() {
    auto measure = [&](int dim, const std::map<Index, Index>& m2c, const std::map<Index, std::vector<Index>>& items) {
      double worst = 0.0;
      for (const auto& [mt, ct] : m2c) {
        const std::vector<Index>& nodes = items.at(mt);
        const std::vector<double> d = distances(dim, ct, nodes);
        if (d.empty()) continue;
        double sum = 0.0;
        std::size_t far = 0;
        for (std::size_t i = 0; i < d.size(); ++i) {
          sum += d[i];
          if (d[i] > d[far]) far = i;
        }
        worst = std::max(worst, d[far]);
        const double mean = sum / static_cast<double>(d.size());
        const double scale = scale_of(nodes);
        rep_.distances.push_back({dim == 1 ? Dim::Curve : Dim::Surface, ct, mean / f_.h, d[far] / f_.h});
        if (mean > opt_.tolerance_cells * scale)
          rep_.far_entities.push_back({dim == 1 ? Dim::Curve : Dim::Surface, ct, mean / scale, node(nodes[far])});
      }
      return worst;
    };
    const double dc = measure(1, c2c_, curve_items_);
    const double ds = measure(2, s2c_, surface_items_);
    measure_overhangs(1, c2c_, curve_items_);
    measure_overhangs(2, s2c_, surface_items_);
    std::stable_sort(rep_.distances.begin(), rep_.distances.end(),
                     [](const EntityDistance& a, const EntityDistance& b) {
                       return std::pair(a.dim, a.id) < std::pair(b.dim, b.id);
                     });
    for (auto* list : {&rep_.far_entities, &rep_.overhangs})
      std::stable_sort(list->begin(), list->end(), [](const FarEntity& a, const FarEntity& b) {
        return std::pair(a.dim, a.id) < std::pair(b.dim, b.id);
      });
    rep_.figures["max_surface_node_distance_cells"] = ds / f_.h;
    rep_.figures["max_curve_node_distance_cells"] = dc / f_.h;
  }

  /// Step 6b: overhanging nodes (see VerifyReport::overhangs), per matched entity that turns by
  /// half a turn: an open curve whose tangent turns by at least kHalfTurn, a surface whose normals
  /// span that much at a straight rim curve (a half cylinder's generator). Past the bound of such
  /// an entity the opposite point of the untrimmed carrier lies inside the trimmed range, and an
  /// extrema search confined to the range returns it: the far side. "Past" is judged against the
  /// smooth entity, not its facets: an end's tangent (a rim's tangent plane) is its first chord
  /// (facet) turned on by half the turn to the next one.
  void measure_overhangs(int dim, const std::map<Index, Index>& m2c, const std::map<Index, std::vector<Index>>& items) {
    auto pt = [&](Index p) -> const Vec3& { return b_.points[static_cast<std::size_t>(p)]; };
    for (const auto& [mt, matched] : m2c) {
      const Index ct = matched;  // a plain variable: lambdas below capture it
      const std::vector<Index>& nodes = items.at(mt);
      if (nodes.empty()) continue;
      const double scale = scale_of(nodes);
      const double off = 1e-3 * scale;  // how far past the bound counts
      std::vector<char> over(nodes.size(), 0);
      std::vector<double> d(nodes.size(), 0.0), far_side(nodes.size(), 0.0);
      if (dim == 1) {
        // Curves: behind the smooth tangent at an end, within two cells of it; the far side is the
        // other end.
        const Curve& cu = b_.curves[static_cast<std::size_t>(ct)];
        if (cu.start == kNone || cu.start == cu.end || cu.points.size() < 3 || curve_turning(b_, cu) < kHalfTurn)
          continue;
        struct End {
          Vec3 at, tangent, other;
        };
        std::array<End, 2> ends;
        for (int e = 0; e < 2; ++e) {
          const std::size_t n = cu.points.size();
          auto p = [&](std::size_t i) -> const Vec3& { return pt(cu.points[e == 0 ? i : n - 1 - i]); };
          const Vec3 d1 = (p(1) - p(0)).normalized(), d2 = (p(2) - p(1)).normalized();
          ends[static_cast<std::size_t>(e)] = {p(0), (1.5 * d1 - 0.5 * d2).normalized(), p(n - 1)};
        }
        tbb::parallel_for(tbb::blocked_range<std::size_t>(0, nodes.size(), 256),
                          [&](const tbb::blocked_range<std::size_t>& r) {
                            for (std::size_t i = r.begin(); i != r.end(); ++i) {
                              const Vec3& x = node(nodes[i]);
                              d[i] = q_.closest_on_curve(ct, x).distance;
                              for (const End& e : ends)
                                if ((x - e.at).norm() < 2 * scale && (x - e.at).dot(e.tangent) < -off) {
                                  over[i] = 1;
                                  far_side[i] = (x - e.other).norm();
                                }
                            }
                          });
      } else {
        // Surfaces: the rim edges on straight curves, and the facets.
        const Surface& su = b_.surfaces[static_cast<std::size_t>(ct)];
        std::set<std::pair<Index, Index>> rim;
        for (const auto& loop : su.loops)
          for (const CurveUse& u : loop) {
            if (!curve_is_straight(b_, b_.curves[static_cast<std::size_t>(u.curve)])) continue;
            const auto& pts = b_.curves[static_cast<std::size_t>(u.curve)].points;
            for (std::size_t i = 1; i < pts.size(); ++i) rim.insert(std::minmax(pts[i - 1], pts[i]));
          }
        if (rim.empty()) continue;
        const SurfaceFacets facets = surface_facets(b_, ct);
        if (!facets.half_turn) continue;
        const auto& tris = su.triangles;
        tbb::parallel_for(
            tbb::blocked_range<std::size_t>(0, nodes.size(), 256), [&](const tbb::blocked_range<std::size_t>& r) {
              for (std::size_t i = r.begin(); i != r.end(); ++i) {
                const Vec3& x = node(nodes[i]);
                const SurfacePoint sp = q_.closest_on_surface(ct, x);
                d[i] = sp.distance;
                const auto k = static_cast<std::size_t>(sp.triangle);
                const Triangle& t = tris[k];
                const Vec3& n = facets.normals[k];
                if (n.isZero()) continue;
                for (int e = 0; e < 3 && !over[i]; ++e) {
                  const Index pa = t[static_cast<std::size_t>(e)], pb = t[static_cast<std::size_t>((e + 1) % 3)];
                  if (!rim.count(std::minmax(pa, pb))) continue;
                  if ((x - pt(pa)).dot(rim_outward(b_, su, facets, k, pa, pb)) <= off) continue;
                  // Past the rim: the far side is the nearest triangle facing the other way.
                  double far = std::numeric_limits<double>::infinity();
                  for (std::size_t j = 0; j < tris.size(); ++j)
                    if (!facets.normals[j].isZero() && facets.normals[j].dot(n) <= facets.opposite)
                      far = std::min(far, (x - facets.centroids[j]).norm());
                  if (std::isfinite(far)) over[i] = 1, far_side[i] = far;
                }
              }
            });
      }
      double sum = 0.0;
      std::size_t first = nodes.size();
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        sum += over[i] ? far_side[i] : d[i];
        if (over[i] && first == nodes.size()) first = i;
      }
      const double mean = sum / static_cast<double>(nodes.size());
      if (first < nodes.size() && mean > opt_.tolerance_cells * scale)
        rep_.overhangs.push_back({dim == 1 ? Dim::Curve : Dim::Surface, ct, mean / scale, node(nodes[first])});
    }
  }

  // Step 7: the mesh covers each whole entity, not a piece near it; the volume ratio.
  void check_coverage() {
    std::size_t short_curves = 0;
    std::string first_curve;
    for (const auto& [c, cc] : c2c_) {
      double lm = 0.0;
      std::vector<Index> ends;
      for (std::uint64_t e : f_.curve_edges[static_cast<std::size_t>(c)]) {
        lm += (node(edge_key_lo(e)) - node(edge_key_hi(e))).norm();
        ends.push_back(edge_key_lo(e));
      }
      const double lc = curve_length_[static_cast<std::size_t>(cc)];
      if (lm < 0.9 * lc - 2 * scale_of(ends)) {
        if (short_curves++ == 0) first_curve = fmt::format("curve {} {:.3g} vs {:.3g}", c, lm, lc);
      }
    }
    if (short_curves) fail("{} mesh curves much shorter than their B-Rep curve (first: {})", short_curves, first_curve);
    std::size_t small = 0;
    std::string first_surface;
    for (const auto& [s, cs] : s2c_) {
      double am = 0.0;
      for (Index qi : f_.surface_quads[static_cast<std::size_t>(s)]) {
        const auto& q = m_.quads[static_cast<std::size_t>(qi)];
        const Vec3 &p0 = node(q[0]), &p1 = node(q[1]), &p2 = node(q[2]), &p3 = node(q[3]);
        am += 0.5 * ((p1 - p0).cross(p2 - p0).norm() + (p2 - p0).cross(p3 - p0).norm());
      }
      double ac = 0.0;
      for (const Triangle& t : b_.surfaces[static_cast<std::size_t>(cs)].triangles) {
        const Vec3 &a = b_.points[static_cast<std::size_t>(t[0])], &b = b_.points[static_cast<std::size_t>(t[1])],
                   &c = b_.points[static_cast<std::size_t>(t[2])];
        ac += 0.5 * (b - a).cross(c - a).norm();
      }
      double perimeter = 0.0;
      for (Index c : bounding_[static_cast<std::size_t>(cs)]) {
        if (!optional_[static_cast<std::size_t>(c)]) perimeter += curve_length_[static_cast<std::size_t>(c)];
      }
      if (am < 0.9 * ac - 0.5 * perimeter * scale_of(f_.surface_nodes[static_cast<std::size_t>(s)])) {
        if (small++ == 0) first_surface = fmt::format("surface {} area {:.3g} vs {:.3g}", s, am, ac);
      }
    }
    if (small) fail("{} mesh surfaces much smaller than their B-Rep surface (first: {})", small, first_surface);
    double vc = 0.0;
    for (const Volume& v : b_.volumes) {
      for (const SurfaceUse& u : v.surfaces) {
        double sv = 0.0;
        for (const Triangle& t : b_.surfaces[static_cast<std::size_t>(u.surface)].triangles) {
          sv += b_.points[static_cast<std::size_t>(t[0])].dot(b_.points[static_cast<std::size_t>(t[1])].cross(b_.points[static_cast<std::size_t>(t[2])])) / 6.0;
        }
        vc += u.reversed ? -sv : sv;
      }
    }
    rep_.figures["volume_ratio"] = vc > 0 ? f_.volume / vc : std::numeric_limits<double>::quiet_NaN();
  }

  // Step 8: a finished mesh: nodes on their geometry, volume kept.
  void check_finished() {
    const double dmax = opt_.max_distance_cells;
    const double ds = rep_.figures["max_surface_node_distance_cells"], dc = rep_.figures["max_curve_node_distance_cells"],
                 dv = rep_.figures["max_vertex_distance_cells"];
    if (ds > dmax) fail("a surface node lies {:.2f} cells from its B-Rep surface", ds);
    if (dc > dmax) fail("a curve node lies {:.2f} cells from its B-Rep curve", dc);
    if (dv > dmax) fail("a B-Rep vertex lies {:.2f} cells from its mesh vertex node", dv);
    const double r = rep_.figures["volume_ratio"];
    if (!(std::abs(r - 1) <= opt_.max_volume_error)) fail("mesh volume is {:.3f} of the B-Rep volume", r);
  }

  const HexMesh& m_;
  const MeshFacts& f_;
  const BRep& b_;
  const BRepQuery& q_;
  const VerifyOptions& opt_;
  VerifyReport& rep_;
  const double tol_;
  std::vector<std::vector<Index>> bounding_;  // per B-Rep surface: its curves (seams twice)
  std::vector<bool> optional_;                // per B-Rep curve: seam or degenerate
  std::vector<double> curve_length_;          // per B-Rep curve
  std::vector<Index> feature_points_;         // B-Rep vertices ending a feature curve
  std::map<Index, std::vector<Index>> surface_items_, curve_items_;  // mesh entity -> its nodes
  std::map<Index, Index> s2c_, c2c_;          // mesh entity -> matched B-Rep entity
};

}  // namespace

VerifyReport verify_mesh(const HexMesh& mesh, const VerifyOptions& options) {
  VerifyReport report;
  MeshChecker(mesh, options, report).run();
  return report;
}

VerifyReport verify_against_brep(const HexMesh& mesh, const BRep& brep, const BRepQuery& query, const VerifyOptions& options) {
  VerifyReport report;
  MeshChecker checker(mesh, options, report);
  if (checker.run()) BRepChecker(mesh, checker.facts(), brep, query, options, report).run();
  return report;
}

}  // namespace hexembed
