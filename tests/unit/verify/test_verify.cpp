// Tests of verify/verify.cpp: a structured box mesh with full ownership passes every check, and each
// kind of corruption fails with the sentence that names it; figures (scaled Jacobian, volume, Euler
// characteristics) agree with closed-form values; the B-Rep checks match the mesh to box_brep.

#include "hexembed/verify/verify.hpp"

#include "../../support/faceted_models.hpp"
#include "hexembed/brep/primitives.hpp"
#include "hexembed/embed/embed_features.hpp"
#include "hexembed/mesh/from_embedding.hpp"
#include "hexembed/mesh/structured.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace hexembed {
namespace {

using ::testing::Contains;
using ::testing::HasSubstr;
using ::testing::Not;

const Vec3 kLo(-1.0, 0.0, 2.0), kHi(2.0, 1.5, 3.0);

HexMesh box(std::array<int, 3> n = {3, 3, 3}) { return structured_box_mesh(kLo, kHi, n); }

std::string all_failures(const VerifyReport& r) {
  std::string s;
  for (const auto& f : r.failures) s += f + "\n";
  return s;
}

/// Expects a failure containing `what`.
void expect_failure(const VerifyReport& r, const std::string& what) {
  EXPECT_FALSE(r.ok());
  EXPECT_THAT(r.failures, Contains(HasSubstr(what))) << all_failures(r);
}

/// Index of the line of curve `c` with both nodes given (kNone when absent).
Index line_of(const HexMesh& m, Index c, std::size_t k) {
  std::size_t seen = 0;
  for (std::size_t i = 0; i < m.lines.size(); ++i) {
    if (m.line_curve[i] == c && seen++ == k) return static_cast<Index>(i);
  }
  return kNone;
}

template <class T>
void erase_at(std::vector<T>& v, std::size_t i) {
  v.erase(v.begin() + static_cast<std::ptrdiff_t>(i));
}

TEST(Verify, StructuredBoxPasses) {
  for (std::array<int, 3> n : {std::array<int, 3>{1, 1, 1}, std::array<int, 3>{3, 3, 3}, std::array<int, 3>{4, 2, 5}}) {
    const HexMesh m = box(n);
    const VerifyReport r = verify_mesh(m);
    EXPECT_TRUE(r.ok()) << all_failures(r);
    EXPECT_EQ(r.figures.at("hexes"), n[0] * n[1] * n[2]);
    EXPECT_EQ(r.figures.at("nodes"), (n[0] + 1) * (n[1] + 1) * (n[2] + 1));
    // Rectangular hexes: scaled Jacobian 1 everywhere; the volume of the box; each face a disc.
    EXPECT_NEAR(r.figures.at("min_scaled_jacobian"), 1.0, 1e-12);
    EXPECT_NEAR(r.figures.at("mean_scaled_jacobian"), 1.0, 1e-12);
    EXPECT_EQ(r.figures.at("inverted"), 0);
    const Vec3 d = kHi - kLo;
    EXPECT_NEAR(r.figures.at("volume"), d.x() * d.y() * d.z(), 1e-12);
    EXPECT_EQ(r.surface_euler, std::vector<int>(6, 1));
  }
}

TEST(Verify, ScaledJacobianOfAShearedHexIsTheClosedForm) {
  // Shear x by s*z: at every corner the normalised determinant is 1 / sqrt(1 + s^2) or 1, at the
  // centre too: the minimum is 1 / sqrt(1 + s^2).
  HexMesh m = box({1, 1, 1});
  const double s = 0.75;
  for (Vec3& p : m.nodes) p.x() += s * (p.z() - kLo.z());
  const VerifyReport r = verify_mesh(m);
  EXPECT_TRUE(r.ok()) << all_failures(r);
  EXPECT_NEAR(r.figures.at("min_scaled_jacobian"), 1.0 / std::sqrt(1.0 + s * s), 1e-12);
}

TEST(Verify, HexRemovedFromTheMiddleLeavesAFaceOnNoSurface) {
  HexMesh m = box();
  erase_at(m.hexes, 13);  // the centre cell of 3 x 3 x 3
  erase_at(m.hex_volume, 13);
  const VerifyReport r = verify_mesh(m);
  expect_failure(r, "6 boundary/interface faces of the hex mesh belong to no surface");
  expect_failure(r, "nodes classified on an entity they do not lie on");
}

TEST(Verify, QuadRemovedFromASurfaceFails) {
  HexMesh m = box();
  erase_at(m.quads, 4);  // the middle quad of surface 0 (3 x 3 quads)
  erase_at(m.quad_surface, 4);
  const VerifyReport r = verify_mesh(m);
  expect_failure(r, "1 boundary/interface faces of the hex mesh belong to no surface");
  expect_failure(r, "surface 0: 4 rim edges are not on curves that bound it");
}

TEST(Verify, TwoSurfacesMergedFail) {
  // Surface 2 (y = lo)'s quads relabelled as surface 0 (x = lo): the merged patch's rim runs on
  // curves that do not bound surface 0, and surface 2 is left without quads.
  HexMesh m = box();
  for (Index& s : m.quad_surface) s = s == 2 ? 0 : s;
  const VerifyReport r = verify_mesh(m);
  expect_failure(r, "surface 2: no quads");
  expect_failure(r, "rim edges are not on curves that bound it");
}

TEST(Verify, FeatureEdgeOffACurveFails) {
  // Curve 8 (along z at x = lo, y = lo, between surfaces 0 and 2) loses its lines: the edges where
  // the two surfaces meet lie on no curve.
  HexMesh m = box();
  for (std::size_t i = m.lines.size(); i-- > 0;) {
    if (m.line_curve[i] == 8) {
      erase_at(m.lines, i);
      erase_at(m.line_curve, i);
    }
  }
  const VerifyReport r = verify_mesh(m);
  expect_failure(r, "3 edges where different surfaces meet lie on no curve");
  expect_failure(r, "curve 8: owns nodes but has no line elements");
}

TEST(Verify, CurveSplitInTwoFails) {
  HexMesh m = box();
  const Index l = line_of(m, 0, 1);  // the middle one of curve 0's three lines
  ASSERT_NE(l, kNone);
  erase_at(m.lines, static_cast<std::size_t>(l));
  erase_at(m.line_curve, static_cast<std::size_t>(l));
  const VerifyReport r = verify_mesh(m);
  expect_failure(r, "curve 0: its edges form 2 pieces");
  expect_failure(r, "curve 0: path ends");
}

TEST(Verify, VertexNodeMovedIntoACurveFails) {
  HexMesh m = box();
  const Index l = line_of(m, 0, 0);
  m.vertex_node[0] = m.lines[static_cast<std::size_t>(l)][1];  // the first interior node of curve 0
  const VerifyReport r = verify_mesh(m);
  expect_failure(r, "curve 0: path ends");
  expect_failure(r, "nodes classified on an entity they do not lie on");
}

TEST(Verify, DuplicatedNodeFails) {
  HexMesh m = box();
  // Hex 13 (the centre) uses a copy of its first corner: coincident nodes, and its faces no longer
  // match their neighbours'.
  const Index n = m.hexes[13][0];
  m.nodes.push_back(m.nodes[static_cast<std::size_t>(n)]);
  m.node_owner.push_back(m.node_owner[static_cast<std::size_t>(n)]);
  m.hexes[13][0] = m.num_nodes() - 1;
  const VerifyReport r = verify_mesh(m);
  expect_failure(r, "1 coincident nodes");
}

TEST(Verify, InvertedHexIsReportedAndFailsAMinimum) {
  HexMesh m = box();
  auto& h = m.hexes[13];
  h = {h[4], h[5], h[6], h[7], h[0], h[1], h[2], h[3]};  // top and bottom swapped: mirrored
  VerifyReport r = verify_mesh(m);
  EXPECT_TRUE(r.ok()) << all_failures(r);  // topology intact; quality is reported only by default
  EXPECT_EQ(r.figures.at("inverted"), 1);
  EXPECT_NEAR(r.figures.at("min_scaled_jacobian"), -1.0, 1e-12);
  VerifyOptions o;
  o.min_scaled_jacobian = 0.2;
  r = verify_mesh(m, o);
  expect_failure(r, "min scaled Jacobian -1.000 below 0.2");
}

TEST(Verify, MissingVolumeOrBrokenArraysAreFailuresNotCrashes) {
  HexMesh m = box({1, 1, 1});
  m.hexes[0][3] = 1000;
  expect_failure(verify_mesh(m), "element corners refer to nodes that do not exist");
  HexMesh empty;
  expect_failure(verify_mesh(empty), "no volume entity");
  HexMesh novol = box({1, 1, 1});
  novol.hexes.clear();
  novol.hex_volume.clear();
  expect_failure(verify_mesh(novol), "volume 0: no hexahedra");
}

/// Lattices with interfaces and a cavity (numbered as lattice_brep).
struct Lattice {
  const char* name;
  std::array<std::vector<double>, 3> planes;
  std::vector<Index> labels;
};
std::vector<Lattice> lattices() {
  std::vector<Index> cavity(27, 0);
  cavity[13] = kNone;
  return {{"two_boxes", {{{0, 1, 2}, {0, 1}, {0, 1}}}, {0, 1}},
          {"eight_cubes", {{{0, 1, 2}, {0, 1, 2}, {0, 1, 2}}}, {0, 1, 2, 3, 4, 5, 6, 7}},
          {"cavity", {{{0, 1, 2, 3}, {0, 1, 2, 3}, {0, 1, 2, 3}}}, cavity},
          {"l_shape", {{{0, 1, 2}, {0, 1, 2}, {0, 1}}}, {0, 0, 0, kNone}}};
}

TEST(Verify, LatticesWithInterfacesAndCavitiesPass) {
  for (const Lattice& l : lattices()) {
    SCOPED_TRACE(l.name);
    const HexMesh m = structured_lattice_mesh(l.planes, l.labels, {2, 2, 3});
    const VerifyReport r = verify_mesh(m);
    EXPECT_TRUE(r.ok()) << all_failures(r);
    for (int e : r.surface_euler) EXPECT_EQ(e, 1);
  }
}

TEST(Verify, InterfaceQuadMissingFails) {
  HexMesh m = structured_lattice_mesh(lattices()[0].planes, lattices()[0].labels, {2, 2, 2});
  // Surface 1 is the interface x = 1 between volumes 0 and 1.
  ASSERT_EQ(m.topology.surface_volumes[1], (std::array<Index, 2>{0, 1}));
  const auto it = std::find(m.quad_surface.begin(), m.quad_surface.end(), 1);
  const auto q = static_cast<std::size_t>(it - m.quad_surface.begin());
  erase_at(m.quads, q);
  erase_at(m.quad_surface, q);
  expect_failure(verify_mesh(m), "1 boundary/interface faces of the hex mesh belong to no surface");
}

TEST(Verify, InterfaceNodeOwnedByAVolumeFails) {
  HexMesh m = structured_lattice_mesh(lattices()[0].planes, lattices()[0].labels, {2, 2, 2});
  for (EntityRef& o : m.node_owner) {
    if (o == EntityRef{Dim::Surface, 1}) o = {Dim::Volume, 0};
  }
  // Counted twice, as hexcheck counts it: off its surface, and a volume node on the boundary.
  expect_failure(verify_mesh(m), "2 nodes classified on an entity they do not lie on");
}

// ----- against the B-Rep ---------------------------------------------------------------------------

TEST(VerifyAgainstBRep, LatticesMatchLatticeBReps) {
  for (const Lattice& l : lattices()) {
    SCOPED_TRACE(l.name);
    const BRep b = lattice_brep(l.planes, l.labels, 2);
    const BRepQuery q(b);
    const HexMesh m = structured_lattice_mesh(l.planes, l.labels, {3, 2, 2});
    for (bool geometry : {true, false}) {
      VerifyOptions o;
      o.match_by_geometry = geometry;
      o.max_distance_cells = 0.01;
      const VerifyReport r = verify_against_brep(m, b, q, o);
      EXPECT_TRUE(r.ok()) << (geometry ? "geometry: " : "identity: ") << all_failures(r);
      EXPECT_NEAR(r.figures.at("volume_ratio"), 1.0, 1e-12);
    }
  }
}

TEST(VerifyAgainstBRep, BoxMatchesBoxBRep) {
  const BRep b = box_brep(kLo, kHi, 2);
  const BRepQuery q(b);
  const HexMesh m = box({3, 4, 2});
  for (bool geometry : {true, false}) {
    VerifyOptions o;
    o.match_by_geometry = geometry;
    o.max_distance_cells = 0.01;  // a finished mesh: every node on its entity
    const VerifyReport r = verify_against_brep(m, b, q, o);
    EXPECT_TRUE(r.ok()) << (geometry ? "geometry: " : "identity: ") << all_failures(r);
    EXPECT_LT(r.figures.at("max_surface_node_distance_cells"), 1e-9);
    EXPECT_LT(r.figures.at("max_curve_node_distance_cells"), 1e-9);
    EXPECT_LT(r.figures.at("max_vertex_distance_cells"), 1e-9);
    EXPECT_NEAR(r.figures.at("volume_ratio"), 1.0, 1e-12);
    EXPECT_EQ(r.figures.at("brep_curves"), 12);
    EXPECT_TRUE(r.far_entities.empty());
  }
}

// Entities the mesh follows at more than the tolerance on average are named (by B-Rep id), with
// their mean distance in cells and the owned node farthest from them: a finding, not a failure.
TEST(VerifyAgainstBRep, EntitiesFartherThanACellOnAverageAreNamed) {
  const BRep b = box_brep(Vec3(1.5, 0, 0), Vec3(5.5, 4, 4), 1);  // the mesh's box moved 1.5 cells along x
  const BRepQuery q(b);
  const HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(4, 4, 4), {4, 4, 4});
  VerifyOptions o;
  o.match_by_geometry = false;
  const VerifyReport r = verify_against_brep(m, b, q, o);
  // Far: the two faces across x (1.5 cells everywhere) and their 8 curves. Not far: the faces and
  // curves along x, whose nodes lie on them but for the first 1.5 cells (mean 0.4 cells).
  int surfaces = 0, curves = 0;
  for (const FarEntity& f : r.far_entities) {
    EXPECT_NEAR(f.mean_cells, 1.5, 1e-9) << dim_name(f.dim) << " " << f.id;
    EXPECT_TRUE(std::abs(f.where.x()) < 1e-12 || std::abs(f.where.x() - 4.0) < 1e-12);
    if (f.dim == Dim::Surface) {
      ++surfaces;
      for (const Triangle& t : b.surfaces[static_cast<std::size_t>(f.id)].triangles)
        for (Index p : t) {
          const double x = b.points[static_cast<std::size_t>(p)].x();
          EXPECT_TRUE(x == 1.5 || x == 5.5) << "surface " << f.id << " lies across x";
        }
    } else {
      ++curves;
      EXPECT_EQ(f.dim, Dim::Curve);
    }
  }
  EXPECT_EQ(surfaces, 2);
  EXPECT_EQ(curves, 8);
  // Sorted: curves first, then surfaces, each by id.
  EXPECT_TRUE(std::is_sorted(r.far_entities.begin(), r.far_entities.end(), [](const FarEntity& a, const FarEntity& c) {
    return std::pair(a.dim, a.id) < std::pair(c.dim, c.id);
  }));
}

// Every matched vertex, curve and surface has its distance (what the HTML report's entity table shows):
// the shifted box's faces across x lie 1.5 cells off everywhere, its vertices sqrt(1.5^2) = 1.5 off.
TEST(VerifyAgainstBRep, DistancesPerEntity) {
  const BRep b = box_brep(Vec3(1.5, 0, 0), Vec3(5.5, 4, 4), 1);
  const BRepQuery q(b);
  const HexMesh m = structured_box_mesh(Vec3(0, 0, 0), Vec3(4, 4, 4), {4, 4, 4});
  VerifyOptions o;
  o.match_by_geometry = false;
  const VerifyReport r = verify_against_brep(m, b, q, o);
  ASSERT_EQ(r.distances.size(), static_cast<std::size_t>(8 + 12 + 6));
  EXPECT_TRUE(
      std::is_sorted(r.distances.begin(), r.distances.end(), [](const EntityDistance& a, const EntityDistance& c) {
        return std::pair(a.dim, a.id) < std::pair(c.dim, c.id);
      }));
  int across = 0;
  for (const EntityDistance& d : r.distances) {
    EXPECT_LE(d.mean_cells, d.max_cells + 1e-12);
    if (d.dim == Dim::Vertex) EXPECT_NEAR(d.max_cells, 1.5, 1e-9);
    if (d.dim == Dim::Surface && std::abs(d.mean_cells - 1.5) < 1e-9) ++across;
    if (d.dim != Dim::Vertex) EXPECT_NEAR(d.max_cells, 1.5, 1e-9) << dim_name(d.dim) << " " << d.id;
  }
  EXPECT_EQ(across, 2);
}

// A mesh that overhangs a half cylinder's straight rims (nodes past the rim, where the untrimmed
// cylinder's opposite point lies inside the trimmed range) or a half circle's ends is named; one
// that overhangs a planar face or a straight curve is not (their projections stay exact past the
// bounds).
TEST(VerifyAgainstBRep, OverhangsOfHalfTurnSurfacesAndArcsAreNamed) {
  // A D-shaped prism along x: a half disk of radius 2 (y >= 0, 12 facets) between x = 0 and 2.
  constexpr double kR = 2.0;
  std::vector<std::array<double, 2>> profile;
  for (int i = 0; i <= 12; ++i) {
    const double a = -0.5 * M_PI + M_PI * i / 12;
    profile.push_back({kR * std::cos(a), kR * std::sin(a)});
  }
  const BRep b = test::faceted_prism(profile, 2.0);
  const BRepQuery q(b);
  const double h = 0.25;
  Embedding emb(Grid(Vec3(-0.5 - 0.5 * h, -0.5 - 0.3 * h, -2.5 - 0.4 * h), h, {12, 12, 21}));
  ASSERT_TRUE(embed_features(q, emb).ok());
  HexMesh m = mesh_from_embedding(b, emb);
  VerifyOptions o;
  o.match_by_geometry = false;
  ASSERT_TRUE(verify_against_brep(m, b, q, o).ok());
  // The curved surface (normals not all parallel) and the half circles (the curves not straight).
  SurfaceId curved = kNone;
  for (SurfaceId s = 0; s < b.num_surfaces(); ++s) {
    const auto& t = b.surfaces[static_cast<std::size_t>(s)].triangles;
    if (std::any_of(t.begin(), t.end(), [&](const Triangle& x) {
          const Vec3 n = (b.points[x[1]] - b.points[x[0]]).cross(b.points[x[2]] - b.points[x[0]]);
          return std::abs(n.normalized().y()) < 0.99 && std::abs(n.normalized().x()) < 0.99;
        }))
      curved = s;
  }
  ASSERT_NE(curved, kNone);
  // The nodes on the rim lines (y = 0, z = +-2) and the vertex nodes at their ends, moved to
  // y = -0.4 cells: past the half cylinder's rims and the half circles' ends, off the diameter
  // face by 0.4 cells only. (The embedding puts a vertex node in front of its half circle, on
  // the side y > 0.)
  std::vector<Index> moved;
  for (Index n = 0; n < static_cast<Index>(m.nodes.size()); ++n) {
    const EntityRef& own = m.node_owner[static_cast<std::size_t>(n)];
    const bool on_rim = own.dim == Dim::Curve && b.curves[static_cast<std::size_t>(own.id)].points.size() == 2 &&
                        std::abs(b.points[b.curves[static_cast<std::size_t>(own.id)].points[0]].x() -
                                 b.points[b.curves[static_cast<std::size_t>(own.id)].points[1]].x()) > 1.0;
    if (on_rim || own.dim == Dim::Vertex) {
      m.nodes[static_cast<std::size_t>(n)].y() = -0.4 * h;
      moved.push_back(n);
    }
  }
  ASSERT_FALSE(moved.empty());
  const VerifyReport r = verify_against_brep(m, b, q, o);
  std::vector<SurfaceId> surfaces;
  std::vector<CurveId> curves;
  for (const FarEntity& f : r.overhangs) {
    EXPECT_GT(f.mean_cells, o.tolerance_cells);
    (f.dim == Dim::Surface ? surfaces : curves).push_back(f.id);
  }
  EXPECT_EQ(surfaces, std::vector<SurfaceId>{curved});  // not the planar faces beside the rims
  // The half circles end at the rims: their end nodes moved past their ends; the rim lines are
  // straight and never listed.
  ASSERT_EQ(curves.size(), 2u);
  for (CurveId c : curves) {
    const Curve& cu = b.curves[static_cast<std::size_t>(c)];
    EXPECT_NE(cu.start, cu.end);
    EXPECT_GT(cu.points.size(), 3u) << "curve " << c << " is a half circle, not a rim line";
  }
  // The first overhanging node of each entity is one of those moved.
  for (const FarEntity& f : r.overhangs)
    EXPECT_TRUE(std::any_of(moved.begin(), moved.end(),
                            [&](Index n) { return (m.nodes[static_cast<std::size_t>(n)] - f.where).norm() < 1e-12; }));
  // Overhangs are findings, not failures.
  EXPECT_TRUE(r.ok()) << all_failures(r);
}

TEST(VerifyAgainstBRep, ShiftedMeshDoesNotMatch) {
  const BRep b = box_brep(kLo, kHi, 1);
  const BRepQuery q(b);
  HexMesh m = box({3, 3, 3});
  for (Vec3& p : m.nodes) p.x() += 0.6;  // 0.6 cells along x
  VerifyOptions o;
  o.tolerance_cells = 0.5;
  expect_failure(verify_against_brep(m, b, q, o), "surfaces: 6 in the mesh, 6 in the B-Rep, 4 of those matched within 0.5 cells");
  o.match_by_geometry = false;
  o.max_distance_cells = 0.1;
  const VerifyReport r = verify_against_brep(m, b, q, o);
  expect_failure(r, "a surface node lies 0.60 cells from its B-Rep surface");
  expect_failure(r, "a B-Rep vertex lies 0.60 cells from its mesh vertex node");
  EXPECT_THAT(r.failures, Not(Contains(HasSubstr("vertices:"))));  // 0.6 cells is within 1.5 * 0.5
}

TEST(VerifyAgainstBRep, CountsAndAdjacencyMustAgree) {
  const BRep b = box_brep(kLo, kHi, 1);
  const BRepQuery q(b);
  HexMesh m = box({2, 2, 2});
  // The mesh claims surface 0 is bounded by curve 0 instead of curve 4: its rim fails, and the
  // bounding curves differ from the B-Rep surface's.
  auto& sc = m.topology.surface_curves[0];
  std::replace(sc.begin(), sc.end(), Index{4}, Index{0});
  for (bool geometry : {true, false}) {
    VerifyOptions o;
    o.match_by_geometry = geometry;
    expect_failure(verify_against_brep(m, b, q, o), "1 surfaces whose bounding curves differ from the B-Rep surface's");
  }
  const BRep two = two_box_brep(1);
  const BRepQuery q2(two);
  VerifyOptions o;
  o.match_by_geometry = false;
  const VerifyReport r = verify_against_brep(box({2, 2, 2}), two, q2, o);
  expect_failure(r, "volumes: 1 in the mesh, 2 in the B-Rep");
  expect_failure(r, "surfaces: 6 in the mesh, 11 in the B-Rep");
}

}  // namespace
}  // namespace hexembed
