#include "hexembed/grid/adaptive_grid.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/core/memory.hpp"
#include "hexembed/core/progress.hpp"

#include <fmt/format.h>

#include <Eigen/LU>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>
#include <tuple>

namespace hexembed {

namespace {

constexpr const char* kStage = "adaptive grid";
/// Nodes handled by one task when faces and edges are collected (fixed: the same ids for any
/// thread count).
constexpr std::size_t kNodeChunk = 8192;
/// Grain of the other parallel loops (their results are written by index, so any split is fine).
constexpr std::size_t kGrain = 4096;
/// Lattice units per deepest leaf: a template unit (1 / kTemplateUnits) of a deepest leaf is one
/// key unit, so a base cell is kTemplateUnits * 3^deepest key units.
constexpr std::int64_t kUnits = kTemplateUnits;

template <class F>
void parallel_range(std::size_t n, F&& f) {
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain), [&](const auto& r) {
    for (std::size_t i = r.begin(); i != r.end(); ++i) f(i);
  });
}

/// Per template and per "leaf at the domain's maximum side" flags (bit a: the leaf touches the
/// maximum face normal to axis a): the rank of each template node among the nodes the leaf owns, or
/// -1. A leaf owns the nodes of its half-open box [lo, hi), closed on the domain's maximum sides, so
/// that every node has exactly one owner.
struct Ownership {
  std::array<std::array<std::vector<std::int16_t>, 8>, kNumLeafPatterns> rank;
  std::array<std::array<std::int16_t, 8>, kNumLeafPatterns> count{};
};

const Ownership& ownership() {
  static const Ownership o = [] {
    Ownership x;
    for (int code = 0; code < kNumLeafPatterns; ++code) {
      const LeafTemplate& t = leaf_template(LeafPattern::from_code(static_cast<std::uint8_t>(code)));
      for (int flags = 0; flags < 8; ++flags) {
        std::int16_t k = 0;
        x.rank[code][flags].assign(t.nodes.size(), -1);
        for (std::size_t i = 0; i < t.nodes.size(); ++i) {
          bool owned = true;
          for (int a = 0; a < 3; ++a)
            if (t.nodes[i][a] == kTemplateUnits && !(flags >> a & 1)) owned = false;
          if (owned) x.rank[code][flags][i] = k++;
        }
        x.count[code][flags] = k;
      }
    }
    return x;
  }();
  return o;
}

bool key_less(const Int3& p, const Int3& q) { return std::tie(p[2], p[1], p[0]) < std::tie(q[2], q[1], q[0]); }

/// For each local corner of a hex, the local faces (kHexLocalFaces) and local edges (kHexLocalEdges)
/// that hold it.
struct CornerIncidence {
  std::array<std::array<int, 3>, 8> faces{}, edges{};
};

const CornerIncidence& corner_incidence() {
  static const CornerIncidence table = [] {
    CornerIncidence x;
    std::array<int, 8> nf{}, ne{};
    for (int f = 0; f < 6; ++f)
      for (int c : kHexLocalFaces[f]) x.faces[c][nf[c]++] = f;
    for (int e = 0; e < 12; ++e)
      for (int c : kHexLocalEdges[e]) x.edges[c][ne[c]++] = e;
    return x;
  }();
  return table;
}

/// The local corner of cell `c` (VTK order) at node n.
int corner_of(const std::vector<std::int32_t>& cell_nodes, std::int32_t c, std::int32_t n) {
  int i = 0;
  while (cell_nodes[8 * static_cast<std::size_t>(c) + i] != n) ++i;
  return i;
}

std::int32_t narrow(std::int64_t v, const char* what) {
  if (v > std::numeric_limits<std::int32_t>::max())
    throw ResourceError(fmt::format("adaptive grid: {} {} exceed the 32-bit ids", v, what));
  return static_cast<std::int32_t>(v);
}

}  // namespace

/// The steps of AdaptiveGrid::build after the tree: cells, nodes (owned by leaves, looked up through
/// the tree, renumbered by lattice key), then faces and edges collected at their lowest node, then the
/// adjacency lists.
class AdaptiveGridBuilder {
 public:
  AdaptiveGridBuilder(AdaptiveGrid& g, const RefinementTree& tree) : g_(g), tree_(tree) {}

  void number_cells();
  void make_nodes();
  void make_faces();
  void make_edges();
  void make_face_edges();
  void make_node_lists();
  void make_edge_rings();

 private:
  [[nodiscard]] int boundary_flags(std::int32_t t) const {
    int flags = 0;
    const int level = tree_.level(t);
    for (int a = 0; a < 3; ++a)
      if (tree_.coord(t)[a] == tree_.extent(level, a) - 1) flags |= 1 << a;
    return flags;
  }
  [[nodiscard]] Int3 key(std::int32_t t, const TemplatePoint& p) const {
    const std::int64_t step = RefinementTree::pow3(tree_.deepest_level() - tree_.level(t));
    const Int3& c = tree_.coord(t);
    return {(kUnits * c[0] + p[0]) * step, (kUnits * c[1] + p[1]) * step, (kUnits * c[2] + p[2]) * step};
  }
  [[nodiscard]] std::int32_t owner_lookup(const Int3& k) const;
  void face_candidates(std::int32_t n, std::vector<std::array<std::int32_t, 8>>& out) const;
  /// The edge joining nodes a and b (edge_first_ must be built).
  [[nodiscard]] std::int32_t edge_between(std::int32_t a, std::int32_t b) const;

  AdaptiveGrid& g_;
  const RefinementTree& tree_;
  std::vector<std::int32_t> leaves_;      ///< tree cell of each leaf ordinal
  std::vector<std::int64_t> own_first_;   ///< per leaf ordinal, its first owned node (temporary ids)
  std::vector<Int3> keys_;                ///< lattice key of each temporary node id
  std::vector<std::int32_t> edge_first_;  ///< per node, the first edge whose lower node it is
};

void AdaptiveGridBuilder::number_cells() {
  leaves_ = tree_.leaves_in_order();
  const std::size_t nl = leaves_.size();
  g_.tree_link_.resize(static_cast<std::size_t>(tree_.num_tree_cells()));
  for (std::int32_t t = 0; t < tree_.num_tree_cells(); ++t) g_.tree_link_[t] = tree_.first_child(t);
  g_.leaf_first_hex_.assign(nl + 1, 0);
  for (std::size_t i = 0; i < nl; ++i) {
    g_.tree_link_[leaves_[i]] = -static_cast<std::int32_t>(i) - 1;
    g_.leaf_first_hex_[i + 1] = g_.leaf_first_hex_[i] + template_hex_count(tree_.pattern(leaves_[i]));
  }
  const auto nc = static_cast<std::size_t>(g_.leaf_first_hex_[nl]);
  g_.cell_level_.resize(nc);
  g_.cell_kind_.resize(nc);
  parallel_range(nl, [&](std::size_t i) {
    const std::int32_t t = leaves_[i];
    for (std::int32_t c = g_.leaf_first_hex_[i]; c < g_.leaf_first_hex_[i + 1]; ++c) {
      g_.cell_level_[c] = static_cast<std::uint8_t>(tree_.level(t));
      g_.cell_kind_[c] = static_cast<std::uint8_t>(tree_.pattern(t).kind);
    }
  });
}

std::int32_t AdaptiveGridBuilder::owner_lookup(const Int3& k) const {
  // The leaf whose half-open box holds the key (clamped at the domain's maximum sides), then the key
  // among the few nodes it owns.
  const int deepest = tree_.deepest_level();
  Int3 cell{};
  for (int a = 0; a < 3; ++a) cell[a] = std::min(k[a] / kUnits, tree_.extent(deepest, a) - 1);
  const std::int32_t t = tree_.find(deepest, cell);
  const std::int32_t ordinal = -g_.tree_link_[t] - 1;
  for (std::int64_t i = own_first_[ordinal]; i < own_first_[ordinal + 1]; ++i)
    if (keys_[i] == k) return static_cast<std::int32_t>(i);
  throw std::logic_error("adaptive grid: a template node has no owner (non-conforming templates)");
}

void AdaptiveGridBuilder::make_nodes() {
  const Ownership& own = ownership();
  const std::size_t nl = leaves_.size();
  // 1. The nodes each leaf owns, numbered leaf by leaf (temporary ids).
  own_first_.assign(nl + 1, 0);
  for (std::size_t i = 0; i < nl; ++i)
    own_first_[i + 1] = own_first_[i] + own.count[tree_.pattern(leaves_[i]).code()][boundary_flags(leaves_[i])];
  keys_.resize(static_cast<std::size_t>(narrow(own_first_[nl], "nodes")));
  parallel_range(nl, [&](std::size_t i) {
    const std::int32_t t = leaves_[i];
    const LeafPattern p = tree_.pattern(t);
    const auto& rank = own.rank[p.code()][boundary_flags(t)];
    const LeafTemplate& tpl = leaf_template(p);
    for (std::size_t j = 0; j < tpl.nodes.size(); ++j)
      if (rank[j] >= 0) keys_[own_first_[i] + rank[j]] = key(t, tpl.nodes[j]);
  });
  // 2. Hex corners: the leaf's own nodes by rank, the others through their owner.
  g_.cell_nodes_.resize(8 * g_.cell_level_.size());
  parallel_range(nl, [&](std::size_t i) {
    const std::int32_t t = leaves_[i];
    const LeafPattern p = tree_.pattern(t);
    const auto& rank = own.rank[p.code()][boundary_flags(t)];
    const LeafTemplate& tpl = leaf_template(p);
    for (std::size_t h = 0; h < tpl.hexes.size(); ++h)
      for (int j = 0; j < 8; ++j) {
        const int node = tpl.hexes[h][j];
        g_.cell_nodes_[8 * (g_.leaf_first_hex_[i] + h) + j] =
            rank[node] >= 0 ? static_cast<std::int32_t>(own_first_[i] + rank[node])
                            : owner_lookup(key(t, tpl.nodes[node]));
      }
  });
  // 3. Final ids in lattice-key order (z, y, x): the base grid's node order.
  const std::size_t nn = keys_.size();
  struct Keyed {
    Int3 key;
    std::int32_t id;
  };
  std::vector<Keyed> sorted(nn);
  parallel_range(nn, [&](std::size_t i) { sorted[i] = {keys_[i], static_cast<std::int32_t>(i)}; });
  keys_ = {};
  tbb::parallel_sort(sorted.begin(), sorted.end(),
                     [](const Keyed& a, const Keyed& b) { return key_less(a.key, b.key); });
  std::vector<std::int32_t> new_id(nn);
  parallel_range(nn, [&](std::size_t i) { new_id[sorted[i].id] = static_cast<std::int32_t>(i); });
  parallel_range(g_.cell_nodes_.size(), [&](std::size_t i) { g_.cell_nodes_[i] = new_id[g_.cell_nodes_[i]]; });
  new_id = {};
  const Grid& base = g_.base_;
  const std::int64_t per_cell = kUnits * RefinementTree::pow3(tree_.deepest_level());
  g_.positions_.resize(nn);
  parallel_range(nn, [&](std::size_t i) {
    const Int3& k = sorted[i].key;
    for (int a = 0; a < 3; ++a) {
      // origin + h * (whole cells + fraction): exactly Grid::node_position at whole cells.
      const std::int64_t whole = k[a] / per_cell, part = k[a] % per_cell;
      const double t = static_cast<double>(whole) + static_cast<double>(part) / static_cast<double>(per_cell);
      g_.positions_[i][a] = base.origin()[a] + base.spacing() * t;
    }
  });
  sorted = {};
  own_first_ = {};
  // 4. Cells at each node, in cell order (ascending).
  g_.node_cell_off_.assign(nn + 1, 0);
  for (std::int32_t n : g_.cell_nodes_) ++g_.node_cell_off_[n + 1];
  for (std::size_t n = 0; n < nn; ++n) g_.node_cell_off_[n + 1] += g_.node_cell_off_[n];
  g_.node_cells_.resize(g_.cell_nodes_.size());
  std::vector<std::int32_t> fill(g_.node_cell_off_.begin(), g_.node_cell_off_.end() - 1);
  for (std::size_t i = 0; i < g_.cell_nodes_.size(); ++i)
    g_.node_cells_[fill[g_.cell_nodes_[i]]++] = static_cast<std::int32_t>(i / 8);
}

void AdaptiveGridBuilder::face_candidates(std::int32_t n, std::vector<std::array<std::int32_t, 8>>& out) const {
  // Every local face of the cells at n whose lowest node is n, as {sorted nodes, outward nodes
  // rotated to start at n}; cell and local face follow in out's caller.
  out.clear();
  const CornerIncidence& inc = corner_incidence();
  for (std::int32_t c : g_.node_cells(n))
    for (int lf : inc.faces[corner_of(g_.cell_nodes_, c, n)]) {
      std::array<std::int32_t, 4> v{};
      for (int i = 0; i < 4; ++i) v[i] = g_.cell_nodes_[8 * static_cast<std::size_t>(c) + kHexLocalFaces[lf][i]];
      if (*std::min_element(v.begin(), v.end()) != n) continue;
      std::rotate(v.begin(), std::find(v.begin(), v.end(), n), v.end());
      std::array<std::int32_t, 4> s = v;
      std::sort(s.begin(), s.end());
      out.push_back({s[1], s[2], s[3], v[1], v[2], v[3], c, lf});
    }
  std::sort(out.begin(), out.end());
}

void AdaptiveGridBuilder::make_faces() {
  struct Face {
    std::array<std::int32_t, 4> nodes;
    std::array<std::int32_t, 2> cells;
    std::array<std::int64_t, 2> slots;  ///< 6 c + local face of its cells (-1: none)
  };
  const std::size_t nn = g_.positions_.size();
  const std::size_t chunks = (nn + kNodeChunk - 1) / kNodeChunk;
  std::vector<std::vector<Face>> found(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ci) {
    std::vector<std::array<std::int32_t, 8>> cand;
    std::vector<Face> here;
    found[ci].reserve(4 * kNodeChunk);
    for (std::size_t n = ci * kNodeChunk; n < std::min(nn, (ci + 1) * kNodeChunk); ++n) {
      const auto node = static_cast<std::int32_t>(n);
      face_candidates(node, cand);
      here.clear();
      for (std::size_t i = 0; i < cand.size();) {
        std::size_t j = i + 1;
        while (j < cand.size() && std::equal(cand[j].begin(), cand[j].begin() + 3, cand[i].begin())) ++j;
        if (j - i > 2) throw std::logic_error("adaptive grid: a face is shared by more than two cells");
        // Orientation: the largest component of the normal (diagonals' cross product) positive.
        std::array<std::int32_t, 4> f{node, cand[i][3], cand[i][4], cand[i][5]};
        const auto& x = g_.positions_;
        const Vec3 nrm = (x[f[2]] - x[f[0]]).cross(x[f[3]] - x[f[1]]);
        int k = 0;
        for (int a = 1; a < 3; ++a)
          if (std::abs(nrm[a]) > std::abs(nrm[k])) k = a;
        if (nrm[k] < 0.0) std::swap(f[1], f[3]);
        Face face{f, {kNoGrid, kNoGrid}, {-1, -1}};
        for (std::size_t q = i; q < j; ++q) {
          // A cell whose outward order is the face's lies on the negative side: slot 0.
          const int side = cand[q][3] == f[1] ? 0 : 1;
          if (face.cells[side] != kNoGrid) throw std::logic_error("adaptive grid: two cells on one side of a face");
          face.cells[side] = cand[q][6];
          face.slots[side] = 6 * static_cast<std::int64_t>(cand[q][6]) + cand[q][7];
        }
        here.push_back(face);
        i = j;
      }
      std::sort(here.begin(), here.end(), [](const Face& a, const Face& b) { return a.nodes < b.nodes; });
      found[ci].insert(found[ci].end(), here.begin(), here.end());
    }
  });
  std::size_t nf = 0;
  for (const auto& v : found) nf += v.size();
  narrow(static_cast<std::int64_t>(4 * nf), "face corners");
  g_.face_nodes_.reserve(4 * nf);
  g_.face_cells_.reserve(2 * nf);
  g_.cell_faces_.assign(6 * g_.cell_level_.size(), -1);
  for (auto& v : found) {
    for (const Face& f : v) {
      const auto id = static_cast<std::int32_t>(g_.face_cells_.size() / 2);
      g_.face_nodes_.insert(g_.face_nodes_.end(), f.nodes.begin(), f.nodes.end());
      g_.face_cells_.insert(g_.face_cells_.end(), f.cells.begin(), f.cells.end());
      for (std::int64_t s : f.slots)
        if (s >= 0) g_.cell_faces_[s] = id;
    }
    v = {};
  }
}

void AdaptiveGridBuilder::make_edges() {
  // Each edge is found at its lower node, from the 3 local edges of each cell at that node.
  const std::size_t nn = g_.positions_.size();
  const std::size_t chunks = (nn + kNodeChunk - 1) / kNodeChunk;
  std::vector<std::vector<std::array<std::int32_t, 2>>> found(chunks);
  tbb::parallel_for(std::size_t{0}, chunks, [&](std::size_t ci) {
    std::vector<std::array<std::int32_t, 2>>& out = found[ci];
    out.reserve(4 * kNodeChunk);
    std::vector<std::int32_t> other;
    for (std::size_t n = ci * kNodeChunk; n < std::min(nn, (ci + 1) * kNodeChunk); ++n) {
      const auto node = static_cast<std::int32_t>(n);
      other.clear();
      for (std::int32_t c : g_.node_cells(node))
        for (int le : corner_incidence().edges[corner_of(g_.cell_nodes_, c, node)]) {
          const std::int32_t a = g_.cell_nodes_[8 * static_cast<std::size_t>(c) + kHexLocalEdges[le][0]];
          const std::int32_t b = g_.cell_nodes_[8 * static_cast<std::size_t>(c) + kHexLocalEdges[le][1]];
          const std::int32_t m = a == node ? b : a;
          if (m > node) other.push_back(m);
        }
      std::sort(other.begin(), other.end());
      other.erase(std::unique(other.begin(), other.end()), other.end());
      for (std::int32_t m : other) out.push_back({node, m});
    }
  });
  std::size_t ne = 0;
  for (const auto& f : found) ne += f.size();
  narrow(static_cast<std::int64_t>(2 * ne), "edge ends");
  g_.edge_nodes_.reserve(2 * ne);
  edge_first_.assign(nn + 1, 0);
  for (auto& f : found) {
    for (const auto& e : f) {
      g_.edge_nodes_.insert(g_.edge_nodes_.end(), e.begin(), e.end());
      ++edge_first_[e[0] + 1];
    }
    f = {};
  }
  for (std::size_t n = 0; n < nn; ++n) edge_first_[n + 1] += edge_first_[n];
  g_.cell_edges_.resize(12 * g_.cell_level_.size());
  parallel_range(g_.cell_level_.size(), [&](std::size_t c) {
    for (int le = 0; le < 12; ++le)
      g_.cell_edges_[12 * c + le] =
          edge_between(g_.cell_nodes_[8 * c + kHexLocalEdges[le][0]], g_.cell_nodes_[8 * c + kHexLocalEdges[le][1]]);
  });
}

std::int32_t AdaptiveGridBuilder::edge_between(std::int32_t a, std::int32_t b) const {
  // The edges of the lower node are sorted by their higher node.
  const std::int32_t lo = std::min(a, b), hi = std::max(a, b);
  std::int32_t e = edge_first_[lo];
  const std::int32_t end = edge_first_[lo + 1];
  while (e < end && g_.edge_nodes_[2 * static_cast<std::size_t>(e) + 1] < hi) ++e;
  if (e == end || g_.edge_nodes_[2 * static_cast<std::size_t>(e) + 1] != hi)
    throw std::logic_error("adaptive grid: two nodes of a cell side are joined by no edge");
  return e;
}

void AdaptiveGridBuilder::make_face_edges() {
  const std::size_t nf = g_.face_cells_.size() / 2;
  g_.face_edges_.resize(4 * nf);
  parallel_range(nf, [&](std::size_t f) {
    for (int i = 0; i < 4; ++i)
      g_.face_edges_[4 * f + i] = edge_between(g_.face_nodes_[4 * f + i], g_.face_nodes_[4 * f + (i + 1) % 4]);
  });
  edge_first_ = {};
}

namespace {

/// CSR lists from `n_items` items with `per` entries each in `entries` (row ids): offsets into
/// `off` (rows + 1), item ids into `items`, in item order (ascending).
void invert(const std::vector<std::int32_t>& entries, int per, std::size_t rows, std::vector<std::int32_t>& off,
            std::vector<std::int32_t>& items) {
  off.assign(rows + 1, 0);
  for (std::int32_t r : entries) ++off[r + 1];
  for (std::size_t r = 0; r < rows; ++r) off[r + 1] += off[r];
  items.resize(entries.size());
  std::vector<std::int32_t> fill(off.begin(), off.end() - 1);
  for (std::size_t i = 0; i < entries.size(); ++i) items[fill[entries[i]]++] = static_cast<std::int32_t>(i / per);
}

}  // namespace

void AdaptiveGridBuilder::make_node_lists() {
  invert(g_.edge_nodes_, 2, g_.positions_.size(), g_.node_edge_off_, g_.node_edges_);
  invert(g_.face_nodes_, 4, g_.positions_.size(), g_.node_face_off_, g_.node_faces_);
}

void AdaptiveGridBuilder::make_edge_rings() {
  const std::size_t ne = g_.edge_nodes_.size() / 2;
  invert(g_.face_edges_, 4, ne, g_.edge_ring_off_, g_.edge_faces_);
  g_.edge_cells_.assign(g_.edge_faces_.size(), kNoGrid);
  parallel_range(ne, [&](std::size_t e) {
    // Counter-clockwise about a -> b, the cell after face f is face_cells[1] when f runs a -> b (its
    // interior lies to the left of the edge, seen from its normal), else face_cells[0].
    const std::int32_t a = g_.edge_nodes_[2 * e], b = g_.edge_nodes_[2 * e + 1];
    const std::span<std::int32_t> faces(g_.edge_faces_.data() + g_.edge_ring_off_[e],
                                        g_.edge_faces_.data() + g_.edge_ring_off_[e + 1]);
    const auto next_cell = [&](std::int32_t f, bool after) {
      int i = 0;
      while (g_.face_nodes_[4 * static_cast<std::size_t>(f) + i] != a) ++i;
      const bool forward = g_.face_nodes_[4 * static_cast<std::size_t>(f) + (i + 1) % 4] == b;
      return g_.face_cells_[2 * static_cast<std::size_t>(f) + (forward == after ? 1 : 0)];
    };
    std::array<std::int32_t, 64> ring, cells;  // NOLINT(cppcoreguidelines-pro-type-member-init): filled below
    const std::size_t m = faces.size();
    if (m > ring.size()) throw std::logic_error("adaptive grid: too many faces at an edge");
    std::size_t start = 0;
    for (std::size_t k = 0; k < m; ++k)
      if (next_cell(faces[k], false) == kNoGrid) start = k;
    std::int32_t f = faces[start];
    for (std::size_t k = 0; k < m; ++k) {
      ring[k] = f;
      cells[k] = next_cell(f, true);
      if (cells[k] == kNoGrid) {
        if (k + 1 != m) throw std::logic_error("adaptive grid: the faces at an edge do not form a fan");
        break;
      }
      std::int32_t g = -1;
      for (std::int32_t h : faces)
        if (h != f && (g_.face_cells_[2 * static_cast<std::size_t>(h)] == cells[k] ||
                       g_.face_cells_[2 * static_cast<std::size_t>(h) + 1] == cells[k]))
          g = h;
      if (g < 0 || (k + 1 < m && g == faces[start]) || (k + 1 == m && g != faces[start]))
        throw std::logic_error("adaptive grid: the faces at an edge do not form a cycle");
      f = g;
    }
    std::copy(ring.begin(), ring.begin() + static_cast<std::ptrdiff_t>(m), faces.begin());
    std::copy(cells.begin(), cells.begin() + static_cast<std::ptrdiff_t>(m),
              g_.edge_cells_.begin() + g_.edge_ring_off_[e]);
  });
}

AdaptiveGrid AdaptiveGrid::build(const Grid& base, std::span<const RefineRequest> requests,
                                 const AdaptiveGridOptions& options) {
  const RefinementTree tree = RefinementTree::build(base, requests, options);
  if (tree.num_hexes() > options.max_cells)
    throw ResourceError(fmt::format("adaptive grid: the refinement makes {} hexes, more than max_cells = {}",
                                    tree.num_hexes(), options.max_cells));
  require_memory(estimate_adaptive_grid_bytes(tree.num_hexes()), "the adaptive grid");
  AdaptiveGrid g;
  g.base_ = base;
  g.deepest_ = tree.deepest_level();
  g.shallowest_ = tree.shallowest_level();
  for (int l = 0; l <= kMaxRefinementLevel; ++l) g.level_size_[l] = tree.edge(l);
  AdaptiveGridBuilder b(g, tree);
  const std::array<std::function<void()>, 7> steps = {
      [&] { b.number_cells(); },    [&] { b.make_nodes(); },      [&] { b.make_faces(); },     [&] { b.make_edges(); },
      [&] { b.make_face_edges(); }, [&] { b.make_node_lists(); }, [&] { b.make_edge_rings(); }};
  for (std::size_t s = 0; s < steps.size(); ++s) {
    steps[s]();
    report_progress(options.progress, kStage, 0.3 + 0.7 * static_cast<double>(s + 1) / steps.size());
  }
  return g;
}

Vec3 AdaptiveGrid::clamp_to_domain(const Vec3& p) const {
  Vec3 q;
  for (int a = 0; a < 3; ++a) {
    const double lo = base_.origin()[a], hi = lo + base_.spacing() * static_cast<double>(base_.cells()[a]);
    q[a] = std::isnan(p[a]) ? lo : std::clamp(p[a], lo, hi);
  }
  return q;
}

double AdaptiveGrid::outside(GridIndex c, const Vec3& p) const {
  // Newton on the trilinear map x(u) = sum N_i(u) x_i, from the centre; positions relative to corner
  // 0 for conditioning.
  std::array<Vec3, 8> x;
  const auto nodes = cell_nodes(c);
  for (int i = 0; i < 8; ++i) x[i] = positions_[nodes[i]] - positions_[nodes[0]];
  const Vec3 target = p - positions_[nodes[0]];
  static constexpr int kRef[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                     {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  Vec3 u = Vec3::Constant(0.5);
  for (int it = 0; it < 40; ++it) {
    Vec3 r = -target;
    Eigen::Matrix3d jac = Eigen::Matrix3d::Zero();
    for (int i = 0; i < 8; ++i) {
      double w[3], dw[3];
      for (int a = 0; a < 3; ++a) {
        w[a] = kRef[i][a] ? u[a] : 1.0 - u[a];
        dw[a] = kRef[i][a] ? 1.0 : -1.0;
      }
      r += w[0] * w[1] * w[2] * x[i];
      jac.col(0) += dw[0] * w[1] * w[2] * x[i];
      jac.col(1) += w[0] * dw[1] * w[2] * x[i];
      jac.col(2) += w[0] * w[1] * dw[2] * x[i];
    }
    const Vec3 step = jac.partialPivLu().solve(r);
    if (!step.allFinite()) break;
    u = (u - step).cwiseMax(-1.0).cwiseMin(2.0);
    if (step.norm() < 1e-12) break;
  }
  double out = 0.0;
  for (int a = 0; a < 3; ++a) out = std::max({out, -u[a], u[a] - 1.0});
  return out;
}

GridIndex AdaptiveGrid::containing_cell(const Vec3& p) const {
  const Vec3 q = clamp_to_domain(p);
  const auto& n = base_.cells();
  Vec3 u;
  Int3 c{};
  for (int a = 0; a < 3; ++a) {
    u[a] = (q[a] - base_.origin()[a]) / base_.spacing();
    c[a] = std::clamp(static_cast<std::int64_t>(std::floor(u[a])), std::int64_t{0}, n[a] - 1);
  }
  std::int32_t t = static_cast<std::int32_t>(base_.cell_id(c));
  double scale = 1.0;
  while (tree_link_[t] >= 0) {
    scale *= 3.0;
    std::int32_t child = 0, stride = 1;
    for (int a = 0; a < 3; ++a) {
      const double s = u[a] * scale - 3.0 * static_cast<double>(c[a]);
      const auto d = std::clamp(static_cast<std::int64_t>(std::floor(s)), std::int64_t{0}, std::int64_t{2});
      c[a] = 3 * c[a] + d;
      child += static_cast<std::int32_t>(d) * stride;
      stride *= 3;
    }
    t = tree_link_[t] + child;
  }
  const std::int32_t leaf = -tree_link_[t] - 1;
  const std::int32_t first = leaf_first_hex_[leaf], end = leaf_first_hex_[leaf + 1];
  GridIndex best = first;
  double best_out = std::numeric_limits<double>::infinity();
  for (std::int32_t h = first; h < end && end - first > 1; ++h) {
    const double o = outside(h, q);
    if (o < best_out) {
      best_out = o;
      best = h;
    }
  }
  return best;
}

GridIndex AdaptiveGrid::nearest_node(const Vec3& p) const {
  const Vec3 q = clamp_to_domain(p);
  GridIndex best = kNoGrid;
  double best_d2 = std::numeric_limits<double>::infinity();
  const auto consider = [&](GridIndex node) {
    const double d2 = (positions_[node] - q).squaredNorm();
    if (d2 < best_d2 || (d2 == best_d2 && node < best)) {
      best_d2 = d2;
      best = node;
    }
  };
  for (GridIndex node : cell_nodes(containing_cell(q))) consider(node);
  // Every node within that distance is a corner of a hex of a leaf whose box meets the ball.
  const double r = std::sqrt(best_d2) / base_.spacing();
  Vec3 lo, hi;
  Int3 r0{}, r1{};
  for (int a = 0; a < 3; ++a) {
    const double u = (q[a] - base_.origin()[a]) / base_.spacing();
    lo[a] = u - r;
    hi[a] = u + r;
    r0[a] = std::clamp(static_cast<std::int64_t>(std::ceil(lo[a])) - 1, std::int64_t{0}, base_.cells()[a] - 1);
    r1[a] = std::clamp(static_cast<std::int64_t>(std::floor(hi[a])), std::int64_t{0}, base_.cells()[a] - 1);
  }
  struct Item {
    std::int32_t t;
    int level;
    Int3 c;
  };
  std::vector<Item> stack;
  for (std::int64_t k = r0[2]; k <= r1[2]; ++k)
    for (std::int64_t j = r0[1]; j <= r1[1]; ++j)
      for (std::int64_t i = r0[0]; i <= r1[0]; ++i)
        stack.push_back({static_cast<std::int32_t>(base_.cell_id(i, j, k)), 0, {i, j, k}});
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    const double e = 1.0 / static_cast<double>(RefinementTree::pow3(it.level));
    bool meets = true;
    for (int a = 0; a < 3; ++a)
      if (static_cast<double>(it.c[a]) * e > hi[a] || static_cast<double>(it.c[a] + 1) * e < lo[a]) meets = false;
    if (!meets) continue;
    if (tree_link_[it.t] < 0) {
      const std::int32_t leaf = -tree_link_[it.t] - 1;
      for (std::int32_t h = leaf_first_hex_[leaf]; h < leaf_first_hex_[leaf + 1]; ++h)
        for (int i = 0; i < 8; ++i) consider(cell_nodes_[8 * static_cast<std::size_t>(h) + i]);
      continue;
    }
    for (int k = 0; k < 27; ++k)
      stack.push_back(
          {tree_link_[it.t] + k, it.level + 1, {3 * it.c[0] + k % 3, 3 * it.c[1] + (k / 3) % 3, 3 * it.c[2] + k / 9}});
  }
  return best;
}

std::uint64_t AdaptiveGrid::memory_bytes() const {
  std::uint64_t b = positions_.capacity() * sizeof(Vec3) + cell_level_.capacity() + cell_kind_.capacity();
  for (const auto* v : {&cell_nodes_, &cell_faces_, &cell_edges_, &edge_nodes_, &face_nodes_, &face_cells_,
                        &face_edges_, &node_edge_off_, &node_edges_, &node_face_off_, &node_faces_, &node_cell_off_,
                        &node_cells_, &edge_ring_off_, &edge_faces_, &edge_cells_, &tree_link_, &leaf_first_hex_})
    b += v->capacity() * sizeof(std::int32_t);
  return b;
}

std::int64_t count_adaptive_cells(const Grid& base, std::span<const RefineRequest> requests,
                                  const AdaptiveGridOptions& options) {
  return RefinementTree::build(base, requests, options).num_hexes();
}

std::uint64_t estimate_adaptive_grid_bytes(std::int64_t cells) {
  // About 500 bytes per hex in the complex (measured by bench_adaptive_grid) plus the build's
  // scratch (the tree, the lattice keys, the collected faces).
  return static_cast<std::uint64_t>(std::max<std::int64_t>(cells, 0)) * 750ULL;
}

}  // namespace hexembed
