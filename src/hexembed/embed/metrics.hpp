#pragma once
/// @file metrics.hpp
/// The matching metrics of the paper's section 4: mu (eq. 1: how well a grid entity matches a B-Rep
/// entity, direction times normalised inverse-squared-distance weight), J (eq. 3: the ideal number
/// of quarter faces for a surface angle) and m (eq. 2: how well a face path matches a surface at a
/// vertex), plus the ranking of curve -> half-edge pairings by the sum of mu (4.1).
///
/// All vectors and points are in one common frame (the embedding stages use grid space); the
/// metrics are invariant under rigid motions and uniform scaling of the points.

#include "hexembed/core/types.hpp"

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace hexembed {

/// One candidate of eq. 1: grid entity j against the B-Rep entity.
/// For edges at a vertex (4.1): v_m = the half-edge direction, p_m its midpoint, v_g the curve's
/// outward direction, p_g the point on the curve at arc length h/2 from the vertex (the same for
/// every candidate). For curves (4.2): p_g = the projection of the edge midpoint on the curve, v_g
/// the curve tangent there. For surfaces (4.3): v_m, v_g = face and surface normals, p_m the face
/// centre, p_g its projection on the surface.
struct MuCandidate {
  Vec3 v_m = Vec3::Zero();  ///< direction of the grid entity (normalised inside)
  Vec3 v_g = Vec3::Zero();  ///< direction of the B-Rep entity (normalised inside)
  Vec3 p_m = Vec3::Zero();  ///< representative point of the grid entity
  Vec3 p_g = Vec3::Zero();  ///< representative point of the B-Rep entity
};

/// The normalised inverse-squared-distance weights of eq. 1:
/// w_j = |p_m_j - p_g_j|^-2 / sum_j' |p_m_j' - p_g_j'|^-2, each in [0, 1], summing to 1.
/// When some distances are exactly 0 (the limit of eq. 1) those candidates share the weight
/// equally and the others get 0. Empty input gives an empty result.
[[nodiscard]] std::vector<double> mu_weights(std::span<const MuCandidate> candidates);

/// Eq. 1 for one candidate given its weight: mu = (v_m . v_g) * weight with both directions
/// normalised (a zero direction gives mu = 0). In [-1, 1] for weights in [0, 1].
[[nodiscard]] double mu_value(const Vec3& v_m, const Vec3& v_g, double weight);

/// Eq. 1 for every candidate: mu_j = (V_Mj . V_Gj) * w_j with the weights of `mu_weights`.
[[nodiscard]] std::vector<double> mu_metric(std::span<const MuCandidate> candidates);

/// Eq. 1 for the half-edges at a grid node (`directions`: their unit directions, NodeStar order)
/// against one curve end (4.1): V_Mj = half-edge direction, P_Mj = node + (h/2) * direction,
/// V_G = `curve_dir` (the curve's first facet segment, outward from the vertex), P_G = `curve_point`
/// (on the curve at arc length h/2 from the vertex). `node` and `curve_point` in the same frame,
/// `h` the cell size at the node in that frame's units (> 0). Throws InvalidInput for h <= 0.
[[nodiscard]] std::vector<double> half_edge_mu(std::span<const Vec3> directions, const Vec3& node, double h,
                                               const Vec3& curve_dir, const Vec3& curve_point);

/// Eq. 3: the ideal number of quarter faces J for a surface whose angle at the vertex between its
/// two curves is `theta` (radians): 1 for theta <= 3pi/4, 2 for 3pi/4 < theta <= 5pi/4, 3 above.
/// Boundary cases: the paper's first two intervals overlap at exactly 3pi/4; it is given J = 1
/// (the smaller count); exactly 5pi/4 gives J = 2. A quarter of a flat disc (pi/2) is 1, a half
/// (pi, a straight curve through the vertex) 2, three quarters (3pi/2, a re-entrant corner) 3.
[[nodiscard]] int ideal_face_count(double theta);

/// Eq. 2: how well a face path of `num_faces` quarter faces with mean outward tangent `t_p`
/// matches a surface with tangent `t_g` (the in-surface direction bisecting its two curves) and
/// ideal face count `j` (eq. 3):
///   m = (1 + 0.5 T_G . T_P) / (1.5 (1 + |J - N|)).
/// Eq. 2 as printed has the numerator (1 + 0.5 T_G.T_P) in [0.5, 1.5], which contradicts the
/// paper's stated range 0 <= m <= 1; dividing by the maximum 1.5 restores that range without
/// changing any comparison of m (every m is scaled by the same constant). So m is in (0, 1] and
/// m = 1 exactly for N = J and T_P = T_G. Directions are normalised inside (zero gives dot 0).
[[nodiscard]] double path_metric(const Vec3& t_g, const Vec3& t_p, int j, int num_faces);

/// One assignment of curve ends to distinct half-edges with the sum of its mu values.
struct Pairing {
  std::vector<int> half_edge;  ///< per curve end (the rows of `mu`), a half-edge index, all distinct
  double score = 0.0;          ///< sum over ends of mu[end][half_edge[end]]
};

/// Ranks every injective pairing of k = mu.size() curve ends to the m half-edges of a node (every
/// row of `mu` has m entries, m <= 64) by the sum of mu, best first (paper 4.1: m!/(m-k)!
/// permutations, 720 at a Cartesian node). Ties (sums equal to 1e-12) are broken by the half-edge
/// sequence, lexicographically smallest first, so the order is deterministic. `allowed[i]`
/// (optional, one mask per end, bit h = half-edge h allowed) removes pairings using a forbidden
/// half-edge. At most `max_count` pairings are returned. k = 0 gives one empty pairing. Throws
/// InvalidInput for k > m, rows of different lengths or a wrong `allowed` size.
[[nodiscard]] std::vector<Pairing> rank_pairings(std::span<const std::vector<double>> mu, std::size_t max_count,
                                                 std::span<const std::uint64_t> allowed = {});

}  // namespace hexembed
