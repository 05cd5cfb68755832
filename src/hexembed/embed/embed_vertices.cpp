#include "hexembed/embed/embed_vertices.hpp"

#include "hexembed/brep/half_turn.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/embed/metrics.hpp"
#include "hexembed/embed/vertex_star_geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <tuple>
#include <unordered_map>

namespace hexembed {

namespace {

constexpr double kScoreEps = 1e-12;
constexpr const char* kStage = "embed vertices";

// ---------------------------------------------------------------------------------------------------
// Step (a) helpers
// ---------------------------------------------------------------------------------------------------

double dist2(const BaseGrid& grid, const Vec3& p, GridIndex n) { return (p - grid.node_position(n)).squaredNorm(); }

// ---------------------------------------------------------------------------------------------------
// Steps (b)-(d): the search at one vertex
// ---------------------------------------------------------------------------------------------------

/// One curve end at the vertex.
struct End {
  CurveId curve;
  bool at_start;
};

/// The curve ends at v, sorted by (curve, start end first).
std::vector<End> curve_ends(const BRep& brep, VertexId v) {
  std::vector<End> ends;
  for (CurveId c : brep.vertices[static_cast<std::size_t>(v)].curves) {
    const Curve& cu = brep.curves[static_cast<std::size_t>(c)];
    if (cu.start == v) ends.push_back({c, true});
    if (cu.end == v) ends.push_back({c, false});
  }
  std::sort(ends.begin(), ends.end(), [](const End& a, const End& b) {
    return std::tie(a.curve, b.at_start) < std::tie(b.curve, a.at_start);
  });
  ends.erase(std::unique(ends.begin(), ends.end(),
                         [](const End& a, const End& b) { return a.curve == b.curve && a.at_start == b.at_start; }),
             ends.end());
  return ends;
}

/// A star as the search sees it (grid space).
struct StarInput {
  VolumeId volume = kNone;
  std::vector<int> end_of;          ///< per star curve: index into the vertex's ends
  std::vector<SurfaceId> surfaces;  ///< per sector
  std::vector<Vec3> t_g;            ///< per sector: T_G in grid space
  std::vector<Vec3> normal;         ///< per sector: outward normal in grid space
  std::vector<int> ideal;           ///< per sector: J (eq. 3)
};

/// The local state of the grid around the node: its star (ids and geometry) and current owners.
struct NodeState {
  NodeStar star;
  std::vector<GridIndex> edge;
  std::vector<CurveId> edge_owner;
  std::vector<VertexId> far_owner;  ///< vertex owning the far node of each half-edge
  std::vector<GridIndex> face;
  std::vector<SurfaceId> face_owner;
  std::vector<GridIndex> cell;
  std::vector<VolumeId> cell_owner;
};

NodeState node_state(const Embedding& emb, GridIndex node) {
  NodeState s{NodeStar(emb.grid(), node), {}, {}, {}, {}, {}, {}, {}};
  for (const NodeStar::HalfEdge& he : s.star.half_edges()) {
    s.edge.push_back(he.edge);
    s.edge_owner.push_back(he.edge == kNoGrid ? kNone : emb.edge_owner(he.edge));
    s.far_owner.push_back(he.edge == kNoGrid ? kNone : emb.node_owner(he.far));
  }
  for (const NodeStar::QuarterFace& q : s.star.faces()) {
    s.face.push_back(q.face);
    s.face_owner.push_back(q.face == kNoGrid ? kNone : emb.face_owner(q.face));
  }
  for (const NodeStar::Octant& o : s.star.octants()) {
    s.cell.push_back(o.cell);
    s.cell_owner.push_back(o.cell == kNoGrid ? kNone : emb.cell_owner(o.cell));
  }
  return s;
}

StarMask bit(int i) { return StarMask{1} << i; }

/// Backtracking search of face loops for all stars of one vertex under one pairing.
class LoopSearch {
 public:
  LoopSearch(const NodeState& state, const std::vector<StarInput>& stars, bool respect_claims, bool require_agreement)
      : st_(state), stars_(stars), respect_(respect_claims), require_agree_(require_agreement) {
    // Intermediate half-edges of a path must lie on the grid and not be a curve's edge.
    for (int h = 0; h < st_.star.num_half_edges(); ++h) {
      const auto i = static_cast<std::size_t>(h);
      if (st_.edge[i] == kNoGrid || (respect_ && st_.edge_owner[i] != kNone)) blocked_intermediate_ |= bit(h);
    }
  }

  /// Runs the search for `pairing` (half-edge per vertex end). Returns false when some star has
  /// no valid loop; otherwise fills `out` (per star) and `total` (sum of m).
  bool run(const std::vector<int>& pairing, std::vector<StarChoice>& out, double& total) {
    paired_ = 0;
    for (int h : pairing) paired_ |= bit(h);
    used_h_ = 0;
    used_f_ = 0;
    used_inside_ = 0;
    out.assign(stars_.size(), StarChoice{});
    total = 0.0;
    for (std::size_t s = 0; s < stars_.size(); ++s) {
      const StarInput& star = stars_[s];
      out[s].volume = star.volume;
      if (star.end_of.empty()) continue;  // a star without curves: nothing to embed at the node
      he_.clear();
      for (int e : star.end_of) he_.push_back(pairing[static_cast<std::size_t>(e)]);
      if (!search_star(star, out, s)) return false;
      // Commit the star's loop for the following stars.
      for (const SectorChoice& sec : out[s].sectors) {
        for (int q : sec.quarter_faces) used_f_ |= bit(q);
        for (std::size_t k = 1; k + 1 < sec.path.size(); ++k) used_h_ |= bit(sec.path[k]);
      }
      used_inside_ |= out[s].inside;
      total += best_;
    }
    return true;
  }

 private:
  /// Faces a path of surface `s` must not use (off the grid, or owned by another surface).
  StarMask blocked_faces_for(SurfaceId s) const {
    StarMask m = 0;
    for (int q = 0; q < st_.star.num_faces(); ++q) {
      const auto i = static_cast<std::size_t>(q);
      if (st_.face[i] == kNoGrid || (respect_ && st_.face_owner[i] != kNone && st_.face_owner[i] != s)) m |= bit(q);
    }
    return m;
  }

  /// The reversed path of surface s from an earlier star at this vertex running b -> a, if any.
  const SectorChoice* shared_sector(const std::vector<StarChoice>& out, std::size_t star, SurfaceId s, int a, int b) const {
    for (std::size_t t = 0; t < star; ++t) {
      for (const SectorChoice& sec : out[t].sectors) {
        if (sec.surface == s && sec.path.front() == b && sec.path.back() == a) return &sec;
      }
    }
    return nullptr;
  }

  struct Candidate {
    HalfEdgePath path;
    std::vector<int> faces;
    double m;
  };

  bool search_star(const StarInput& star, std::vector<StarChoice>& out, std::size_t s) {
    const std::size_t n = star.end_of.size();
    // Step 1: the candidates of every sector, and an upper bound of m per sector for pruning.
    // Candidates depend on the choices of earlier sectors only through the used masks, so they
    // are enumerated once here with the static masks and filtered during the recursion.
    cand_.assign(n, {});
    ub_.assign(n + 1, 0.0);
    const StarMask blocked_h = paired_ | used_h_ | blocked_intermediate_;
    for (std::size_t i = 0; i < n; ++i) {
      const int a = he_[i], b = he_[(i + 1) % n];
      const SurfaceId surf = star.surfaces[i];
      if (const SectorChoice* shared = shared_sector(out, s, surf, a, b)) {
        Candidate c;
        c.path.assign(shared->path.rbegin(), shared->path.rend());
        c.faces = st_.star.path_faces(c.path);
        c.m = path_metric(star.t_g[i], st_.star.path_tangent(c.faces), star.ideal[i], static_cast<int>(c.faces.size()));
        cand_[i].push_back(std::move(c));
      } else {
        const StarMask blocked_f = blocked_faces_for(surf) | used_f_;
        for (HalfEdgePath& p : st_.star.simple_paths(a, b, blocked_h, blocked_f)) {
          Candidate c;
          c.faces = st_.star.path_faces(p);
          c.m =
              path_metric(star.t_g[i], st_.star.path_tangent(c.faces), star.ideal[i], static_cast<int>(c.faces.size()));
          c.path = std::move(p);
          cand_[i].push_back(std::move(c));
        }
      }
      std::stable_sort(cand_[i].begin(), cand_[i].end(), [](const Candidate& x, const Candidate& y) { return x.m > y.m; });
      if (cand_[i].empty()) return false;
    }
    for (std::size_t i = n; i-- > 0;) ub_[i] = ub_[i + 1] + cand_[i].front().m;
    // Step 2: depth-first over the sectors, best m first, pruned by the bound.
    best_ = -1.0;
    chosen_.assign(n, -1);
    best_choice_.assign(n, -1);
    best_inside_ = 0;
    recurse(star, 0, 0, 0, 0.0);
    if (best_ < 0.0) return false;
    // Step 3: the choice.
    StarChoice& sc = out[s];
    sc.volume = star.volume;
    sc.inside = best_inside_;
    sc.sectors.clear();
    for (std::size_t i = 0; i < n; ++i) {
      const Candidate& c = cand_[i][static_cast<std::size_t>(best_choice_[i])];
      SectorChoice sec;
      sec.surface = star.surfaces[i];
      sec.path = c.path;
      sec.quarter_faces = c.faces;
      for (int q : c.faces) sec.grid_faces.push_back(st_.face[static_cast<std::size_t>(q)]);
      sec.m = c.m;
      sec.ideal_faces = star.ideal[i];
      sc.sectors.push_back(std::move(sec));
    }
    sc.normals_agree = agreement(star, best_choice_) >= 0.0;
    sc.inside_cells.clear();
    for (int o = 0; o < st_.star.num_octants(); ++o)
      if (sc.inside & bit(o)) sc.inside_cells.push_back(st_.cell[static_cast<std::size_t>(o)]);
    return true;
  }

  /// Cross-check (d): the sum over the loop's faces of the face's normal turned towards its outside
  /// (left) octant, dotted with its sector's outward normal; negative when the surfaces' normals
  /// point to the side the loop calls inside.
  double agreement(const StarInput& star, const std::vector<int>& choice) const {
    double agree = 0.0;
    for (std::size_t i = 0; i < choice.size(); ++i) {
      const Candidate& c = cand_[i][static_cast<std::size_t>(choice[i])];
      for (std::size_t k = 0; k + 1 < c.path.size(); ++k) {
        const int lo = st_.star.left_octant_of_arc(c.path[k], c.path[k + 1]);
        const Vec3& fn = st_.star.faces()[static_cast<std::size_t>(c.faces[k])].normal;
        const double side = fn.dot(st_.star.octants()[static_cast<std::size_t>(lo)].direction) > 0 ? 1.0 : -1.0;
        agree += side * fn.dot(star.normal[i]);
      }
    }
    return agree;
  }

  void recurse(const StarInput& star, std::size_t i, StarMask cur_h, StarMask cur_f, double acc) {
    const std::size_t n = star.end_of.size();
    if (i == n) {
      evaluate_leaf(star, acc);
      return;
    }
    for (std::size_t k = 0; k < cand_[i].size(); ++k) {
      const Candidate& c = cand_[i][k];
      if (acc + c.m + ub_[i + 1] <= best_ + kScoreEps) break;  // sorted by m: nothing better follows
      StarMask ph = 0;
      for (std::size_t j = 1; j + 1 < c.path.size(); ++j) ph |= bit(c.path[j]);
      StarMask pf = 0;
      for (int q : c.faces) pf |= bit(q);
      if ((ph & cur_h) || (pf & cur_f)) continue;
      chosen_[i] = static_cast<int>(k);
      recurse(star, i + 1, cur_h | ph, cur_f | pf, acc + c.m);
    }
  }

  void evaluate_leaf(const StarInput& star, double acc) {
    if (acc <= best_ + kScoreEps) return;
    const std::size_t n = star.end_of.size();
    // The closed cycle: every path without its last half-edge (the next path's first).
    std::vector<int> cycle;
    for (std::size_t i = 0; i < n; ++i) {
      const HalfEdgePath& p = cand_[i][static_cast<std::size_t>(chosen_[i])].path;
      cycle.insert(cycle.end(), p.begin(), p.end() - 1);
    }
    const CycleSplit split = st_.star.split_cycle(cycle);
    if (!split.valid) return;
    // The star runs counter-clockwise seen from outside the volume: the inside is on the right.
    const StarMask inside = split.right;
    if (inside & used_inside_) return;
    for (int o = 0; o < st_.star.num_octants(); ++o) {
      const auto u = static_cast<std::size_t>(o);
      if (inside & bit(o)) {
        if (st_.cell[u] == kNoGrid) return;
        if (respect_ && st_.cell_owner[u] != kNone && st_.cell_owner[u] != star.volume) return;
      } else if (respect_ && st_.cell_owner[u] == star.volume && star.volume != kNone) {
        return;  // an outside cell already inside the same volume: inconsistent with neighbours
      }
    }
    if (require_agree_ && agreement(star, chosen_) < 0.0) return;
    best_ = acc;
    best_choice_ = chosen_;
    best_inside_ = inside;
  }

  const NodeState& st_;
  const std::vector<StarInput>& stars_;
  bool respect_;
  bool require_agree_;
  StarMask blocked_intermediate_ = 0;
  StarMask paired_ = 0, used_h_ = 0;
  StarMask used_f_ = 0;
  StarMask used_inside_ = 0;
  std::vector<int> he_;
  std::vector<std::vector<Candidate>> cand_;
  std::vector<double> ub_;
  std::vector<int> chosen_, best_choice_;
  StarMask best_inside_ = 0;
  double best_ = -1.0;
};

/// Outcome of the search at one vertex under one set of rules.
struct VertexSearchResult {
  bool found = false;
  int rank = -1;
  double mu_sum = 0.0, m_sum = 0.0;
  std::vector<int> pairing;
  std::vector<StarChoice> stars;
};

VertexSearchResult search_vertex(const NodeState& st, const std::vector<StarInput>& stars,
                                 const std::vector<std::vector<double>>& mu, const std::vector<StarMask>& allowed,
                                 std::size_t max_pairings, bool respect_claims, bool require_agreement) {
  VertexSearchResult best;
  const std::vector<Pairing> pairings = rank_pairings(mu, max_pairings, allowed);
  std::size_t sectors = 0;
  for (const StarInput& s : stars) sectors += s.end_of.size();
  const double ceiling = static_cast<double>(sectors);  // m <= 1 per sector
  LoopSearch search(st, stars, respect_claims, require_agreement);
  std::vector<StarChoice> choice;
  for (std::size_t r = 0; r < pairings.size(); ++r) {
    double total = 0.0;
    if (!search.run(pairings[r].half_edge, choice, total)) continue;
    if (!best.found || total > best.m_sum + kScoreEps) {
      best.found = true;
      best.rank = static_cast<int>(r);
      best.mu_sum = pairings[r].score;
      best.m_sum = total;
      best.pairing = pairings[r].half_edge;
      best.stars = choice;
      if (total >= ceiling - kScoreEps) break;  // no later pairing can do better
    }
  }
  return best;
}

/// The search input of every star of v (its sectors' geometry mapped to grid space).
/// Throws TopologyError when a star names a curve end that `ends` lacks.
std::vector<StarInput> star_inputs(const BRep& brep, VertexId v, const std::vector<End>& ends, const GridTransform& xf,
                                   double h) {
  std::vector<StarInput> stars;
  const auto& vstars = brep.vertices[static_cast<std::size_t>(v)].stars;
  const std::vector<StarGeometry> geometry = vertex_star_geometry(brep, v, 0.5 * h);
  for (std::size_t s = 0; s < vstars.size(); ++s) {
    const VertexStar& star = vstars[s];
    StarInput in;
    in.volume = star.volume;
    for (std::size_t i = 0; i < star.curves.size(); ++i) {
      const auto it = std::find_if(ends.begin(), ends.end(), [&](const End& e) {
        return e.curve == star.curves[i] && e.at_start == star.curve_at_start[i];
      });
      if (it == ends.end()) {
        throw TopologyError(fmt::format("vertex {}: its star lists curve {} which does not end at it", v, star.curves[i]));
      }
      in.end_of.push_back(static_cast<int>(it - ends.begin()));
    }
    for (const SurfaceSectorGeometry& sec : geometry[s].sectors) {
      in.surfaces.push_back(sec.surface);
      in.t_g.push_back(xf.vector_to_grid(sec.bisector));
      in.normal.push_back(xf.vector_to_grid(sec.normal));
      in.ideal.push_back(ideal_face_count(sec.theta));
    }
    stars.push_back(std::move(in));
  }
  return stars;
}

/// Claims the chosen half-edges (curves), quarter faces (surfaces) and inside cells (volumes).
/// All or nothing: on a collision everything claimed here is released and false is returned.
bool claim_choice(Embedding& embedding, const NodeState& st, const std::vector<End>& ends, const VertexSearchResult& found) {
  std::vector<GridIndex> new_edges, new_faces, new_cells;
  bool ok = true;
  for (std::size_t i = 0; i < ends.size() && ok; ++i) {
    const GridIndex e = st.edge[static_cast<std::size_t>(found.pairing[i])];
    const bool fresh = embedding.edge_owner(e) == kNone;
    if (!embedding.claim_edge(e, ends[i].curve)) {
      ok = false;
    } else if (fresh) {
      new_edges.push_back(e);
    }
  }
  for (const StarChoice& sc : found.stars) {
    for (const SectorChoice& sec : sc.sectors) {
      for (GridIndex f : sec.grid_faces) {
        if (!ok) break;
        const bool fresh = embedding.face_owner(f) == kNone;
        if (!embedding.claim_face(f, sec.surface)) {
          ok = false;
        } else if (fresh) {
          new_faces.push_back(f);
        }
      }
    }
    for (GridIndex c : sc.inside_cells) {
      if (!ok) break;
      const VolumeId owner = embedding.cell_owner(c);
      if (owner != kNone && owner != sc.volume) {
        ok = false;
      } else if (owner == kNone) {
        embedding.set_cell_owner(c, sc.volume);
        new_cells.push_back(c);
      }
    }
  }
  if (!ok) {
    for (GridIndex e : new_edges) embedding.release_edge(e);
    for (GridIndex f : new_faces) embedding.release_face(f);
    for (GridIndex c : new_cells) embedding.set_cell_owner(c, kNone);
    return false;
  }
  // The octants no star took are outside every volume at this vertex. Decided now, so that a
  // vertex on a neighbouring node cannot take them inside and undo the faces claimed here.
  for (std::size_t o = 0; o < st.cell.size(); ++o) {
    const GridIndex c = st.cell[o];
    if (c != kNoGrid && embedding.cell_owner(c) == kNone) embedding.set_cell_owner(c, kExcluded);
  }
  return true;
}

/// True when the curve runs straight for at least `reach` (model units) from its start
/// (`at_start`) or end: its polyline up to that arc length lies on the line of its first segment
/// (within 1e-6 of `reach`). A curve that bends only further away, like a line that runs into a
/// fillet, leaves its vertex like a straight one.
bool starts_straight(const BRep& brep, const Curve& cu, bool at_start, double reach) {
  const std::size_t n = cu.points.size();
  if (n < 2 || !(reach > 0)) return false;
  auto pt = [&](std::size_t i) { return brep.points[static_cast<std::size_t>(cu.points[at_start ? i : n - 1 - i])]; };
  const Vec3 a = pt(0);
  const Vec3 first = pt(1) - a;
  if (!(first.norm() > 0)) return false;
  const Vec3 u = first.normalized();
  double s = 0.0;
  for (std::size_t i = 1; i < n && s < reach; ++i) {
    const Vec3 seg = pt(i) - pt(i - 1);
    const double l = seg.norm();
    // The point at arc length min(s + l, reach): a segment that crosses `reach` counts up to there.
    const Vec3 q = s + l > reach ? Vec3(pt(i - 1) + seg * ((reach - s) / l)) : pt(i);
    s += l;
    const Vec3 d = q - a;
    if ((d - d.dot(u) * u).norm() > 1e-6 * reach) return false;
  }
  return true;
}

/// Per vertex, whether another vertex lies within two of its cells (then it keeps its nearest node:
/// moving it to a corner in front of its arcs would only trade the arcs' ends for collisions with
/// its neighbours). All false unless `needed`.
std::vector<bool> crowded_vertices(std::span<const Vec3> points, const std::vector<double>& size, bool needed) {
  const std::size_t n = points.size();
  std::vector<bool> crowded(n, false);
  if (!needed || n == 0) return crowded;
  // Buckets of twice the largest cell size at a vertex: every pair within two cells of one of them
  // lies in neighbouring buckets.
  const double bucket = 2.0 * *std::max_element(size.begin(), size.end());
  std::map<std::array<std::int64_t, 3>, std::vector<std::size_t>> buckets;
  auto bucket_of = [&](const Vec3& p) {
    std::array<std::int64_t, 3> b{};
    for (int a = 0; a < 3; ++a) b[static_cast<std::size_t>(a)] = static_cast<std::int64_t>(std::floor(p[a] / bucket));
    return b;
  };
  for (std::size_t v = 0; v < n; ++v) buckets[bucket_of(points[v])].push_back(v);
  for (std::size_t v = 0; v < n; ++v) {
    const auto b = bucket_of(points[v]);
    for (int o = 0; o < 27 && !crowded[v]; ++o) {
      const std::array<std::int64_t, 3> nb{b[0] + o % 3 - 1, b[1] + (o / 3) % 3 - 1, b[2] + o / 9 - 1};
      auto it = buckets.find(nb);
      if (it == buckets.end()) continue;
      for (std::size_t w : it->second)
        if (w != v && (points[w] - points[v]).norm() < 2 * size[v]) crowded[v] = true;
    }
  }
  return crowded;
}

std::string where_text(const Vec3& p) { return fmt::format("({:.6g}, {:.6g}, {:.6g})", p.x(), p.y(), p.z()); }

}  // namespace

// ---------------------------------------------------------------------------------------------------

const CurveEndChoice* VertexEmbedding::find_end(VertexId v, CurveId c, bool at_start) const {
  if (v < 0 || static_cast<std::size_t>(v) >= vertices.size()) return nullptr;
  for (const CurveEndChoice& e : vertices[static_cast<std::size_t>(v)].ends) {
    if (e.curve == c && e.at_start == at_start) return &e;
  }
  return nullptr;
}

std::vector<GridIndex> assign_vertex_nodes(const BaseGrid& grid, std::span<const Vec3> points,
                                           std::span<const std::vector<VertexId>> related, int search_radius,
                                           std::vector<bool>* displaced,
                                           std::span<const std::vector<ArcFront>> fronts) {
  const std::size_t n = points.size();
  if (related.size() != n) {
    throw InvalidInput(fmt::format("assign_vertex_nodes: {} relation lists for {} vertices", related.size(), n));
  }
  if (static_cast<GridIndex>(n) > grid.num_nodes()) {
    throw ResourceError(fmt::format("assign_vertex_nodes: {} vertices do not fit on {} grid nodes", n, grid.num_nodes()));
  }
  if (!fronts.empty() && fronts.size() != n) {
    throw InvalidInput(fmt::format("assign_vertex_nodes: {} front lists for {} vertices", fronts.size(), n));
  }
  std::vector<GridIndex> out(n, kNoGrid);
  std::vector<bool> moved(n, false);
  // The cell size at each vertex (what "a cell" means for its rules).
  std::vector<double> size(n);
  for (std::size_t v = 0; v < n; ++v) size[v] = grid.cell_size(grid.containing_cell(points[v]));
  // Whether node c lies behind the start of v's arc f (see `fronts`).
  auto is_behind = [&](std::size_t v, GridIndex c, const ArcFront& f) {
    const double eps = (1e-9 + f.tolerance) * size[v];
    return (grid.node_position(c) - points[v]).dot(f.direction) < -eps;
  };
  // How many of v's curved curves node c lies behind.
  auto behind = [&](std::size_t v, GridIndex c) {
    if (fronts.empty()) return 0;
    return static_cast<int>(
        std::count_if(fronts[v].begin(), fronts[v].end(), [&](const ArcFront& f) { return is_behind(v, c, f); }));
  };
  // Per curve, how many of its ends the wanted nodes so far lie behind.
  std::map<CurveId, int> ends_behind;
  auto behind_twice = [&](std::size_t v, GridIndex c) {
    return static_cast<int>(std::count_if(fronts[v].begin(), fronts[v].end(), [&](const ArcFront& f) {
      auto it = ends_behind.find(f.curve);
      return f.half_turn && it != ends_behind.end() && it->second > 0 && is_behind(v, c, f);
    }));
  };
  // Step 1: nearest nodes (in front of the vertex's arcs where given); the closest vertex per node
  // keeps it (order: distance, then id).
  std::vector<GridIndex> want(n);
  std::vector<double> d2(n);
  const std::vector<bool> crowded = crowded_vertices(points, size, !fronts.empty());
  // The corners of a cell in the order of their offset bits (x, then y, then z), from the VTK order.
  static constexpr std::array<int, 8> kBitOrder{0, 1, 3, 2, 4, 5, 7, 6};
  for (std::size_t v = 0; v < n; ++v) {
    want[v] = grid.nearest_node(points[v]);
    if (!fronts.empty() && !fronts[v].empty() && !crowded[v]) {
      const auto corners = grid.cell_nodes(grid.containing_cell(points[v]));
      auto key_of = [&](GridIndex c) {
        return std::tuple<int, int, double>{behind(v, c), behind_twice(v, c), dist2(grid, points[v], c)};
      };
      std::tuple<int, int, double> best = key_of(want[v]);
      for (int o : kBitOrder) {
        const GridIndex c = corners[static_cast<std::size_t>(o)];
        const auto key = key_of(c);
        if (key < best) best = key, want[v] = c;
      }
    }
    if (!fronts.empty())
      for (const ArcFront& f : fronts[v])
        if (is_behind(v, want[v], f)) ++ends_behind[f.curve];
    d2[v] = dist2(grid, points[v], want[v]);
  }
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d2[a] < d2[b]; });
  std::unordered_map<GridIndex, VertexId> taken;  // lookups only; never iterated
  std::vector<std::size_t> losers;
  for (std::size_t v : order) {
    if (taken.try_emplace(want[v], static_cast<VertexId>(v)).second) {
      out[v] = want[v];
    } else {
      losers.push_back(v);
    }
  }
  // Step 2: the others take the best free node near their wanted node.
  auto adjacent_unrelated = [&](GridIndex c, std::size_t v) {
    for (GridIndex e : grid.node_edges(c)) {
      auto it = taken.find(grid.other_node(e, c));
      if (it == taken.end()) continue;
      if (!std::binary_search(related[v].begin(), related[v].end(), it->second)) return true;
    }
    return false;
  };
  for (std::size_t v : losers) {
    bool found = false;
    for (std::int64_t r = std::max(search_radius, 1);; r *= 2) {
      std::tuple<int, double, GridIndex> best{4, 0.0, kNoGrid};
      bool covers_grid = false;
      for (GridIndex c : grid.nodes_around(want[v], r, &covers_grid)) {
        if (taken.count(c)) continue;
        const int front = crowded[v] ? 0 : std::min(behind(v, c), 1);
        const std::tuple<int, double, GridIndex> key{(adjacent_unrelated(c, v) ? 2 : 0) + front,
                                                     dist2(grid, points[v], c), c};
        if (std::get<2>(best) == kNoGrid || key < best) best = key;
      }
      if (std::get<2>(best) != kNoGrid) {
        out[v] = std::get<2>(best);
        moved[v] = true;
        taken.emplace(std::get<2>(best), static_cast<VertexId>(v));
        found = true;
        break;
      }
      if (covers_grid) break;
    }
    if (!found) throw ResourceError("assign_vertex_nodes: no free grid node left for a vertex");
  }
  if (displaced) *displaced = std::move(moved);
  return out;
}

EmbedReport embed_vertices(const BRep& brep, const BRepQuery& query, Embedding& embedding, const VertexOptions& options,
                           VertexEmbedding* result) {
  (void)query;
  EmbedReport report;
  const BaseGrid& grid = embedding.grid();
  const GridTransform& xf = grid.transform();
  const Index nv = brep.num_vertices();
  VertexEmbedding local;
  VertexEmbedding& res = result ? *result : local;
  res.vertices.assign(static_cast<std::size_t>(nv), VertexChoice{});
  report_progress(options.progress, kStage, 0.0);

  auto fail = [&](VertexId v, const char* kind, std::string reason, double suggested) {
    report.failures.push_back(
        {EntityRef{Dim::Vertex, v}, kind, brep.vertex_point(v), std::move(reason), suggested});
  };

  // Step (a): nodes for all vertices first (so that step (b) knows every vertex node).
  std::vector<Vec3> points(static_cast<std::size_t>(nv));
  std::vector<std::vector<VertexId>> related(static_cast<std::size_t>(nv));
  for (VertexId v = 0; v < nv; ++v) points[static_cast<std::size_t>(v)] = xf.to_grid(brep.vertex_point(v));
  for (const Curve& c : brep.curves) {
    if (c.start != kNone && c.end != kNone && c.start != c.end) {
      related[static_cast<std::size_t>(c.start)].push_back(c.end);
      related[static_cast<std::size_t>(c.end)].push_back(c.start);
    }
  }
  for (auto& r : related) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  // The directions the curved curves leave each vertex in (straight ones need none). Where the
  // polylines are the model itself (triangle-mesh input, no tessellation), a curve that leaves a
  // vertex straight for 4 cells and bends only further on counts as straight there. A CAD curve's
  // polyline only approximates a smooth curve, arc or B-spline, whose closest point from a node
  // behind the vertex lies past the curve's end; CAD curves keep the rule (docs/embedding.md).
  const bool exact_polylines = !(brep.info.tessellation_deflection > 0.0);
  std::vector<std::vector<ArcFront>> fronts(static_cast<std::size_t>(nv));
  // The cell size at each vertex.
  auto size_at = [&](VertexId v) { return grid.cell_size(grid.containing_cell(points[static_cast<std::size_t>(v)])); };
  for (CurveId c = 0; c < brep.num_curves(); ++c) {
    const Curve& cu = brep.curves[static_cast<std::size_t>(c)];
    if (cu.start == kNone || curve_is_straight(brep, cu)) continue;
    for (const bool at_start : {true, false}) {
      const VertexId v = at_start ? cu.start : cu.end;
      const double h = size_at(v);
      if (exact_polylines && starts_straight(brep, cu, at_start, 4.0 * h)) continue;  // no arc start at v
      const Vec3 t = xf.vector_to_grid(curve_end_geometry(brep, c, at_start, 0.5 * h).direction);
      // Less than half a turn (with 0.1 pi to spare): a quarter cell behind still counts as in front.
      const bool half_turn = curve_turning(brep, cu) >= 0.9 * M_PI;
      if (t.norm() > 0)
        fronts[static_cast<std::size_t>(v)].push_back({t.normalized(), c, half_turn ? 0.0 : 0.25, half_turn});
    }
  }
  std::vector<bool> displaced;
  const std::vector<GridIndex> nodes =
      assign_vertex_nodes(grid, points, related, options.collision_search_radius, &displaced, fronts);
  Index moved = 0;
  for (VertexId v = 0; v < nv; ++v) {
    VertexChoice& vc = res.vertices[static_cast<std::size_t>(v)];
    vc.displaced = displaced[static_cast<std::size_t>(v)];
    moved += vc.displaced ? 1 : 0;
    const GridIndex node = nodes[static_cast<std::size_t>(v)];
    if (embedding.claim_node(node, v)) {
      vc.node = node;
    } else {
      vc.status = VertexStatus::NoNode;
      fail(v, "collision",
           fmt::format("the grid node chosen for vertex {} is owned by vertex {}", v, embedding.node_owner(node)),
           0.5 * grid.node_size(node));
    }
  }
  if (moved > 0) {
    report.notes.push_back(fmt::format("vertex embedding: {} vertices moved to a free node by collision resolution", moved));
  }

  // Steps (b)-(e) per vertex, in id order.
  for (VertexId v = 0; v < nv; ++v) {
    report_progress(options.progress, kStage, static_cast<double>(v) / std::max<double>(nv, 1));
    VertexChoice& vc = res.vertices[static_cast<std::size_t>(v)];
    if (vc.node == kNoGrid) continue;
    const std::vector<End> ends = curve_ends(brep, v);
    for (const End& e : ends) vc.ends.push_back({e.curve, e.at_start, -1, kNoGrid, 0.0});
    if (ends.empty()) {
      vc.status = VertexStatus::NoCurves;
      report.notes.push_back(fmt::format("vertex {} ends no curve: only its node is embedded", v));
      continue;
    }
    const NodeState st = node_state(embedding, vc.node);
    if (static_cast<int>(ends.size()) > st.star.num_half_edges()) {
      vc.status = VertexStatus::Valence;
      fail(v, "valence",
           grid.adaptive()
               ? fmt::format("vertex {} has {} curve ends but its grid node has only {} edges", v, ends.size(),
                             st.star.num_half_edges())
               : fmt::format("vertex {} has {} curve ends but a Cartesian grid node has only 6 edges", v, ends.size()),
           0.0);
      continue;
    }
    const double h = grid.node_size(vc.node);

    // Step (b): geometry (facets, model units -> grid space) and mu per curve end and half-edge.
    const Vec3 node_pos = grid.node_position(vc.node);
    std::vector<Vec3> directions;
    for (const NodeStar::HalfEdge& he : st.star.half_edges()) directions.push_back(he.direction);
    std::vector<std::vector<double>> mu(ends.size());
    for (std::size_t i = 0; i < ends.size(); ++i) {
      const CurveEndGeometry g = curve_end_geometry(brep, ends[i].curve, ends[i].at_start, 0.5 * h);
      mu[i] = half_edge_mu(directions, node_pos, h, xf.vector_to_grid(g.direction), xf.to_grid(g.point));
    }
    auto allowed_masks = [&](bool respect) {
      std::vector<StarMask> allowed(ends.size(), 0);
      for (std::size_t i = 0; i < ends.size(); ++i) {
        const Curve& cu = brep.curves[static_cast<std::size_t>(ends[i].curve)];
        const VertexId other = ends[i].at_start ? cu.end : cu.start;
        for (int he = 0; he < st.star.num_half_edges(); ++he) {
          const auto u = static_cast<std::size_t>(he);
          if (st.edge[u] == kNoGrid) continue;
          if (respect && st.edge_owner[u] != kNone && st.edge_owner[u] != ends[i].curve) continue;
          if (respect && st.far_owner[u] != kNone && st.far_owner[u] != other) continue;
          allowed[i] |= bit(he);
        }
        // A curve whose other vertex sits on an adjacent node, and the only curve between the two
        // vertices: its chain is the one grid edge between them, so that edge is the only choice.
        const auto joining = std::count_if(ends.begin(), ends.end(), [&](const End& e) {
          const Curve& c2 = brep.curves[static_cast<std::size_t>(e.curve)];
          return (e.at_start ? c2.end : c2.start) == other;
        });
        if (respect && other != v && joining == 1) {
          StarMask direct = 0;
          for (int he = 0; he < st.star.num_half_edges(); ++he)
            if (st.far_owner[static_cast<std::size_t>(he)] == other) direct = bit(he);
          if ((allowed[i] & direct) != 0) allowed[i] = direct;
        }
      }
      return allowed;
    };
    const std::vector<StarInput> stars = star_inputs(brep, v, ends, xf, h);

    // Step (c): the best face loops over the best pairings; then classify a failure.
    // Loops whose inside disagrees with the surface normals are taken only when no other exists.
    VertexSearchResult found = search_vertex(st, stars, mu, allowed_masks(true), options.max_pairings, true, true);
    if (!found.found) found = search_vertex(st, stars, mu, allowed_masks(true), options.max_pairings, true, false);
    if (!found.found) {
      const VertexSearchResult relaxed =
          search_vertex(st, stars, mu, allowed_masks(false), options.max_pairings, false, false);
      if (relaxed.found) {
        vc.status = VertexStatus::Collision;
        fail(v, "collision",
             fmt::format("vertex {}: every face loop at its grid node needs grid edges, faces or cells already "
                         "owned by nearby entities",
                         v),
             0.5 * h);
      } else {
        vc.status = VertexStatus::NoFaceLoop;
        fail(v, "no face loop",
             fmt::format("vertex {}: none of the {} best curve-edge pairings admits a closed loop of grid faces "
                         "matching its surfaces",
                         v, options.max_pairings),
             0.5 * h);
      }
      continue;
    }

    // Steps (d)/(e): claim edges, faces and cells (all or nothing).
    if (!claim_choice(embedding, st, ends, found)) {
      vc.status = VertexStatus::Collision;
      fail(v, "collision", fmt::format("vertex {}: its face loop collides with grid entities claimed by its own stars", v),
           0.5 * h);
      continue;
    }
    vc.status = VertexStatus::Embedded;
    vc.pairing_rank = found.rank;
    vc.mu_sum = found.mu_sum;
    vc.m_sum = found.m_sum;
    for (std::size_t i = 0; i < ends.size(); ++i) {
      const int he = found.pairing[i];
      vc.ends[i].half_edge = he;
      vc.ends[i].grid_edge = st.edge[static_cast<std::size_t>(he)];
      vc.ends[i].mu = mu[i][static_cast<std::size_t>(he)];
    }
    vc.stars = std::move(found.stars);
    for (const StarChoice& sc : vc.stars) {
      if (!sc.normals_agree) {
        report.notes.push_back(fmt::format(
            "vertex {} at {}: the inside octants of volume {} disagree with the surface normals", v,
            where_text(brep.vertex_point(v)), sc.volume));
      }
    }
  }
  const auto embedded = std::count_if(res.vertices.begin(), res.vertices.end(),
                                      [](const VertexChoice& c) { return c.status == VertexStatus::Embedded; });
  report.notes.push_back(fmt::format("vertex embedding: {} of {} vertices embedded", embedded, nv));
  report_progress(options.progress, kStage, 1.0);
  return report;
}

}  // namespace hexembed
