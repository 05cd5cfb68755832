#include "hexembed/complete/optimize.hpp"

#include "hexembed/complete/adjacency.hpp"
#include "hexembed/quality/metrics.hpp"

#include <LBFGS.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace hexembed {

namespace {

using Clock = std::chrono::steady_clock;

/// Garanzha et al.'s regularised determinant chi(D, eps) = (D + sqrt(eps^2 + D^2)) / 2, in the
/// form that keeps its precision for D < 0; positive for eps > 0, tends to max(D, 0) as eps -> 0.
double chi(double d, double eps) {
  const double r = std::sqrt(eps * eps + d * d);
  return d > 0 ? 0.5 * (d + r) : 0.5 * eps * eps / (r - d);
}

/// The centre frame (Verdict's principal axes) as signs of the 8 corners in each axis; the axes
/// are divided by 4 so that they are mean edge vectors.
constexpr std::array<std::array<double, 8>, 3> kCentre = {
    {{-1, 1, 1, -1, -1, 1, 1, -1}, {-1, -1, 1, 1, -1, -1, 1, 1}, {-1, -1, -1, -1, 1, 1, 1, 1}}};

/// The parameters of the frame energy.
struct EnergyParams {
  double eps = 1.0;      ///< regularisation of the determinant
  double theta = 0.5;    ///< weight of the volume term
  double quality = 0.0;  ///< weight of the quality term (0: untangling energy only)
  double target = 0.5;   ///< the quality term is (target / SJ)^power
  double power = 8.0;
};

/// x^p, by squaring for p = 8 (the default), else std::pow.
double power_of(double x, double p) {
  if (p == 8.0) {
    const double x2 = x * x, x4 = x2 * x2;
    return x4 * x4;
  }
  return std::pow(x, p);
}

/// The energy of one frame with Jacobian columns j (edge vectors over the target size) and its
/// gradient with respect to the columns (written to g). The shape term is (tr(J^T J) / 3)^(3/2) /
/// chi(det J): Garanzha et al.'s tr(J^T J) / det^(2/3) to the power 3/2 (the same minimisers,
/// scale-invariant, no cube root).
double frame_energy(const std::array<Vec3, 3>& j, const EnergyParams& p, std::array<Vec3, 3>& g) {
  const std::array<Vec3, 3> k{j[1].cross(j[2]), j[2].cross(j[0]), j[0].cross(j[1])};  // d det / d j_i
  const double det = j[0].dot(k[0]);
  const double r = std::sqrt(p.eps * p.eps + det * det);
  const double c = det > 0 ? 0.5 * (det + r) : 0.5 * p.eps * p.eps / (r - det);  // chi(det, eps)
  const double cd = 0.5 + 0.5 * det / r;                                         // chi'(det)
  const double ic = 1.0 / c;
  const std::array<double, 3> n2{j[0].squaredNorm(), j[1].squaredNorm(), j[2].squaredNorm()};
  const double t3 = (n2[0] + n2[1] + n2[2]) * (1.0 / 3.0);
  const double rt = std::sqrt(t3);
  const double shape = t3 * rt * ic, volume = (1.0 + det * det) * ic;
  double f = (1.0 - p.theta) * shape + p.theta * volume;
  const double a1 = (1.0 - p.theta) * rt * ic;
  double a2 = (-(1.0 - p.theta) * shape * cd + p.theta * (2.0 * det - volume * cd)) * ic;
  std::array<double, 3> b{a1, a1, a1};
  if (p.quality > 0) {
    // The regularised scaled Jacobian chi(det) / (|j0| |j1| |j2|) and the term (target / SJ)^p.
    const double prod = std::sqrt(n2[0] * n2[1] * n2[2]);
    if (!(prod > 1e-300)) return std::numeric_limits<double>::infinity();
    const double ip = 1.0 / prod;
    const double sj = c * ip;
    const double q = power_of(p.target * prod * ic, p.power);
    f += p.quality * q;
    const double w = -p.quality * p.power * q * prod * ic;  // d term / d sj
    a2 += w * cd * ip;
    for (std::size_t i = 0; i < 3; ++i) b[i] -= w * sj / n2[i];
  }
  for (std::size_t i = 0; i < 3; ++i) g[i] = b[i] * j[i] + a2 * k[i];
  return f;
}

/// The energy of hex `p` (its 9 frames, target size s) and its gradient per corner (written to g).
double hex_energy(const std::array<Vec3, 8>& p, double s, const EnergyParams& ep, std::array<Vec3, 8>& g) {
  g.fill(Vec3::Zero());
  double f = 0.0;
  const double inv = 1.0 / s;
  std::array<Vec3, 3> j, gj;
  for (const auto& cc : kHexCorners) {
    const Vec3& o = p[static_cast<std::size_t>(cc[0])];
    for (std::size_t i = 0; i < 3; ++i) j[i] = (p[static_cast<std::size_t>(cc[i + 1])] - o) * inv;
    f += frame_energy(j, ep, gj);
    for (std::size_t i = 0; i < 3; ++i) gj[i] *= inv;
    g[static_cast<std::size_t>(cc[1])] += gj[0];
    g[static_cast<std::size_t>(cc[2])] += gj[1];
    g[static_cast<std::size_t>(cc[3])] += gj[2];
    g[static_cast<std::size_t>(cc[0])] -= gj[0] + gj[1] + gj[2];
  }
  // The centre frame: the principal axes over 4 (sums of the 4 edges along each hex direction).
  const double q = 0.25 * inv;
  j[0] = ((p[1] - p[0]) + (p[2] - p[3]) + (p[5] - p[4]) + (p[6] - p[7])) * q;
  j[1] = ((p[3] - p[0]) + (p[2] - p[1]) + (p[7] - p[4]) + (p[6] - p[5])) * q;
  j[2] = ((p[4] - p[0]) + (p[5] - p[1]) + (p[6] - p[2]) + (p[7] - p[3])) * q;
  f += frame_energy(j, ep, gj);
  for (std::size_t k = 0; k < 8; ++k)
    g[k] += q * (kCentre[0][k] * gj[0] + kCentre[1][k] * gj[1] + kCentre[2][k] * gj[2]);
  return f;
}

/// The smallest normalised frame determinant of hex p (target size s): det(J) over its 9 frames.
double hex_min_det(const std::array<Vec3, 8>& p, double s) {
  double out = std::numeric_limits<double>::infinity();
  const double inv3 = 1.0 / (s * s * s);
  for (const auto& cc : kHexCorners) {
    const Vec3& o = p[static_cast<std::size_t>(cc[0])];
    const Vec3 a = p[static_cast<std::size_t>(cc[1])] - o, b = p[static_cast<std::size_t>(cc[2])] - o,
               c = p[static_cast<std::size_t>(cc[3])] - o;
    out = std::min(out, a.dot(b.cross(c)) * inv3);
  }
  std::array<Vec3, 3> x;
  for (std::size_t i = 0; i < 3; ++i) {
    x[i] = Vec3::Zero();
    for (std::size_t k = 0; k < 8; ++k) x[i] += kCentre[i][k] * p[k];
    x[i] *= 0.25;
  }
  return std::min(out, x[0].dot(x[1].cross(x[2])) * inv3);
}

/// One independent part of the work: free nodes and the hexes whose energy depends on them (no
/// hex has free nodes of two components).
struct Component {
  std::vector<Index> free;   ///< free nodes, increasing
  std::vector<Index> hexes;  ///< hexes with a free node, increasing
};

/// Seeds: the hexes with a scaled Jacobian below `bar`, grown by `rings` rings through shared
/// nodes; their nodes other than vertex nodes are free. Split into components joined through
/// hexes, in the order of their smallest free node.
std::vector<Component> make_components(const HexMesh& mesh, const Csr& hexes_of, const std::vector<double>& sj,
                                       double bar, int rings) {
  const auto nh = static_cast<std::size_t>(mesh.num_hexes());
  const auto nn = static_cast<std::size_t>(mesh.num_nodes());
  std::vector<char> in(nh, 0);
  for (std::size_t h = 0; h < nh; ++h) in[h] = sj[h] < bar ? 1 : 0;
  std::vector<char> node_in(nn, 0);
  for (int r = 0; r < rings; ++r) {
    for (std::size_t h = 0; h < nh; ++h)
      if (in[h])
        for (Index v : mesh.hexes[h]) node_in[static_cast<std::size_t>(v)] = 1;
    for (std::size_t v = 0; v < nn; ++v)
      if (node_in[v])
        for (Index h : hexes_of.row(static_cast<Index>(v))) in[static_cast<std::size_t>(h)] = 1;
  }
  // Free nodes, joined through the hexes at them (union-find, the smallest node as the root).
  std::vector<Index> root(nn, kNone);
  for (std::size_t h = 0; h < nh; ++h)
    if (in[h])
      for (Index v : mesh.hexes[h])
        if (mesh.node_owner[static_cast<std::size_t>(v)].dim != Dim::Vertex) root[static_cast<std::size_t>(v)] = v;
  auto find = [&](Index v) {
    while (root[static_cast<std::size_t>(v)] != v) {
      root[static_cast<std::size_t>(v)] = root[static_cast<std::size_t>(root[static_cast<std::size_t>(v)])];
      v = root[static_cast<std::size_t>(v)];
    }
    return v;
  };
  std::vector<char> energy_hex(nh, 0);
  for (std::size_t v = 0; v < nn; ++v) {
    if (root[v] == kNone) continue;
    for (Index h : hexes_of.row(static_cast<Index>(v))) {
      energy_hex[static_cast<std::size_t>(h)] = 1;
      for (Index w : mesh.hexes[static_cast<std::size_t>(h)]) {
        if (root[static_cast<std::size_t>(w)] == kNone) continue;
        const Index a = find(static_cast<Index>(v)), b = find(w);
        if (a != b) root[static_cast<std::size_t>(std::max(a, b))] = std::min(a, b);
      }
    }
  }
  std::vector<Component> out;
  std::vector<Index> index_of(nn, kNone);  // component root -> component index
  for (std::size_t v = 0; v < nn; ++v) {
    if (root[v] == kNone) continue;
    const auto r = static_cast<std::size_t>(find(static_cast<Index>(v)));
    if (index_of[r] == kNone) {
      index_of[r] = static_cast<Index>(out.size());
      out.emplace_back();
    }
    out[static_cast<std::size_t>(index_of[r])].free.push_back(static_cast<Index>(v));
  }
  for (std::size_t h = 0; h < nh; ++h) {
    if (!energy_hex[h]) continue;
    for (Index w : mesh.hexes[h])
      if (root[static_cast<std::size_t>(w)] != kNone) {
        out[static_cast<std::size_t>(index_of[static_cast<std::size_t>(find(w))])].hexes.push_back(
            static_cast<Index>(h));
        break;
      }
  }
  return out;
}

/// The optimisation problem of one component: the free nodes' displacements in their frames, in
/// local numbering (free nodes first, then the fixed nodes of its hexes). Node i is at
/// x0_i + s_i T_i u_i, with T_i its free directions (3 inside a volume, the tangent plane on a
/// surface, the tangent on a curve) and s_i a length at the node.
class Problem {
 public:
  Problem(const BRepQuery& q, HexMesh& mesh, const Csr& edge_nb, const Component& c)
      : q_(q), mesh_(mesh), nodes_(c.free), nfree_(c.free.size()) {
    // Step 1: local numbering and connectivity.
    std::vector<std::pair<Index, Index>> local;  // (global, local) of the fixed nodes
    hex_.resize(c.hexes.size());
    size_.resize(c.hexes.size());
    for (std::size_t s = 0; s < c.hexes.size(); ++s) {
      const auto& hx = mesh.hexes[static_cast<std::size_t>(c.hexes[s])];
      for (std::size_t k = 0; k < 8; ++k) {
        const auto it = std::lower_bound(c.free.begin(), c.free.end(), hx[k]);
        if (it != c.free.end() && *it == hx[k]) {
          hex_[s][k] = static_cast<Index>(it - c.free.begin());
        } else {
          hex_[s][k] = kNone;
          local.emplace_back(hx[k], static_cast<Index>(s * 8 + k));
        }
      }
    }
    std::sort(local.begin(), local.end());
    for (std::size_t i = 0; i < local.size(); ++i) {
      if (i == 0 || local[i].first != local[i - 1].first) nodes_.push_back(local[i].first);
      const auto slot = static_cast<std::size_t>(local[i].second);
      hex_[slot / 8][slot % 8] = static_cast<Index>(nodes_.size() - 1);
    }
    pos_.resize(nodes_.size());
    for (std::size_t i = 0; i < nodes_.size(); ++i) pos_[i] = mesh.nodes[static_cast<std::size_t>(nodes_[i])];
    // Step 2: per free node its (hex, corner) items, in hex order.
    offsets_.assign(nfree_ + 1, 0);
    for (const auto& hx : hex_)
      for (Index v : hx)
        if (static_cast<std::size_t>(v) < nfree_) ++offsets_[static_cast<std::size_t>(v) + 1];
    for (std::size_t i = 0; i < nfree_; ++i) offsets_[i + 1] += offsets_[i];
    items_.resize(static_cast<std::size_t>(offsets_[nfree_]));
    std::vector<std::int64_t> fill(offsets_.begin(), offsets_.end() - 1);
    for (std::size_t s = 0; s < hex_.size(); ++s)
      for (std::size_t k = 0; k < 8; ++k) {
        const auto v = static_cast<std::size_t>(hex_[s][k]);
        if (v < nfree_) items_[static_cast<std::size_t>(fill[v]++)] = static_cast<std::int64_t>(s * 8 + k);
      }
    // Step 3: degrees of freedom and lengths (per node the mean of its edges, per hex of its 12).
    ndirs_.resize(nfree_);
    offset_.resize(nfree_ + 1);
    offset_[0] = 0;
    scale_.resize(nfree_);
    for (std::size_t i = 0; i < nfree_; ++i) {
      const Dim d = mesh.node_owner[static_cast<std::size_t>(nodes_[i])].dim;
      ndirs_[i] = d == Dim::Surface ? 2 : d == Dim::Curve ? 1 : 3;
      offset_[i + 1] = offset_[i] + ndirs_[i];
      double len = 0.0;
      const auto row = edge_nb.row(nodes_[i]);
      for (Index w : row) len += (mesh.nodes[static_cast<std::size_t>(w)] - pos_[i]).norm();
      scale_[i] = row.empty() || !(len > 0) ? 1.0 : len / static_cast<double>(row.size());
    }
    for (std::size_t s = 0; s < hex_.size(); ++s) {
      const auto p = points(s);
      double len = 0.0;
      for (const auto& e : kHexEdges)
        len += (p[static_cast<std::size_t>(e[1])] - p[static_cast<std::size_t>(e[0])]).norm();
      size_[s] = len > 0 ? len / 12.0 : 1.0;
    }
    base_.resize(nfree_);
    dirs_.resize(nfree_);
    grad_.resize(hex_.size() * 8);
    energy_.resize(hex_.size());
    take_frames();
  }

  [[nodiscard]] int dofs() const { return offset_.back(); }
  [[nodiscard]] std::size_t free_nodes() const { return nfree_; }
  [[nodiscard]] std::size_t hexes() const { return hex_.size(); }
  EnergyParams params;
  std::int64_t evaluations = 0;

  /// The energy at u and its gradient (LBFGS++'s functor).
  double operator()(const Eigen::VectorXd& u, Eigen::VectorXd& grad) {
    ++evaluations;
    place(u);
    parallel(hex_.size(), [&](std::size_t s) {
      std::array<Vec3, 8> g;
      energy_[s] = hex_energy(points(s), size_[s], params, g);
      for (std::size_t k = 0; k < 8; ++k) grad_[s * 8 + k] = g[k];
    });
    double f = 0.0;  // summed in hex order, whatever the threads did
    for (double e : energy_) f += e;
    f *= unit_;
    parallel(nfree_, [&](std::size_t i) {
      Vec3 gx = Vec3::Zero();
      for (auto it = offsets_[i]; it < offsets_[i + 1]; ++it)
        gx += grad_[static_cast<std::size_t>(items_[static_cast<std::size_t>(it)])];
      for (int d = 0; d < ndirs_[i]; ++d)
        grad[offset_[i] + d] = unit_ * scale_[i] * dirs_[i][static_cast<std::size_t>(d)].dot(gx);
    });
    if (!std::isfinite(f)) return std::numeric_limits<double>::infinity();
    if (f < best_f_) {
      best_f_ = f;
      best_u_ = u;
    }
    return f;
  }

  /// Runs L-BFGS from the current frames (u = 0) for at most `iterations`; moves the nodes to the
  /// best point found, projects them back onto their entities and takes new frames there. Returns
  /// the iterations used.
  int run(int iterations) {
    Eigen::VectorXd u = Eigen::VectorXd::Zero(dofs());
    if (u.size() == 0) return 0;
    LBFGSpp::LBFGSParam<double> lp;
    lp.m = 8;
    lp.max_iterations = iterations;
    lp.epsilon = 1e-8;
    lp.epsilon_rel = 0.0;
    lp.past = 3;
    lp.delta = 1e-7;
    lp.max_linesearch = 40;
    LBFGSpp::LBFGSSolver<double> solver(lp);
    // The energy in units of its value at the start: L-BFGS's first step is 1 / |gradient|, and
    // a start with a near-degenerate frame has an energy of 1e20 and more.
    const double start = energy();
    unit_ = std::isfinite(start) && start > 0 ? 1.0 / start : 1.0;
    best_f_ = std::numeric_limits<double>::infinity();
    best_u_ = u;
    double fx = 0.0;
    int its = 0;
    try {
      its = solver.minimize(*this, u, fx);
    } catch (const std::runtime_error&) {  // the line search gave up: keep the best point seen
      its = lp.max_iterations;
    } catch (const std::logic_error&) {  // not a descent direction (rounding at a minimum)
      its = 1;
    }
    unit_ = 1.0;
    place(best_u_);
    take_frames();
    return its;
  }

  /// The energy at the current node positions.
  double energy() {
    Eigen::VectorXd g(dofs());
    return (*this)(Eigen::VectorXd::Zero(dofs()), g);
  }

  /// The smallest normalised frame determinant over the component's hexes.
  [[nodiscard]] double min_det() const {
    double m = std::numeric_limits<double>::infinity();
    for (std::size_t s = 0; s < hex_.size(); ++s) m = std::min(m, hex_min_det(points(s), size_[s]));
    return m;
  }

  /// The scaled Jacobian of each of the component's hexes (into sj), and their (inverted, worst).
  void measure(std::vector<double>& sj) const {
    sj.resize(hex_.size());
    parallel(hex_.size(), [&](std::size_t s) { sj[s] = hex_scaled_jacobian(points(s)); });
  }

  /// The free nodes' positions (local order) and a way back to them.
  [[nodiscard]] std::vector<Vec3> state() const {
    return {pos_.begin(), pos_.begin() + static_cast<std::ptrdiff_t>(nfree_)};
  }
  void restore(const std::vector<Vec3>& x) {
    std::copy(x.begin(), x.end(), pos_.begin());
    take_frames();
  }

  /// Writes the free nodes into the mesh.
  void commit() const {
    for (std::size_t i = 0; i < nfree_; ++i) mesh_.nodes[static_cast<std::size_t>(nodes_[i])] = pos_[i];
  }

 private:
  /// Runs f(i) for i in [0, n): in parallel for large components, in order for small ones (which
  /// run side by side instead); the results are the same either way.
  template <class F>
  void parallel(std::size_t n, const F& f) const {
    if (n < 2048) {
      for (std::size_t i = 0; i < n; ++i) f(i);
    } else {
      tbb::parallel_for(std::size_t{0}, n, f);
    }
  }

  [[nodiscard]] std::array<Vec3, 8> points(std::size_t s) const {
    std::array<Vec3, 8> p;
    for (std::size_t k = 0; k < 8; ++k) p[k] = pos_[static_cast<std::size_t>(hex_[s][k])];
    return p;
  }

  /// Free node positions at u.
  void place(const Eigen::VectorXd& u) {
    parallel(nfree_, [&](std::size_t i) {
      Vec3 x = base_[i];
      for (int d = 0; d < ndirs_[i]; ++d) x += (scale_[i] * u[offset_[i] + d]) * dirs_[i][static_cast<std::size_t>(d)];
      pos_[i] = x;
    });
  }

  /// Each free node onto its entity (surface and curve nodes) and its free directions there.
  void take_frames() {
    parallel(nfree_, [&](std::size_t i) {
      const EntityRef owner = mesh_.node_owner[static_cast<std::size_t>(nodes_[i])];
      Vec3 x = pos_[i];
      auto& t = dirs_[i];
      if (owner.dim == Dim::Surface) {
        const SurfacePoint sp = q_.closest_on_surface(owner.id, x);
        x = sp.point;
        const Vec3 a = std::abs(sp.normal.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
        t[0] = sp.normal.cross(a).normalized();
        t[1] = sp.normal.cross(t[0]).normalized();
      } else if (owner.dim == Dim::Curve) {
        const CurvePoint cp = q_.closest_on_curve(owner.id, x);
        x = cp.point;
        t[0] = cp.tangent;
      } else {
        t = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
      }
      base_[i] = x;
      pos_[i] = x;
    });
  }

  const BRepQuery& q_;
  HexMesh& mesh_;
  std::vector<Index> nodes_;  ///< local -> global node
  std::size_t nfree_;
  std::vector<std::array<Index, 8>> hex_;  ///< local connectivity
  std::vector<Vec3> pos_;                  ///< local node positions
  std::vector<std::int64_t> offsets_, items_;
  std::vector<Vec3> base_;
  std::vector<std::array<Vec3, 3>> dirs_;
  std::vector<int> ndirs_;
  std::vector<double> scale_;
  std::vector<int> offset_;
  std::vector<double> size_;  ///< per hex: its target size
  std::vector<Vec3> grad_;    ///< per hex and corner: d energy / d position
  std::vector<double> energy_;
  double best_f_ = 0.0;
  Eigen::VectorXd best_u_;
  double unit_ = 1.0;  ///< the energy's unit during a run
};

/// (inverted hexes, worst scaled Jacobian): the state order, fewer inverted first.
struct StateKey {
  std::int64_t inverted = std::numeric_limits<std::int64_t>::max();
  double worst = -2.0;
  [[nodiscard]] bool better_than(const StateKey& o) const {
    return inverted < o.inverted || (inverted == o.inverted && worst > o.worst);
  }
};

StateKey key_of(const std::vector<double>& sj) {
  StateKey k;
  k.inverted = std::count_if(sj.begin(), sj.end(), [](double v) { return v <= 0.0; });
  k.worst = sj.empty() ? 1.0 : *std::min_element(sj.begin(), sj.end());
  return k;
}

/// What one component's run did.
struct ComponentResult {
  int rounds = 0;
  std::int64_t iterations = 0, evaluations = 0;
  StateKey key;
  double energy = 0.0;  ///< at the end, with the phase's last parameters
};

/// Untangles one component: rounds of L-BFGS with eps lowered after each (Garanzha et al.'s
/// rule) until none of its hexes is inverted. Keeps its best state.
ComponentResult untangle(Problem& prob, const OptimizeOptions& o) {
  ComponentResult res;
  std::vector<double> sj;
  prob.measure(sj);
  StateKey best = key_of(sj);
  std::vector<Vec3> best_state = prob.state();
  prob.params.theta = o.theta;
  prob.params.eps = 1.0;
  double e_prev = prob.energy();
  int stalled = 0;
  for (int round = 0; round < o.max_iterations && best.inverted > 0 && stalled < 8; ++round) {
    res.iterations += prob.run(o.round_iterations);
    ++res.rounds;
    prob.measure(sj);
    const StateKey key = key_of(sj);
    const bool gained = key.better_than(best);
    if (gained) best = key, best_state = prob.state();
    const double e = prob.energy();
    const double det_min = prob.min_det();
    stalled = gained ? 0 : stalled + 1;
    const double sigma = std::max(1.0 - e / e_prev, 0.1);
    const double mu = (1.0 - sigma) * chi(det_min, prob.params.eps);
    prob.params.eps = det_min < mu ? 2.0 * std::sqrt(mu * (mu - det_min)) : 1e-10;
    e_prev = prob.energy();
  }
  prob.restore(best_state);
  res.energy = prob.energy();
  res.evaluations = prob.evaluations;
  res.key = best;
  return res;
}

/// Raises one component's worst scaled Jacobian: the barrier energy plus (target / SJ)^p, the
/// target a little above the worst value, until it stops rising. Keeps its best state.
ComponentResult improve(Problem& prob, const OptimizeOptions& o) {
  ComponentResult res;
  std::vector<double> sj;
  prob.measure(sj);
  StateKey best = key_of(sj);
  std::vector<Vec3> best_state = prob.state();
  prob.params.theta = o.theta;
  prob.params.eps = 1e-10;
  prob.params.power = o.quality_power;
  prob.params.quality = 1.0;
  double last = best.worst;
  for (int round = 0; round < o.max_iterations; ++round) {
    prob.params.target = std::max(o.min_quality + o.margin, best.worst + 0.1);
    const int its = prob.run(o.round_iterations);
    res.iterations += its;
    ++res.rounds;
    prob.measure(sj);
    const StateKey key = key_of(sj);
    if (key.better_than(best)) best = key, best_state = prob.state();
    if (best.worst >= o.min_quality + o.margin || (round > 0 && best.worst < last + 5e-3)) break;
    last = best.worst;
  }
  prob.restore(best_state);
  res.energy = prob.energy();
  res.evaluations = prob.evaluations;
  res.key = best;
  return res;
}

/// The scaled Jacobian of every hex (into sj), multithreaded.
void measure_all(const HexMesh& mesh, std::vector<double>& sj) {
  sj.resize(static_cast<std::size_t>(mesh.num_hexes()));
  tbb::parallel_for(std::size_t{0}, sj.size(),
                    [&](std::size_t h) { sj[h] = hex_scaled_jacobian(hex_points(mesh, static_cast<Index>(h))); });
}

}  // namespace

OptimizeReport optimize_mesh(const BRepQuery& query, HexMesh& mesh, const OptimizeOptions& options) {
  OptimizeReport report;
  std::vector<double> sj;
  measure_all(mesh, sj);
  StateKey key = key_of(sj);
  report.initial_min = key.worst;
  report.initial_inverted = key.inverted;
  const Csr hexes_of = node_hexes(mesh);
  const Csr edge_nb = node_edge_neighbours(mesh);

  // Runs `phase` on every component (in parallel; each component is independent of the others)
  // and writes the results into the mesh.
  auto run_phase = [&](const std::vector<Component>& comps, const char* stage, auto&& phase) {
    std::vector<ComponentResult> results(comps.size());
    OptimizeStatus st;
    st.phase = stage;
    st.total = comps.size();
    st.worst = 1.0;
    const std::size_t batch = 64;
    for (std::size_t first = 0; first < comps.size(); first += batch) {
      report_progress(options.progress, stage, static_cast<double>(first) / static_cast<double>(comps.size()));
      const std::size_t last = std::min(comps.size(), first + batch);
      tbb::parallel_for(first, last, [&](std::size_t c) {
        Problem prob(query, mesh, edge_nb, comps[c]);
        results[c] = phase(prob);
        prob.commit();
      });
      for (std::size_t c = first; c < last; ++c) {
        st.inverted += results[c].key.inverted;
        st.worst = std::min(st.worst, results[c].key.worst);
        st.energy += results[c].energy;
      }
      st.done = last;
      if (options.status) options.status(st);
    }
    report.regions += static_cast<std::int64_t>(comps.size());
    for (std::size_t c = 0; c < comps.size(); ++c) {
      report.iterations += results[c].iterations;
      report.evaluations += results[c].evaluations;
      report.free_nodes += static_cast<Index>(comps[c].free.size());
      report.energy_hexes += static_cast<Index>(comps[c].hexes.size());
    }
    return results;
  };

  // Phase 1: untangling around the inverted hexes; a component that stays tangled is taken again
  // with twice the rings.
  auto t0 = Clock::now();
  int rings = options.rings;
  for (int attempt = 0; attempt < 3 && key.inverted > 0 && options.max_iterations > 0; ++attempt, rings *= 2) {
    const StateKey before = key;
    const auto comps = make_components(mesh, hexes_of, sj, 1e-9, rings);
    const auto results = run_phase(comps, "untangle", [&](Problem& p) { return untangle(p, options); });
    for (const auto& r : results) report.untangle_rounds = std::max(report.untangle_rounds, r.rounds);
    measure_all(mesh, sj);
    key = key_of(sj);
    if (!key.better_than(before)) break;
  }
  report.untangle_seconds = std::chrono::duration<double>(Clock::now() - t0).count();

  // Phase 2: quality, on the hexes below the target plus the margin and their rings; then again
  // on the hexes near the worst value only (smaller regions, which converge sooner), while that
  // gains.
  t0 = Clock::now();
  double bar = options.min_quality + options.margin;
  for (int pass = 0; pass < 4 && key.worst < options.min_quality + options.margin && options.max_iterations > 0;
       ++pass) {
    const double before = key.worst;
    const auto comps = make_components(mesh, hexes_of, sj, bar, options.rings);
    const auto results = run_phase(comps, "optimise quality", [&](Problem& p) { return improve(p, options); });
    for (const auto& r : results) report.quality_rounds = std::max(report.quality_rounds, r.rounds);
    measure_all(mesh, sj);
    key = key_of(sj);
    if (pass > 0 && key.worst < before + 5e-3) break;
    if (key.worst + 0.1 > bar - 1e-3) break;  // the same hexes again: no use
    bar = key.worst + 0.1;
  }
  report.quality_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  report.final_min = key.worst;
  report.final_inverted = key.inverted;
  report.final_mean = sj.empty() ? 1.0 : std::accumulate(sj.begin(), sj.end(), 0.0) / static_cast<double>(sj.size());
  report.reached = report.final_min >= options.min_quality;
  report_progress(options.progress, "optimise quality", 1.0);
  return report;
}

}  // namespace hexembed
