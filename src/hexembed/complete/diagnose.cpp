#include "hexembed/complete/diagnose.hpp"

#include "hexembed/quality/metrics.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace hexembed {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

/// The corner of hex p with the smallest scaled Jacobian (0..7), or 8 when the centre frame is
/// lower than every corner.
int worst_corner(const std::array<Vec3, 8>& p) {
  int best = 0;
  double low = std::numeric_limits<double>::infinity();
  for (int c = 0; c < 8; ++c) {
    const double v = corner_scaled_jacobian(p, c);
    if (v < low) low = v, best = c;
  }
  return hex_scaled_jacobian(p) < low - 1e-12 ? 8 : best;
}

/// The dihedral angle (degrees, in (0, 360)) inside volume v between the two surfaces of curve c
/// at point p; `step` is a length for the inside test. NaN unless the curve bounds two surfaces.
double dihedral_at(const BRepQuery& q, CurveId c, VolumeId v, const Vec3& p, double step) {
  const BRep& b = q.brep();
  const auto& ss = b.curves[static_cast<std::size_t>(c)].surfaces;
  if (ss.size() != 2) return kNaN;
  std::array<Vec3, 2> n;
  for (std::size_t i = 0; i < 2; ++i) {
    n[i] = q.closest_on_surface(ss[i], p).normal;
    if (b.surfaces[static_cast<std::size_t>(ss[i])].inner != v) n[i] = -n[i];  // out of v
  }
  const double between = std::acos(std::clamp(n[0].dot(n[1]), -1.0, 1.0));
  const Vec3 out = n[0] + n[1];
  if (!(out.norm() > 1e-12)) return 180.0;
  const bool convex = q.locate(p - step * out.normalized()) == v;
  return degrees(convex ? std::numbers::pi - between : std::numbers::pi + between);
}

/// The direction in which curve c leaves vertex v (from its polyline), and a point a little way
/// along it.
std::pair<Vec3, Vec3> leaving(const BRep& b, CurveId c, VertexId v, double step) {
  const Curve& cu = b.curves[static_cast<std::size_t>(c)];
  const bool at_start = cu.start == v;
  const Vec3 a = b.points[static_cast<std::size_t>(at_start ? cu.points[0] : cu.points.back())];
  const Vec3 next = b.points[static_cast<std::size_t>(at_start ? cu.points[1] : cu.points[cu.points.size() - 2])];
  const Vec3 d = (next - a).normalized();
  return {d, a + std::min(step, (next - a).norm() * 0.5) * d};
}

/// Fills the configuration of region r from its worst corner.
/// `hexes_at`: per node, the hexes using it.
void describe(const BRepQuery& q, const HexMesh& mesh, const std::vector<Index>& hexes_at, LowQualityRegion& r) {
  const BRep& b = q.brep();
  const auto& hex = mesh.hexes[static_cast<std::size_t>(r.where.worst_hex)];
  std::array<Vec3, 8> p;
  for (std::size_t k = 0; k < 8; ++k) p[k] = mesh.nodes[static_cast<std::size_t>(hex[k])];
  const VolumeId vol = mesh.hex_volume[static_cast<std::size_t>(r.where.worst_hex)];
  double edge = 0.0;
  for (const auto& e : kHexEdges)
    edge += (p[static_cast<std::size_t>(e[1])] - p[static_cast<std::size_t>(e[0])]).norm();
  const double step = 0.1 * edge / 12.0;
  r.dihedral_deg = kNaN;
  r.curve_angle_deg = kNaN;
  const int corner = worst_corner(p);
  if (corner == 8) {
    r.reason = fmt::format("hex {} is twisted: its centre frame is lower than its corners", r.where.worst_hex);
    return;
  }
  const Index node = hex[static_cast<std::size_t>(corner)];
  r.corner_at = mesh.node_owner[static_cast<std::size_t>(node)];
  r.hexes_at_node = hexes_at[static_cast<std::size_t>(node)];
  const Index k = r.hexes_at_node;
  const Index id = r.corner_at.id;
  switch (r.corner_at.dim) {
    case Dim::Vertex: {
      const auto& curves = b.vertices[static_cast<std::size_t>(id)].curves;
      std::vector<Vec3> dirs;
      double sharpest = std::numeric_limits<double>::infinity();
      std::vector<SurfaceId> surfaces;
      for (CurveId c : curves) {
        const auto [d, at] = leaving(b, c, id, step);
        dirs.push_back(d);
        const double a = dihedral_at(q, c, vol, at, step);
        if (std::isfinite(a)) sharpest = std::min(sharpest, a);
        for (SurfaceId s : b.curves[static_cast<std::size_t>(c)].surfaces)
          if (std::find(surfaces.begin(), surfaces.end(), s) == surfaces.end()) surfaces.push_back(s);
      }
      double smallest = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < dirs.size(); ++i)
        for (std::size_t j = i + 1; j < dirs.size(); ++j)
          smallest = std::min(smallest, degrees(std::acos(std::clamp(dirs[i].dot(dirs[j]), -1.0, 1.0))));
      if (std::isfinite(sharpest)) r.dihedral_deg = sharpest;
      if (std::isfinite(smallest)) r.curve_angle_deg = smallest;
      const auto ns = static_cast<Index>(surfaces.size());
      r.reason = fmt::format(
          "vertex {}: {} hexes meet at its node, where {} curves and {} surfaces join (curves {:.0f} degrees apart at "
          "the least, surfaces at {:.0f} degrees at the sharpest){}",
          id, k, curves.size(), ns, r.curve_angle_deg, r.dihedral_deg,
          k > ns ? fmt::format("; the sheets give it {} more hexes than surfaces, which fan around an interior edge "
                               "and share the vertex's solid angle",
                               k - ns)
                 : std::string("; the corner is bounded by the angles of the curves"));
      return;
    }
    case Dim::Curve:
      r.dihedral_deg = dihedral_at(q, id, vol, mesh.nodes[static_cast<std::size_t>(node)], step);
      r.reason = fmt::format("curve {}: its surfaces meet at {:.0f} degrees there and {} hexes share the node{}", id,
                             r.dihedral_deg, k,
                             r.dihedral_deg < 60 || r.dihedral_deg > 240
                                 ? "; a corner across so sharp or so wide an angle cannot be square"
                                 : "");
      return;
    case Dim::Surface:
      r.reason = fmt::format("surface {}: {} hexes share the node ({} in a regular layout)", id, k, 4);
      return;
    default:
      r.reason = fmt::format("inside volume {}: {} hexes share the node ({} in a regular layout)", id, k, 8);
      return;
  }
}

}  // namespace

std::vector<LowQualityRegion> explain_low_quality(const BRepQuery& query, const HexMesh& mesh,
                                                  const std::vector<double>& scaled_jacobian, double below) {
  std::vector<LowQualityRegion> out;
  const std::vector<InvertedRegion> regions = low_quality_regions(mesh, scaled_jacobian, below);
  if (regions.empty()) return out;
  std::vector<Index> hexes_at(mesh.nodes.size(), 0);
  for (const auto& h : mesh.hexes)
    for (Index n : h) ++hexes_at[static_cast<std::size_t>(n)];
  for (const InvertedRegion& reg : regions) {
    LowQualityRegion r;
    r.where = reg;
    describe(query, mesh, hexes_at, r);
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace hexembed
