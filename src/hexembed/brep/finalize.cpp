#include "hexembed/brep/finalize.hpp"

#include "hexembed/core/errors.hpp"

#include <fmt/format.h>
#include <tbb/parallel_sort.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace hexembed {

namespace {


/// One directed triangle edge: `forward` when it runs from the smaller point index to the larger.
struct EdgeRec {
  std::uint64_t key = 0;
  SurfaceId surface = kNone;
  std::uint32_t tri_dir = 0;  ///< triangle * 2 + forward
  [[nodiscard]] Index triangle() const { return static_cast<Index>(tri_dir >> 1); }
  [[nodiscard]] bool forward() const { return (tri_dir & 1u) != 0; }
  friend bool operator<(const EdgeRec& x, const EdgeRec& y) {
    if (x.key != y.key) return x.key < y.key;
    if (x.surface != y.surface) return x.surface < y.surface;
    return x.tri_dir < y.tri_dir;
  }
};

/// One curve segment, for lookups by edge.
struct SegmentRec {
  std::uint64_t key = 0;
  CurveId curve = kNone;
  Index segment = kNone;
  friend bool operator<(const SegmentRec& x, const SegmentRec& y) {
    if (x.key != y.key) return x.key < y.key;
    if (x.curve != y.curve) return x.curve < y.curve;
    return x.segment < y.segment;
  }
};

/// The validation and derivation steps of `finalize_brep`, sharing the edge tables.
class Finalizer {
 public:
  Finalizer(BRep& brep, const FinalizeOptions& options)
      : b_(brep), opt_(options), src_(options.source.empty() ? std::string("B-Rep") : options.source) {}

  void run() {
    report_progress(opt_.progress, "finalize", 0.0);
    check_points();
    check_indices();
    clean_entities();
    check_volume_uses();
    report_progress(opt_.progress, "finalize", 0.1);
    build_edge_tables();
    report_progress(opt_.progress, "finalize", 0.3);
    check_closed_shells();
    derive_curve_surfaces();
    check_boundaries_on_curves();
    check_volumes_positive();
    report_progress(opt_.progress, "finalize", 0.5);
    derive_vertex_curves();
    derive_loops();
    report_progress(opt_.progress, "finalize", 0.7);
    derive_stars();
    report_progress(opt_.progress, "finalize", 1.0);
  }

 private:
  template <typename... Args>
  [[noreturn]] void fail(fmt::format_string<Args...> f, Args&&... args) const {
    throw InvalidInput(src_ + ": " + fmt::format(f, std::forward<Args>(args)...));
  }

  [[nodiscard]] std::string at(Index p) const {
    const Vec3& x = b_.points[p];
    return fmt::format("({:.9g}, {:.9g}, {:.9g})", x.x(), x.y(), x.z());
  }
  [[nodiscard]] std::string edge_text(std::uint64_t key) const {
    return fmt::format("({}, {}) at {}-{}", edge_key_lo(key), edge_key_hi(key), at(edge_key_lo(key)), at(edge_key_hi(key)));
  }

  // Step 1: every coordinate finite.
  void check_points() const {
    for (std::size_t i = 0; i < b_.points.size(); ++i) {
      if (!b_.points[i].allFinite()) fail("point {} has a non-finite coordinate", i);
    }
  }

  // Step 2: every index in range.
  void check_indices() const {
    const auto np = static_cast<Index>(b_.points.size());
    const Index nv = b_.num_vertices(), nc = b_.num_curves(), ns = b_.num_surfaces(), nvol = b_.num_volumes();
    auto in = [](Index i, Index n) { return i >= 0 && i < n; };
    auto in_or_none = [](Index i, Index n) { return i == kNone || (i >= 0 && i < n); };
    for (VertexId v = 0; v < nv; ++v) {
      if (!in(b_.vertices[v].point, np)) fail("vertex {} has point index {} out of range", v, b_.vertices[v].point);
    }
    for (CurveId c = 0; c < nc; ++c) {
      const Curve& cu = b_.curves[c];
      for (Index p : cu.points) {
        if (!in(p, np)) fail("curve {} has point index {} out of range", c, p);
      }
      if (!in_or_none(cu.start, nv) || !in_or_none(cu.end, nv)) fail("curve {} has a vertex index out of range", c);
    }
    for (SurfaceId s = 0; s < ns; ++s) {
      const Surface& su = b_.surfaces[s];
      for (const Triangle& t : su.triangles) {
        for (Index p : t) {
          if (!in(p, np)) fail("surface {} has point index {} out of range", s, p);
        }
      }
      if (!in_or_none(su.inner, nvol) || !in_or_none(su.outer, nvol)) {
        fail("surface {} has a volume index out of range", s);
      }
      if (su.inner == su.outer) {
        fail("surface {} has the same volume ({}) on both sides", s, su.inner);
      }
      for (const auto& loop : su.loops) {
        for (const CurveUse& u : loop) {
          if (!in(u.curve, nc)) fail("surface {} has a loop with curve index {} out of range", s, u.curve);
        }
      }
    }
    for (VolumeId v = 0; v < nvol; ++v) {
      for (const SurfaceUse& u : b_.volumes[v].surfaces) {
        if (!in(u.surface, ns)) fail("volume {} uses surface index {} out of range", v, u.surface);
      }
    }
  }

  // Step 3: drop degenerate triangles and repeated curve points; check curve ends.
  void clean_entities() {
    for (SurfaceId s = 0; s < b_.num_surfaces(); ++s) {
      auto& tris = b_.surfaces[s].triangles;
      std::erase_if(tris, [](const Triangle& t) { return t[0] == t[1] || t[1] == t[2] || t[0] == t[2]; });
      if (tris.empty()) fail("surface {} is empty (no non-degenerate triangle)", s);
      if (tris.size() >= (std::size_t{1} << 31)) fail("surface {} has too many triangles", s);
    }
    for (CurveId c = 0; c < b_.num_curves(); ++c) {
      Curve& cu = b_.curves[c];
      cu.points.erase(std::unique(cu.points.begin(), cu.points.end()), cu.points.end());
      if (cu.points.size() < 2) fail("curve {} has fewer than two distinct points", c);
      if (cu.closed() && cu.points.size() < 4) fail("closed curve {} has fewer than three segments", c);
      if (cu.start != kNone && b_.vertices[cu.start].point != cu.points.front()) {
        fail("curve {} does not start at its start vertex {}", c, cu.start);
      }
      if (cu.end != kNone && b_.vertices[cu.end].point != cu.points.back()) {
        fail("curve {} does not end at its end vertex {}", c, cu.end);
      }
      if (cu.closed() ? cu.start != cu.end : (cu.start == kNone || cu.end == kNone)) {
        fail("curve {} has inconsistent end vertices (start {}, end {})", c, cu.start, cu.end);
      }
    }
  }

  // Step 4: a volume uses surface s forward iff s.inner is the volume, reversed iff s.outer is.
  void check_volume_uses() const {
    std::vector<Index> uses(b_.surfaces.size(), 0);
    for (VolumeId v = 0; v < b_.num_volumes(); ++v) {
      std::vector<SurfaceId> seen;
      for (const SurfaceUse& u : b_.volumes[v].surfaces) {
        const Surface& s = b_.surfaces[u.surface];
        if ((u.reversed ? s.outer : s.inner) != v) {
          fail("volume {} uses surface {} {} but the surface has inner {} and outer {}", v, u.surface,
               u.reversed ? "reversed" : "forward", s.inner, s.outer);
        }
        seen.push_back(u.surface);
        ++uses[u.surface];
      }
      std::sort(seen.begin(), seen.end());
      if (std::adjacent_find(seen.begin(), seen.end()) != seen.end()) fail("volume {} uses a surface twice", v);
    }
    for (SurfaceId s = 0; s < b_.num_surfaces(); ++s) {
      const Index expected = (b_.surfaces[s].inner != kNone ? 1 : 0) + (b_.surfaces[s].outer != kNone ? 1 : 0);
      if (uses[s] != expected) fail("surface {} is not used by the volumes on its sides", s);
    }
  }

  // Step 5: sorted tables of triangle edges and curve segments.
  void build_edge_tables() {
    std::size_t n = 0;
    for (const Surface& s : b_.surfaces) n += 3 * s.triangles.size();
    edges_.clear();
    edges_.reserve(n);
    for (SurfaceId s = 0; s < b_.num_surfaces(); ++s) {
      const auto& tris = b_.surfaces[s].triangles;
      for (std::size_t t = 0; t < tris.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
          const Index a = tris[t][k], c = tris[t][(k + 1) % 3];
          edges_.push_back({edge_key(a, c), s, static_cast<std::uint32_t>(t * 2 + (a < c ? 1 : 0))});
        }
      }
    }
    tbb::parallel_sort(edges_.begin(), edges_.end());
    segments_.clear();
    for (CurveId c = 0; c < b_.num_curves(); ++c) {
      const auto& pts = b_.curves[c].points;
      for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
        segments_.push_back({edge_key(pts[i], pts[i + 1]), c, static_cast<Index>(i)});
      }
    }
    std::sort(segments_.begin(), segments_.end());
    for (std::size_t i = 1; i < segments_.size(); ++i) {
      if (segments_[i].key == segments_[i - 1].key) {
        fail("curves {} and {} share the segment {}", segments_[i - 1].curve, segments_[i].curve,
             edge_text(segments_[i].key));
      }
    }
  }

  /// [first, last) of the edge records with `key`.
  [[nodiscard]] std::pair<std::size_t, std::size_t> edge_range(std::uint64_t key) const {
    auto lo = std::lower_bound(edges_.begin(), edges_.end(), key,
                               [](const EdgeRec& e, std::uint64_t k) { return e.key < k; });
    auto hi = std::upper_bound(lo, edges_.end(), key, [](std::uint64_t k, const EdgeRec& e) { return k < e.key; });
    return {static_cast<std::size_t>(lo - edges_.begin()), static_cast<std::size_t>(hi - edges_.begin())};
  }

  /// The curve segment on edge `key`, or nullptr.
  [[nodiscard]] const SegmentRec* segment_on(std::uint64_t key) const {
    auto it = std::lower_bound(segments_.begin(), segments_.end(), key,
                               [](const SegmentRec& s, std::uint64_t k) { return s.key < k; });
    return (it != segments_.end() && it->key == key) ? &*it : nullptr;
  }

  // Step 6: per volume, every undirected edge of its oriented surface uses appears exactly twice,
  // once in each direction.
  void check_closed_shells() const {
    struct Use {
      VolumeId volume;
      bool forward;
      SurfaceId surface;
    };
    std::vector<Use> uses;
    for (std::size_t i = 0; i < edges_.size();) {
      std::size_t j = i;
      uses.clear();
      for (; j < edges_.size() && edges_[j].key == edges_[i].key; ++j) {
        const Surface& s = b_.surfaces[edges_[j].surface];
        if (s.inner != kNone) uses.push_back({s.inner, edges_[j].forward(), edges_[j].surface});
        if (s.outer != kNone) uses.push_back({s.outer, !edges_[j].forward(), edges_[j].surface});
      }
      std::stable_sort(uses.begin(), uses.end(), [](const Use& x, const Use& y) { return x.volume < y.volume; });
      for (std::size_t u = 0; u < uses.size();) {
        std::size_t w = u;
        int fwd = 0, bwd = 0;
        for (; w < uses.size() && uses[w].volume == uses[u].volume; ++w) (uses[w].forward ? fwd : bwd) += 1;
        const int count = fwd + bwd;
        if (count == 1) {
          fail("shell of volume {} is not closed: edge {} of surface {} is used by one triangle only", uses[u].volume,
               edge_text(edges_[i].key), uses[u].surface);
        }
        if (count > 2) {
          fail("non-manifold edge {} of surface {}: used by {} triangles of volume {}", edge_text(edges_[i].key),
               uses[u].surface, count, uses[u].volume);
        }
        if (fwd != 1) {
          fail("inconsistent orientation in volume {}: edge {} runs the same way in surfaces {} and {}", uses[u].volume,
               edge_text(edges_[i].key), uses[u].surface, uses[u + 1].surface);
        }
        u = w;
      }
      i = j;
    }
  }

  // Step 7: Curve::surfaces from the triangles along each segment; every segment on triangle edges
  // of the same surfaces.
  void derive_curve_surfaces() {
    std::vector<SurfaceId> here;
    for (CurveId c = 0; c < b_.num_curves(); ++c) {
      Curve& cu = b_.curves[c];
      cu.surfaces.clear();
      for (std::size_t i = 0; i + 1 < cu.points.size(); ++i) {
        const std::uint64_t key = edge_key(cu.points[i], cu.points[i + 1]);
        const auto [lo, hi] = edge_range(key);
        if (lo == hi)
          fail("curve {} does not run along triangle edges: segment {} {} is no triangle edge", c, i, edge_text(key));
        here.clear();
        for (std::size_t e = lo; e < hi; ++e) here.push_back(edges_[e].surface);
        here.erase(std::unique(here.begin(), here.end()), here.end());  // records sorted by surface
        if (i == 0) {
          cu.surfaces = here;
        } else if (here != cu.surfaces) {
          fail("curve {} does not bound the same surfaces along its whole length (segment {} {})", c, i,
               edge_text(key));
        }
      }
    }
  }

  // Step 8: where a surface's triangles end (an edge without its opposite in the same surface),
  // there must be a curve.
  void check_boundaries_on_curves() const {
    for (std::size_t i = 0; i < edges_.size();) {
      std::size_t j = i;
      while (j < edges_.size() && edges_[j].key == edges_[i].key) ++j;
      for (std::size_t s = i; s < j;) {
        std::size_t t = s;
        int fwd = 0, bwd = 0;
        for (; t < j && edges_[t].surface == edges_[s].surface; ++t) (edges_[t].forward() ? fwd : bwd) += 1;
        if (fwd != bwd && segment_on(edges_[i].key) == nullptr) {
          fail("surface {} meets another surface along edge {} that lies on no curve", edges_[s].surface,
               edge_text(edges_[i].key));
        }
        s = t;
      }
      i = j;
    }
  }

  // Step 9: every volume encloses a positive volume.
  void check_volumes_positive() const {
    const double diag = bounding_box(b_).size().norm();
    const double tol = opt_.zero_volume_tolerance * diag * diag * diag;
    for (VolumeId v = 0; v < b_.num_volumes(); ++v) {
      const double vol = enclosed_volume(b_, v);
      if (!(vol > tol)) fail("volume {} encloses no volume (signed volume {:.6g})", v, vol);
    }
  }

  // Step 10: Vertex::curves.
  void derive_vertex_curves() {
    for (Vertex& v : b_.vertices) v.curves.clear();
    for (CurveId c = 0; c < b_.num_curves(); ++c) {
      const Curve& cu = b_.curves[c];
      if (cu.start != kNone) b_.vertices[cu.start].curves.push_back(c);
      if (cu.end != kNone && cu.end != cu.start) b_.vertices[cu.end].curves.push_back(c);
    }
  }

  /// The triangle of surface s holding the directed edge a -> b, or kNone.
  [[nodiscard]] Index triangle_with(SurfaceId s, Index a, Index b) const {
    const auto [lo, hi] = edge_range(edge_key(a, b));
    for (std::size_t e = lo; e < hi; ++e) {
      if (edges_[e].surface == s && edges_[e].forward() == (a < b)) return edges_[e].triangle();
    }
    return kNone;
  }

  /// Point following `p` in triangle t (orientation order).
  [[nodiscard]] Index next_corner(SurfaceId s, Index t, Index p) const {
    const Triangle& tri = b_.surfaces[s].triangles[t];
    for (int k = 0; k < 3; ++k) {
      if (tri[k] == p) return tri[(k + 1) % 3];
    }
    return kNone;
  }

  /// First and last point of curve use u, in the use's direction, and its first/last half-edges.
  struct UseEnds {
    Index first_from, first_to, last_from, last_to;
  };
  [[nodiscard]] UseEnds use_ends(const CurveUse& u) const {
    const auto& p = b_.curves[u.curve].points;
    const std::size_t n = p.size();
    if (!u.reversed) return {p[0], p[1], p[n - 2], p[n - 1]};
    return {p[n - 1], p[n - 2], p[1], p[0]};
  }

  // Step 11: Surface::loops (when empty) by chaining the curve uses of each surface: after a use
  // ending at point e, turn about e inside the surface to the next half-edge on a curve.
  void derive_loops() {
    std::vector<std::vector<CurveId>> curves_of(b_.surfaces.size());
    for (CurveId c = 0; c < b_.num_curves(); ++c) {
      for (SurfaceId s : b_.curves[c].surfaces) curves_of[s].push_back(c);
    }
    for (SurfaceId s = 0; s < b_.num_surfaces(); ++s) {
      Surface& su = b_.surfaces[s];
      if (!su.loops.empty()) continue;
      // The uses: a curve is used forward if its first segment runs forward in the triangles.
      std::vector<CurveUse> uses;
      for (CurveId c : curves_of[s]) {
        const auto& p = b_.curves[c].points;
        for (bool rev : {false, true}) {
          bool all = true, any = false;
          for (std::size_t i = 0; i + 1 < p.size(); ++i) {
            const bool has =
                rev ? triangle_with(s, p[i + 1], p[i]) != kNone : triangle_with(s, p[i], p[i + 1]) != kNone;
            all = all && has;
            any = any || has;
          }
          if (any && !all) fail("surface {}: curve {} changes side along its length", s, c);
          if (all) uses.push_back({c, rev});
        }
      }
      // Successor of each use.
      std::vector<Index> next(uses.size(), kNone);
      for (std::size_t u = 0; u < uses.size(); ++u) {
        const UseEnds e = use_ends(uses[u]);
        const Index pivot = e.last_to;
        Index t = triangle_with(s, e.last_from, pivot);
        Index out = kNone;
        for (std::size_t guard = 0; guard <= su.triangles.size() && t != kNone; ++guard) {
          const Index y = next_corner(s, t, pivot);
          if (segment_on(edge_key(pivot, y)) != nullptr) {
            out = y;
            break;
          }
          t = triangle_with(s, y, pivot);
        }
        if (out == kNone)
          fail("surface {}: cannot follow the boundary after curve {} at {}", s, uses[u].curve, at(pivot));
        for (std::size_t w = 0; w < uses.size(); ++w) {
          const UseEnds f = use_ends(uses[w]);
          if (f.first_from == pivot && f.first_to == out) {
            next[u] = static_cast<Index>(w);
            break;
          }
        }
        if (next[u] == kNone) {
          fail("surface {}: the boundary after curve {} continues in the middle of a curve at {}", s, uses[u].curve,
               at(pivot));
        }
      }
      // Cycles in use order.
      std::vector<bool> done(uses.size(), false);
      for (std::size_t u0 = 0; u0 < uses.size(); ++u0) {
        if (done[u0]) continue;
        std::vector<CurveUse> loop;
        std::size_t u = u0;
        while (!done[u]) {
          done[u] = true;
          loop.push_back(uses[u]);
          u = static_cast<std::size_t>(next[u]);
        }
        if (u != u0) fail("surface {}: its boundary curves do not form closed loops (at curve {})", s, uses[u].curve);
        su.loops.push_back(std::move(loop));
      }
    }
  }

  // Step 12: the vertex stars (paper 4.1). For each vertex and adjacent volume, the triangles at the
  // vertex point oriented outward from the volume form fans (p, a, b); the fan is walked in
  // orientation order ((p, a, b) is followed by (p, b, c)), and fan edges on curves ending at the
  // vertex split it into the surfaces between consecutive curves.
  void derive_stars() {
    const auto np = b_.points.size();
    std::vector<VertexId> vertex_at(np, kNone);
    for (VertexId v = 0; v < b_.num_vertices(); ++v) {
      b_.vertices[v].stars.clear();
      if (vertex_at[b_.vertices[v].point] != kNone) {
        fail("vertices {} and {} share the point {}", vertex_at[b_.vertices[v].point], v, b_.vertices[v].point);
      }
      vertex_at[b_.vertices[v].point] = v;
    }
    // Incidences (vertex, surface, triangle, corner), grouped by vertex in a fixed order.
    struct Inc {
      VertexId vertex;
      SurfaceId surface;
      Index triangle;
      int corner;
    };
    std::vector<Inc> inc;
    for (SurfaceId s = 0; s < b_.num_surfaces(); ++s) {
      const auto& tris = b_.surfaces[s].triangles;
      for (std::size_t t = 0; t < tris.size(); ++t) {
        for (int k = 0; k < 3; ++k) {
          if (vertex_at[tris[t][k]] != kNone) inc.push_back({vertex_at[tris[t][k]], s, static_cast<Index>(t), k});
        }
      }
    }
    std::stable_sort(inc.begin(), inc.end(), [](const Inc& x, const Inc& y) { return x.vertex < y.vertex; });

    struct FanTri {
      Index a, b;
      SurfaceId surface;
    };
    struct CurveEnd {
      Index q;  ///< the curve's neighbour point of the vertex
      CurveId curve;
      bool at_start;
    };
    std::vector<FanTri> fan;
    std::vector<std::pair<Index, Index>> by_a;  // (a, fan index)
    for (std::size_t i = 0; i < inc.size();) {
      std::size_t j = i;
      while (j < inc.size() && inc[j].vertex == inc[i].vertex) ++j;
      const VertexId v = inc[i].vertex;
      const Index p = b_.vertices[v].point;
      std::vector<CurveEnd> ends;
      for (CurveId c : b_.vertices[v].curves) {
        const Curve& cu = b_.curves[c];
        if (cu.start == v) ends.push_back({cu.points[1], c, true});
        if (cu.end == v) ends.push_back({cu.points[cu.points.size() - 2], c, false});
      }
      std::vector<VolumeId> vols;
      for (std::size_t k = i; k < j; ++k) {
        const Surface& s = b_.surfaces[inc[k].surface];
        if (s.inner != kNone) vols.push_back(s.inner);
        if (s.outer != kNone) vols.push_back(s.outer);
      }
      std::sort(vols.begin(), vols.end());
      vols.erase(std::unique(vols.begin(), vols.end()), vols.end());
      for (VolumeId vol : vols) {
        // The fan of `vol`, oriented outward.
        fan.clear();
        for (std::size_t k = i; k < j; ++k) {
          const Surface& s = b_.surfaces[inc[k].surface];
          if (s.inner != vol && s.outer != vol) continue;
          const Triangle& t = s.triangles[inc[k].triangle];
          const Index a = t[(inc[k].corner + 1) % 3], c = t[(inc[k].corner + 2) % 3];
          if (s.inner == vol) {
            fan.push_back({a, c, inc[k].surface});
          } else {
            fan.push_back({c, a, inc[k].surface});
          }
        }
        by_a.clear();
        for (std::size_t f = 0; f < fan.size(); ++f) by_a.emplace_back(fan[f].a, static_cast<Index>(f));
        std::sort(by_a.begin(), by_a.end());
        auto follow = [&](Index f) -> Index {
          auto it = std::lower_bound(by_a.begin(), by_a.end(), std::pair<Index, Index>(fan[f].b, -1));
          if (it == by_a.end() || it->first != fan[f].b) {
            fail("vertex {}: the triangles at {} do not form a closed fan in volume {}", v, at(p), vol);
          }
          return it->second;
        };
        // Walk every cycle (one for a manifold vertex).
        std::vector<bool> seen(fan.size(), false);
        for (std::size_t f0 = 0; f0 < fan.size(); ++f0) {
          if (seen[f0]) continue;
          std::vector<Index> cycle;
          for (Index f = static_cast<Index>(f0); !seen[f]; f = follow(f)) {
            seen[f] = true;
            cycle.push_back(f);
          }
          b_.vertices[v].stars.push_back(make_star(vol, cycle, fan, ends));
        }
      }
      i = j;
    }
  }

  template <typename FanTri, typename CurveEnd>
  VertexStar make_star(VolumeId vol, const std::vector<Index>& cycle, const std::vector<FanTri>& fan,
                       const std::vector<CurveEnd>& ends) const {
    VertexStar star;
    star.volume = vol;
    // Positions in the cycle where the entry edge (p, a) is a curve.
    struct Mark {
      std::size_t pos;
      CurveId curve;
      bool at_start;
    };
    std::vector<Mark> marks;
    for (std::size_t k = 0; k < cycle.size(); ++k) {
      for (const CurveEnd& e : ends) {
        if (e.q == fan[cycle[k]].a) marks.push_back({k, e.curve, e.at_start});
      }
    }
    if (marks.empty()) {
      star.surfaces.push_back(fan[cycle[0]].surface);
      return star;
    }
    // Start at the smallest curve id (its start end first) for a canonical order.
    std::size_t first = 0;
    for (std::size_t m = 1; m < marks.size(); ++m) {
      const Mark& x = marks[m];
      const Mark& y = marks[first];
      if (x.curve < y.curve || (x.curve == y.curve && x.at_start && !y.at_start)) first = m;
    }
    for (std::size_t m = 0; m < marks.size(); ++m) {
      const Mark& x = marks[(first + m) % marks.size()];
      star.curves.push_back(x.curve);
      star.curve_at_start.push_back(x.at_start);
      star.surfaces.push_back(fan[cycle[x.pos]].surface);
    }
    return star;
  }

  BRep& b_;
  const FinalizeOptions& opt_;
  std::string src_;
  std::vector<EdgeRec> edges_;
  std::vector<SegmentRec> segments_;
};

}  // namespace

void finalize_brep(BRep& brep, const FinalizeOptions& options) { Finalizer(brep, options).run(); }

double enclosed_volume(const BRep& brep, VolumeId v) {
  // Divergence theorem about a reference point on the volume's boundary (its first triangle
  // corner) to limit cancellation; O(triangles of the volume).
  Vec3 c = Vec3::Zero();
  for (const SurfaceUse& u : brep.volumes[v].surfaces) {
    if (!brep.surfaces[u.surface].triangles.empty()) {
      c = brep.points[brep.surfaces[u.surface].triangles[0][0]];
      break;
    }
  }
  double sum = 0.0;
  for (const SurfaceUse& u : brep.volumes[v].surfaces) {
    double s_sum = 0.0;
    for (const Triangle& t : brep.surfaces[u.surface].triangles) {
      const Vec3 a = brep.points[t[0]] - c, b = brep.points[t[1]] - c, d = brep.points[t[2]] - c;
      s_sum += a.dot(b.cross(d));
    }
    sum += u.reversed ? -s_sum : s_sum;
  }
  return sum / 6.0;
}

double curve_length(const BRep& brep, CurveId c) {
  const auto& p = brep.curves[c].points;
  double len = 0.0;
  for (std::size_t i = 0; i + 1 < p.size(); ++i) len += (brep.points[p[i + 1]] - brep.points[p[i]]).norm();
  return len;
}

double surface_area(const BRep& brep, SurfaceId s) {
  double area = 0.0;
  for (const Triangle& t : brep.surfaces[s].triangles) {
    const Vec3& a = brep.points[t[0]];
    area += 0.5 * (brep.points[t[1]] - a).cross(brep.points[t[2]] - a).norm();
  }
  return area;
}

Box3 bounding_box(const BRep& brep) {
  Box3 box;
  for (const Surface& s : brep.surfaces) {
    for (const Triangle& t : s.triangles) {
      for (Index p : t) box.extend(brep.points[p]);
    }
  }
  for (const Curve& c : brep.curves) {
    for (Index p : c.points) box.extend(brep.points[p]);
  }
  for (const Vertex& v : brep.vertices) box.extend(brep.points[v.point]);
  return box;
}

}  // namespace hexembed
