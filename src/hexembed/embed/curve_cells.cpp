#include "hexembed/embed/curve_cells.hpp"

#include "hexembed/core/errors.hpp"
#include "hexembed/embed/surfaces.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>

namespace hexembed {

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 unit_or_zero(const Vec3& v) {
  const double n = v.norm();
  return n > 0 ? Vec3(v / n) : Vec3::Zero();
}

}  // namespace

CurveSides::CurveSides(const BRep& brep) : brep_(brep) {
  // Step 1: every curve segment as an undirected key.
  std::map<std::pair<Index, Index>, std::vector<std::pair<CurveId, Index>>> segs;
  sides_.resize(static_cast<std::size_t>(brep.num_curves()));
  for (CurveId c = 0; c < brep.num_curves(); ++c) {
    const Curve& cv = brep.curves[static_cast<std::size_t>(c)];
    sides_[static_cast<std::size_t>(c)].resize(cv.points.size() > 0 ? cv.points.size() - 1 : 0);
    for (std::size_t i = 0; i + 1 < cv.points.size(); ++i) {
      const Index a = cv.points[i], b = cv.points[i + 1];
      segs[{std::min(a, b), std::max(a, b)}].emplace_back(c, static_cast<Index>(i));
    }
  }
  // Step 2: the triangles on each segment.
  for (SurfaceId s = 0; s < brep.num_surfaces(); ++s) {
    const auto& tris = brep.surfaces[static_cast<std::size_t>(s)].triangles;
    for (std::size_t t = 0; t < tris.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const Index a = tris[t][k], b = tris[t][(k + 1) % 3];
        auto it = segs.find({std::min(a, b), std::max(a, b)});
        if (it == segs.end()) continue;
        for (const auto& [c, i] : it->second)
          sides_[static_cast<std::size_t>(c)][static_cast<std::size_t>(i)].emplace_back(s, static_cast<Index>(t));
      }
    }
  }
}

DihedralFrame CurveSides::frame(const BRepQuery& query, CurveId c, VolumeId v, const Vec3& p) const {
  const CurvePoint cp = query.closest_on_curve(c, p);
  const Curve& cv = brep_.curves[static_cast<std::size_t>(c)];
  const auto& on = sides_[static_cast<std::size_t>(c)][static_cast<std::size_t>(cp.segment)];
  DihedralFrame f;
  f.tangent = cp.tangent;
  const Vec3 pa = brep_.points[static_cast<std::size_t>(cv.points[static_cast<std::size_t>(cp.segment)])];
  // Step 1: per surface of v on this segment, the direction into it and its normal pointing out of v.
  struct Side {
    SurfaceId s;
    Vec3 into, out_normal;
  };
  std::vector<Side> found;
  for (const auto& [s, t] : on) {
    const Surface& sf = brep_.surfaces[static_cast<std::size_t>(s)];
    if (sf.inner != v && sf.outer != v) continue;
    const Triangle& tri = sf.triangles[static_cast<std::size_t>(t)];
    const Vec3& x0 = brep_.points[static_cast<std::size_t>(tri[0])];
    const Vec3& x1 = brep_.points[static_cast<std::size_t>(tri[1])];
    const Vec3& x2 = brep_.points[static_cast<std::size_t>(tri[2])];
    Vec3 n = unit_or_zero((x1 - x0).cross(x2 - x0));
    if (sf.inner != v) n = -n;  // v is on the normal's side: its outward normal is the opposite
    // the triangle corner that is not on the segment
    Vec3 third = x0;
    for (Index k : tri) {
      bool on_segment = false;
      for (std::size_t j = static_cast<std::size_t>(cp.segment); j <= static_cast<std::size_t>(cp.segment) + 1; ++j)
        on_segment |= (k == cv.points[j]);
      if (!on_segment) third = brep_.points[static_cast<std::size_t>(k)];
    }
    Vec3 into = third - pa;
    into -= f.tangent * f.tangent.dot(into);
    found.push_back({s, unit_or_zero(into), n});
  }
  if (found.size() != 2)
    throw TopologyError(fmt::format("curve {}: {} surfaces of volume {} along it (expected 2)", c, found.size(), v));
  f.a = found[0].s;
  f.b = found[1].s;
  f.into_a = found[0].into;
  f.into_b = found[1].into;
  // Step 2: the interior angle: rotate from into_a towards the inside of v (against a's outward normal).
  const Vec3 e1 = f.into_a;
  Vec3 e2 = -found[0].out_normal;
  e2 -= f.tangent * f.tangent.dot(e2);
  e2 -= e1 * e1.dot(e2);
  e2 = unit_or_zero(e2);
  double phi = std::atan2(f.into_b.dot(e2), f.into_b.dot(e1));
  if (phi <= 0) phi += 2 * kPi;
  f.theta = phi;
  f.bisector = std::cos(0.5 * phi) * e1 + std::sin(0.5 * phi) * e2;
  return f;
}

std::array<GridIndex, 2> run_faces(const BaseGrid& grid, GridIndex edge, const CellRun& run) {
  const EdgeRing faces = grid.edge_faces(edge);
  const std::size_t k = faces.size();
  return {faces[static_cast<std::size_t>(run.first) % k], faces[static_cast<std::size_t>(run.first + run.count) % k]};
}

namespace {

/// The two grid edges of face f that touch node n.
std::array<GridIndex, 2> edges_at_node(const BaseGrid& grid, GridIndex f, GridIndex n) {
  std::array<GridIndex, 2> out{kNoGrid, kNoGrid};
  int k = 0;
  for (GridIndex e : grid.face_edges(f)) {
    const auto en = grid.edge_nodes(e);
    if ((en[0] == n || en[1] == n) && k < 2) out[static_cast<std::size_t>(k++)] = e;
  }
  return out;
}

/// Walks the boundary of volume v around node n from face f (at edge `from`) across the boundary
/// edges at n until edge `to`; returns the face reached there (kNoGrid when the walk fails). The faces
/// passed lie on one side of a path through n that enters by `from` and leaves by `to`.
GridIndex walk_around_node(const Embedding& emb, GridIndex n, GridIndex from, GridIndex f, GridIndex to, VolumeId v) {
  const BaseGrid& grid = emb.grid();
  GridIndex edge = from, face = f;
  for (int step = 0; step < 16 && face != kNoGrid; ++step) {
    const auto two = edges_at_node(grid, face, n);
    const GridIndex other = two[0] == edge ? two[1] : two[0];
    if (other == to) return face;
    face = front_step(emb, other, face, v);
    edge = other;
  }
  return kNoGrid;
}

}  // namespace

EmbedReport claim_curve_faces(const BRepQuery& query, const CurveEmbedding& curves, Embedding& embedding,
                              const CurveCellOptions& options) {
  const BRep& brep = query.brep();
  const BaseGrid& grid = embedding.grid();
  const GridTransform& tf = grid.transform();
  EmbedReport report;
  const CurveSides sides(brep);
  std::size_t collisions = 0;
  for (CurveId c = 0; c < brep.num_curves(); ++c) {
    report_progress(options.progress, "curve faces", static_cast<double>(c) / std::max(1, brep.num_curves()));
    const CurvePath& path = curves.paths[static_cast<std::size_t>(c)];
    const auto& surfs = brep.curves[static_cast<std::size_t>(c)].surfaces;
    if (path.empty() || surfs.empty()) continue;
    const Surface& s0 = brep.surfaces[static_cast<std::size_t>(surfs[0])];
    const VolumeId v = s0.inner != kNone ? s0.inner : s0.outer;
    auto fail = [&](GridIndex e, const std::string& kind, const std::string& reason) {
      report.fail(grid, {Dim::Curve, c}, kind, grid.edge_midpoint(e), reason);
    };
    // Step 1: every chain edge must be a manifold boundary edge of v.
    std::vector<std::array<GridIndex, 2>> faces(path.edges.size());
    bool ok = true;
    for (std::size_t i = 0; i < path.edges.size() && ok; ++i) {
      int first = 0, count = 0;
      ok = boundary_run(embedding, path.edges[i], v, &first, &count);
      if (!ok) fail(path.edges[i], "off boundary", "one of its grid edges is not on the boundary of the volume's cells");
      else faces[i] = run_faces(grid, path.edges[i], {first, count});
    }
    if (!ok) continue;
    // Step 2: the sides at the first edge: the vertex stage's faces when it claimed them, else by
    // proximity of the face centres to the two surfaces (eq. 1's P_M - P_G), else by rotation.
    DihedralFrame f;
    try {
      f = sides.frame(query, c, v, tf.to_model(grid.edge_midpoint(path.edges[0])));
    } catch (const TopologyError& err) {
      fail(path.edges[0], "not two-sided", err.what());
      continue;
    }
    GridIndex fa = faces[0][0], fb = faces[0][1];
    {
      const SurfaceId o0 = embedding.face_owner(fa), o1 = embedding.face_owner(fb);
      bool swap = false;
      if (o0 == f.b || o1 == f.a) {
        swap = true;
      } else if (o0 != f.a && o1 != f.b) {
        const Vec3 c0 = tf.to_model(grid.face_center(fa)), c1 = tf.to_model(grid.face_center(fb));
        const double keep = query.closest_on_surface(f.a, c0).distance + query.closest_on_surface(f.b, c1).distance;
        const double flip = query.closest_on_surface(f.b, c0).distance + query.closest_on_surface(f.a, c1).distance;
        const Vec3 ax = grid.edge_direction(path.edges[0], grid.edge_nodes(path.edges[0])[0]);
        const bool rotation_a_first = tf.vector_to_grid(f.into_a).cross(tf.vector_to_grid(f.bisector)).dot(ax) >= 0;
        swap = std::abs(keep - flip) > 1e-6 * grid.edge_size(path.edges[0]) ? flip < keep : !rotation_a_first;
      }
      if (swap) std::swap(fa, fb);
    }
    // Step 3: carry the sides along the chain: at each node, walk the boundary around it from the
    // previous edge's faces to the next edge (the faces on one side of the chain stay on that side).
    for (std::size_t i = 0; i < path.edges.size(); ++i) {
      if (i > 0) {
        const GridIndex n = path.nodes[i];
        const GridIndex na = walk_around_node(embedding, n, path.edges[i - 1], fa, path.edges[i], v);
        const GridIndex nb = walk_around_node(embedding, n, path.edges[i - 1], fb, path.edges[i], v);
        const bool fits = na != kNoGrid && nb != kNoGrid && na != nb &&
                          ((na == faces[i][0] && nb == faces[i][1]) || (na == faces[i][1] && nb == faces[i][0]));
        if (!fits) {
          fail(path.edges[i], "twisted", "its two sides cannot be followed along its chain of grid edges");
          break;
        }
        fa = na;
        fb = nb;
      }
      const SurfaceId oa = embedding.face_owner(fa), ob = embedding.face_owner(fb);
      if (oa == kNone || oa == f.a) embedding.claim_face(fa, f.a);
      else ++collisions;
      if (ob == kNone || ob == f.b) embedding.claim_face(fb, f.b);
      else ++collisions;
    }
  }
  if (collisions > 0)
    report.notes.push_back(fmt::format("{} faces beside curve edges were already another surface's", collisions));
  report_progress(options.progress, "curve faces", 1.0);
  return report;
}

}  // namespace hexembed
