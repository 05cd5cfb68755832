#include "hexembed/brep/primitives.hpp"

#include "hexembed/brep/finalize.hpp"
#include "hexembed/core/errors.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

namespace hexembed {
namespace {

// Independent check: every triangle's normal (from its corners) points away from the box centre and
// is axis-aligned with the expected face.
TEST(BoxBrep, CountsAndCoordinates) {
  for (int d : {1, 2, 5}) {
    const Vec3 lo(-1.0, 2.0, 0.5), hi(3.0, 2.5, 4.0);
    const BRep b = box_brep(lo, hi, d);
    EXPECT_EQ(b.num_vertices(), 8);
    EXPECT_EQ(b.num_curves(), 12);
    EXPECT_EQ(b.num_surfaces(), 6);
    EXPECT_EQ(b.num_volumes(), 1);
    // Point pool: the surface lattice points of a (d+1)^3 grid.
    const std::size_t n = static_cast<std::size_t>(d + 1);
    EXPECT_EQ(b.points.size(), n * n * n - (n - 2) * (n - 2) * (n - 2));
    for (int ix = 0; ix < 2; ++ix)
      for (int iy = 0; iy < 2; ++iy)
        for (int iz = 0; iz < 2; ++iz) {
          const Vec3 corner(ix ? hi.x() : lo.x(), iy ? hi.y() : lo.y(), iz ? hi.z() : lo.z());
          EXPECT_EQ(b.vertex_point(ix + 2 * iy + 4 * iz), corner);
        }
    for (CurveId c = 0; c < 12; ++c) {
      const Curve& cu = b.curves[c];
      EXPECT_EQ(cu.points.size(), n);
      EXPECT_EQ(cu.points.front(), b.vertices[cu.start].point);
      EXPECT_EQ(cu.points.back(), b.vertices[cu.end].point);
      const Vec3 dir = b.vertex_point(cu.end) - b.vertex_point(cu.start);
      const int axis = c / 4;
      EXPECT_GT(dir[axis], 0.0);
      EXPECT_EQ(dir.cwiseAbs().sum(), std::abs(dir[axis]));
      // Equal segments.
      for (std::size_t i = 0; i + 1 < cu.points.size(); ++i) {
        EXPECT_NEAR((b.points[cu.points[i + 1]] - b.points[cu.points[i]]).norm(), dir.norm() / d, 1e-12);
      }
      EXPECT_EQ(cu.surfaces.size(), 2u);
    }
    for (SurfaceId s = 0; s < 6; ++s) {
      const Surface& su = b.surfaces[s];
      EXPECT_EQ(su.triangles.size(), 2 * (n - 1) * (n - 1));
      EXPECT_EQ(su.inner, 0);
      EXPECT_EQ(su.outer, kNone);
      const int axis = s / 2;
      const double sign = (s % 2) ? 1.0 : -1.0;
      for (const Triangle& t : su.triangles) {
        const Vec3 nrm = (b.points[t[1]] - b.points[t[0]]).cross(b.points[t[2]] - b.points[t[0]]);
        EXPECT_GT(sign * nrm[axis], 0.0);
        EXPECT_NEAR(nrm.norm(), std::abs(nrm[axis]), 1e-12);
        for (Index p : t) EXPECT_EQ(b.points[p][axis], sign > 0 ? hi[axis] : lo[axis]);
      }
      EXPECT_NEAR(surface_area(b, s), (hi - lo).prod() / (hi - lo)[axis], 1e-12);
    }
    EXPECT_NEAR(enclosed_volume(b, 0), (hi - lo).prod(), 1e-12);
  }
}

TEST(BoxBrep, RejectsBadInput) {
  EXPECT_THROW(box_brep(Vec3(0, 0, 0), Vec3(1, 1, 1), 0), InvalidInput);
  EXPECT_THROW(box_brep(Vec3(0, 0, 0), Vec3(1, 0, 1)), InvalidInput);
}

TEST(TwoBoxBrep, SharedFace) {
  const BRep b = two_box_brep();
  EXPECT_EQ(b.num_vertices(), 12);
  EXPECT_EQ(b.num_curves(), 20);
  EXPECT_EQ(b.num_surfaces(), 11);
  EXPECT_EQ(b.num_volumes(), 2);
  int shared = 0;
  for (SurfaceId s = 0; s < b.num_surfaces(); ++s) {
    const Surface& su = b.surfaces[s];
    if (su.outer == kNone) continue;
    ++shared;
    EXPECT_EQ(su.inner, 0);
    EXPECT_EQ(su.outer, 1);
    for (const Triangle& t : su.triangles) {
      for (Index p : t) EXPECT_EQ(b.points[p].x(), 1.0);
      const Vec3 nrm = (b.points[t[1]] - b.points[t[0]]).cross(b.points[t[2]] - b.points[t[0]]);
      EXPECT_GT(nrm.x(), 0.0);  // out of volume 0 (x < 1), into volume 1
    }
  }
  EXPECT_EQ(shared, 1);
  EXPECT_EQ(b.volumes[0].surfaces.size(), 6u);
  EXPECT_EQ(b.volumes[1].surfaces.size(), 6u);
  EXPECT_NEAR(enclosed_volume(b, 0), 1.0, 1e-12);
  EXPECT_NEAR(enclosed_volume(b, 1), 1.0, 1e-12);
  // Curves on the shared face's boundary bound 3 surfaces (two outer faces + the shared one).
  int three = 0;
  for (const Curve& c : b.curves) three += c.surfaces.size() == 3 ? 1 : 0;
  EXPECT_EQ(three, 4);
}

TEST(LatticeBrep, CavityAndInclusion) {
  const std::array<std::vector<double>, 3> planes{std::vector<double>{0, 1, 2, 3}, std::vector<double>{0, 1, 2, 3},
                                                  std::vector<double>{0, 1, 2, 3}};
  std::vector<VolumeId> labels(27, 0);
  labels[13] = kNone;  // the centre cell: a cavity
  const BRep cav = lattice_brep(planes, labels);
  EXPECT_EQ(cav.num_volumes(), 1);
  EXPECT_NEAR(enclosed_volume(cav, 0), 26.0, 1e-12);
  labels[13] = 1;  // an inclusion
  const BRep inc = lattice_brep(planes, labels, 2);
  EXPECT_EQ(inc.num_volumes(), 2);
  EXPECT_NEAR(enclosed_volume(inc, 0), 26.0, 1e-12);
  EXPECT_NEAR(enclosed_volume(inc, 1), 1.0, 1e-12);
  labels[13] = 3;  // labels must be dense
  EXPECT_THROW(lattice_brep(planes, labels), InvalidInput);
}

}  // namespace
}  // namespace hexembed
