#include "hexembed/grid/refinement_tree.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>

#include <tbb/blocked_range.h>
#include <tbb/combinable.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <utility>

namespace hexembed {

namespace {

constexpr const char* kStage = "adaptive grid";
/// A leaf is refined for a request when its edge exceeds the request's size by more than this
/// fraction (so that a size computed as h0/9 in another way still means level 2, not 3).
constexpr double kSizeTolerance = 1e-9;
/// Roots handled by one task of the request refinement (fixed, so that the tree is the same for any
/// thread count).
constexpr std::int64_t kRootChunk = 4096;

/// A request in base-cell units: t = (x - origin) / h0.
struct UnitRequest {
  Vec3 lo, hi;
  double size;
};

void validate(std::span<const RefineRequest> requests, const AdaptiveGridOptions& o) {
  if (o.max_level < 0 || o.max_level > kMaxRefinementLevel)
    throw InvalidInput(fmt::format("adaptive grid: max_level {} is outside [0, {}]", o.max_level, kMaxRefinementLevel));
  if (!std::isfinite(o.grading_cells) || o.grading_cells < 0.0)
    throw InvalidInput(fmt::format("adaptive grid: grading_cells {} is not a finite number >= 0", o.grading_cells));
  if (o.max_cells < 1 || o.max_cells > kMaxAdaptiveCells)
    throw InvalidInput(fmt::format("adaptive grid: max_cells {} is outside [1, {}]", o.max_cells, kMaxAdaptiveCells));
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const RefineRequest& r = requests[i];
    if (!r.lo.allFinite() || !r.hi.allFinite() || !std::isfinite(r.size))
      throw InvalidInput(fmt::format("adaptive grid: refinement request {} has a non-finite coordinate or size", i));
    if ((r.hi - r.lo).minCoeff() < 0.0)
      throw InvalidInput(fmt::format("adaptive grid: refinement request {} has hi < lo", i));
    if (!(r.size > 0.0))
      throw InvalidInput(fmt::format("adaptive grid: refinement request {} has size {} (must be positive)", i, r.size));
  }
  for (std::size_t i = 0; i < o.pillow_points.size(); ++i)
    if (!o.pillow_points[i].allFinite())
      throw InvalidInput(fmt::format("adaptive grid: pillow point {} has a non-finite coordinate", i));
}

/// The 26 neighbour offsets of a cell, and for each the corners of the neighbour it shares with the
/// cell (bit b = local corner b of the neighbour).
struct Offsets {
  std::array<std::array<int, 3>, 26> d{};
  std::array<std::uint8_t, 26> shared{};
};

const Offsets& offsets() {
  static const Offsets table = [] {
    Offsets x;
    int k = 0;
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          x.d[k] = {dx, dy, dz};
          std::uint8_t bits = 0;
          for (int b = 0; b < 8; ++b) {
            const int c[3] = {b & 1, (b >> 1) & 1, (b >> 2) & 1};
            bool ok = true;
            for (int a = 0; a < 3; ++a) {
              const int o = x.d[k][a];
              if ((o == 1 && c[a] != 0) || (o == -1 && c[a] != 1)) ok = false;
            }
            if (ok) bits = static_cast<std::uint8_t>(bits | (1u << b));
          }
          x.shared[k] = bits;
          ++k;
        }
    return x;
  }();
  return table;
}

}  // namespace

/// Builds a RefinementTree in three steps: refinement by the requests (per root, in parallel over
/// fixed chunks of roots), then strong balance and convexification alternated to a fixed point.
class RefinementTreeBuilder {
 public:
  RefinementTreeBuilder(RefinementTree& tree, const AdaptiveGridOptions& options) : t_(tree), o_(options) {}

  void run(std::span<const RefineRequest> requests);

 private:
  // --- request refinement ----------------------------------------------------------------------
  struct LocalCell {
    std::int32_t child = -1;
    std::uint8_t level = 0;
    Int3 coord{};
  };
  struct Chunk {
    std::vector<LocalCell> cells;
    std::vector<std::pair<std::int32_t, std::int32_t>> root_children;  ///< (root id, local first child)
  };

  [[nodiscard]] bool wants(const UnitRequest& r, int level, const Int3& c) const;
  void grow(Chunk& chunk, std::int32_t local, int level, const Int3& c, std::span<const std::int32_t> candidates,
            std::vector<std::vector<std::int32_t>>& scratch, std::atomic<std::int64_t>& refined,
            std::atomic<bool>& overflow) const;
  void refine_requests(std::span<const RefineRequest> requests);

  // --- balance and convexification ---------------------------------------------------------------
  void refine(std::int32_t cell);
  struct Violations {
    std::vector<std::int32_t> coarse;  ///< leaves to refine
    std::vector<std::int32_t> fine;    ///< the refined cells that found them (checked again after)
  };
  [[nodiscard]] Violations coarse_neighbours(std::span<const std::int32_t> refined) const;
  void compute_marks();
  void settle();
  /// Valence enrichment: the regular leaves around each pillow point's node take the PILLOW template.
  void pillow();
  void finish();
  [[noreturn]] void too_many() const;
  [[nodiscard]] bool in_domain(int level, const Int3& c) const {
    for (int a = 0; a < 3; ++a)
      if (c[a] < 0 || c[a] >= t_.extent(level, a)) return false;
    return true;
  }

  RefinementTree& t_;
  const AdaptiveGridOptions& o_;
  std::vector<UnitRequest> requests_;
  std::int64_t refined_ = 0;  ///< refined cells so far (leaves = roots + 26 refined)
};

bool RefinementTreeBuilder::wants(const UnitRequest& r, int level, const Int3& c) const {
  const double scale = static_cast<double>(RefinementTree::pow3(level));  // cells of this level per h0
  if (!(1.0 > r.size * scale * (1.0 + kSizeTolerance))) return false;     // edge 1/scale <= size
  const double g = o_.grading_cells;
  for (int a = 0; a < 3; ++a) {
    const auto ca = static_cast<double>(c[a]);
    if (ca > r.hi[a] * scale + g || ca + 1.0 < r.lo[a] * scale - g) return false;
  }
  return true;
}

void RefinementTreeBuilder::grow(Chunk& chunk, std::int32_t local, int level, const Int3& c,
                                 std::span<const std::int32_t> candidates,
                                 std::vector<std::vector<std::int32_t>>& scratch, std::atomic<std::int64_t>& refined,
                                 std::atomic<bool>& overflow) const {
  if (level >= o_.max_level || overflow.load(std::memory_order_relaxed)) return;
  // The requests this cell answers; only those asking for less than the children's edge go down.
  std::vector<std::int32_t>& keep = scratch[level];
  keep.clear();
  bool refine = false;
  const double child_edge = 1.0 / static_cast<double>(RefinementTree::pow3(level + 1));
  for (std::int32_t r : candidates)
    if (wants(requests_[r], level, c)) {
      refine = true;
      if (child_edge > requests_[r].size * (1.0 + kSizeTolerance)) keep.push_back(r);
    }
  if (!refine) return;
  const std::int64_t roots = t_.base_.num_cells();
  if (roots + 26 * (refined.fetch_add(1, std::memory_order_relaxed) + 1) > o_.max_cells) {
    overflow.store(true, std::memory_order_relaxed);
    return;
  }
  const auto first = static_cast<std::int32_t>(chunk.cells.size());
  if (local < 0)
    chunk.root_children.back().second = first;
  else
    chunk.cells[local].child = first;
  for (int k = 0; k < 27; ++k)
    chunk.cells.push_back(
        {-1, static_cast<std::uint8_t>(level + 1), Int3{3 * c[0] + k % 3, 3 * c[1] + (k / 3) % 3, 3 * c[2] + k / 9}});
  for (int k = 0; k < 27; ++k) {
    const Int3 cc = chunk.cells[first + k].coord;
    grow(chunk, first + k, level + 1, cc, scratch[level], scratch, refined, overflow);
  }
}

void RefinementTreeBuilder::refine_requests(std::span<const RefineRequest> requests) {
  const Grid& g = t_.base_;
  const auto& n = g.cells();
  const std::int64_t roots = g.num_cells();
  // Requests in base-cell units, binned to the roots their level-0 influence box meets.
  std::vector<std::int64_t> bin_count(static_cast<std::size_t>(roots) + 1, 0);
  std::vector<std::array<std::array<std::int64_t, 2>, 3>> ranges;
  for (const RefineRequest& r : requests) {
    UnitRequest u{(r.lo - g.origin()) / g.spacing(), (r.hi - g.origin()) / g.spacing(), r.size / g.spacing()};
    requests_.push_back(u);
    // Per axis, the first and last root whose closed box meets the box dilated by grading * h0.
    std::array<std::array<std::int64_t, 2>, 3> range{{{0, -1}, {0, -1}, {0, -1}}};
    if (o_.max_level > 0 && 1.0 > u.size * (1.0 + kSizeTolerance)) {
      for (int a = 0; a < 3; ++a) {
        const double lo = std::ceil(u.lo[a] - o_.grading_cells) - 1.0, hi = std::floor(u.hi[a] + o_.grading_cells);
        range[a][0] = static_cast<std::int64_t>(std::clamp(lo, 0.0, static_cast<double>(n[a])));
        range[a][1] = static_cast<std::int64_t>(std::clamp(hi, -1.0, static_cast<double>(n[a] - 1)));
      }
    }
    ranges.push_back(range);
  }
  for (const auto& rg : ranges)
    for (std::int64_t k = rg[2][0]; k <= rg[2][1]; ++k)
      for (std::int64_t j = rg[1][0]; j <= rg[1][1]; ++j)
        for (std::int64_t i = rg[0][0]; i <= rg[0][1]; ++i) ++bin_count[g.cell_id(i, j, k) + 1];
  for (std::int64_t r = 0; r < roots; ++r) bin_count[r + 1] += bin_count[r];
  std::vector<std::int32_t> bins(static_cast<std::size_t>(bin_count[roots]));
  {
    std::vector<std::int64_t> fill(bin_count.begin(), bin_count.end() - 1);
    for (std::size_t q = 0; q < ranges.size(); ++q) {
      const auto& rg = ranges[q];
      for (std::int64_t k = rg[2][0]; k <= rg[2][1]; ++k)
        for (std::int64_t j = rg[1][0]; j <= rg[1][1]; ++j)
          for (std::int64_t i = rg[0][0]; i <= rg[0][1]; ++i)
            bins[fill[g.cell_id(i, j, k)]++] = static_cast<std::int32_t>(q);
    }
  }

  // Each chunk of roots grows its subtrees into a buffer of its own.
  const std::int64_t num_chunks = (roots + kRootChunk - 1) / kRootChunk;
  std::vector<Chunk> chunks(static_cast<std::size_t>(num_chunks));
  std::atomic<std::int64_t> refined{0};
  std::atomic<bool> overflow{false};
  tbb::parallel_for(std::int64_t{0}, num_chunks, [&](std::int64_t ci) {
    Chunk& chunk = chunks[ci];
    std::vector<std::vector<std::int32_t>> scratch(static_cast<std::size_t>(o_.max_level) + 1);
    const std::int64_t end = std::min(roots, (ci + 1) * kRootChunk);
    for (std::int64_t r = ci * kRootChunk; r < end; ++r) {
      const std::span<const std::int32_t> cand(bins.data() + bin_count[r], bins.data() + bin_count[r + 1]);
      if (cand.empty()) continue;
      chunk.root_children.emplace_back(static_cast<std::int32_t>(r), -1);
      grow(chunk, -1, 0, g.cell_coord(r), cand, scratch, refined, overflow);
      if (chunk.root_children.back().second < 0) chunk.root_children.pop_back();
    }
  });
  if (overflow.load()) too_many();

  // Concatenate the chunks in root order.
  std::size_t total = t_.child_.size();
  for (const Chunk& chunk : chunks) total += chunk.cells.size();
  t_.child_.reserve(total);
  t_.level_.reserve(total);
  t_.coord_.reserve(total);
  for (const Chunk& chunk : chunks) {
    const auto offset = static_cast<std::int32_t>(t_.child_.size());
    for (const auto& [root, first] : chunk.root_children) t_.child_[root] = offset + first;
    for (const LocalCell& c : chunk.cells) {
      t_.child_.push_back(c.child < 0 ? -1 : offset + c.child);
      t_.level_.push_back(c.level);
      t_.coord_.push_back(c.coord);
    }
  }
  refined_ = refined.load();
}

void RefinementTreeBuilder::too_many() const {
  throw ResourceError(
      fmt::format("adaptive grid: the refinement needs more than max_cells = {} cells; ask for larger sizes, a "
                  "lower max_level or a larger budget",
                  o_.max_cells));
}

void RefinementTreeBuilder::refine(std::int32_t cell) {
  if (t_.base_.num_cells() + 26 * (refined_ + 1) > o_.max_cells) too_many();
  ++refined_;
  const auto first = static_cast<std::int32_t>(t_.child_.size());
  t_.child_[cell] = first;
  const Int3 c = t_.coord_[cell];
  const auto level = static_cast<std::uint8_t>(t_.level_[cell] + 1);
  for (int k = 0; k < 27; ++k) {
    t_.child_.push_back(-1);
    t_.level_.push_back(level);
    t_.coord_.push_back({3 * c[0] + k % 3, 3 * c[1] + (k / 3) % 3, 3 * c[2] + k / 9});
  }
}

RefinementTreeBuilder::Violations RefinementTreeBuilder::coarse_neighbours(
    std::span<const std::int32_t> refined) const {
  // Leaves touching a refined cell P of level L while coarser than L touch P's children (level L+1)
  // across two levels: they must be refined.
  tbb::combinable<Violations> found;
  const Offsets& off = offsets();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, refined.size(), 1024), [&](const auto& range) {
    Violations& out = found.local();
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const std::int32_t p = refined[i];
      const int level = t_.level_[p];
      if (level == 0) continue;
      const Int3& c = t_.coord_[p];
      bool any = false;
      for (const auto& d : off.d) {
        const Int3 nb{c[0] + d[0], c[1] + d[1], c[2] + d[2]};
        if (!in_domain(level, nb)) continue;
        const std::int32_t u = t_.find(level, nb);
        if (t_.level_[u] < level) {
          out.coarse.push_back(u);
          any = true;
        }
      }
      if (any) out.fine.push_back(p);
    }
  });
  Violations all;
  found.combine_each([&](const Violations& v) {
    all.coarse.insert(all.coarse.end(), v.coarse.begin(), v.coarse.end());
    all.fine.insert(all.fine.end(), v.fine.begin(), v.fine.end());
  });
  for (auto* v : {&all.coarse, &all.fine}) {
    std::sort(v->begin(), v->end());
    v->erase(std::unique(v->begin(), v->end()), v->end());
  }
  return all;
}

void RefinementTreeBuilder::compute_marks() {
  // Pushed from every refined cell P to the leaves of P's level around it: the corners they share with
  // P are corners of a refined cell of their level. An atomic OR gives the same bytes in any order.
  t_.marks_.assign(t_.child_.size(), 0);
  std::vector<std::int32_t> refined;
  for (std::int32_t p = 0; p < t_.num_tree_cells(); ++p)
    if (t_.child_[p] >= 0) refined.push_back(p);
  const Offsets& off = offsets();
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, refined.size(), 1024), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const std::int32_t p = refined[i];
      const int level = t_.level_[p];
      const Int3& c = t_.coord_[p];
      for (int k = 0; k < 26; ++k) {
        const Int3 nb{c[0] + off.d[k][0], c[1] + off.d[k][1], c[2] + off.d[k][2]};
        if (!in_domain(level, nb)) continue;
        const std::int32_t u = t_.find(level, nb);
        if (t_.level_[u] == level && t_.child_[u] < 0)
          std::atomic_ref<std::uint8_t>(t_.marks_[u]).fetch_or(off.shared[k], std::memory_order_relaxed);
      }
    }
  });
}

void RefinementTreeBuilder::settle() {
  // Balance to a fixed point from the cells refined since the last check, then mark, then refine the
  // invalid leaves (those with all eight corners marked: every other pattern has a template), all at
  // once so that the result does not depend on an order, and repeat.
  std::vector<std::int32_t> fresh;
  for (std::int32_t p = 0; p < t_.num_tree_cells(); ++p)
    if (t_.child_[p] >= 0) fresh.push_back(p);
  for (int round = 0;; ++round) {
    while (!fresh.empty()) {
      // A refined coarse neighbour may still be two levels coarser than P: P is checked again.
      Violations v = coarse_neighbours(fresh);
      for (std::int32_t u : v.coarse) refine(u);
      fresh = std::move(v.coarse);
      fresh.insert(fresh.end(), v.fine.begin(), v.fine.end());
      std::sort(fresh.begin(), fresh.end());
    }
    compute_marks();
    for (std::int32_t t = 0; t < t_.num_tree_cells(); ++t)
      if (t_.child_[t] < 0 && !classify_marks(t_.marks_[t])) fresh.push_back(t);
    if (fresh.empty()) break;
    for (std::int32_t u : fresh) refine(u);
    report_progress(o_.progress, kStage, std::min(0.3, 0.1 + 0.02 * round));
  }
}

void RefinementTreeBuilder::finish() {
  t_.num_leaves_ = 0;
  t_.num_hexes_ = 0;
  t_.deepest_ = 0;
  t_.shallowest_ = kMaxRefinementLevel;
  for (std::int32_t t = 0; t < t_.num_tree_cells(); ++t) {
    if (t_.child_[t] >= 0) continue;
    ++t_.num_leaves_;
    t_.num_hexes_ += template_hex_count(t_.pattern(t));
    t_.deepest_ = std::max<int>(t_.deepest_, t_.level_[t]);
    t_.shallowest_ = std::min<int>(t_.shallowest_, t_.level_[t]);
  }
}

void RefinementTreeBuilder::run(std::span<const RefineRequest> requests) {
  const Grid& g = t_.base_;
  const std::int64_t roots = g.num_cells();
  if (roots > o_.max_cells)
    throw ResourceError(
        fmt::format("adaptive grid: the base grid alone has {} cells, more than max_cells = {}", roots, o_.max_cells));
  t_.child_.assign(static_cast<std::size_t>(roots), -1);
  t_.level_.assign(static_cast<std::size_t>(roots), 0);
  t_.coord_.resize(static_cast<std::size_t>(roots));
  for (std::int64_t r = 0; r < roots; ++r) t_.coord_[r] = g.cell_coord(r);
  report_progress(o_.progress, kStage, 0.0);
  refine_requests(requests);
  report_progress(o_.progress, kStage, 0.1);
  settle();
  pillow();
  finish();
}

void RefinementTreeBuilder::pillow() {
  const Grid& g = t_.base_;
  for (const Vec3& p : o_.pillow_points) {
    // The leaf containing p, on the deepest level: its level is where the node is.
    const Vec3 u = (p - g.origin()) / g.spacing();
    bool outside = false;
    for (int a = 0; a < 3; ++a) outside = outside || !(u[a] >= 0.0 && u[a] <= static_cast<double>(g.cells()[a]));
    if (outside) continue;
    const double deep = static_cast<double>(RefinementTree::pow3(kMaxRefinementLevel));
    Int3 c;
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor(u[a] * deep)), 0,
                                      t_.extent(kMaxRefinementLevel, a) - 1);
    const int level = t_.level(t_.find(kMaxRefinementLevel, c));
    // The leaf corner nearest p on that level, and the leaves of that level around it.
    const double scale = static_cast<double>(RefinementTree::pow3(level));
    Int3 k;
    for (int a = 0; a < 3; ++a) k[a] = static_cast<std::int64_t>(std::llround(u[a] * scale));
    for (int d = 0; d < 8; ++d) {
      Int3 q;
      bool inside = true;
      for (int a = 0; a < 3; ++a) {
        q[a] = k[a] - ((d >> a) & 1);
        inside = inside && q[a] >= 0 && q[a] < t_.extent(level, a);
      }
      if (!inside) continue;
      const std::int32_t t = t_.find(level, q);
      if (t_.child_[t] >= 0 || t_.level_[t] != level) continue;
      const auto p = classify_marks(t_.marks_[t]);  // its template from the marks: pillowed_ is not sorted yet
      if (p && p->kind == TemplateKind::Regular) t_.pillowed_.push_back(t);
    }
  }
  std::sort(t_.pillowed_.begin(), t_.pillowed_.end());
  t_.pillowed_.erase(std::unique(t_.pillowed_.begin(), t_.pillowed_.end()), t_.pillowed_.end());
}

RefinementTree RefinementTree::build(const Grid& base, std::span<const RefineRequest> requests,
                                     const AdaptiveGridOptions& options) {
  validate(requests, options);
  RefinementTree tree;
  tree.base_ = base;
  RefinementTreeBuilder(tree, options).run(requests);
  return tree;
}

LeafPattern RefinementTree::pattern(std::int32_t t) const {
  if (!pillowed_.empty() && std::binary_search(pillowed_.begin(), pillowed_.end(), t))
    return {TemplateKind::Pillow, -1};
  const auto p = classify_marks(marks_[t]);
  return p ? *p : LeafPattern{};
}

std::int32_t RefinementTree::find(int level, const Int3& c) const {
  // Base-3 digits of c below the root, least significant (deepest level) first.
  std::array<std::array<std::int64_t, 3>, kMaxRefinementLevel> digit;
  Int3 q = c;
  for (int l = level; l >= 1; --l)
    for (int a = 0; a < 3; ++a) {
      digit[l - 1][a] = q[a] % 3;
      q[a] /= 3;
    }
  auto t = static_cast<std::int32_t>(base_.cell_id(q));
  for (int l = 1; l <= level; ++l) {
    const std::int32_t first = child_[t];
    if (first < 0) break;
    t = first + static_cast<std::int32_t>(digit[l - 1][0] + 3 * digit[l - 1][1] + 9 * digit[l - 1][2]);
  }
  return t;
}

std::vector<std::int32_t> RefinementTree::leaves_in_order() const {
  std::vector<std::int32_t> out;
  out.reserve(static_cast<std::size_t>(num_leaves_));
  std::vector<std::int32_t> stack;
  for (std::int32_t r = 0; r < static_cast<std::int32_t>(base_.num_cells()); ++r) {
    stack.push_back(r);
    while (!stack.empty()) {
      const std::int32_t t = stack.back();
      stack.pop_back();
      if (child_[t] < 0) {
        out.push_back(t);
        continue;
      }
      for (int k = 26; k >= 0; --k) stack.push_back(child_[t] + k);
    }
  }
  return out;
}

double RefinementTree::edge(int level) const { return base_.spacing() / static_cast<double>(pow3(level)); }

}  // namespace hexembed
