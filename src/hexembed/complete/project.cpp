#include "hexembed/complete/project.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/complete/adjacency.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/quality/metrics.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <map>

namespace hexembed {

Vec3 curve_point_at(const BRep& brep, CurveId c, double s) {
  const auto& pts = brep.curves[static_cast<std::size_t>(c)].points;
  auto at = [&](std::size_t i) { return brep.points[static_cast<std::size_t>(pts[i])]; };
  if (s <= 0.0) return at(0);
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double l = (at(i) - at(i - 1)).norm();
    if (s <= l && l > 0) return at(i - 1) + (s / l) * (at(i) - at(i - 1));
    s -= l;
  }
  return at(pts.size() - 1);
}

namespace {

/// The nodes of curve c's lines in chain order from `start` (size = edges + 1; a cycle repeats its
/// first node last), or empty when they do not form one chain through `start`.
std::vector<Index> chain_from(const std::vector<std::array<Index, 2>>& lines, Index start, Index second) {
  std::map<Index, std::vector<Index>> nb;
  for (const auto& l : lines) {
    nb[l[0]].push_back(l[1]);
    nb[l[1]].push_back(l[0]);
  }
  for (const auto& [n, list] : nb)
    if (list.size() > 2) return {};
  if (!nb.count(start)) return {};
  std::vector<Index> out{start};
  Index prev = kNone, cur = start;
  for (std::size_t step = 0; step < lines.size(); ++step) {
    const auto& list = nb[cur];
    Index next = kNone;
    if (prev == kNone) {
      next = second != kNone ? second : list[0];
      if (std::find(list.begin(), list.end(), next) == list.end()) return {};
    } else {
      for (Index x : list)
        if (x != prev) next = x;
      if (list.size() == 2 && list[0] == list[1]) next = list[0];
    }
    if (next == kNone) return {};
    out.push_back(next);
    prev = cur;
    cur = next;
  }
  return out.size() == lines.size() + 1 ? out : std::vector<Index>{};
}

}  // namespace

ProjectReport project_boundary(const BRepQuery& query, HexMesh& mesh, const ProjectOptions& options) {
  const BRep& brep = query.brep();
  const MeshTopology& topo = mesh.topology;
  if (topo.num_vertices != brep.num_vertices() || topo.num_curves() != brep.num_curves() ||
      topo.num_surfaces() != brep.num_surfaces()) {
    throw InvalidInput(fmt::format("project_boundary: the mesh refers to {}/{}/{} vertices/curves/surfaces, the B-Rep "
                                   "has {}/{}/{}",
                                   topo.num_vertices, topo.num_curves(), topo.num_surfaces(), brep.num_vertices(),
                                   brep.num_curves(), brep.num_surfaces()));
  }
  ProjectReport report;
  const auto nn = static_cast<std::size_t>(mesh.num_nodes());
  report_progress(options.progress, "project", 0.0);

  // Step 1: vertex nodes onto their vertices.
  for (VertexId v = 0; v < brep.num_vertices(); ++v) {
    const Index n = mesh.vertex_node[static_cast<std::size_t>(v)];
    if (n == kNone) continue;
    const Vec3 p = brep.vertex_point(v);
    report.max_vertex_move = std::max(report.max_vertex_move, (mesh.nodes[static_cast<std::size_t>(n)] - p).norm());
    mesh.nodes[static_cast<std::size_t>(n)] = p;
  }

  // Step 2: curve nodes at equal arc-length steps along their curve, in chain order.
  std::vector<std::vector<std::array<Index, 2>>> curve_lines(static_cast<std::size_t>(brep.num_curves()));
  for (std::size_t l = 0; l < mesh.lines.size(); ++l)
    curve_lines[static_cast<std::size_t>(mesh.line_curve[l])].push_back(mesh.lines[l]);
  for (CurveId c = 0; c < brep.num_curves(); ++c) {
    const auto& lines = curve_lines[static_cast<std::size_t>(c)];
    if (lines.empty()) continue;
    const Curve& cu = brep.curves[static_cast<std::size_t>(c)];
    const Vec3 p0 = brep.points[static_cast<std::size_t>(cu.points[0])];
    const Vec3 p1 = brep.points[static_cast<std::size_t>(cu.points[1])];
    Index start = cu.start != kNone ? mesh.vertex_node[static_cast<std::size_t>(cu.start)] : kNone;
    if (start == kNone) {  // a closed curve without a vertex: the chain node nearest its first point
      double best = 1e300;
      for (const auto& l : lines)
        for (Index n : l) {
          const double d = (mesh.nodes[static_cast<std::size_t>(n)] - p0).squaredNorm();
          if (d < best || (d == best && n < start)) best = d, start = n;
        }
    }
    Index second = kNone;
    if (cu.closed()) {  // both neighbours of the start are candidates: follow the curve's direction
      double best = -1e300;
      for (const auto& l : lines) {
        const Index other = l[0] == start ? l[1] : l[1] == start ? l[0] : kNone;
        if (other == kNone) continue;
        const double d = (mesh.nodes[static_cast<std::size_t>(other)] - mesh.nodes[static_cast<std::size_t>(start)]).dot(p1 - p0);
        if (d > best || (d == best && other < second)) best = d, second = other;
      }
    }
    const std::vector<Index> chain = chain_from(lines, start, second);
    if (chain.empty() || (!cu.closed() && cu.end != kNone && chain.back() != mesh.vertex_node[static_cast<std::size_t>(cu.end)])) {
      report.notes.push_back(fmt::format("curve {}: its mesh lines are not one chain between its vertices; not projected", c));
      continue;
    }
    const double len = curve_length(brep, c);
    const double edges = static_cast<double>(chain.size() - 1);
    // Where each node goes: for an open curve half way between the equal step and the arc length
    // of its closest point (made increasing along the chain), so that nodes move little and stay
    // in order; for a closed curve the equal step.
    std::vector<double> at(chain.size());
    for (std::size_t k = 0; k < chain.size(); ++k) at[k] = len * static_cast<double>(k) / edges;
    if (!cu.closed()) {
      double prev = 0.0;
      for (std::size_t k = 1; k + 1 < chain.size(); ++k) {
        const double uniform = at[k];
        double near = query.closest_on_curve(c, mesh.nodes[static_cast<std::size_t>(chain[k])]).arc_length;
        near = std::clamp(near, prev, len);
        prev = near;
        at[k] = 0.5 * (uniform + near);
      }
    }
    for (std::size_t k = 1; k + 1 < chain.size(); ++k) {
      const Index n = chain[k];
      if (mesh.node_owner[static_cast<std::size_t>(n)].dim != Dim::Curve) continue;
      const Vec3 p = curve_point_at(brep, c, at[k]);
      report.max_curve_move = std::max(report.max_curve_move, (mesh.nodes[static_cast<std::size_t>(n)] - p).norm());
      mesh.nodes[static_cast<std::size_t>(n)] = p;
    }
    if (cu.closed() && cu.start == kNone && mesh.node_owner[static_cast<std::size_t>(start)].dim == Dim::Curve) {
      mesh.nodes[static_cast<std::size_t>(start)] = p0;
    }
  }
  report_progress(options.progress, "project", 0.3);

  // Step 3: surface nodes onto their surfaces, then relaxed on them (Jacobi rounds: the mean of the
  // quad neighbours, projected back).
  std::vector<Index> surface_nodes;
  for (std::size_t n = 0; n < nn; ++n)
    if (mesh.node_owner[n].dim == Dim::Surface) surface_nodes.push_back(static_cast<Index>(n));
  std::vector<double> moved(surface_nodes.size(), 0.0);
  tbb::parallel_for(std::size_t{0}, surface_nodes.size(), [&](std::size_t i) {
    const auto n = static_cast<std::size_t>(surface_nodes[i]);
    const SurfacePoint sp = query.closest_on_surface(mesh.node_owner[n].id, mesh.nodes[n]);
    moved[i] = sp.distance;
    mesh.nodes[n] = sp.point;
  });
  for (double d : moved) report.max_surface_move = std::max(report.max_surface_move, d);
  const Csr quad_nb = node_quad_neighbours(mesh);
  std::vector<Vec3> next(surface_nodes.size());
  for (int it = 0; it < options.surface_relax_iterations; ++it) {
    tbb::parallel_for(std::size_t{0}, surface_nodes.size(), [&](std::size_t i) {
      const Index n = surface_nodes[i];
      const auto row = quad_nb.row(n);
      Vec3 mean = Vec3::Zero();
      for (Index m : row) mean += mesh.nodes[static_cast<std::size_t>(m)];
      if (row.empty()) {
        next[i] = mesh.nodes[static_cast<std::size_t>(n)];
        return;
      }
      mean /= static_cast<double>(row.size());
      next[i] = query.closest_on_surface(mesh.node_owner[static_cast<std::size_t>(n)].id, mean).point;
    });
    for (std::size_t i = 0; i < surface_nodes.size(); ++i) mesh.nodes[static_cast<std::size_t>(surface_nodes[i])] = next[i];
  }
  report_progress(options.progress, "project", 0.7);

  // Step 4: interior nodes relaxed (Jacobi rounds of the Laplacian over hex edges). Guarded (an
  // option): no round may leave a hex below the floor or, where lower, below the worst scaled
  // Jacobian before the round of the hexes sharing a node with it.
  std::vector<Index> inner;
  for (std::size_t n = 0; n < nn; ++n)
    if (mesh.node_owner[n].dim == Dim::Volume) inner.push_back(static_cast<Index>(n));
  const Csr edge_nb = node_edge_neighbours(mesh);
  const bool guard = options.guard_volume_relax;
  const Csr hexes_at = guard ? node_hexes(mesh) : Csr{};
  std::vector<double> hex_sj(guard ? mesh.hexes.size() : 0);
  auto sj = [&](std::size_t h) { return hex_scaled_jacobian(hex_points(mesh, static_cast<Index>(h))); };
  // The scaled Jacobian of hex h with node n at `at` (the others where they are).
  auto sj_with = [&](std::size_t h, Index n, const Vec3& at) {
    std::array<Vec3, 8> p = hex_points(mesh, static_cast<Index>(h));
    for (std::size_t k = 0; k < 8; ++k)
      if (mesh.hexes[h][k] == n) p[k] = at;
    return hex_scaled_jacobian(p);
  };
  // What hex h may fall to in a round: the floor, or lower where a hex sharing a node with it is
  // already lower (a move that improves an inverted hex may cost its neighbours as much).
  std::vector<double> node_low(guard ? nn : 0), hex_low(guard ? mesh.hexes.size() : 0);
  auto allowed = [&](std::size_t h, double value) { return value >= hex_low[h]; };
  std::vector<Vec3> inner_next(inner.size());
  std::vector<Vec3> old_pos;
  for (int it = 0; it < options.volume_relax_iterations; ++it) {
    // 4a: the scaled Jacobians before the round.
    if (guard) {
      tbb::parallel_for(std::size_t{0}, hex_sj.size(), [&](std::size_t h) { hex_sj[h] = sj(h); });
      tbb::parallel_for(std::size_t{0}, nn, [&](std::size_t n) {
        double low = options.guard_floor;
        for (Index h : hexes_at.row(static_cast<Index>(n))) low = std::min(low, hex_sj[static_cast<std::size_t>(h)]);
        node_low[n] = low;
      });
      tbb::parallel_for(std::size_t{0}, hex_low.size(), [&](std::size_t h) {
        double low = options.guard_floor;
        for (Index k : mesh.hexes[h]) low = std::min(low, node_low[static_cast<std::size_t>(k)]);
        hex_low[h] = low;
      });
    }
    // 4b: each node's move to the mean of its neighbours, kept (when guarded) if no hex at it,
    // with the others where they are, falls below what is allowed.
    tbb::parallel_for(std::size_t{0}, inner.size(), [&](std::size_t i) {
      const Index n = inner[i];
      const auto row = edge_nb.row(n);
      inner_next[i] = mesh.nodes[static_cast<std::size_t>(n)];
      if (row.empty()) return;
      Vec3 mean = Vec3::Zero();
      for (Index m : row) mean += mesh.nodes[static_cast<std::size_t>(m)];
      mean /= static_cast<double>(row.size());
      if (guard)
        for (Index h : hexes_at.row(n))
          if (!allowed(static_cast<std::size_t>(h), sj_with(static_cast<std::size_t>(h), n, mean))) return;
      inner_next[i] = mean;
    });
    if (guard) {
      old_pos.resize(inner.size());
      for (std::size_t i = 0; i < inner.size(); ++i) old_pos[i] = mesh.nodes[static_cast<std::size_t>(inner[i])];
    }
    for (std::size_t i = 0; i < inner.size(); ++i) mesh.nodes[static_cast<std::size_t>(inner[i])] = inner_next[i];
    if (!guard) continue;
    // 4c: moves of neighbours together can still break a hex: put its moved nodes back, in hex id
    // order, pass by pass over the hexes at nodes put back, until every hex is allowed.
    std::vector<Index> check;
    for (std::size_t i = 0; i < inner.size(); ++i)
      if (!(inner_next[i] == old_pos[i]))
        for (Index h : hexes_at.row(inner[i])) check.push_back(h);
    while (!check.empty()) {
      std::sort(check.begin(), check.end());
      check.erase(std::unique(check.begin(), check.end()), check.end());
      std::vector<char> bad(check.size(), 0);
      tbb::parallel_for(std::size_t{0}, check.size(), [&](std::size_t j) {
        const auto h = static_cast<std::size_t>(check[j]);
        bad[j] = allowed(h, sj(h)) ? 0 : 1;
      });
      std::vector<Index> next_check;
      for (std::size_t j = 0; j < check.size(); ++j) {
        if (!bad[j]) continue;
        for (Index k : mesh.hexes[static_cast<std::size_t>(check[j])]) {
          if (mesh.node_owner[static_cast<std::size_t>(k)].dim != Dim::Volume) continue;
          const auto pos = std::lower_bound(inner.begin(), inner.end(), k);
          const auto i = static_cast<std::size_t>(pos - inner.begin());
          if (mesh.nodes[static_cast<std::size_t>(k)] == old_pos[i]) continue;
          mesh.nodes[static_cast<std::size_t>(k)] = old_pos[i];
          for (Index g : hexes_at.row(k)) next_check.push_back(g);
        }
      }
      check = std::move(next_check);
    }
  }
  report_progress(options.progress, "project", 1.0);
  return report;
}

}  // namespace hexembed
