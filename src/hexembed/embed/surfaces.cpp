#include "hexembed/embed/surfaces.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <bit>
#include <deque>
#include <map>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace hexembed {

namespace {

/// Components of the cells of `set` linked by `adjacency` (bit j of adjacency[i]: cells i and j
/// share a face at the block's node): their number.
int block_components(StarMask set, std::span<const StarMask> adjacency) {
  int count = 0;
  StarMask seen = 0;
  for (std::size_t s = 0; s < adjacency.size(); ++s) {
    const StarMask bs = StarMask{1} << s;
    if (!(set & bs) || (seen & bs)) continue;
    ++count;
    StarMask frontier = bs;
    seen |= bs;
    while (frontier) {
      const int o = std::countr_zero(frontier);
      frontier &= frontier - 1;
      const StarMask next = adjacency[static_cast<std::size_t>(o)] & set & ~seen;
      seen |= next;
      frontier |= next;
    }
  }
  return count;
}

/// The labels of the grid cells during this stage: a volume id, or negative for outside.
class Labels {
 public:
  explicit Labels(Embedding& e) : emb_(e) {}
  VolumeId at(GridIndex c) const { return c == kNoGrid ? kExcluded : emb_.cell_owner(c); }
  void set(GridIndex c, VolumeId v) { emb_.set_cell_owner(c, v); }
  /// The cells of `block` that belong to v.
  StarMask mask(const CellBlock& block, VolumeId v) const {
    StarMask m = 0;
    for (std::size_t o = 0; o < block.cells.size(); ++o)
      if (at(block.cells[o]) == v) m |= StarMask{1} << o;
    return m;
  }

 private:
  Embedding& emb_;
};

}  // namespace

CellBlock cell_block(const BaseGrid& grid, GridIndex node) {
  CellBlock b;
  b.cells = grid.node_cells(node);
  if (!grid.adaptive()) {
    // The uniform grid: the octants of the 2x2x2 block, face neighbours differing in one sign bit.
    for (std::size_t o = 0; o < b.cells.size(); ++o)
      b.adjacency.push_back(StarMask{(1u << (o ^ 1)) | (1u << (o ^ 2)) | (1u << (o ^ 4))});
    return b;
  }
  // Any grid: cells sharing a face that holds the node; a node on the domain's boundary gets one
  // more entry (kNoGrid) for everything off the domain, adjacent to the cells with a boundary face
  // there.
  const std::size_t n = b.cells.size();
  for (std::size_t i = 0; i < n; ++i) b.adjacency.push_back(0);
  for (std::size_t i = 0; i < n; ++i) {
    for (GridIndex f : grid.cell_faces(b.cells[i])) {
      const auto fn = grid.face_nodes(f);
      if (std::find(fn.begin(), fn.end(), node) == fn.end()) continue;
      const auto fc = grid.face_cells(f);
      const GridIndex other = fc[0] == b.cells[i] ? fc[1] : fc[0];
      if (other == kNoGrid && b.cells.size() == n) {
        b.cells.push_back(kNoGrid);
        b.adjacency.push_back(0);
      }
      std::size_t j = 0;
      while (j < b.cells.size() && b.cells[j] != other) ++j;
      if (j == b.cells.size() || j == i) continue;
      b.adjacency[i] |= StarMask{1} << j;
      b.adjacency[j] |= StarMask{1} << i;
    }
  }
  return b;
}

bool manifold_block(const CellBlock& block, StarMask set) {
  const std::size_t n = block.cells.size();
  const StarMask all = n == 64 ? ~StarMask{0} : (StarMask{1} << n) - 1;
  set &= all;
  if (set == 0 || set == all) return true;
  const std::span<const StarMask> adj(block.adjacency.begin(), block.adjacency.size());
  return block_components(set, adj) == 1 && block_components(all & ~set, adj) == 1;
}

GridIndex front_step(const Embedding& embedding, GridIndex e, GridIndex f, VolumeId v, FrontMove* move) {
  const BaseGrid& grid = embedding.grid();
  if (move) *move = FrontMove::None;
  const EdgeRing cells = grid.edge_cells(e);
  const EdgeRing faces = grid.edge_faces(e);
  const int n = static_cast<int>(cells.size());
  int k = -1;
  for (int i = 0; i < n && k < 0; ++i)
    if (faces[static_cast<std::size_t>(i)] == f) k = i;
  if (k < 0) return kNoGrid;
  auto wrap = [n](int q) { return static_cast<std::size_t>(((q % n) + n) % n); };
  auto in = [&](int q) {
    const GridIndex c = cells[wrap(q)];
    return c != kNoGrid && embedding.cell_owner(c) == v;
  };
  // Face k lies between cells k-1 and k; exactly one of them is v's for a boundary face.
  if (in(k) == in(k - 1)) return kNoGrid;
  const int dirn = in(k) ? +1 : -1;  // M0 = cell k (walk counter-clockwise) or k-1 (clockwise)
  const int m0 = dirn > 0 ? k : k - 1;
  for (int step = 1; step < n; ++step) {
    const int mi = m0 + dirn * step;  // M1, M2, ...
    if (!in(mi)) {
      // On a Cartesian edge (4 cells) the moves of Fig. 11: down, forward, up.
      if (move) *move = step == 1 ? FrontMove::Down : step == 2 ? FrontMove::Forward : FrontMove::Up;
      return dirn > 0 ? faces[wrap(mi)] : faces[wrap(mi + 1)];
    }
  }
  return kNoGrid;
}

bool boundary_run(const Embedding& embedding, GridIndex edge, VolumeId v, int* first, int* count) {
  const EdgeRing cells = embedding.grid().edge_cells(edge);
  const std::size_t k = cells.size();
  int n = 0, start = -1, starts = 0;
  for (std::size_t q = 0; q < k; ++q) {
    const GridIndex c = cells[q];
    const GridIndex p = cells[(q + k - 1) % k];
    const bool in = c != kNoGrid && embedding.cell_owner(c) == v;
    const bool prev_in = p != kNoGrid && embedding.cell_owner(p) == v;
    n += in;
    if (in && !prev_in) start = static_cast<int>(q), ++starts;
  }
  if (n == 0 || n == static_cast<int>(k) || starts != 1) {
    *count = 0;
    return false;
  }
  *first = start;
  *count = n;
  return true;
}

EmbedReport label_cells(const BRepQuery& query, const std::vector<VolumeId>& classification, Embedding& embedding,
                        const SurfaceOptions& options) {
  const BRep& brep = query.brep();
  const BaseGrid& grid = embedding.grid();
  const GridTransform& tf = grid.transform();
  const GridIndex ncell = grid.num_cells();
  EmbedReport report;
  Labels labels(embedding);

  // Step 1: the decided cells stay; every other cell takes the side its centre lies on.
  std::vector<std::uint8_t> forced(static_cast<std::size_t>(ncell), 0);
  for (GridIndex c = 0; c < ncell; ++c) {
    if (embedding.cell_owner(c) != kNone) {
      forced[static_cast<std::size_t>(c)] = 1;
    } else {
      const VolumeId v = classification[static_cast<std::size_t>(c)];
      labels.set(c, v >= 0 ? v : kExcluded);
    }
  }
  report_progress(options.progress, "cells", 0.1);

  // Step 2: manifold repair over the nodes of boundary cells (a worklist; a flipped cell re-queues
  // the blocks of its 8 corners). The flip chosen is the undecided cell nearest to the surface whose
  // flip makes the block manifold (the most ambiguous cell, whose faces have the best mu).
  std::unordered_map<GridIndex, double> cell_distance;
  auto distance_of = [&](GridIndex c) {
    auto it = cell_distance.find(c);
    if (it != cell_distance.end()) return it->second;
    const double d = query.closest_on_any_surface(tf.to_model(grid.cell_center(c))).distance;
    cell_distance.emplace(c, d);
    return d;
  };
  std::set<GridIndex> work;  // ordered: deterministic
  for (GridIndex c = 0; c < ncell; ++c) {
    const VolumeId v = labels.at(c);
    if (v < 0) continue;
    bool boundary = false;
    for (GridIndex f : grid.cell_faces(c)) {
      for (GridIndex other : grid.face_cells(f)) boundary |= (other != c && labels.at(other) != v);
    }
    if (!boundary) continue;
    for (GridIndex n : grid.cell_nodes(c)) work.insert(n);
  }
  std::unordered_map<GridIndex, int> flips;
  int rounds = 0;
  std::vector<GridIndex> unresolved;
  while (!work.empty() && rounds < options.max_repair_rounds) {
    ++rounds;
    std::set<GridIndex> next;
    for (GridIndex n : work) {
      const CellBlock block = cell_block(grid, n);
      // Volumes present in this block.
      std::set<VolumeId> vols;
      for (GridIndex c : block.cells) {
        const VolumeId v = labels.at(c);
        if (v >= 0) vols.insert(v);
      }
      for (VolumeId v : vols) {
        const StarMask m = labels.mask(block, v);
        if (manifold_block(block, m)) continue;
        // Candidate flips: undecided cells of the block, toggled in or out of v.
        GridIndex best = kNoGrid;
        bool best_fixes = false;
        double best_d = 0;
        for (std::size_t o = 0; o < block.cells.size(); ++o) {
          const GridIndex c = block.cells[o];
          if (c == kNoGrid || forced[static_cast<std::size_t>(c)] || flips[c] >= 2) continue;
          const bool fixes = manifold_block(block, m ^ (StarMask{1} << o));
          const double d = distance_of(c);
          if (best == kNoGrid || (fixes && !best_fixes) || (fixes == best_fixes && d < best_d)) {
            best = c, best_fixes = fixes, best_d = d;
          }
        }
        if (best == kNoGrid) {
          unresolved.push_back(n);
          continue;
        }
        ++flips[best];
        if (labels.at(best) == v) {
          // Leaving v: take the label most of its face neighbours have (outside for one volume).
          std::map<VolumeId, int> votes;
          for (GridIndex f : grid.cell_faces(best))
            for (GridIndex other : grid.face_cells(f))
              if (other != best && labels.at(other) != v) ++votes[std::max(labels.at(other), kExcluded)];
          VolumeId to = kExcluded;
          int top = 0;
          for (const auto& [w, k] : votes)
            if (k > top) top = k, to = w;
          labels.set(best, to);
        } else {
          labels.set(best, v);
        }
        for (GridIndex corner : grid.cell_nodes(best)) next.insert(corner);
      }
    }
    work = std::move(next);
    report_progress(options.progress, "cells", 0.1 + 0.6 * rounds / options.max_repair_rounds);
  }
  for (GridIndex n : work) unresolved.push_back(n);
  std::sort(unresolved.begin(), unresolved.end());
  unresolved.erase(std::unique(unresolved.begin(), unresolved.end()), unresolved.end());
  if (!unresolved.empty()) {
    report.fail(
        grid, {Dim::Volume, 0}, "non-manifold", grid.node_position(unresolved.front()),
        fmt::format("{} grid nodes keep a non-manifold arrangement of cells that the vertex and curve stages fixed "
                    "(features closer than a cell)",
                    unresolved.size()));
  }

  // Step 3: volumes (4.4): flood fill from the decided interior cells; other pieces are discarded.
  std::vector<Index> component(static_cast<std::size_t>(ncell), kNone);
  std::vector<GridIndex> stack;
  Index ncomp = 0;
  std::vector<std::pair<VolumeId, GridIndex>> comp_info;  // volume, size
  std::vector<bool> comp_forced;
  for (GridIndex s = 0; s < ncell; ++s) {
    const VolumeId v = labels.at(s);
    if (v < 0 || component[static_cast<std::size_t>(s)] != kNone) continue;
    const Index id = ncomp++;
    GridIndex size = 0;
    bool has_forced = false;
    stack.push_back(s);
    component[static_cast<std::size_t>(s)] = id;
    while (!stack.empty()) {
      const GridIndex c = stack.back();
      stack.pop_back();
      ++size;
      has_forced |= forced[static_cast<std::size_t>(c)] != 0;
      for (GridIndex f : grid.cell_faces(c)) {
        for (GridIndex o : grid.face_cells(f)) {
          if (o == kNoGrid || o == c || component[static_cast<std::size_t>(o)] != kNone || labels.at(o) != v) continue;
          component[static_cast<std::size_t>(o)] = id;
          stack.push_back(o);
        }
      }
    }
    comp_info.emplace_back(v, size);
    comp_forced.push_back(has_forced);
  }
  std::vector<bool> keep(static_cast<std::size_t>(ncomp), false);
  for (VolumeId v = 0; v < brep.num_volumes(); ++v) {
    Index largest = kNone, forced_count = 0;
    for (Index i = 0; i < ncomp; ++i) {
      if (comp_info[static_cast<std::size_t>(i)].first != v) continue;
      if (comp_forced[static_cast<std::size_t>(i)]) {
        keep[static_cast<std::size_t>(i)] = true;
        ++forced_count;
      }
      if (largest == kNone ||
          comp_info[static_cast<std::size_t>(i)].second > comp_info[static_cast<std::size_t>(largest)].second)
        largest = i;
    }
    if (forced_count == 0 && largest != kNone) keep[static_cast<std::size_t>(largest)] = true;
    if (largest == kNone) {
      report.fail(grid, {Dim::Volume, v}, "empty volume", grid.uniform().origin(),
                  "no cell of the grid lies in this volume (a part thinner than a cell)");
    } else if (forced_count > 1) {
      report.fail(grid, {Dim::Volume, v}, "volume split", grid.uniform().origin(),
                  fmt::format("its cells fall into {} pieces (a section thinner than a cell)", forced_count));
    }
  }
  for (GridIndex c = 0; c < ncell; ++c) {
    const Index id = component[static_cast<std::size_t>(c)];
    if (id != kNone && !keep[static_cast<std::size_t>(id)]) labels.set(c, kExcluded);
  }
  report_progress(options.progress, "cells", 1.0);
  return report;
}

EmbedReport embed_surfaces(const BRepQuery& query, Embedding& embedding, const SurfaceOptions& options) {
  const BRep& brep = query.brep();
  const BaseGrid& grid = embedding.grid();
  const GridTransform& tf = grid.transform();
  const GridIndex ncell = grid.num_cells();
  EmbedReport report;
  Labels labels(embedding);

  // Step 4: surfaces (4.3): advancing fronts over the boundary faces from the captured ones.
  // A boundary face of v separates a cell of v from one that is not; its "inner" cell is v's.
  auto inner_cell = [&](GridIndex f, VolumeId* vol) -> GridIndex {
    const auto cells = grid.face_cells(f);
    const VolumeId a = labels.at(cells[0]), b = labels.at(cells[1]);
    if (a == b) return kNoGrid;
    // For an interface, the lower volume id's cell is the inner one (its side is the front's).
    if (a >= 0 && (b < 0 || a < b)) {
      *vol = a;
      return cells[0];
    }
    if (b >= 0) {
      *vol = b;
      return cells[1];
    }
    return kNoGrid;
  };
  auto next_face = [&](GridIndex e, GridIndex f, VolumeId v) { return front_step(embedding, e, f, v); };
  std::unordered_map<GridIndex, SurfaceId> face_surface;
  std::deque<GridIndex> front;
  for (const auto& [f, s] : embedding.sorted_faces()) {
    VolumeId v = kNone;
    if (inner_cell(f, &v) == kNoGrid) {
      report.fail(grid, {Dim::Surface, s}, "lost face", grid.face_center(f),
                  "a face captured at one of its vertices or curves is no longer on the volume's boundary");
      continue;
    }
    face_surface[f] = s;
    front.push_back(f);
  }
  std::map<std::pair<SurfaceId, SurfaceId>, GridIndex> leaks;
  auto advance = [&](std::deque<GridIndex>& q) {
    while (!q.empty()) {
      const GridIndex f = q.front();
      q.pop_front();
      const SurfaceId s = face_surface.at(f);
      VolumeId v = kNone;
      if (inner_cell(f, &v) == kNoGrid) continue;
      for (GridIndex e : grid.face_edges(f)) {
        if (embedding.edge_owner(e) != kNone) continue;  // fronts stop at curves
        const GridIndex g = next_face(e, f, v);
        if (g == kNoGrid) continue;
        auto it = face_surface.find(g);
        if (it == face_surface.end()) {
          face_surface.emplace(g, s);
          q.push_back(g);
        } else if (it->second != s) {
          leaks.try_emplace({std::min(s, it->second), std::max(s, it->second)}, g);
        }
      }
    }
  };
  advance(front);
  // The contact each surface is (its two sides), so that an assembly's report names the volumes.
  auto sides = [&](SurfaceId s) {
    const Surface& surf = brep.surfaces[static_cast<std::size_t>(s)];
    auto name = [](VolumeId v) { return v == kNone ? std::string("outside") : fmt::format("volume {}", v); };
    return fmt::format("{} | {}", name(surf.inner), name(surf.outer));
  };
  for (const auto& [pair, f] : leaks) {
    report.fail(
        grid, {Dim::Surface, pair.first}, "leak", grid.face_center(f),
        fmt::format("its faces ({}) meet those of surface {} ({}) away from any curve between them (a gap or wall "
                    "thinner than a cell, or a curve that could not be embedded)",
                    sides(pair.first), pair.second, sides(pair.second)));
  }
  report_progress(options.progress, "surfaces", 0.8);

  // Step 5: boundary not reached by any front: surfaces without curves (sphere, torus, cavity).
  // Each unreached piece goes to the surface most of its faces are nearest to.
  std::set<SurfaceId> seeded;
  for (const auto& [f, s] : face_surface) seeded.insert(s);
  for (GridIndex c = 0; c < ncell; ++c) {
    if (labels.at(c) < 0) continue;
    for (GridIndex f : grid.cell_faces(c)) {
      VolumeId v = kNone;
      if (face_surface.count(f) || inner_cell(f, &v) != c) continue;
      // Collect the piece with a front of its own, then vote.
      std::map<SurfaceId, int> votes;
      const SurfaceId probe = -100;  // a temporary label
      std::deque<GridIndex> q{f};
      face_surface[f] = probe;
      std::vector<GridIndex> piece{f};
      while (!q.empty()) {
        const GridIndex g = q.front();
        q.pop_front();
        VolumeId w = kNone;
        if (inner_cell(g, &w) == kNoGrid) continue;
        for (GridIndex e : grid.face_edges(g)) {
          if (embedding.edge_owner(e) != kNone) continue;
          const GridIndex n = next_face(e, g, w);
          if (n == kNoGrid || face_surface.count(n)) continue;
          face_surface[n] = probe;
          q.push_back(n);
          piece.push_back(n);
        }
      }
      for (std::size_t i = 0; i < piece.size(); i += std::max<std::size_t>(1, piece.size() / 64)) {
        const SurfacePoint sp = query.closest_on_any_surface(tf.to_model(grid.face_center(piece[i])));
        if (sp.surface != kNone) ++votes[sp.surface];
      }
      SurfaceId pick = kNone;
      int top = 0;
      for (const auto& [s, k] : votes)
        if (k > top) top = k, pick = s;
      if (pick != kNone && seeded.count(pick)) {
        report.fail(grid, {Dim::Surface, pick}, "stray faces", grid.face_center(f),
                    fmt::format("{} boundary faces near it are not connected to the rest of it", piece.size()));
      }
      for (GridIndex g : piece) face_surface[g] = pick;
      if (pick != kNone) seeded.insert(pick);
    }
  }
  report_progress(options.progress, "surfaces", 0.95);

  // Step 6: claim the faces; report surfaces that got none.
  std::vector<GridIndex> sorted_faces;
  sorted_faces.reserve(face_surface.size());
  for (const auto& [f, s] : face_surface) sorted_faces.push_back(f);
  std::sort(sorted_faces.begin(), sorted_faces.end());
  std::vector<std::size_t> per_surface(static_cast<std::size_t>(brep.num_surfaces()), 0);
  for (GridIndex f : sorted_faces) {
    const SurfaceId s = face_surface[f];
    if (s < 0) continue;
    embedding.claim_face(f, s);
    ++per_surface[static_cast<std::size_t>(s)];
  }
  for (SurfaceId s = 0; s < brep.num_surfaces(); ++s) {
    if (per_surface[static_cast<std::size_t>(s)] == 0) {
      const auto& tri = brep.surfaces[static_cast<std::size_t>(s)].triangles;
      const Vec3 at = tri.empty() ? Vec3::Zero() : brep.points[static_cast<std::size_t>(tri[0][0])];
      report.fail(grid, {Dim::Surface, s}, "surface lost", tf.to_grid(at),
                  "no grid face could be given to this surface");
    }
  }
  report_progress(options.progress, "surfaces", 1.0);
  return report;
}

}  // namespace hexembed
