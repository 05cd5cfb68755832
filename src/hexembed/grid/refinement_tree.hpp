#pragma once
/// @file refinement_tree.hpp
/// The 27-tree of the adaptive base grid (docs/enrichment.md, "The tree"): every cell of a uniform
/// `Grid` is a root (level 0, edge h0); a refined cell of level L has 27 children of level L+1 (edge
/// h0 / 3^(L+1)). `RefinementTree::build` refines where the requests ask, then makes the tree
///   - strongly balanced: leaves that share at least a node differ by at most one level, and
///   - valid: every leaf's corner marks form one of the patterns of refinement_templates.hpp
///     (convexification refines the others: leaves with all eight corners marked),
/// alternating the two to a fixed point. The adaptive grid (adaptive_grid.hpp) replaces each leaf by
/// its template. This part is not yet the embedding of paper section 4: it only builds the cells on
/// which it runs.
///
/// Tree cells have dense int32 ids: the roots first (id = the base cell id), then groups of 27
/// siblings, child (dx, dy, dz) at first_child + dx + 3 dy + 9 dz. A cell of level L has lattice
/// coordinates c at that level: it spans [c h0/3^L, (c+1) h0/3^L] from the base grid's origin.

#include "hexembed/core/progress.hpp"
#include "hexembed/core/types.hpp"
#include "hexembed/grid/grid.hpp"
#include "hexembed/grid/refinement_templates.hpp"

#include <cstdint>
#include <span>
#include <vector>

namespace hexembed {

/// One request for local refinement: the cells that meet the closed box [lo, hi] (grid space, model
/// units) get an edge of at most `size`, down to the deepest level allowed.
struct RefineRequest {
  Vec3 lo = Vec3::Zero();
  Vec3 hi = Vec3::Zero();
  double size = 0.0;
};

/// Options of the adaptive base grid (shared by the tree, `AdaptiveGrid::build` and
/// `count_adaptive_cells`).
struct AdaptiveGridOptions {
  /// Deepest level: cells are never smaller than h0 / 3^max_level. In [0, kMaxRefinementLevel].
  int max_level = 6;
  /// A leaf of edge e is refined when it meets a request's box dilated by grading_cells * e (its
  /// own edge): about that many cells of each size lie between the box and the next coarser size.
  /// Finite, >= 0.
  double grading_cells = 2.0;
  /// Upper limit on the hexes (ResourceError beyond it, checked before anything large is
  /// allocated); the tree itself stops at that many leaves. In [1, kMaxAdaptiveCells].
  std::int64_t max_cells = 50'000'000;
  /// Valence enrichment (docs/enrichment.md, "Valence enrichment"): points (grid space, model units)
  /// whose nearest node needs more edges than a grid node has. The leaves around the leaf corner
  /// nearest each point, on the level of the leaf containing it, take the PILLOW template where
  /// they have no split edge (refinement_templates.hpp); each adds one edge at that node. Points
  /// outside the domain are ignored. Finite coordinates.
  std::vector<Vec3> pillow_points;
  ProgressFn progress;
};

/// Deepest level an adaptive grid may have (3^12 = 531441 cells per base cell edge).
inline constexpr int kMaxRefinementLevel = 12;
/// Most hexes an adaptive grid may have: its ids and adjacency offsets are int32, and the longest
/// list, 4 entries per face (face corners, edge rings, node faces) at about 3 faces per hex, must stay
/// below 2^31 (the build checks each count as well and throws ResourceError past it).
inline constexpr std::int64_t kMaxAdaptiveCells = 150'000'000;

/// The refined, balanced and valid 27-tree over a base grid.
class RefinementTree {
 public:
  /// Builds the tree for `requests` (grid space). Throws InvalidInput for options out of range or a
  /// request with a non-finite coordinate, hi < lo on some axis or size <= 0 (naming the request);
  /// ResourceError when the base grid alone, or the tree's leaves, exceed options.max_cells;
  /// Cancelled when the progress hook says so. Deterministic, whatever the thread count.
  static RefinementTree build(const Grid& base, std::span<const RefineRequest> requests,
                              const AdaptiveGridOptions& options);

  [[nodiscard]] const Grid& base() const { return base_; }
  [[nodiscard]] std::int32_t num_tree_cells() const { return static_cast<std::int32_t>(child_.size()); }
  [[nodiscard]] std::int64_t num_leaves() const { return num_leaves_; }
  /// Hexes of the leaves' templates (1 to 67 per leaf).
  [[nodiscard]] std::int64_t num_hexes() const { return num_hexes_; }
  /// The deepest level of any leaf (0 without refinement).
  [[nodiscard]] int deepest_level() const { return deepest_; }
  /// The shallowest level of any leaf.
  [[nodiscard]] int shallowest_level() const { return shallowest_; }

  [[nodiscard]] int level(std::int32_t t) const { return level_[t]; }
  [[nodiscard]] const Int3& coord(std::int32_t t) const { return coord_[t]; }
  [[nodiscard]] bool is_leaf(std::int32_t t) const { return child_[t] < 0; }
  /// The first of the 27 children of t, or -1 for a leaf.
  [[nodiscard]] std::int32_t first_child(std::int32_t t) const { return child_[t]; }
  /// A leaf's corner marks (bit b = local corner b is a corner of a refined cell of its level).
  [[nodiscard]] std::uint8_t marks(std::int32_t t) const { return marks_[t]; }
  /// A leaf's template (valid for every leaf of a built tree): from its marks, or Pillow.
  [[nodiscard]] LeafPattern pattern(std::int32_t t) const;
  /// The leaves that take the PILLOW template (AdaptiveGridOptions::pillow_points), sorted.
  [[nodiscard]] const std::vector<std::int32_t>& pillowed() const { return pillowed_; }

  /// The deepest tree cell of level <= `level` that contains the level-`level` cell `c` (which must
  /// lie in the domain: 0 <= c[a] < cells[a] * 3^level).
  [[nodiscard]] std::int32_t find(int level, const Int3& c) const;
  /// The leaves in tree order: roots by base cell id, each followed depth-first by its children in
  /// child order (the order of the adaptive grid's cells).
  [[nodiscard]] std::vector<std::int32_t> leaves_in_order() const;
  /// Edge of a cell of `level`, h0 / 3^level.
  [[nodiscard]] double edge(int level) const;
  /// Cells of `level` along axis a: cells[a] * 3^level.
  [[nodiscard]] std::int64_t extent(int level, int axis) const { return base_.cells()[axis] * pow3(level); }

  [[nodiscard]] static std::int64_t pow3(int n) {
    std::int64_t p = 1;
    for (int i = 0; i < n; ++i) p *= 3;
    return p;
  }

 private:
  friend class RefinementTreeBuilder;

  Grid base_;
  std::vector<std::int32_t> child_;
  std::vector<std::uint8_t> level_;
  std::vector<Int3> coord_;
  std::vector<std::uint8_t> marks_;
  std::vector<std::int32_t> pillowed_;
  std::int64_t num_leaves_ = 0;
  std::int64_t num_hexes_ = 0;
  int deepest_ = 0;
  int shallowest_ = 0;
};

}  // namespace hexembed
