#include "hexembed/complete/smooth.hpp"

#include "hexembed/complete/adjacency.hpp"
#include "hexembed/quality/metrics.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace hexembed {

namespace {

std::array<Vec3, 8> hex_points(const HexMesh& m, Index h) {
  std::array<Vec3, 8> p;
  for (std::size_t k = 0; k < 8; ++k) p[k] = m.nodes[static_cast<std::size_t>(m.hexes[static_cast<std::size_t>(h)][k])];
  return p;
}

/// Greedy colouring in node order: the smallest colour no node sharing a hex already has.
std::vector<int> colour_nodes(const HexMesh& mesh, const Csr& hexes_of, int* count) {
  const auto n = static_cast<std::size_t>(mesh.num_nodes());
  std::vector<int> colour(n, -1);
  std::vector<int> seen_at(64, -1);
  int ncol = 0;
  for (std::size_t v = 0; v < n; ++v) {
    for (Index h : hexes_of.row(static_cast<Index>(v)))
      for (Index w : mesh.hexes[static_cast<std::size_t>(h)]) {
        const int c = colour[static_cast<std::size_t>(w)];
        if (c >= 0) {
          if (static_cast<std::size_t>(c) >= seen_at.size()) seen_at.resize(static_cast<std::size_t>(c) + 1, -1);
          seen_at[static_cast<std::size_t>(c)] = static_cast<int>(v);
        }
      }
    int c = 0;
    while (static_cast<std::size_t>(c) < seen_at.size() && seen_at[static_cast<std::size_t>(c)] == static_cast<int>(v)) ++c;
    colour[v] = c;
    ncol = std::max(ncol, c + 1);
  }
  *count = ncol;
  return colour;
}

/// The node optimiser: the worst scaled Jacobian of the hexes at one node as a function of where
/// the node is, searched over the node's freedom (a pattern search with projection).
class NodeOptimiser {
 public:
  NodeOptimiser(const BRepQuery& q, const HexMesh& m, const Csr& hexes_of, const Csr& edge_nb, int rounds)
      : q_(q), m_(m), hexes_of_(hexes_of), edge_nb_(edge_nb), rounds_(rounds) {}

  /// The quality around node n with n at x: the worst and the mean of the values that depend on
  /// n (in each hex at n: the corners at n and at its three edge neighbours, and the centre).
  struct Score {
    double worst = 2.0;
    double mean = 0.0;
    /// Better: a higher worst value, or the same worst value and a higher mean.
    [[nodiscard]] bool better_than(const Score& o) const {
      return worst > o.worst + 1e-12 || (worst >= o.worst - 1e-12 && mean > o.mean + 1e-12);
    }
  };
  Score objective(Index n, const Vec3& x) const {
    Score sc;
    int count = 0;
    for (Index h : hexes_of_.row(n)) {
      auto p = hex_points(m_, h);
      int local = -1;
      for (std::size_t k = 0; k < 8; ++k)
        if (m_.hexes[static_cast<std::size_t>(h)][k] == n) p[k] = x, local = static_cast<int>(k);
      for (int c = 0; c < 8; ++c) {
        const auto& cc = kHexCorners[static_cast<std::size_t>(c)];
        if (cc[0] != local && cc[1] != local && cc[2] != local && cc[3] != local) continue;
        const double v = corner_scaled_jacobian(p, c);
        sc.worst = std::min(sc.worst, v);
        sc.mean += v;
        ++count;
      }
      const double centre = hex_scaled_jacobian(p);  // includes the centre (and bounds the corners)
      sc.worst = std::min(sc.worst, centre);
    }
    if (count > 0) sc.mean /= count;
    return sc;
  }

  /// Returns the better position for n (or its current one).
  Vec3 optimise(Index n) const {
    const EntityRef owner = m_.node_owner[static_cast<std::size_t>(n)];
    Vec3 x = m_.nodes[static_cast<std::size_t>(n)];
    Score f = objective(n, x);
    // The free directions and the projection back onto the node's entity.
    std::array<Vec3, 3> dirs{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    int ndirs = 3;
    auto project = [&](const Vec3& p) -> Vec3 {
      if (owner.dim == Dim::Surface) return q_.closest_on_surface(owner.id, p).point;
      if (owner.dim == Dim::Curve) return q_.closest_on_curve(owner.id, p).point;
      return p;
    };
    if (owner.dim == Dim::Surface) {
      const Vec3 nrm = q_.closest_on_surface(owner.id, x).normal;
      const Vec3 a = std::abs(nrm.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
      dirs[0] = nrm.cross(a).normalized();
      dirs[1] = nrm.cross(dirs[0]).normalized();
      ndirs = 2;
    } else if (owner.dim == Dim::Curve) {
      dirs[0] = q_.closest_on_curve(owner.id, x).tangent;
      ndirs = 1;
    }
    // The step: a third of the mean edge length at the node.
    double len = 0.0;
    const auto nb = edge_nb_.row(n);
    Vec3 mean = Vec3::Zero();
    for (Index w : nb) {
      len += (m_.nodes[static_cast<std::size_t>(w)] - x).norm();
      mean += m_.nodes[static_cast<std::size_t>(w)];
    }
    if (nb.empty() || !(len > 0)) return x;
    len /= static_cast<double>(nb.size());
    mean /= static_cast<double>(nb.size());
    // First guess: the mean of the neighbours (Laplacian), projected.
    {
      const Vec3 y = project(mean);
      const Score fy = objective(n, y);
      if (fy.better_than(f)) x = y, f = fy;
    }
    double step = len / 3.0;
    for (int r = 0; r < rounds_; ++r) {
      Vec3 best = x;
      Score fbest = f;
      // The axis directions and the diagonals of the free directions (a pattern of 3^k - 1 moves).
      const int total = ndirs == 3 ? 27 : ndirs == 2 ? 9 : 3;
      for (int code = 0; code < total; ++code) {
        Vec3 move = Vec3::Zero();
        int c = code;
        for (int d = 0; d < ndirs; ++d, c /= 3) move += static_cast<double>(c % 3 - 1) * dirs[static_cast<std::size_t>(d)];
        if (move.squaredNorm() == 0.0) continue;
        const Vec3 y = project(x + (step / move.norm()) * move);
        const Score fy = objective(n, y);
        if (fy.better_than(fbest)) best = y, fbest = fy;
      }
      if (fbest.better_than(f)) {
        x = best;
        f = fbest;
      } else {
        step *= 0.5;
      }
    }
    return x;
  }

 private:
  const BRepQuery& q_;
  const HexMesh& m_;
  const Csr& hexes_of_;
  const Csr& edge_nb_;
  int rounds_;
};

}  // namespace

SmoothReport smooth_mesh(const BRepQuery& query, HexMesh& mesh, const SmoothOptions& options) {
  SmoothReport report;
  const auto nh = static_cast<std::size_t>(mesh.num_hexes());
  const auto nn = static_cast<std::size_t>(mesh.num_nodes());
  report_progress(options.progress, "smooth", 0.0);
  if (nh == 0) {
    report.initial_min = report.final_min = report.final_mean = 1.0;
    report.reached = true;
    return report;
  }
  // Step 1: adjacency and colouring.
  const Csr hexes_of = node_hexes(mesh);
  const Csr edge_nb = node_edge_neighbours(mesh);
  const std::vector<int> colour = colour_nodes(mesh, hexes_of, &report.colours);
  const NodeOptimiser opt(query, mesh, hexes_of, edge_nb, options.node_rounds);
  std::vector<double> sj(nh);
  auto measure = [&] {
    tbb::parallel_for(std::size_t{0}, nh, [&](std::size_t h) { sj[h] = hex_scaled_jacobian(hex_points(mesh, static_cast<Index>(h))); });
  };
  measure();
  report.initial_min = *std::min_element(sj.begin(), sj.end());
  double current_min = report.initial_min;
  double best_min = current_min;
  int stalled_sweeps = 0;

  // Step 2: sweeps over the nodes of the bad hexes, colour by colour.
  for (int it = 0; it < options.max_iterations && current_min < options.min_quality; ++it) {
    report_progress(options.progress, "smooth", static_cast<double>(it) / options.max_iterations);
    const double bar = options.min_quality + options.margin;
    std::vector<char> active(nn, 0);
    for (std::size_t h = 0; h < nh; ++h)
      if (sj[h] < bar)
        for (Index v : mesh.hexes[h])
          if (mesh.node_owner[static_cast<std::size_t>(v)].dim != Dim::Vertex) active[static_cast<std::size_t>(v)] = 1;
    std::vector<std::vector<Index>> by_colour(static_cast<std::size_t>(report.colours));
    for (std::size_t v = 0; v < nn; ++v)
      if (active[v]) by_colour[static_cast<std::size_t>(colour[v])].push_back(static_cast<Index>(v));
    std::int64_t moves = 0;
    for (const auto& nodes : by_colour) {
      std::vector<Vec3> next(nodes.size());
      tbb::parallel_for(std::size_t{0}, nodes.size(), [&](std::size_t i) { next[i] = opt.optimise(nodes[i]); });
      for (std::size_t i = 0; i < nodes.size(); ++i) {
        Vec3& x = mesh.nodes[static_cast<std::size_t>(nodes[i])];
        if (next[i] != x) ++moves;
        x = next[i];
      }
    }
    report.moves += moves;
    ++report.iterations;
    measure();
    const double new_min = *std::min_element(sj.begin(), sj.end());
    stalled_sweeps = new_min > best_min + 1e-6 ? 0 : stalled_sweeps + 1;
    best_min = std::max(best_min, new_min);
    current_min = new_min;
    if (moves == 0 || stalled_sweeps >= 6) break;
  }
  report.final_min = current_min;
  report.final_mean = std::accumulate(sj.begin(), sj.end(), 0.0) / static_cast<double>(nh);
  report.reached = report.final_min >= options.min_quality;
  report_progress(options.progress, "smooth", 1.0);
  return report;
}

}  // namespace hexembed
