#include "expect_error.hpp"
#include "hexembed/brep/finalize.hpp"
#include "hexembed/cad/import.hpp"
#include "hexembed/core/errors.hpp"
#include "mesh_fixtures.hpp"
#include "test_support.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>

namespace hexembed {
namespace {

using test::TestMesh;
using ::testing::HasSubstr;

using test::expect_error;

BRep from_mesh(const TestMesh& m, const ImportOptions& o = {}) {
  return brep_from_triangles(m.points, m.triangles, m.groups, "test mesh", o);
}

struct Counts {
  Index vertices, curves, surfaces, volumes;
  friend bool operator==(const Counts&, const Counts&) = default;
  friend std::ostream& operator<<(std::ostream& os, const Counts& c) {
    return os << c.vertices << "V " << c.curves << "C " << c.surfaces << "S " << c.volumes << "Vol";
  }
};

Counts counts(const BRep& b) { return {b.num_vertices(), b.num_curves(), b.num_surfaces(), b.num_volumes()}; }

/// Volume of a closed triangle set by the divergence theorem, straight from the mesh (the tests'
/// own computation, not the library's).
double mesh_volume(const TestMesh& m) {
  double v = 0.0;
  for (const Triangle& t : m.triangles) v += m.points[t[0]].dot(m.points[t[1]].cross(m.points[t[2]]));
  return v / 6.0;
}

/// Invariants every imported mesh B-Rep satisfies: each triangle corner in the pool, each curve
/// segment an edge of triangles of the curve's two surfaces, curve ends at their vertices.
void expect_consistent(const BRep& b) {
  std::set<std::pair<Index, Index>> edges;
  for (const Surface& s : b.surfaces)
    for (const Triangle& t : s.triangles)
      for (int k = 0; k < 3; ++k) edges.insert(std::minmax(t[k], t[(k + 1) % 3]));
  for (CurveId c = 0; c < b.num_curves(); ++c) {
    const Curve& cu = b.curves[c];
    ASSERT_GE(cu.points.size(), 2u);
    for (std::size_t i = 0; i + 1 < cu.points.size(); ++i)
      EXPECT_TRUE(edges.count(std::minmax(cu.points[i], cu.points[i + 1]))) << "curve " << c << " segment " << i;
    if (cu.start != kNone) EXPECT_EQ(b.vertices[cu.start].point, cu.points.front());
    if (cu.end != kNone) EXPECT_EQ(b.vertices[cu.end].point, cu.points.back());
    ASSERT_EQ(cu.surfaces.size(), 2u) << "curve " << c;
    EXPECT_NE(cu.surfaces[0], cu.surfaces[1]);
  }
  for (SurfaceId s = 0; s < b.num_surfaces(); ++s) {
    EXPECT_NE(b.surfaces[s].inner, kNone);
    EXPECT_EQ(b.surfaces[s].outer, kNone);
  }
  for (VolumeId v = 0; v < b.num_volumes(); ++v) EXPECT_GT(enclosed_volume(b, v), 0.0);
}

// ---- Shapes ---------------------------------------------------------------------------------------

TEST(BrepFromTriangles, CubeIsEightTwelveSixOne) {
  const TestMesh m = test::cube(Vec3(1, 2, 3), 2.0);
  const BRep b = from_mesh(m);
  EXPECT_EQ(counts(b), (Counts{8, 12, 6, 1}));
  EXPECT_EQ(b.points.size(), 8u);
  expect_consistent(b);
  EXPECT_NEAR(enclosed_volume(b, 0), 8.0, 1e-12);
  for (SurfaceId s = 0; s < 6; ++s) EXPECT_NEAR(surface_area(b, s), 4.0, 1e-12);
  for (CurveId c = 0; c < 12; ++c) EXPECT_NEAR(curve_length(b, c), 2.0, 1e-12);
  for (const Vertex& v : b.vertices) EXPECT_EQ(v.curves.size(), 3u);
}

TEST(BrepFromTriangles, OrientationIsRepairedWhateverTheInput) {
  TestMesh m = test::cube();
  EXPECT_NEAR(enclosed_volume(from_mesh(test::flipped(m)), 0), 1.0, 1e-12);
  std::mt19937 rng(7);
  for (Triangle& t : m.triangles)
    if (rng() % 2) std::swap(t[1], t[2]);
  const BRep b = from_mesh(m);
  EXPECT_EQ(counts(b), (Counts{8, 12, 6, 1}));
  EXPECT_NEAR(enclosed_volume(b, 0), 1.0, 1e-12);
}

TEST(BrepFromTriangles, CubeWithCavityIsOneVolumeOfTwelveSurfaces) {
  TestMesh m = test::cube(Vec3(0, 0, 0), 3.0);
  test::append(m, test::cube(Vec3(1, 1, 1), 1.0));  // outward, as if it were a solid: must be flipped
  const BRep b = from_mesh(m);
  EXPECT_EQ(counts(b), (Counts{16, 24, 12, 1}));
  expect_consistent(b);
  EXPECT_NEAR(enclosed_volume(b, 0), 27.0 - 1.0, 1e-12);
  EXPECT_EQ(b.volumes[0].surfaces.size(), 12u);
}

TEST(BrepFromTriangles, SolidInsideACavityIsAnotherVolume) {
  TestMesh m = test::cube(Vec3(0, 0, 0), 5.0);
  test::append(m, test::flipped(test::cube(Vec3(1, 1, 1), 3.0)));
  test::append(m, test::cube(Vec3(2, 2, 2), 1.0));
  const BRep b = from_mesh(m);
  EXPECT_EQ(counts(b), (Counts{24, 36, 18, 2}));
  expect_consistent(b);
  EXPECT_NEAR(enclosed_volume(b, 0) + enclosed_volume(b, 1), 125.0 - 27.0 + 1.0, 1e-9);
  EXPECT_NEAR(std::min(enclosed_volume(b, 0), enclosed_volume(b, 1)), 1.0, 1e-12);
}

TEST(BrepFromTriangles, TwoDisjointCubesAreTwoVolumes) {
  TestMesh m = test::cube();
  test::append(m, test::cube(Vec3(3, 0, 0)));
  const BRep b = from_mesh(m);
  EXPECT_EQ(counts(b), (Counts{16, 24, 12, 2}));
  expect_consistent(b);
  for (VolumeId v = 0; v < 2; ++v) {
    EXPECT_NEAR(enclosed_volume(b, v), 1.0, 1e-12);
    EXPECT_EQ(b.volumes[v].surfaces.size(), 6u);
  }
}

TEST(BrepFromTriangles, OverlappingShellsAreRefusedReportedOrSkipped) {
  TestMesh m = test::cube();
  test::append(m, test::cube(Vec3(0.5, 0.3, 0.2)));
  expect_error<InvalidInput>([&] { from_mesh(m); },
                             {"test mesh: self-intersecting mesh: 12 pairs of triangles cross, the first at (0.75, "
                              "0.3, 1) between shell 0 and shell 1"});
  ImportOptions report;
  report.self_intersections = SelfIntersectionPolicy::Report;
  const BRep b = from_mesh(m, report);
  EXPECT_EQ(b.num_volumes(), 2);
  EXPECT_EQ(b.info.self_intersections, 12);
  EXPECT_EQ(b.info.first_self_intersection, Vec3(0.75, 0.3, 1));
  EXPECT_EQ(b.info.self_intersection_place, "between shell 0 and shell 1");
  ImportOptions skip;
  skip.self_intersections = SelfIntersectionPolicy::Skip;
  EXPECT_EQ(from_mesh(m, skip).info.self_intersections, -1);
  // The same cubes apart: checked, nothing found.
  TestMesh apart = test::cube();
  test::append(apart, test::cube(Vec3(3, 0, 0)));
  EXPECT_EQ(from_mesh(apart).info.self_intersections, 0);
}

TEST(BrepFromTriangles, AShellCrossingItselfIsNamed) {
  // A sphere whose top cap is pushed down through its bottom: one closed shell crossing itself.
  TestMesh m = test::icosphere(2);
  for (Vec3& p : m.points)
    if (p.z() > 0.5) p.z() = -1.5 + p.z();
  expect_error<InvalidInput>([&] { from_mesh(m); }, {"test mesh: self-intersecting mesh: ", "where shell 0 crosses itself"});
}

TEST(BrepFromTriangles, IcosphereIsOneSurfaceWithoutCurves) {
  const TestMesh m = test::icosphere(3, Vec3(1, 1, 1), 2.0);
  const BRep b = from_mesh(m);
  EXPECT_EQ(counts(b), (Counts{0, 0, 1, 1}));
  expect_consistent(b);
  EXPECT_NEAR(enclosed_volume(b, 0), mesh_volume(m), 1e-9);
  EXPECT_TRUE(b.surfaces[0].loops.empty());
}

TEST(BrepFromTriangles, PrismGivesThreeSurfacesAndTwoClosedCurves) {
  const TestMesh m = test::prism(40, 2.0);
  ImportOptions o;
  o.feature_angle_deg = 30.0;
  const BRep b = from_mesh(m, o);
  EXPECT_EQ(counts(b), (Counts{0, 2, 3, 1}));
  expect_consistent(b);
  for (const Curve& c : b.curves) {
    EXPECT_TRUE(c.closed());
    EXPECT_EQ(c.start, kNone);
    EXPECT_EQ(c.end, kNone);
    EXPECT_NEAR(curve_length(b, static_cast<CurveId>(&c - b.curves.data())), 80.0 * std::sin(M_PI / 40.0), 1e-9);
  }
  EXPECT_NEAR(enclosed_volume(b, 0), mesh_volume(m), 1e-9);
  EXPECT_EQ(b.info.feature_angle_deg, 30.0);
}

TEST(BrepFromTriangles, GroupsBecomeSurfaces) {
  TestMesh m = test::cube();
  m.groups.assign(12, 0);
  m.groups[0] = m.groups[1] = 1;  // the bottom face alone
  ImportOptions o;
  o.feature_angle_deg = 120.0;  // no angle features: only the group boundary splits
  const BRep b = from_mesh(m, o);
  EXPECT_EQ(counts(b), (Counts{0, 1, 2, 1}));  // the bottom square is one closed curve
  expect_consistent(b);
  EXPECT_EQ(b.curves[0].points.size(), 5u);
}

TEST(BrepFromTriangles, WeldsWithinTheTolerance) {
  // A soup (three points per triangle, as in STL) with the copies jittered by 1e-10 of the size.
  const TestMesh c = test::cube(Vec3::Zero(), 10.0);
  TestMesh soup;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> jitter(-1e-9, 1e-9);
  for (const Triangle& t : c.triangles) {
    Triangle u;
    for (int k = 0; k < 3; ++k) {
      u[k] = static_cast<Index>(soup.points.size());
      soup.points.push_back(c.points[t[k]] + Vec3(jitter(rng), jitter(rng), jitter(rng)));
    }
    soup.triangles.push_back(u);
  }
  ImportOptions o;
  o.weld_tolerance = 1e-9;  // of the diagonal 17.3: 1.7e-8 > the jitter
  const BRep b = from_mesh(soup, o);
  EXPECT_EQ(b.points.size(), 8u);
  EXPECT_EQ(counts(b), (Counts{8, 12, 6, 1}));
  o.weld_tolerance = 1e-12;  // below the jitter: nothing welds, nothing is closed
  expect_error<InvalidInput>([&] { from_mesh(soup, o); }, {"test mesh", "open mesh", "36 edges"});
}

TEST(BrepFromTriangles, DropsDegenerateAndDuplicateTriangles) {
  TestMesh m = test::cube();
  m.points.emplace_back(0.5, 0.5, 0.5);  // an unused point
  m.triangles.push_back(m.triangles[3]);
  m.triangles.push_back({m.triangles[5][2], m.triangles[5][1], m.triangles[5][0]});  // reversed duplicate
  m.triangles.push_back({0, 0, 1});
  const BRep b = from_mesh(m);
  EXPECT_EQ(counts(b), (Counts{8, 12, 6, 1}));
  EXPECT_EQ(b.points.size(), 8u);
  std::string all;
  for (const std::string& w : b.info.warnings) all += w + "\n";
  EXPECT_THAT(all, HasSubstr("1 degenerate"));
  EXPECT_THAT(all, HasSubstr("2 duplicate triangles"));
}

TEST(BrepFromTriangles, IsDeterministic) {
  TestMesh m = test::prism(17);
  test::append(m, test::icosphere(2, Vec3(0, 0, 0.5), 0.3));  // a spherical cavity inside
  const BRep a = from_mesh(m), b = from_mesh(m);
  EXPECT_EQ(counts(a), (Counts{0, 2, 4, 1}));
  ASSERT_EQ(a.points, b.points);
  ASSERT_EQ(a.curves.size(), b.curves.size());
  for (std::size_t c = 0; c < a.curves.size(); ++c) EXPECT_EQ(a.curves[c].points, b.curves[c].points);
  for (std::size_t s = 0; s < a.surfaces.size(); ++s) EXPECT_EQ(a.surfaces[s].triangles, b.surfaces[s].triangles);
}

// ---- Bad meshes -------------------------------------------------------------------------------------

TEST(BrepFromTriangles, OpenMeshNamesCountAndPlace) {
  TestMesh m = test::cube();
  m.triangles.erase(m.triangles.begin());
  expect_error<InvalidInput>([&] { from_mesh(m); }, {"test mesh: open mesh: 3 edges are on one triangle only, the first at ("});
}

TEST(BrepFromTriangles, NonManifoldEdgeAndVertex) {
  TestMesh edge = test::cube();
  test::append(edge, test::cube(Vec3(1, 1, 0)));  // shares the edge x = y = 1 after welding
  expect_error<InvalidInput>([&] { from_mesh(edge); }, {"test mesh: non-manifold mesh: 1 edges", "(1, 1, 0.5)"});
  TestMesh vertex = test::cube();
  test::append(vertex, test::cube(Vec3(1, 1, 1)));  // shares the corner (1, 1, 1)
  expect_error<InvalidInput>([&] { from_mesh(vertex); }, {"test mesh: non-manifold mesh: 1 vertices", "(1, 1, 1)"});
}

TEST(BrepFromTriangles, InvalidData) {
  TestMesh m = test::cube();
  m.points[3].x() = std::numeric_limits<double>::quiet_NaN();
  expect_error<InvalidInput>([&] { from_mesh(m); }, {"test mesh: vertex 3 has a non-finite coordinate"});
  m = test::cube();
  m.triangles[4][1] = 8;
  expect_error<InvalidInput>([&] { from_mesh(m); }, {"test mesh: triangle 4 references vertex 8"});
  m = test::cube();
  m.triangles.resize(3);
  expect_error<InvalidInput>([&] { from_mesh(m); }, {"test mesh: 3 triangles"});
  m = test::cube();
  m.groups = {1, 2};
  expect_error<InvalidInput>([&] { from_mesh(m); }, {"groups"});
  ImportOptions o;
  o.feature_angle_deg = std::numeric_limits<double>::quiet_NaN();
  expect_error<InvalidInput>([&] { from_mesh(test::cube(), o); }, {"feature angle"});
}

TEST(BrepFromTriangles, FlatMeshHasZeroVolume) {
  // A tetrahedron flattened into the plane z = 0: closed and manifold, but encloses nothing.
  TestMesh flat;
  flat.points = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  flat.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  expect_error<InvalidInput>([&] { from_mesh(flat); }, {"test mesh: zero volume"});
}

TEST(BrepFromTriangles, NonOrientable) {
  // The 6-point real projective plane (the hemi-icosahedron): closed, every edge on two triangles,
  // one fan per point, but no consistent orientation (it self-intersects in space, which is not checked).
  TestMesh rp2;
  rp2.points = {{0, 0, 0}, {1, 0.1, 0.2}, {0.3, 1, 0.1}, {0.2, 0.4, 1}, {1, 1, 0.7}, {0.6, 0.2, 0.9}};
  rp2.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}, {0, 5, 1},
                   {1, 2, 4}, {2, 3, 5}, {3, 4, 1}, {4, 5, 2}, {5, 1, 3}};
  std::map<std::pair<Index, Index>, int> uses;
  for (const Triangle& t : rp2.triangles)
    for (int k = 0; k < 3; ++k) ++uses[std::minmax(t[k], t[(k + 1) % 3])];
  ASSERT_EQ(uses.size(), 15u);
  for (const auto& [e, n] : uses) ASSERT_EQ(n, 2);
  expect_error<InvalidInput>([&] { from_mesh(rp2); }, {"test mesh: non-orientable"});
}

// ---- Files in every format --------------------------------------------------------------------------

TEST(ImportTriangleMesh, SameBRepFromEveryFormat) {
  const auto dir = test::temp_dir("import_mesh_formats");
  struct Case {
    std::string name;
    TestMesh mesh;
    Counts expected;
    double volume;  // of volume 0
  };
  TestMesh cavity = test::cube(Vec3::Zero(), 3.0);
  test::append(cavity, test::cube(Vec3(1, 1, 1)));
  TestMesh two = test::cube();
  test::append(two, test::cube(Vec3(2, 0.5, 0)));
  const std::vector<Case> cases = {{"cube", test::cube(), {8, 12, 6, 1}, 1.0},
                                   {"cavity", cavity, {16, 24, 12, 1}, 26.0},
                                   {"sphere", test::icosphere(2), {0, 0, 1, 1}, mesh_volume(test::icosphere(2))},
                                   {"prism", test::prism(36), {0, 2, 3, 1}, mesh_volume(test::prism(36))},
                                   {"two", two, {16, 24, 12, 2}, 1.0}};
  for (const Case& c : cases)
    for (const auto& [suffix, content] : test::all_encodings(c.mesh)) {
      const auto path = dir / (c.name + "_" + suffix);
      test::write_text(path, content);
      const BRep b = import_triangle_mesh(path);
      EXPECT_EQ(counts(b), c.expected) << path;
      EXPECT_EQ(b.info.source, path.string());
      EXPECT_EQ(b.info.format, path.extension() == ".stl"   ? "STL"
                               : path.extension() == ".obj" ? "OBJ"
                               : path.extension() == ".off" ? "OFF"
                                                            : "PLY");
      EXPECT_NEAR(enclosed_volume(b, 0), c.volume, 1e-5) << path;
    }
}

TEST(ImportTriangleMesh, ObjGroupsNameTheSurfaces) {
  const auto dir = test::temp_dir("import_mesh_groups");
  TestMesh m = test::icosphere(2);
  for (const Triangle& t : m.triangles) m.groups.push_back(m.points[t[0]].x() + m.points[t[1]].x() + m.points[t[2]].x() > 0.1);
  test::write_text(dir / "g.obj", test::obj_text(m));
  const BRep b = import_triangle_mesh(dir / "g.obj");
  ASSERT_EQ(b.num_surfaces(), 2);
  std::set<std::string> names = {b.surfaces[0].name, b.surfaces[1].name};
  EXPECT_EQ(names, (std::set<std::string>{"group_0", "group_1"}));
  EXPECT_EQ(b.num_curves(), 1);
}

TEST(ImportTriangleMesh, FuzzSeedsAreValidCubes) {
  // The fuzz targets mutate these seeds: each must be a good unit cube, so that mutations start from
  // input that reaches every stage of the pipeline.
  int seen = 0;
  for (const char* format : {"stl", "obj", "off", "ply"}) {
    const std::filesystem::path dir = std::filesystem::path(HEXEMBED_SOURCE_DIR) / "tests/fuzz/seeds" / format;
    ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
    for (const auto& e : std::filesystem::directory_iterator(dir)) {
      const BRep b = import_triangle_mesh(e.path());
      EXPECT_EQ(counts(b), (Counts{8, 12, 6, 1})) << e.path();
      EXPECT_NEAR(enclosed_volume(b, 0), 1.0, 1e-9) << e.path();
      ++seen;
    }
  }
  EXPECT_GE(seen, 12);
}

TEST(ImportTriangleMesh, BadFilesNameTheFile) {
  const auto dir = test::temp_dir("import_mesh_bad");
  TestMesh open = test::cube();
  open.triangles.pop_back();
  test::write_text(dir / "open.stl", test::stl_binary(open));
  expect_error<InvalidInput>([&] { import_triangle_mesh(dir / "open.stl"); }, {"open.stl: open mesh: 3 edges"});
  const std::string bin = test::stl_binary(test::cube());
  test::write_text(dir / "cut.stl", bin.substr(0, bin.size() - 1));
  expect_error<InvalidInput>([&] { import_triangle_mesh(dir / "cut.stl"); }, {"cut.stl", "truncated"});
  test::write_text(dir / "bad.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 ?\n");
  expect_error<InvalidInput>([&] { import_triangle_mesh(dir / "bad.obj"); }, {"bad.obj: line 4"});
  test::write_text(dir / "empty.ply", "");
  expect_error<InvalidInput>([&] { import_triangle_mesh(dir / "empty.ply"); }, {"empty.ply: the file is empty"});
  TestMesh nan = test::cube();
  nan.points[2].z() = std::numeric_limits<double>::quiet_NaN();
  test::write_text(dir / "nan.off", test::off_text(nan));
  expect_error<InvalidInput>([&] { import_triangle_mesh(dir / "nan.off"); }, {"nan.off: line 6", "non-finite"});
  TestMesh flat;
  flat.points = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}};
  flat.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  test::write_text(dir / "flat.ply", test::ply_text(flat, "binary_little_endian"));
  expect_error<InvalidInput>([&] { import_triangle_mesh(dir / "flat.ply"); }, {"flat.ply: zero volume"});
  expect_error<IOError>([&] { import_triangle_mesh(dir / "missing.obj"); }, {"missing.obj"});
}

}  // namespace
}  // namespace hexembed
