// The size field: samples of every measurement, merged per entity, octave and cube (size_field.hpp).

#include "hexembed/brep/size_field.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/half_turn.hpp"
#include "hexembed/brep/probes.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/core/errors.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <map>
#include <tuple>
#include <utility>

namespace hexembed {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kQuarterTurn = 0.5 * kPi;
/// Turns below this (radians) are taken as straight: a radius over 1000 segment lengths.
constexpr double kStraight = 1e-3;

/// The kinds, indices into `size_kinds()`.
enum Kind : int {
  kShortCurve,
  kCurveTurning,
  kNarrowSurface,
  kSurfaceTurning,
  kThinWall,
  kNarrowGap,
  kCloseVertices,
  kVertexNearCurve,
};

/// One measurement: a feature size, where it was measured, the entities, and the box it covers.
struct Sample {
  int kind = 0;
  double size = 0.0;  ///< the feature, model units
  Vec3 where = Vec3::Zero();
  EntityRef a, b;
  Box3 box;
};

/// The order of samples within a source: smaller first, then by entities and place (a total order,
/// so that the sample naming a source does not depend on the order samples arrive in).
bool before(const Sample& x, const Sample& y) {
  return std::tuple(x.size, static_cast<int>(x.a.dim), x.a.id, static_cast<int>(x.b.dim), x.b.id, x.where.x(),
                    x.where.y(), x.where.z()) < std::tuple(y.size, static_cast<int>(y.a.dim), y.a.id,
                                                           static_cast<int>(y.b.dim), y.b.id, y.where.x(), y.where.y(),
                                                           y.where.z());
}

Box3 box_of(std::initializer_list<Vec3> points) {
  Box3 b;
  for (const Vec3& p : points) b.extend(p);
  return b;
}

/// The cell size a feature asks for: feature / cells_per_feature, clamped.
double cell_for(const SizeFieldOptions& o, double feature) {
  double h = feature / o.cells_per_feature;
  if (o.min_size > 0) h = std::max(h, o.min_size);
  if (o.max_size > 0) h = std::min(h, o.max_size);
  return h;
}

/// Samples merged into sources: one per kind, entity (pair), octave of the cell size and cube of
/// `cluster_cells` cells of that octave (keyed by the sample's `where`).
class Clusters {
 public:
  explicit Clusters(const SizeFieldOptions& o) : o_(&o) {}

  void add(const Sample& s) {
    if (!(s.size > 0) || !std::isfinite(s.size) || !s.where.allFinite()) return;
    int octave = 0;
    std::frexp(cell_for(*o_, s.size), &octave);  // cell in [2^(octave-1), 2^octave)
    const double side = std::ldexp(o_->cluster_cells, octave);
    Index ea = s.a.id, eb = kNone;
    if (s.kind == kThinWall || s.kind == kNarrowGap || s.kind == kCloseVertices) {
      ea = std::min(s.a.id, s.b.id);  // one source per unordered pair
      eb = std::max(s.a.id, s.b.id);
    } else if (s.kind == kVertexNearCurve) {
      eb = s.b.id;
    }
    const Key key{s.kind,
                  ea,
                  eb,
                  octave,
                  static_cast<std::int64_t>(std::floor(s.where.x() / side)),
                  static_cast<std::int64_t>(std::floor(s.where.y() / side)),
                  static_cast<std::int64_t>(std::floor(s.where.z() / side))};
    auto [it, fresh] = map_.try_emplace(key, s);
    if (!fresh) absorb(it->second, s);
  }

  void merge(const Clusters& other) {
    for (const auto& [key, s] : other.map_) {
      auto [it, fresh] = map_.try_emplace(key, s);
      if (!fresh) absorb(it->second, s);
    }
  }

  /// The sources, in key order (sorted later).
  [[nodiscard]] std::vector<SizeSource> sources() const {
    std::vector<SizeSource> out;
    out.reserve(map_.size());
    for (const auto& [key, s] : map_) {
      SizeSource src;
      src.size = cell_for(*o_, s.size);
      const Vec3 grow = Vec3::Constant(o_->margin * src.size);
      src.box.lo = s.box.lo - grow;
      src.box.hi = s.box.hi + grow;
      src.feature.size = s.size;
      src.feature.where = s.where;
      src.feature.a = s.a;
      src.feature.b = s.b;
      src.feature.kind = size_kinds()[static_cast<std::size_t>(s.kind)];
      out.push_back(std::move(src));
    }
    return out;
  }

 private:
  using Key = std::tuple<int, Index, Index, int, std::int64_t, std::int64_t, std::int64_t>;
  static void absorb(Sample& into, const Sample& s) {
    Box3 box = into.box;
    box.extend(s.box.lo);
    box.extend(s.box.hi);
    if (before(s, into)) into = s;
    into.box = box;
  }
  const SizeFieldOptions* o_;
  std::map<Key, Sample> map_;
};

// ---- curves ------------------------------------------------------------------------------------

/// "curve turning" at each polyline point of curve c where the curve turns: the radius R of the
/// circle through its two segments (exact for a polyline inscribed in a circle), feature R pi/2 (a
/// quarter turn's length). It counts when the curve's direction turns by at least half the nominal
/// (pi/2 / cells_per_feature) across one cell of that size around the point (a sustained bend, not
/// a lone kink of a few degrees on a triangle mesh's feature line), and when the feature is not
/// longer than the curve, within 10 % (below a quarter turn at that radius the curve's length asks
/// for less).
void curve_turning_samples(const BRep& brep, CurveId c, const SizeFieldOptions& o, Clusters& out) {
  const Curve& cv = brep.curves[static_cast<std::size_t>(c)];
  const auto& ids = cv.points;
  const std::size_t n = ids.size();
  if (n < 3) return;
  auto pt = [&](std::size_t i) -> const Vec3& { return brep.points[static_cast<std::size_t>(ids[i])]; };
  // Cumulative arc length and unit segment directions.
  std::vector<double> arc(n, 0.0);
  std::vector<Vec3> dir(n - 1, Vec3::Zero());
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const Vec3 d = pt(i + 1) - pt(i);
    arc[i + 1] = arc[i] + d.norm();
    if (d.norm() > 0) dir[i] = d.normalized();
  }
  const bool closed = cv.closed();
  const double total = arc.back();
  // The segment at arc length s (wrapping round a closed curve, clamped on an open one).
  auto segment_at = [&](double s) {
    if (closed) s -= std::floor(s / total) * total;
    s = std::clamp(s, 0.0, total);
    const auto it = std::upper_bound(arc.begin(), arc.end(), s);
    return std::min<std::size_t>(n - 2, static_cast<std::size_t>(std::max<std::ptrdiff_t>(1, it - arc.begin()) - 1));
  };
  const double nominal = kQuarterTurn / o.cells_per_feature;  // the turn over one cell of an arc
  for (std::size_t i = closed ? 0 : 1; i + 1 < n; ++i) {
    const std::size_t prev = i == 0 ? n - 2 : i - 1;  // the closing point's segment before it
    const double l1 = (pt(i) - pt(prev)).norm(), l2 = (pt(i + 1) - pt(i)).norm();
    if (!(l1 > 0 && l2 > 0)) continue;
    const double turn = std::acos(std::clamp(dir[prev].dot(dir[i]), -1.0, 1.0));
    if (turn < kStraight) continue;
    const double radius = 0.5 * (l1 + l2) / (2.0 * std::sin(0.5 * turn));
    const double feature = radius * kQuarterTurn;
    // Less than a quarter turn at that radius: the length asks for less (10 % of slack: an inscribed
    // polyline is shorter than its arc, 2.6 % at 8 segments a turn).
    if (feature > 1.1 * total) continue;
    const double cell = feature / o.cells_per_feature;
    const std::size_t sa = segment_at(arc[i] - 0.5 * cell), sb = segment_at(arc[i] + 0.5 * cell);
    const double window_turn = std::acos(std::clamp(dir[sa].dot(dir[sb]), -1.0, 1.0));
    if (window_turn < 0.5 * nominal) continue;
    out.add({kCurveTurning, feature, pt(i), {Dim::Curve, c}, {}, box_of({pt(prev), pt(i), pt(i + 1)})});
  }
}

/// "short curve" (each curve's length over its box) and "curve turning".
void curve_samples(const BRep& brep, const std::vector<double>& length, const SizeFieldOptions& o, Clusters& out) {
  for (CurveId c = 0; c < brep.num_curves(); ++c) {
    const double len = length[static_cast<std::size_t>(c)];
    if (o.kinds.curves && len > 0) {
      Box3 box;
      for (Index p : brep.curves[static_cast<std::size_t>(c)].points)
        box.extend(brep.points[static_cast<std::size_t>(p)]);
      out.add({kShortCurve, len, curve_midpoint(brep, c, len), {Dim::Curve, c}, {}, box});
    }
    if (o.kinds.curvature) curve_turning_samples(brep, c, o, out);
  }
}

// ---- vertices ----------------------------------------------------------------------------------

/// "close vertices" and "vertex near curve" of vertex v (see size_field.hpp).
std::vector<Sample> vertex_samples(const BRep& brep, const BRepQuery& query, const std::vector<double>& length,
                                   VertexId v, double tolerance) {
  std::vector<Sample> out;
  const Vertex& vx = brep.vertices[static_cast<std::size_t>(v)];
  const Vec3& p = brep.vertex_point(v);
  // The vertices sharing a curve with v.
  std::vector<VertexId> linked;
  for (CurveId c : vx.curves)
    for (VertexId u : {brep.curves[static_cast<std::size_t>(c)].start, brep.curves[static_cast<std::size_t>(c)].end})
      if (u != kNone) linked.push_back(u);
  std::sort(linked.begin(), linked.end());
  // The closest point on a curve not incident to v; curves whose closest point is a linked vertex
  // are passed over (their distance is a curve's length, measured as such).
  std::vector<CurveId> skip = vx.curves;
  constexpr int kRounds = 32;
  for (int round = 0; round < kRounds; ++round) {
    const CurvePoint cp = query.closest_on_other_curve(p, skip);
    if (cp.curve == kNone) break;
    const Curve& cv = brep.curves[static_cast<std::size_t>(cp.curve)];
    VertexId at = kNone;
    for (VertexId u : {cv.start, cv.end})
      if (u != kNone && (cp.point - brep.vertex_point(u)).norm() <= tolerance) at = u;
    if (at != kNone && std::binary_search(linked.begin(), linked.end(), at)) {
      skip.insert(std::upper_bound(skip.begin(), skip.end(), cp.curve), cp.curve);
      continue;
    }
    const EntityRef other = at != kNone ? EntityRef{Dim::Vertex, at} : EntityRef{Dim::Curve, cp.curve};
    out.push_back({at != kNone ? kCloseVertices : kVertexNearCurve,
                   cp.distance,
                   0.5 * (p + cp.point),
                   {Dim::Vertex, v},
                   other,
                   box_of({p, cp.point})});
    break;
  }
  // The two ends of one of its curves, closer in space than half the curve's length.
  for (CurveId c : vx.curves) {
    const Curve& cv = brep.curves[static_cast<std::size_t>(c)];
    const VertexId u = cv.start == v ? cv.end : cv.start;
    if (u == kNone || u == v) continue;
    const Vec3& q = brep.vertex_point(u);
    const double d = (q - p).norm();
    if (length[static_cast<std::size_t>(c)] > 2.0 * d)
      out.push_back({kCloseVertices, d, 0.5 * (p + q), {Dim::Vertex, v}, {Dim::Vertex, u}, box_of({p, q})});
  }
  return out;
}

// ---- surfaces ----------------------------------------------------------------------------------

/// The end of a straight walk across a surface's facets.
struct WalkEnd {
  bool reached = false;  ///< ended on the rim (else lost: a degenerate facet, a non-manifold edge)
  double length = 0.0;
  Vec3 end = Vec3::Zero();
  std::uint64_t rim_edge = 0;  ///< edge_key of the rim edge reached
  Box3 box;                    ///< of the path
};

/// Walks from `start` on rim side j of triangle k straight into the surface, perpendicular to that
/// side, unfolding the direction over each edge crossed (the straightest path on the facets), until
/// it leaves through a rim edge. At most one step per triangle, and no longer than `max_length`.
WalkEnd walk_across(const BRep& brep, const Surface& sf, const SurfaceAdjacency& adj, const std::vector<Vec3>& normals,
                    Index k, int j, const Vec3& start, double max_length) {
  auto pt = [&](Index i) -> const Vec3& { return brep.points[static_cast<std::size_t>(i)]; };
  WalkEnd w;
  const Triangle& t0 = sf.triangles[static_cast<std::size_t>(k)];
  const Vec3 &a = pt(t0[j]), &b = pt(t0[(j + 1) % 3]), &c = pt(t0[(j + 2) % 3]);
  const Vec3& n0 = normals[static_cast<std::size_t>(k)];
  if (n0.isZero()) return w;
  Vec3 d = n0.cross(b - a).normalized();
  if (d.dot(c - start) < 0) d = -d;
  Vec3 x = start;
  w.box.extend(x);
  const double eps = 1e-12 * (b - a).norm();
  Index t = k;
  int entry = j;
  for (std::size_t step = 0; step <= sf.triangles.size(); ++step) {
    const Triangle& tr = sf.triangles[static_cast<std::size_t>(t)];
    const Vec3& nt = normals[static_cast<std::size_t>(t)];
    if (nt.isZero()) return w;
    // The exit: the nearest other side the ray x + s d crosses (s > 0, within the side).
    double best_s = std::numeric_limits<double>::infinity();
    int exit = -1;
    for (int side = 0; side < 3; ++side) {
      if (side == entry) continue;
      const Vec3& u = pt(tr[side]);
      const Vec3 e = pt(tr[(side + 1) % 3]) - u;
      const double denom = d.cross(e).dot(nt);
      if (denom == 0.0) continue;
      const double s = (u - x).cross(e).dot(nt) / denom;
      const double r = (u - x).cross(d).dot(nt) / denom;
      if (s > eps && r >= -1e-9 && r <= 1.0 + 1e-9 && s < best_s) best_s = s, exit = side;
    }
    if (exit < 0) return w;
    x += best_s * d;
    w.length += best_s;
    if (w.length > max_length) return w;
    w.box.extend(x);
    const Index across = adj.across[static_cast<std::size_t>(t)][exit];
    if (across == kNone) {
      w.reached = true;
      w.end = x;
      w.rim_edge = edge_key(tr[exit], tr[(exit + 1) % 3]);
      return w;
    }
    if (across == kManyAcross) return w;
    // Unfold: keep the component along the edge, turn the rest into the next facet's plane.
    const Index next = across / 3;
    const int next_side = across % 3;
    const Triangle& tn = sf.triangles[static_cast<std::size_t>(next)];
    const Vec3& u = pt(tr[exit]);
    const Vec3 axis = (pt(tr[(exit + 1) % 3]) - u).normalized();
    Vec3 m = pt(tn[(next_side + 2) % 3]) - u;
    m -= m.dot(axis) * axis;
    if (!(m.norm() > 0)) return w;
    const double along = d.dot(axis);
    d = (along * axis + (d - along * axis).norm() * m.normalized()).normalized();
    t = next;
    entry = next_side;
  }
  return w;
}

/// Where each rim edge lies on the curves: for the walks, which curve a walk leaves and reaches.
class RimCurves {
 public:
  /// Where an edge lies: its curve (kNone when on none) and the arc length at its first point.
  struct At {
    CurveId curve = kNone;
    double arc = 0.0;
  };

  explicit RimCurves(const BRep& brep) : brep_(brep) {
    for (CurveId c = 0; c < brep.num_curves(); ++c) {
      const auto& p = brep.curves[static_cast<std::size_t>(c)].points;
      double arc = 0.0;
      for (std::size_t i = 0; i + 1 < p.size(); ++i) {
        edges_.push_back({edge_key(p[i], p[i + 1]), {c, arc}});
        arc += (brep.points[static_cast<std::size_t>(p[i + 1])] - brep.points[static_cast<std::size_t>(p[i])]).norm();
      }
    }
    std::sort(edges_.begin(), edges_.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  }

  [[nodiscard]] At at(std::uint64_t key) const {
    const auto it =
        std::lower_bound(edges_.begin(), edges_.end(), key, [](const auto& e, std::uint64_t k) { return e.first < k; });
    return it != edges_.end() && it->first == key ? it->second : At{};
  }

  /// True when a walk of length `walk` from `from` to `to` measures a width across the surface, not
  /// the opening of a corner: the curves meet in no wedge (a vertex of both where they leave it
  /// less than kWedge apart; a closed curve through its vertex smoothly, a circle, faces itself
  /// across its disc), and a walk from an open curve back to it spans at least twice its length
  /// along the curve (a U-shaped curve facing itself).
  [[nodiscard]] bool across(const At& from, const At& to, double walk) const {
    if (from.curve == kNone || to.curve == kNone) return true;
    const Curve& a = brep_.curves[static_cast<std::size_t>(from.curve)];
    if (from.curve == to.curve && !a.closed()) return std::abs(to.arc - from.arc) >= 2.0 * walk;
    const Curve& b = brep_.curves[static_cast<std::size_t>(to.curve)];
    for (VertexId v : {a.start, a.end}) {
      if (v == kNone || (v != b.start && v != b.end)) continue;
      const std::vector<Vec3> da = leaving(a, v), db = from.curve == to.curve ? std::vector<Vec3>{} : leaving(b, v);
      for (std::size_t i = 0; i < da.size(); ++i) {
        if (from.curve == to.curve) {
          if (i == 1 && angle(da[0], da[1]) < kWedge) return false;
          continue;
        }
        for (const Vec3& d : db)
          if (angle(da[i], d) < kWedge) return false;
      }
    }
    return true;
  }

 private:
  /// Two curves leaving a common vertex less than this far apart form a wedge (a surface corner
  /// narrower than a right angle has walks from one curve reaching the other near the vertex).
  static constexpr double kWedge = 2.0 * kPi / 3.0;
  static double angle(const Vec3& x, const Vec3& y) { return std::atan2(x.cross(y).norm(), x.dot(y)); }
  /// The directions curve c leaves vertex v in (two for a closed curve through v).
  [[nodiscard]] std::vector<Vec3> leaving(const Curve& c, VertexId v) const {
    auto pt = [&](std::size_t i) -> const Vec3& { return brep_.points[static_cast<std::size_t>(c.points[i])]; };
    const std::size_t n = c.points.size();
    std::vector<Vec3> out;
    if (c.start == v) out.push_back(pt(1) - pt(0));
    if (c.end == v) out.push_back(pt(n - 2) - pt(n - 1));
    return out;
  }
  const BRep& brep_;
  std::vector<std::pair<std::uint64_t, At>> edges_;
};

/// "narrow surface" samples of surface s: walks across from each rim edge (from several points
/// along an edge longer than twice the width found at its middle, so that a long edge of a coarse
/// planar tessellation gets the width along it), and the rectangle width over the whole surface
/// where no walk counts, or where the surface is elongated and that width is less than half of
/// every walk.
void narrow_surface_samples(const BRep& brep, SurfaceId s, const SurfaceAdjacency& adj,
                            const std::vector<Vec3>& normals, const Box3& extent, const RimCurves& rims,
                            std::vector<Sample>& out) {
  const Surface& sf = brep.surfaces[static_cast<std::size_t>(s)];
  constexpr int kMostWalksPerEdge = 16;
  // Walks start a little off the middle of their piece of rim: a walk from the middle of a rim edge
  // of a regular fan runs into its apex, where it cannot tell which facet comes next.
  constexpr double kOffMiddle = 0.5 + 0.0417;
  // A walk longer than twice the surface's box diagonal measures no width (it winds round a closed
  // part of the surface back to a small hole).
  const double max_length = 2.0 * extent.size().norm();
  double narrowest = std::numeric_limits<double>::infinity();
  for (const auto& [key, use] : adj.rim) {
    const Index k = use / 3;
    const int j = use % 3;
    const Triangle& t = sf.triangles[static_cast<std::size_t>(k)];
    const Vec3 &a = brep.points[static_cast<std::size_t>(t[j])],
               &b = brep.points[static_cast<std::size_t>(t[(j + 1) % 3])];
    const RimCurves::At from = rims.at(key);
    auto walk_from = [&](double f, const Vec3& lo, const Vec3& hi) {
      const WalkEnd w = walk_across(brep, sf, adj, normals, k, j, a + f * (b - a), max_length);
      if (!w.reached) return -1.0;
      const RimCurves::At to = rims.at(w.rim_edge);
      if (!rims.across(from, to, w.length)) return -1.0;
      Box3 box = w.box;
      box.extend(lo);
      box.extend(hi);
      out.push_back({kNarrowSurface,
                     w.length,
                     0.5 * (a + f * (b - a) + w.end),
                     {Dim::Surface, s},
                     to.curve == kNone ? EntityRef{} : EntityRef{Dim::Curve, to.curve},
                     box});
      narrowest = std::min(narrowest, w.length);
      return w.length;
    };
    const double mid = walk_from(kOffMiddle, a, b);
    const double edge = (b - a).norm();
    if (mid > 0 && edge > 2.0 * mid) {
      // The edge is long for the width: walks from the middles of m equal pieces, each over its piece.
      out.pop_back();
      const int m = std::min(kMostWalksPerEdge, static_cast<int>(std::ceil(edge / mid)));
      for (int i = 0; i < m; ++i)
        walk_from((i + kOffMiddle) / m, a + (static_cast<double>(i) / m) * (b - a),
                  a + (static_cast<double>(i + 1) / m) * (b - a));
    }
  }
  if (!(adj.perimeter > 0)) return;
  // The rectangle width where no walk counts, or where it is an elongated shape's (P^2 > 16 A: a
  // real rectangle) and less than half of every walk (walks missed a narrow part between curves
  // meeting in a wedge). Round shapes have no rectangle: their quarter perimeter is a guess, and a
  // surface with a small hole has a small one.
  const double area = surface_area(brep, s);
  const double width = rectangle_width(area, adj.perimeter);
  const bool elongated = adj.perimeter * adj.perimeter > 16.0 * area;
  if (!std::isfinite(narrowest) || (elongated && width < 0.5 * narrowest))
    out.push_back({kNarrowSurface,
                   width,
                   brep.points[static_cast<std::size_t>(edge_key_lo(adj.rim.back().first))],
                   {Dim::Surface, s},
                   {},
                   extent});
}

/// "surface turning" of surface s, when its facets' normals turn by at least an eighth of a turn
/// (less asks for less than one cell at the rule's 2 cells per quarter turn): along each edge of its
/// facets, the radius of the circle through its two ends with the surface's normals there, R =
/// length / (2 sin(turn / 2)), feature R pi/2, unless that quarter turn is longer than the
/// surface's box diagonal (its flat parts). The normal at a point is the mean of the surface's
/// facet normals round it weighted by their angles there (Thuermer and Wuethrich 1998): on the
/// facets of a cylinder or a sphere these turn between neighbouring points as the smooth normals
/// do, whatever the triangulation (a facet's own normal belongs to no point of it, so facet-to-facet
/// turns depend on the triangles' shape; area weights tilt the normals of a sphere's slivers).
void surface_turning_samples(const BRep& brep, SurfaceId s, const SurfaceAdjacency& adj,
                             const std::vector<Vec3>& normals, const Box3& extent, std::vector<Sample>& out) {
  if (widest_normal_cosine(normals) > std::cos(0.5 * kQuarterTurn)) return;
  const Surface& sf = brep.surfaces[static_cast<std::size_t>(s)];
  auto pt = [&](Index i) -> const Vec3& { return brep.points[static_cast<std::size_t>(i)]; };
  const double span = extent.size().norm();
  // The normal at each point of the surface: its facets' angle-weighted normals summed, in facet
  // order (the same sum for any thread count), then made unit.
  std::vector<std::pair<Index, Vec3>> at_point;
  at_point.reserve(3 * sf.triangles.size());
  for (std::size_t k = 0; k < sf.triangles.size(); ++k) {
    const Triangle& t = sf.triangles[k];
    if (normals[k].isZero()) continue;
    for (int c = 0; c < 3; ++c) {
      const Vec3 e1 = pt(t[(c + 1) % 3]) - pt(t[c]), e2 = pt(t[(c + 2) % 3]) - pt(t[c]);
      const double angle = std::atan2(e1.cross(e2).norm(), e1.dot(e2));
      at_point.emplace_back(t[c], angle * normals[k]);
    }
  }
  std::stable_sort(at_point.begin(), at_point.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  std::vector<std::pair<Index, Vec3>> point_normal;
  for (const auto& [p, n] : at_point) {
    if (point_normal.empty() || point_normal.back().first != p) point_normal.emplace_back(p, Vec3::Zero());
    point_normal.back().second += n;
  }
  for (auto& [p, n] : point_normal)
    if (n.norm() > 0) n.normalize();
  const Vec3 none = Vec3::Zero();
  auto normal_at = [&](Index p) -> const Vec3& {
    const auto it = std::lower_bound(point_normal.begin(), point_normal.end(), p,
                                     [](const auto& x, Index q) { return x.first < q; });
    return it != point_normal.end() && it->first == p ? it->second : none;
  };
  // Each edge once: from the lower triangle of its two (rim edges from their one).
  for (std::size_t k = 0; k < sf.triangles.size(); ++k)
    for (int j = 0; j < 3; ++j) {
      const Index across = adj.across[k][j];
      if (across >= 0 && static_cast<std::size_t>(across / 3) < k) continue;
      const Triangle& t = sf.triangles[k];
      const Index pa = t[j], pb = t[(j + 1) % 3];
      const Vec3 &na = normal_at(pa), &nb = normal_at(pb);
      if (na.isZero() || nb.isZero()) continue;
      const double turn = std::acos(std::clamp(na.dot(nb), -1.0, 1.0));
      if (turn < kStraight) continue;
      const double radius = (pt(pb) - pt(pa)).norm() / (2.0 * std::sin(0.5 * turn));
      if (radius * kQuarterTurn > span) continue;  // a quarter turn longer than the surface spans
      Box3 box = box_of({pt(t[0]), pt(t[1]), pt(t[2])});
      if (across >= 0)
        for (Index p : sf.triangles[static_cast<std::size_t>(across / 3)]) box.extend(pt(p));
      out.push_back({kSurfaceTurning, radius * kQuarterTurn, 0.5 * (pt(pa) + pt(pb)), {Dim::Surface, s}, {}, box});
    }
}

/// The samples of one surface: narrow widths and turning.
std::vector<Sample> surface_samples(const BRep& brep, SurfaceId s, const RimCurves& rims, const SizeKinds& kinds) {
  std::vector<Sample> out;
  const auto& tris = brep.surfaces[static_cast<std::size_t>(s)].triangles;
  const SurfaceAdjacency adj = surface_adjacency(brep, s);
  std::vector<Vec3> normals(tris.size(), Vec3::Zero());
  Box3 extent;
  for (std::size_t k = 0; k < tris.size(); ++k) {
    const Vec3 &a = brep.points[static_cast<std::size_t>(tris[k][0])],
               &b = brep.points[static_cast<std::size_t>(tris[k][1])],
               &c = brep.points[static_cast<std::size_t>(tris[k][2])];
    const Vec3 n = (b - a).cross(c - a);
    if (n.norm() > 0) normals[k] = n.normalized();
    for (const Vec3* p : {&a, &b, &c}) extent.extend(*p);
  }
  if (kinds.surfaces) narrow_surface_samples(brep, s, adj, normals, extent, rims, out);
  if (kinds.curvature) surface_turning_samples(brep, s, adj, normals, extent, out);
  return out;
}

// ---- walls and gaps ----------------------------------------------------------------------------

/// "thin wall" and "narrow gap": every ray of `FeatureRays`, over its triangle and the ray, in
/// batches of chunks (progress between batches), merged in chunk order.
void ray_samples(const BRep& brep, const BRepQuery& query, double diagonal, const SizeFieldOptions& o, Clusters& out) {
  const FeatureRays rays(brep, query, diagonal);
  constexpr std::size_t kBatch = 16;
  for (std::size_t first = 0; first < rays.chunks(); first += kBatch) {
    const std::size_t last = std::min(rays.chunks(), first + kBatch);
    std::vector<Clusters> per_chunk(last - first, Clusters(o));
    tbb::parallel_for(first, last, [&](std::size_t ci) {
      Clusters& local = per_chunk[ci - first];
      rays.shoot(ci, [&](const FeatureRay& r) {
        const Triangle& t =
            brep.surfaces[static_cast<std::size_t>(r.from)].triangles[static_cast<std::size_t>(r.triangle)];
        Box3 box = box_of({brep.points[static_cast<std::size_t>(t[0])], brep.points[static_cast<std::size_t>(t[1])],
                           brep.points[static_cast<std::size_t>(t[2])]});
        box.extend(r.end());
        local.add({r.gap ? kNarrowGap : kThinWall,
                   r.length,
                   r.midpoint(),
                   {Dim::Surface, r.from},
                   {Dim::Surface, r.hit},
                   box});
      });
    });
    for (const Clusters& c : per_chunk) out.merge(c);
    report_progress(o.progress, "size field",
                    0.4 + 0.55 * static_cast<double>(last) / static_cast<double>(rays.chunks()));
  }
}

/// Throws InvalidInput naming the first option out of range.
void check_options(const SizeFieldOptions& o) {
  auto require = [](bool ok, const char* what, const char* range, double v) {
    if (!ok) throw InvalidInput(fmt::format("size field: {} must be {}, not {}", what, range, v));
  };
  require(o.cells_per_feature > 0 && std::isfinite(o.cells_per_feature), "cells_per_feature", "positive",
          o.cells_per_feature);
  require(o.min_size >= 0 && std::isfinite(o.min_size), "min_size", "0 or positive", o.min_size);
  require(o.max_size >= 0 && std::isfinite(o.max_size), "max_size", "0 or positive", o.max_size);
  require(!(o.min_size > 0 && o.max_size > 0 && o.min_size > o.max_size), "min_size", "at most max_size", o.min_size);
  require(o.margin >= 0 && std::isfinite(o.margin), "margin", "0 or positive", o.margin);
  require(o.cluster_cells >= 1 && std::isfinite(o.cluster_cells), "cluster_cells", "at least 1", o.cluster_cells);
}

}  // namespace

const std::vector<std::string>& size_kinds() {
  static const std::vector<std::string> names{"short curve", "curve turning", "narrow surface", "surface turning",
                                              "thin wall",   "narrow gap",    "close vertices", "vertex near curve"};
  return names;
}

SizeField measure_size_field(const BRep& brep, const BRepQuery& query, const SizeFieldOptions& options) {
  check_options(options);
  SizeField field;
  field.box = bounding_box(brep);
  const double diagonal = field.box.size().norm();
  Clusters clusters(options);
  std::vector<double> length(static_cast<std::size_t>(brep.num_curves()));
  for (CurveId c = 0; c < brep.num_curves(); ++c) length[static_cast<std::size_t>(c)] = curve_length(brep, c);

  // Step 1: curves (lengths, turning).
  report_progress(options.progress, "size field", 0.0);
  curve_samples(brep, length, options, clusters);

  // Step 2: vertices, in parallel, added in vertex order.
  report_progress(options.progress, "size field", 0.05);
  if (options.kinds.vertices) {
    std::vector<std::vector<Sample>> per_vertex(static_cast<std::size_t>(brep.num_vertices()));
    tbb::parallel_for(Index{0}, brep.num_vertices(), [&](Index v) {
      per_vertex[static_cast<std::size_t>(v)] = vertex_samples(brep, query, length, v, 1e-9 * diagonal);
    });
    for (const auto& samples : per_vertex)
      for (const Sample& s : samples) clusters.add(s);
  }

  // Step 3: surfaces (widths across, turning), in parallel, added in surface order.
  report_progress(options.progress, "size field", 0.15);
  if (options.kinds.surfaces || options.kinds.curvature) {
    const RimCurves rims(brep);
    std::vector<std::vector<Sample>> per_surface(static_cast<std::size_t>(brep.num_surfaces()));
    tbb::parallel_for(Index{0}, brep.num_surfaces(), [&](Index s) {
      per_surface[static_cast<std::size_t>(s)] = surface_samples(brep, s, rims, options.kinds);
    });
    for (const auto& samples : per_surface)
      for (const Sample& s : samples) clusters.add(s);
  }

  // Step 4: thin walls and narrow gaps.
  report_progress(options.progress, "size field", 0.4);
  if (options.kinds.walls_and_gaps) ray_samples(brep, query, diagonal, options, clusters);

  // Step 5: the sources, smallest first.
  field.sources = clusters.sources();
  std::sort(field.sources.begin(), field.sources.end(), [](const SizeSource& x, const SizeSource& y) {
    if (x.size != y.size) return x.size < y.size;
    if (smaller_feature(x.feature, y.feature)) return true;
    if (smaller_feature(y.feature, x.feature)) return false;
    return std::tuple(x.feature.kind, x.box.lo.x(), x.box.lo.y(), x.box.lo.z(), x.box.hi.x(), x.box.hi.y(),
                      x.box.hi.z()) < std::tuple(y.feature.kind, y.box.lo.x(), y.box.lo.y(), y.box.lo.z(), y.box.hi.x(),
                                                 y.box.hi.y(), y.box.hi.z());
  });
  report_progress(options.progress, "size field", 1.0);
  return field;
}

SizeFieldSummary summarize(const SizeField& field, std::size_t shown) {
  SizeFieldSummary sum;
  sum.sources = field.sources.size();
  if (field.sources.empty()) return sum;
  sum.smallest = field.sources.front().size;
  sum.largest = field.sources.back().size;
  sum.largest_source = field.sources.back();
  // The smallest, one per (kind, entity).
  std::vector<std::pair<std::string, EntityRef>> seen;
  for (const SizeSource& s : field.sources) {
    if (sum.smallest_sources.size() >= shown) break;
    const std::pair<std::string, EntityRef> id(s.feature.kind, s.feature.a);
    if (std::find(seen.begin(), seen.end(), id) != seen.end()) continue;
    seen.push_back(id);
    sum.smallest_sources.push_back(s);
  }
  // Per kind, in the fixed order.
  for (const std::string& kind : size_kinds()) {
    SizeFieldSummary::Kind k;
    k.kind = kind;
    for (const SizeSource& s : field.sources) {
      if (s.feature.kind != kind) continue;
      if (k.sources++ == 0) k.smallest = s.size;  // sorted: the first is the smallest
    }
    if (k.sources > 0) sum.kinds.push_back(k);
  }
  const Vec3 extent = field.box.size();
  sum.uniform_cells = 1.0;
  for (int a = 0; a < 3; ++a) sum.uniform_cells *= std::max(1.0, std::ceil(extent[a] / sum.smallest));
  return sum;
}

}  // namespace hexembed
