#include "hexembed/embed/curve_paths.hpp"

#include "hexembed/brep/half_turn.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/embed/surfaces.hpp"

#include <functional>

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>
#include <queue>
#include <set>
#include <unordered_map>
#include <unordered_set>

namespace hexembed {

namespace {

/// Geometry of one curve as the search needs it, with memoised closest-point queries.
/// Per curve: for a straight curve, the direction past its rim (`rim_outward`, model space) on each
/// surface it bounds that turns by half a turn (a half cylinder's generator); none for other
/// curves. A chain node there overhangs the surface, and a projection onto the trimmed surface
/// from there lands on its far side (docs/embedding.md). Each surface's facets are measured once,
/// and only for surfaces such a curve bounds.
std::vector<std::vector<Vec3>> half_turn_rims(const BRep& brep) {
  std::vector<std::vector<Vec3>> out(static_cast<std::size_t>(brep.num_curves()));
  std::map<SurfaceId, SurfaceFacets> facets_of;
  for (CurveId c = 0; c < brep.num_curves(); ++c) {
    const Curve& cu = brep.curves[static_cast<std::size_t>(c)];
    if (cu.points.size() != 2 || cu.start == kNone || cu.start == cu.end) continue;
    const Index pa = cu.points.front(), pb = cu.points.back();
    for (SurfaceId s : cu.surfaces) {
      const Surface& su = brep.surfaces[static_cast<std::size_t>(s)];
      auto it = facets_of.find(s);
      if (it == facets_of.end()) it = facets_of.emplace(s, surface_facets(brep, s)).first;
      const SurfaceFacets& facets = it->second;
      if (!facets.half_turn) continue;
      for (std::size_t k = 0; k < su.triangles.size(); ++k) {
        const Triangle& t = su.triangles[k];
        if (std::count(t.begin(), t.end(), pa) && std::count(t.begin(), t.end(), pb) && !facets.normals[k].isZero()) {
          out[static_cast<std::size_t>(c)].push_back(rim_outward(brep, su, facets, k, pa, pb));
          break;
        }
      }
    }
  }
  return out;
}

class CurveField {
 public:
  /// `rims`: the curve's entry of `half_turn_rims` (none: no rim rule).
  CurveField(const BRepQuery& q, const BaseGrid& g, CurveId c, std::vector<Vec3> rims = {})
      : query_(q), grid_(g), curve_(c), rims_(std::move(rims)) {
    length_ = curve_length(q.brep(), c);
  }
  /// Whether a grid node lies past the rim of a half-turn surface this (straight) curve bounds.
  bool past_rim(GridIndex n) {
    if (rims_.empty()) return false;
    const CurvePoint& p = node(n);
    const Vec3 off = grid_.transform().to_model(grid_.node_position(n)) - p.point;
    const double h = grid_.node_size(n);
    return std::any_of(rims_.begin(), rims_.end(), [&](const Vec3& w) { return off.dot(w) > 1e-9 * h; });
  }
  double length() const { return length_; }
  /// Closest point on the curve to a grid-space point (distance in model units = grid units).
  CurvePoint at(const Vec3& grid_point) const {
    return query_.closest_on_curve(curve_, grid_.transform().to_model(grid_point));
  }
  const CurvePoint& node(GridIndex n) {
    auto it = nodes_.find(n);
    if (it != nodes_.end()) return it->second;
    return nodes_.emplace(n, at(grid_.node_position(n))).first->second;
  }
  const CurvePoint& edge(GridIndex e) {
    auto it = edges_.find(e);
    if (it != edges_.end()) return it->second;
    return edges_.emplace(e, at(grid_.edge_midpoint(e))).first->second;
  }
  Vec3 tangent_in_grid(const CurvePoint& p) const { return grid_.transform().vector_to_grid(p.tangent); }

 private:
  const BRepQuery& query_;
  const BaseGrid& grid_;
  CurveId curve_;
  std::vector<Vec3> rims_;  ///< model space: past the rim of each half-turn surface (rim_outward)
  double length_ = 0;
  std::unordered_map<GridIndex, CurvePoint> nodes_, edges_;
};

/// One curve's search problem.
struct Endpoints {
  GridIndex start_node = kNoGrid;  ///< vertex node (or chosen start node of a vertex-less closed curve)
  GridIndex end_node = kNoGrid;
  GridIndex source = kNoGrid;      ///< far node of the start edge
  GridIndex target = kNoGrid;      ///< far node of the end edge (== end_node for a vertex-less closed curve)
  GridIndex start_edge = kNoGrid;  ///< start_node -> source
  GridIndex end_edge = kNoGrid;    ///< target -> end_node (kNoGrid: any, vertex-less closed curve)
};

/// Whether travelling along edge `in` into node n and on along edge `out` is a change of direction
/// (the chain turns at n; the two edges are not in line).
bool turns(const BaseGrid& grid, GridIndex in, GridIndex n, GridIndex out) {
  return -grid.edge_direction(in, n).dot(grid.edge_direction(out, n)) < 1.0 - 1e-9;
}

/// Owned edges of curve c at node n (in `BaseGrid::node_edges` order).
std::vector<GridIndex> owned_edges(const Embedding& emb, GridIndex n, CurveId c) {
  std::vector<GridIndex> out;
  for (GridIndex e : emb.grid().node_edges(n))
    if (emb.edge_owner(e) == c) out.push_back(e);
  return out;
}

/// The cost of the chain taking grid edge e from node n, before any turn:
/// 1 + distance_weight (d/h)^2 + alignment_weight (1 - V_M . V_G), with d the distance of the
/// edge's midpoint from the curve, h the cell size at the edge and V_G the curve's tangent there
/// (eq. 1's terms).
double edge_cost(const BaseGrid& grid, CurveField& field, GridIndex n, GridIndex e, const CurvePathOptions& o) {
  const CurvePoint& pe = field.edge(e);
  const double align = grid.edge_direction(e, n).dot(field.tangent_in_grid(pe));  // V_M . V_G of eq. 1
  const double dn = pe.distance / grid.edge_size(e);
  const double rim = field.past_rim(grid.other_node(e, n)) ? o.rim_weight : 0.0;
  return 1.0 + o.distance_weight * dn * dn + o.alignment_weight * (1.0 - align) + rim;
}

/// The search: shortest path over (node, incoming direction) states from `source` to `target`.
/// Returns the node sequence source..target (empty when none); then `stuck` (optional) gets the
/// point of the curve (model units) nearest the node the search got farthest along the curve to.
std::vector<GridIndex> search(const BaseGrid& grid, CurveField& field, const Endpoints& ends,
                              const std::unordered_set<GridIndex>& blocked, double tube_cells, bool closed_no_vertex,
                              const std::function<bool(GridIndex)>& edge_allowed, const CurvePathOptions& o,
                              Vec3* stuck = nullptr) {
  const double len = field.length();
  // Progress along the curve. A vertex-less closed curve starts and ends at one node; its arc
  // length is counted from that node's closest point, which may lie just before or just after the
  // curve's first point, so that the chain goes once around without crossing the origin anywhere
  // but at its last step.
  const double origin = closed_no_vertex ? field.node(ends.target).arc_length : 0.0;
  auto progress = [&](GridIndex n) {
    const double s = field.node(n).arc_length;
    if (!closed_no_vertex) return s;
    const double t = s - origin;
    return t < 0.0 ? t + len : t;
  };
  // A state: a node and the edge the chain came in by, keyed node * 32 + the edge's travel code
  // (BaseGrid::travel_code); queue ties go to the smaller key.
  using Key = std::int64_t;
  auto key = [&](GridIndex n, GridIndex in) { return n * 32 + grid.travel_code(in, n); };
  std::unordered_map<Key, double> dist;
  std::unordered_map<Key, Key> parent;
  using Item = std::tuple<double, Key, GridIndex>;  // cost, state, the edge it came in by
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  const Key k0 = key(ends.source, ends.start_edge);
  dist[k0] = 0;
  pq.emplace(0.0, k0, ends.start_edge);
  Key best_end = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  GridIndex farthest = ends.source;  // the expanded node farthest along the curve
  double farthest_s = -1.0;
  std::size_t expanded = 0;
  const std::size_t max_expanded = 4'000'000;
  while (!pq.empty()) {
    auto [cost, k, in] = pq.top();
    pq.pop();
    if (cost > dist[k] || cost >= best_cost) continue;
    if (++expanded > max_expanded) break;
    const GridIndex n = k / 32;
    const double s_here = progress(n);
    if (s_here > farthest_s) farthest_s = s_here, farthest = n;
    // Reaching the target: add the turn into the fixed end edge.
    if (n == ends.target && k != k0) {
      const bool turn = ends.end_edge != kNoGrid && turns(grid, in, n, ends.end_edge);
      const double total = cost + (turn ? o.turn_weight : 0.0);
      if (total < best_cost) best_cost = total, best_end = k;
      continue;
    }
    if (n == ends.target && ends.source == ends.target) {
      best_cost = cost, best_end = k;
      continue;
    }
    const double h = grid.node_size(n);
    for (GridIndex e : grid.node_edges(n)) {
      if (e == in) continue;  // no immediate reversal
      const GridIndex m = grid.other_node(e, n);
      const bool is_target = m == ends.target;
      if (!is_target && blocked.count(m)) continue;
      if (m == ends.source) continue;
      const CurvePoint& pm = field.node(m);
      if (!is_target && pm.distance > tube_cells * grid.node_size(m)) continue;
      // Progress along the curve: no going back, no jumps (closest points far apart on the curve);
      // the step onto a closed curve's start node closes the turn.
      const double ds = (closed_no_vertex && is_target ? len : progress(m)) - s_here;
      if (ds < -0.75 * h || ds > 3.0 * h) continue;
      if (edge_allowed && !edge_allowed(e)) continue;
      const double c = edge_cost(grid, field, n, e, o) + (turns(grid, in, n, e) ? o.turn_weight : 0.0);
      const Key km = key(m, e);
      const double nc = cost + c;
      auto it = dist.find(km);
      if (it == dist.end() || nc < it->second) {
        dist[km] = nc;
        parent[km] = k;
        pq.emplace(nc, km, e);
      }
    }
  }
  std::vector<GridIndex> nodes;
  if (best_end < 0) {
    if (stuck) *stuck = field.node(farthest).point;
    return nodes;
  }
  for (Key k = best_end;; k = parent.at(k)) {
    nodes.push_back(k / 32);
    if (k == k0) break;
  }
  std::reverse(nodes.begin(), nodes.end());
  return nodes;
}

}  // namespace

std::vector<GridIndex> vertex_nodes(const BRep& brep, const Embedding& embedding) {
  std::vector<GridIndex> out(static_cast<std::size_t>(brep.num_vertices()), kNoGrid);
  for (const auto& [n, v] : embedding.sorted_nodes())
    if (v >= 0 && v < brep.num_vertices()) out[static_cast<std::size_t>(v)] = n;
  return out;
}

namespace {

/// The volume of cell c for the junction test: kNone for outside (no cell, excluded, undecided).
VolumeId side_of(const Embedding& embedding, GridIndex c) {
  if (c == kNoGrid) return kNone;
  const VolumeId v = embedding.cell_owner(c);
  return v >= 0 ? v : kNone;
}

}  // namespace

bool separates_all(const Embedding& embedding, GridIndex edge,
                   const std::vector<std::pair<VolumeId, VolumeId>>& pairs) {
  const EdgeRing cells = embedding.grid().edge_cells(edge);
  const std::size_t k = cells.size();
  FixedList<VolumeId, kMaxEdgeRing> side;
  for (GridIndex c : cells) side.push_back(side_of(embedding, c));
  for (const auto& [a, b] : pairs) {
    bool found = false;
    for (std::size_t q = 0; q < k && !found; ++q) {
      const VolumeId x = side[q], y = side[(q + 1) % k];
      found = std::min(x, y) == a && std::max(x, y) == b;
    }
    if (!found) return false;
  }
  return true;
}

namespace {

/// The edges curve c's chain may use: with `on_boundary`, those on the boundary of the cells
/// labelled so far (the volume of the curve's first surface on one side) that lie where every pair
/// of volumes the curve's surfaces separate meets. Empty (anything goes) without it.
std::function<bool(GridIndex)> chain_edge_rule(const BRep& brep, const Embedding& embedding, CurveId c,
                                               bool on_boundary) {
  const Curve& cv = brep.curves[static_cast<std::size_t>(c)];
  if (!on_boundary || cv.surfaces.empty()) return {};
  const Surface& s0 = brep.surfaces[static_cast<std::size_t>(cv.surfaces[0])];
  const VolumeId v = s0.inner != kNone ? s0.inner : s0.outer;
  // The pairs of volumes the curve's surfaces separate (kNone: outside). In an assembly a curve
  // where three or four volumes meet must lie where all of them meet, not merely on one volume's
  // boundary: a chain beside the junction lets the front of one surface run past the curve onto
  // the next (section 6).
  std::vector<std::pair<VolumeId, VolumeId>> pairs;
  for (SurfaceId sid : cv.surfaces) {
    const Surface& sf = brep.surfaces[static_cast<std::size_t>(sid)];
    pairs.emplace_back(std::min(sf.inner, sf.outer), std::max(sf.inner, sf.outer));
  }
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  return [&embedding, v, pairs](GridIndex edge) {
    int first = 0, count = 0;
    if (!boundary_run(embedding, edge, v, &first, &count)) return false;
    return separates_all(embedding, edge, pairs);
  };
}

/// The start of a vertex-less closed curve's chain (section 4.2: closed curves): a grid edge from
/// a node n0 near the curve's first point to its neighbour `source`, which the search leaves from
/// and comes back to n0 at the end. The edge must be one the chain may use (`chain_edge_rule`),
/// both nodes free, and the step must go forward along the curve (by at most 3 cells), so that the
/// search, which counts arc length from n0, goes once around.
/// First tried: the node nearest the first point, leaving along the grid direction that best
/// matches the curve there (eq. 1's V_M . V_G); when that edge is not usable, the best of the edges
/// at the 27 nodes around it by the search's own `edge_cost` plus the distance term of n0.
/// Fills `e`; false when none is usable.
bool closed_curve_start(const BRepQuery& query, const Embedding& embedding, CurveId c,
                        const std::unordered_set<GridIndex>& blocked, const CurvePathOptions& o, Endpoints& e) {
  const BRep& brep = query.brep();
  const BaseGrid& grid = embedding.grid();
  const Curve& cv = brep.curves[static_cast<std::size_t>(c)];
  CurveField field(query, grid, c);
  const double len = field.length();
  const std::function<bool(GridIndex)> allowed = chain_edge_rule(brep, embedding, c, o.on_boundary);
  auto usable = [&](GridIndex n0, GridIndex edge) {
    const GridIndex m = grid.other_node(edge, n0);
    if (blocked.count(n0) || blocked.count(m)) return false;
    if (allowed && !allowed(edge)) return false;
    double gap = field.node(m).arc_length - field.node(n0).arc_length;
    if (gap < -0.5 * len) gap += len;
    if (gap > 0.5 * len) gap -= len;
    return gap > 0.0 && gap <= 3.0 * grid.node_size(n0);
  };
  auto take = [&](GridIndex n0, GridIndex edge) {
    e.start_node = e.end_node = e.target = n0;
    e.start_edge = edge;
    e.source = grid.other_node(edge, n0);
  };
  const Vec3 p0 = grid.transform().to_grid(brep.points[static_cast<std::size_t>(cv.points[0])]);
  const Vec3 p1 = grid.transform().to_grid(brep.points[static_cast<std::size_t>(cv.points[1])]);
  const GridIndex near = grid.nearest_node(p0);
  GridIndex best = kNoGrid;
  double best_dot = 0.0;
  for (GridIndex edge : grid.node_edges(near)) {
    const double dot = grid.edge_direction(edge, near).dot(p1 - p0);
    if (best == kNoGrid || dot > best_dot) best = edge, best_dot = dot;
  }
  if (best != kNoGrid && usable(near, best)) {
    take(near, best);
    return true;
  }
  // The best usable edge at the nodes of the cells around `near` (ties: node id, then travel code).
  std::tuple<double, GridIndex, int> pick{std::numeric_limits<double>::infinity(), kNoGrid, -1};
  GridIndex pick_edge = kNoGrid;
  for (GridIndex n0 : grid.nodes_around(near, 1)) {
    for (GridIndex edge : grid.node_edges(n0)) {
      if (!usable(n0, edge)) continue;
      const double dn0 = field.node(n0).distance / grid.node_size(n0);  // n0 is the chain's node too
      const double cost = o.distance_weight * dn0 * dn0 + edge_cost(grid, field, n0, edge, o);
      const std::tuple<double, GridIndex, int> key{cost, n0, grid.travel_code(edge, grid.other_node(edge, n0))};
      if (key < pick) pick = key, pick_edge = edge;
    }
  }
  if (pick_edge == kNoGrid) return false;
  take(std::get<1>(pick), pick_edge);
  return true;
}

}  // namespace

EmbedReport embed_curve_paths(const BRepQuery& query, Embedding& embedding, CurveEmbedding& out,
                              const CurvePathOptions& options) {
  const BRep& brep = query.brep();
  const BaseGrid& grid = embedding.grid();
  EmbedReport report;
  out.paths.assign(static_cast<std::size_t>(brep.num_curves()), {});
  const std::vector<GridIndex> vnode = vertex_nodes(brep, embedding);
  const std::vector<std::vector<Vec3>> rims = half_turn_rims(brep);

  // Step 1: the end edges of every curve (from the vertex stage), reserved before any search so that
  // no curve's path runs through another curve's first or last node.
  std::vector<Endpoints> ends(static_cast<std::size_t>(brep.num_curves()));
  std::vector<bool> usable(static_cast<std::size_t>(brep.num_curves()), true);
  std::unordered_set<GridIndex> blocked;  // nodes of vertices and of curve paths (collision-free)
  for (GridIndex n : vnode)
    if (n != kNoGrid) blocked.insert(n);
  // Where each curve's last failed search got stuck (model units); failures elsewhere name the
  // curve's middle point.
  std::vector<std::optional<Vec3>> stuck_at(static_cast<std::size_t>(brep.num_curves()));
  auto fail = [&](CurveId c, const std::string& kind, const std::string& reason) {
    const Curve& cv = brep.curves[static_cast<std::size_t>(c)];
    EntityDiagnostic d;
    d.entity = {Dim::Curve, c};
    d.kind = kind;
    const auto& stuck = stuck_at[static_cast<std::size_t>(c)];
    d.where = stuck ? *stuck : brep.points[static_cast<std::size_t>(cv.points[cv.points.size() / 2])];
    d.reason = reason;
    d.suggested_cell_size = 0.5 * grid.cell_size(grid.containing_cell(grid.transform().to_grid(d.where)));
    report.failures.push_back(d);
    usable[static_cast<std::size_t>(c)] = false;
  };
  for (CurveId c = 0; c < brep.num_curves(); ++c) {
    const Curve& cv = brep.curves[static_cast<std::size_t>(c)];
    Endpoints& e = ends[static_cast<std::size_t>(c)];
    if (cv.start == kNone) {
      if (!closed_curve_start(query, embedding, c, blocked, options, e)) {
        fail(c, "collision",
             "no free grid edge near this closed curve's first point lies on the boundary where its chain must run");
        continue;
      }
      blocked.insert(e.start_node);
      blocked.insert(e.source);
      continue;
    }
    const GridIndex ns = vnode[static_cast<std::size_t>(cv.start)], ne = vnode[static_cast<std::size_t>(cv.end)];
    if (ns == kNoGrid || ne == kNoGrid) {
      fail(c, "vertex not embedded", fmt::format("its {} vertex has no grid node", ns == kNoGrid ? "start" : "end"));
      continue;
    }
    std::vector<GridIndex> ds = owned_edges(embedding, ns, c);
    std::vector<GridIndex> de = owned_edges(embedding, ne, c);
    GridIndex sd = kNoGrid, ed = kNoGrid;  // the owned edges at the vertex nodes
    if (cv.start == cv.end) {
      // Both ends at one vertex: the edge that best follows the curve's first segment starts it.
      if (ds.size() != 2) {
        fail(c, "vertex not embedded", "its vertex did not pair two grid edges with this closed curve");
        continue;
      }
      const Vec3 t0 = grid.transform().vector_to_grid(brep.points[static_cast<std::size_t>(cv.points[1])] -
                                                      brep.points[static_cast<std::size_t>(cv.points[0])]);
      const bool first = grid.edge_direction(ds[0], ns).dot(t0) >= grid.edge_direction(ds[1], ns).dot(t0);
      sd = first ? ds[0] : ds[1];
      ed = first ? ds[1] : ds[0];
    } else {
      if (ds.size() != 1 || de.size() != 1) {
        fail(c, "vertex not embedded", "a vertex of this curve did not pair exactly one grid edge with it");
        continue;
      }
      sd = ds[0];
      ed = de[0];
    }
    e.start_node = ns;
    e.end_node = ne;
    e.start_edge = sd;
    e.source = grid.other_node(sd, ns);
    e.target = grid.other_node(ed, ne);
    e.end_edge = ed;
  }
  // Reserve every curve's first and last far nodes; two curves wanting the same one collide.
  std::unordered_map<GridIndex, CurveId> reserved;
  for (CurveId c = 0; c < brep.num_curves(); ++c) {
    if (!usable[static_cast<std::size_t>(c)]) continue;
    const Endpoints& e = ends[static_cast<std::size_t>(c)];
    for (GridIndex n : {e.source, e.target}) {
      if (n == e.start_node || n == e.end_node) continue;  // a one-edge curve ends on a vertex node
      auto [it, fresh] = reserved.try_emplace(n, c);
      if (!fresh && it->second != c) {
        fail(c, "collision", fmt::format("its first or last grid edge meets curve {} at the same node", it->second));
        break;
      }
    }
  }
  for (const auto& [n, c] : reserved)
    if (usable[static_cast<std::size_t>(c)]) blocked.insert(n);

  // Step 2: shortest paths, shortest curves first (they have the fewest alternatives); blocked curves
  // are retried after the others in a wider tube (the paper's "changing the order").
  std::vector<CurveId> order(static_cast<std::size_t>(brep.num_curves()));
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> lengths(order.size());
  for (CurveId c = 0; c < brep.num_curves(); ++c) lengths[static_cast<std::size_t>(c)] = curve_length(brep, c);
  std::stable_sort(order.begin(), order.end(), [&](CurveId a, CurveId b) {
    return lengths[static_cast<std::size_t>(a)] < lengths[static_cast<std::size_t>(b)];
  });
  std::unordered_map<GridIndex, CurveId> node_curve;  // nodes this stage blocked -> their curve
  std::size_t done = 0;
  // Routes curve c in a tube of `tube` cells; on success claims its edges and blocks its nodes.
  auto route = [&](CurveId c, double tube) -> bool {
    report_progress(options.progress, "curves",
                    static_cast<double>(done) / static_cast<double>(std::max<std::size_t>(1, order.size())));
    const Curve& cv = brep.curves[static_cast<std::size_t>(c)];
    const Endpoints& e = ends[static_cast<std::size_t>(c)];
    const bool closed_no_vertex = cv.start == kNone;
    CurvePath path;
    if (!closed_no_vertex && e.source == e.end_node) {
      path.nodes = {e.start_node, e.end_node};  // one grid edge
    } else {
      CurveField field(query, grid, c, rims[static_cast<std::size_t>(c)]);
      std::unordered_set<GridIndex> mine = blocked;
      mine.erase(e.source);
      mine.erase(e.target);
      const std::function<bool(GridIndex)> allowed = chain_edge_rule(brep, embedding, c, options.on_boundary);
      Vec3 stuck = Vec3::Zero();
      const std::vector<GridIndex> mid = search(grid, field, e, mine, tube, closed_no_vertex, allowed, options, &stuck);
      if (mid.empty()) {
        stuck_at[static_cast<std::size_t>(c)] = stuck;
        return false;
      }
      path.nodes.push_back(e.start_node);
      path.nodes.insert(path.nodes.end(), mid.begin(), mid.end());
      if (!closed_no_vertex) path.nodes.push_back(e.end_node);
    }
    for (std::size_t i = 0; i + 1 < path.nodes.size(); ++i) {
      const GridIndex edge = grid.edge_between(path.nodes[i], path.nodes[i + 1]);
      path.edges.push_back(edge);
      embedding.claim_edge(edge, c);
    }
    for (GridIndex n : path.nodes) {
      if (blocked.insert(n).second) node_curve.emplace(n, c);
    }
    out.paths[static_cast<std::size_t>(c)] = std::move(path);
    ++done;
    return true;
  };
  // Rips curve c's chain up again (its vertex half-edges and reserved end nodes stay).
  auto unroute = [&](CurveId c) {
    CurvePath& path = out.paths[static_cast<std::size_t>(c)];
    const Endpoints& e = ends[static_cast<std::size_t>(c)];
    const bool has_vertices = brep.curves[static_cast<std::size_t>(c)].start != kNone;
    for (std::size_t i = 0; i < path.edges.size(); ++i) {
      const bool vertex_edge = has_vertices && (i == 0 || i + 1 == path.edges.size());
      if (!vertex_edge) embedding.release_edge(path.edges[i]);
    }
    for (GridIndex n : path.nodes) {
      auto it = node_curve.find(n);
      if (it == node_curve.end() || it->second != c || n == e.source || n == e.target || n == e.start_node) continue;
      node_curve.erase(it);
      blocked.erase(n);
    }
    path = {};
    --done;
  };

  // Step 3: a first pass in order; then each blocked curve is routed again in a wider tube after
  // ripping up the curves whose chains run through its tube (routed again after it).
  std::vector<CurveId> pending;
  for (CurveId c : order)
    if (usable[static_cast<std::size_t>(c)] && !route(c, options.tube_cells)) pending.push_back(c);
  std::map<CurveId, int> ripups;
  for (int round = 0; round <= options.widenings && !pending.empty(); ++round) {
    const double tube = options.tube_cells + round;
    std::vector<CurveId> still;
    for (CurveId c : pending) {
      if (!out.paths[static_cast<std::size_t>(c)].empty()) continue;
      if (route(c, tube)) continue;
      // Who is in the way: routed curves with a node within the tube of c.
      CurveField field(query, grid, c);
      std::set<CurveId> blockers;
      for (const auto& [n, d] : node_curve) {
        if (d != c && !blockers.count(d) && ripups[d] < 3 && field.node(n).distance <= tube * grid.node_size(n))
          blockers.insert(d);
      }
      for (CurveId d : blockers) {
        ++ripups[d];
        unroute(d);
      }
      const bool ok = route(c, tube);
      for (CurveId d : blockers)
        if (!route(d, tube)) still.push_back(d);
      if (!ok) still.push_back(c);
    }
    std::sort(still.begin(), still.end());
    still.erase(std::unique(still.begin(), still.end()), still.end());
    pending = std::move(still);
  }
  for (CurveId c : pending) {
    fail(c, "blocked path",
         fmt::format("no collision-free chain of grid edges follows it within {:.3g} cells (other entities take the "
                     "nodes near it: a feature thinner than a cell)",
                     options.tube_cells + options.widenings));
  }
  std::sort(report.failures.begin(), report.failures.end(),
            [](const EntityDiagnostic& a, const EntityDiagnostic& b) { return a.entity.id < b.entity.id; });
  report_progress(options.progress, "curves", 1.0);
  return report;
}

}  // namespace hexembed
