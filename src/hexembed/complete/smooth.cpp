#include "hexembed/complete/smooth.hpp"

#include "hexembed/complete/adjacency.hpp"
#include "hexembed/quality/metrics.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <utility>

namespace hexembed {

namespace {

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
    while (static_cast<std::size_t>(c) < seen_at.size() && seen_at[static_cast<std::size_t>(c)] == static_cast<int>(v))
      ++c;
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
  /// `curve_nb`: per node, its neighbours along the mesh lines of its curve with the length of
  /// that line before smoothing (empty off curves).
  /// `edge_start`: the length of each hex edge of `edge_nb` (parallel to its items) before
  /// smoothing; `min_edge_fraction`: how far a move may shorten one (see SmoothOptions).
  NodeOptimiser(const BRepQuery& q, const HexMesh& m, const Csr& hexes_of, const Csr& edge_nb,
                const std::vector<double>& edge_start, double min_edge_fraction,
                const std::vector<std::vector<std::pair<Index, double>>>& curve_nb, int rounds)
      : q_(q),
        m_(m),
        hexes_of_(hexes_of),
        edge_nb_(edge_nb),
        edge_start_(edge_start),
        min_edge_fraction_(min_edge_fraction),
        curve_nb_(curve_nb),
        rounds_(rounds) {}

  /// Untangling phase: the smallest unnormalised corner determinant comes first in comparisons
  /// (maximising it untangles; the normalised value saturates at -1 and cannot).
  void set_untangle(bool on) { untangle_ = on; }

  /// The quality around node n with n at x: the worst and the mean of the values that depend on
  /// n (in each hex at n: the corners at n and at its three edge neighbours, and the centre).
  struct Score {
    double tangle = 1e300;  ///< untangling: the smallest corner determinant (unnormalised, / L^3)
    double worst = 2.0;
    double mean = 0.0;
    bool untangle = false;  ///< compare the tangle first (the untangling phase)
    /// Better: (when untangling: less tangled, else) a higher worst value, else the same worst
    /// value and a higher mean.
    [[nodiscard]] bool better_than(const Score& o) const {
      if (untangle && tangle > o.tangle + 1e-12) return true;
      if (untangle && tangle < o.tangle - 1e-12) return false;
      return worst > o.worst + 1e-12 || (worst >= o.worst - 1e-12 && mean > o.mean + 1e-12);
    }
  };
  /// `scale`: a length at the node (the unnormalised determinants are divided by its cube, so that
  /// the untangling term does not saturate as the normalised one does at -1).
  Score objective(Index n, const Vec3& x, double scale = 1.0) const {
    Score sc;
    sc.untangle = untangle_;
    int count = 0;
    const double inv = 1.0 / (scale * scale * scale);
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
        if (untangle_) {
          const Vec3& o = p[static_cast<std::size_t>(cc[0])];
          const double det =
              (p[static_cast<std::size_t>(cc[1])] - o)
                  .dot((p[static_cast<std::size_t>(cc[2])] - o).cross(p[static_cast<std::size_t>(cc[3])] - o));
          sc.tangle = std::min(sc.tangle, det * inv);
        }
      }
      sc.worst = std::min(sc.worst, hex_scaled_jacobian(p));  // the centre value (and the others)
    }
    if (count > 0) sc.mean /= count;
    return sc;
  }

  /// Returns the better position for n (or its current one).
  Vec3 optimise(Index n) const {
    const EntityRef owner = m_.node_owner[static_cast<std::size_t>(n)];
    Vec3 x = m_.nodes[static_cast<std::size_t>(n)];
    // The free directions and the projection back onto the node's entity.
    std::array<Vec3, 3> dirs{Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    int ndirs = 3;
    auto project = [&](const Vec3& p) -> Vec3 {
      if (owner.dim == Dim::Surface) return q_.closest_on_surface(owner.id, p).point;
      if (owner.dim == Dim::Curve) return q_.closest_on_curve(owner.id, p).point;
      return p;
    };
    // Trial moves stay in the tangent plane (line) at the node; only the chosen position is
    // projected onto the entity (one closest-point query per node instead of one per trial).
    auto slide = [&](const Vec3& p) -> Vec3 { return p; };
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
    // A curve node keeps its place in the curve's chain: it stays on its side of each chain
    // neighbour and at least 30 % of their gap before smoothing away from it. Without this, the
    // untangler can trade an inverted corner for a collapsed curve edge (a determinant of 0 beats
    // a negative one), and the neighbours' mean projected onto the curve can land on the next node.
    const Vec3 x0 = x;
    auto keeps_order = [&](const Vec3& y) {
      if (owner.dim != Dim::Curve) return true;
      for (const auto& [w, start_gap] : curve_nb_[static_cast<std::size_t>(n)]) {
        const Vec3& xw = m_.nodes[static_cast<std::size_t>(w)];
        const Vec3 d0 = x0 - xw;
        const double d0n = d0.norm();
        if (!(d0n > 0)) continue;
        if ((y - xw).dot(d0) / d0n <= 0.3 * start_gap) return false;
      }
      return true;
    };
    // No hex edge at the node gets shorter than `min_edge_fraction` of its length before smoothing
    // (or than it already is): the scaled Jacobian does not see a hex flattened into a pancake, and
    // without this the sheets' hexes get edge ratios of 1e3 and more.
    const auto first = static_cast<std::size_t>(edge_nb_.offsets[static_cast<std::size_t>(n)]);
    std::vector<double> floor(nb.size());
    for (std::size_t j = 0; j < nb.size(); ++j)
      floor[j] = std::min(min_edge_fraction_ * edge_start_[first + j],
                          (x0 - m_.nodes[static_cast<std::size_t>(nb[j])]).norm());
    auto keeps_edges = [&](const Vec3& y) {
      for (std::size_t j = 0; j < nb.size(); ++j)
        if ((y - m_.nodes[static_cast<std::size_t>(nb[j])]).norm() < floor[j]) return false;
      return true;
    };
    auto allowed = [&](const Vec3& y) { return keeps_order(y) && keeps_edges(y); };
    len /= static_cast<double>(nb.size());
    mean /= static_cast<double>(nb.size());
    Score f = objective(n, x, len);
    // First guess: the mean of the neighbours (Laplacian), projected.
    {
      const Vec3 y = project(mean);
      const Score fy = objective(n, y, len);
      if (allowed(y) && fy.better_than(f)) x = y, f = fy;
    }
    double step = len / 3.0;
    for (int r = 0; r < rounds_; ++r) {
      Vec3 best = x;
      Score fbest = f;
      for (int d = 0; d < ndirs; ++d)
        for (double sign : {1.0, -1.0}) {
          const Vec3 y = slide(x + sign * step * dirs[static_cast<std::size_t>(d)]);
          if (!allowed(y)) continue;
          const Score fy = objective(n, y, len);
          if (fy.better_than(fbest)) best = y, fbest = fy;
        }
      if (fbest.better_than(f)) {
        x = best;
        f = fbest;
      } else {
        step *= 0.5;
      }
    }
    if (owner.dim == Dim::Surface || owner.dim == Dim::Curve) {
      // Back onto the entity; kept only if that is still better than where the node was.
      const Vec3 y = project(x);
      return allowed(y) && objective(n, y, len).better_than(objective(n, x0, len)) ? y : x0;
    }
    return x;
  }

 private:
  const BRepQuery& q_;
  const HexMesh& m_;
  const Csr& hexes_of_;
  const Csr& edge_nb_;
  const std::vector<double>& edge_start_;
  double min_edge_fraction_;
  const std::vector<std::vector<std::pair<Index, double>>>& curve_nb_;
  int rounds_;
  bool untangle_ = false;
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
  // Neighbours along each curve's mesh lines, with the line's length before smoothing.
  std::vector<std::vector<std::pair<Index, double>>> curve_nb(nn);
  for (const auto& [a, b] : mesh.lines) {
    const double gap = (mesh.nodes[static_cast<std::size_t>(a)] - mesh.nodes[static_cast<std::size_t>(b)]).norm();
    curve_nb[static_cast<std::size_t>(a)].emplace_back(b, gap);
    curve_nb[static_cast<std::size_t>(b)].emplace_back(a, gap);
  }
  std::vector<double> edge_start(edge_nb.items.size());
  for (Index a = 0; a < edge_nb.rows(); ++a) {
    const auto first = static_cast<std::size_t>(edge_nb.offsets[static_cast<std::size_t>(a)]);
    const auto row = edge_nb.row(a);
    for (std::size_t j = 0; j < row.size(); ++j)
      edge_start[first + j] =
          (mesh.nodes[static_cast<std::size_t>(a)] - mesh.nodes[static_cast<std::size_t>(row[j])]).norm();
  }
  NodeOptimiser opt(query, mesh, hexes_of, edge_nb, edge_start, options.min_edge_fraction, curve_nb,
                    options.node_rounds);
  std::vector<double> sj(nh);
  std::vector<Vec3> saved_nodes;  // the nodes of the best state seen so far
  auto measure = [&] {
    tbb::parallel_for(std::size_t{0}, nh,
                      [&](std::size_t h) { sj[h] = hex_scaled_jacobian(hex_points(mesh, static_cast<Index>(h))); });
  };
  measure();
  report.initial_min = *std::min_element(sj.begin(), sj.end());
  double current_min = report.initial_min;
  double best_min = current_min;
  int stalled_sweeps = 0;
  bool untangling = false, untangled_once = false;
  int kicks = 0;  // restarts from the neighbours' means at a local optimum
  // The best state seen (fewest inverted hexes, then the highest worst value) and its nodes.
  std::pair<std::int64_t, double> best_key{std::numeric_limits<std::int64_t>::max(), -2.0};
  auto current_key = [&] {
    const std::int64_t inv = std::count_if(sj.begin(), sj.end(), [](double v) { return v <= 0.0; });
    return std::pair<std::int64_t, double>{inv, *std::min_element(sj.begin(), sj.end())};
  };
  auto better_key = [](const std::pair<std::int64_t, double>& a, const std::pair<std::int64_t, double>& b) {
    return a.first < b.first || (a.first == b.first && a.second > b.second);
  };
  auto remember_best = [&] {
    const auto k = current_key();
    if (better_key(k, best_key)) {
      best_key = k;
      saved_nodes = mesh.nodes;
    }
  };

  std::int64_t fewest_inverted = std::numeric_limits<std::int64_t>::max();
  // The phase switches: untangling (the smallest determinant first) and back to quality.
  auto start_untangling = [&] {
    untangling = true;
    opt.set_untangle(true);
    stalled_sweeps = 0;
  };
  auto end_untangling = [&] {
    untangling = false;
    untangled_once = true;
    opt.set_untangle(false);
    stalled_sweeps = 0;
    best_min = current_min;
  };
  // A tangled start untangles first (the negative determinants before the worst value).
  if (current_min <= 0.0) start_untangling();

  // Step 2: sweeps over the nodes of the bad hexes, colour by colour.
  for (int it = 0; it < options.max_iterations && current_min < options.min_quality; ++it) {
    report_progress(options.progress, "smooth", static_cast<double>(it) / options.max_iterations);
    // Untangling moves only the nodes of inverted hexes (the rest keeps its shape for the quality
    // phase); the quality phase the nodes of hexes below the target plus the margin.
    const double bar = untangling ? 1e-12 : options.min_quality + options.margin;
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
    const auto inverted = std::count_if(sj.begin(), sj.end(), [](double v) { return v <= 0.0; });
    if (untangling) {  // progress while untangling: fewer inverted hexes
      stalled_sweeps = inverted < fewest_inverted ? 0 : stalled_sweeps + 1;
      fewest_inverted = std::min<std::int64_t>(fewest_inverted, inverted);
    } else {
      stalled_sweeps = new_min > best_min + 1e-3 ? 0 : stalled_sweeps + 1;
    }
    best_min = std::max(best_min, new_min);
    current_min = new_min;
    if (moves == 0 || stalled_sweeps >= options.patience) {
      // Stalled with inverted hexes left: switch to untangling (the negative determinants first)
      // until none is left, then back to raising the worst value. At most one switch each way.
      if (current_min <= 0.0 && !untangling && !untangled_once) {
        start_untangling();
        continue;
      }
      if (untangling) {
        end_untangling();
        continue;
      }
      if (current_min < options.min_quality && kicks < options.max_kicks) {
        // At a local optimum below the target: move the interior nodes of the worst hexes (the
        // inverted ones, else those within 0.05 of the worst) to the mean of their neighbours,
        // even if worse, and start again from there. The best state seen is kept in the end.
        ++kicks;
        remember_best();
        const double kick_bar = current_min <= 0.0 ? 0.0 : current_min + 0.05;
        std::vector<std::pair<Index, Vec3>> moved;
        for (std::size_t h = 0; h < nh; ++h) {
          if (sj[h] > kick_bar) continue;
          for (Index v : mesh.hexes[h]) {
            if (mesh.node_owner[static_cast<std::size_t>(v)].dim != Dim::Volume) continue;
            Vec3 mean = Vec3::Zero();
            const auto row = edge_nb.row(v);
            for (Index w : row) mean += mesh.nodes[static_cast<std::size_t>(w)];
            if (!row.empty()) moved.emplace_back(v, mean / static_cast<double>(row.size()));
          }
        }
        for (const auto& [v, x] : moved) mesh.nodes[static_cast<std::size_t>(v)] = x;
        measure();
        current_min = *std::min_element(sj.begin(), sj.end());
        best_min = current_min;
        untangling = current_min <= 0.0;
        untangled_once = false;
        opt.set_untangle(untangling);
        fewest_inverted = std::numeric_limits<std::int64_t>::max();
        stalled_sweeps = 0;
        continue;
      }
      break;
    }
    if (untangling && current_min > 0.0) end_untangling();
  }
  if (kicks > 0 && better_key(best_key, current_key())) {  // a kick made it worse: back to the best
    mesh.nodes = saved_nodes;
    measure();
    current_min = *std::min_element(sj.begin(), sj.end());
  }
  report.final_min = current_min;
  report.final_mean = std::accumulate(sj.begin(), sj.end(), 0.0) / static_cast<double>(nh);
  report.reached = report.final_min >= options.min_quality;
  report_progress(options.progress, "smooth", 1.0);
  return report;
}

}  // namespace hexembed
