// Tests of cad/generate.cpp: the parametric models' topology (counts derived by hand from their
// construction), watertightness, enclosed volume against exact formulas and against OpenCASCADE's
// own mass properties of the written STEP file, and the STEP round trip.
#include "hexembed/cad/generate.hpp"

#include "brep_checks.hpp"
#include "hexembed/brep/finalize.hpp"
#include "hexembed/cad/import.hpp"
#include "hexembed/core/errors.hpp"
#include "test_support.hpp"

#include <BRepGProp.hxx>
#include <GProp_GProps.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <STEPControl_Reader.hxx>
#include <TopoDS_Shape.hxx>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

namespace hexembed {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

struct Counts {
  Index vertices, curves, surfaces, volumes;
};

Counts counts(const BRep& b) { return {b.num_vertices(), b.num_curves(), b.num_surfaces(), b.num_volumes()}; }

void expect_counts(const std::string& name, Counts want) {
  const BRep b = generate_model(name);
  const Counts got = counts(b);
  EXPECT_EQ(got.vertices, want.vertices) << name;
  EXPECT_EQ(got.curves, want.curves) << name;
  EXPECT_EQ(got.surfaces, want.surfaces) << name;
  EXPECT_EQ(got.volumes, want.volumes) << name;
}

/// Exact volumes from the construction in generate.cpp.
double exact_volume(const std::string& name) {
  if (name == "box") return 2.0 * 1.5 * 1.0;
  if (name.rfind("pyramid", 0) == 0) {
    const int n = std::stoi(name.substr(7));
    return (0.5 * n * std::sin(2.0 * kPi / n)) / 3.0;  // base area of the unit n-gon, height 1
  }
  if (name == "cshape") return (60.0 - 36.0 + 3.4) * 3.0;  // 10x6 minus the 9x4 cavity plus the 1x3.4 post
  if (name == "cylinder") return kPi * 2.0;
  if (name == "sphere") return 4.0 / 3.0 * kPi;
  if (name == "torus") return 2.0 * kPi * kPi * 2.0 * 0.6 * 0.6;
  if (name == "lbracket") {
    const double l = (6.0 * 1.0 + 1.0 * 4.0) * 4.0;         // L profile area times depth
    const double fillet = (0.25 - kPi * 0.25 / 4.0) * 4.0;   // corner square minus quarter disc, radius 0.5
    const double hole = kPi * 0.36 * 1.0;                   // radius 0.6 through the 1-thick base
    return l + fillet - hole;
  }
  if (name == "two_boxes") return 8.0 + 2.0 * 1.0 * 2.0;
  return 0.0;
}

TEST(GenerateModel, NamesAreComplete) {
  const auto names = generated_model_names();
  for (const char* n : {"box", "pyramid4", "pyramid5", "pyramid6", "pyramid7", "cshape", "cylinder", "sphere", "torus",
                        "lbracket", "two_boxes"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

TEST(GenerateModel, CountsFollowTheConstruction) {
  expect_counts("box", {8, 12, 6, 1});
  for (int n = 4; n <= 7; ++n) expect_counts("pyramid" + std::to_string(n), {n + 1, 2 * n, n + 1, 1});
  expect_counts("cshape", {20, 30, 12, 1});    // a 10-gon prism
  expect_counts("cylinder", {2, 2, 3, 1});     // two circles with one vertex each, the seam dropped
  expect_counts("sphere", {0, 0, 1, 1});       // seam and poles dropped
  expect_counts("torus", {0, 0, 1, 1});        // both seams dropped
  expect_counts("lbracket", {16, 23, 10, 1});  // 6-gon prism (12/18/8), fillet (+2/+3/+1), hole (+2/+2/+1)
  expect_counts("two_boxes", {16, 26, 13, 2}); // the big box's x = 2 face split in three, the middle one shared
}

TEST(GenerateModel, CylinderCurvesAreClosedCircles) {
  const BRep b = generate_model("cylinder");
  ASSERT_EQ(b.num_curves(), 2);
  for (const Curve& c : b.curves) {
    EXPECT_TRUE(c.closed());
    EXPECT_NE(c.start, kNone);
    EXPECT_EQ(c.start, c.end);
    for (Index p : c.points) EXPECT_NEAR(b.points[static_cast<std::size_t>(p)].head<2>().norm(), 1.0, 1e-9);
  }
  EXPECT_EQ(b.info.seam_edges, 1);
  EXPECT_EQ(b.info.kernel_edges, 3);
}

TEST(GenerateModel, SphereAndTorusDropSeamsAndPoles) {
  const BRep s = generate_model("sphere");
  EXPECT_EQ(s.info.degenerate_edges, 2);
  EXPECT_EQ(s.info.seam_edges, 1);
  EXPECT_EQ(s.info.seam_only_vertices, 2);
  EXPECT_TRUE(s.surfaces[0].loops.empty());
  const BRep t = generate_model("torus");
  EXPECT_EQ(t.info.seam_edges, 2);
  EXPECT_EQ(t.info.seam_only_vertices, 1);
}

TEST(GenerateModel, PyramidApexValenceIsN) {
  for (int n = 4; n <= 7; ++n) {
    const BRep b = generate_model("pyramid" + std::to_string(n));
    VertexId apex = kNone;
    for (VertexId v = 0; v < b.num_vertices(); ++v)
      if ((b.vertex_point(v) - Vec3(0, 0, 1)).norm() < 1e-9) apex = v;
    ASSERT_NE(apex, kNone) << n;
    EXPECT_EQ(test::curve_ends_at(b, apex), n);
    EXPECT_EQ(b.vertices[static_cast<std::size_t>(apex)].curves.size(), static_cast<std::size_t>(n));
  }
}

TEST(GenerateModel, CShapeHasTheNarrowGap) {
  const BRep b = generate_model("cshape");
  // The post's top (y = 4.4) and the upper arm's underside (y = 5) face each other over x in [9, 10].
  bool post_top = false, arm_bottom = false;
  for (VertexId v = 0; v < b.num_vertices(); ++v) {
    const Vec3& p = b.vertex_point(v);
    post_top |= std::abs(p.y() - 4.4) < 1e-9 && std::abs(p.x() - 9.0) < 1e-9;
    arm_bottom |= std::abs(p.y() - 5.0) < 1e-9 && std::abs(p.x() - 10.0) < 1e-9;
  }
  EXPECT_TRUE(post_top && arm_bottom);
  const Box3 box = bounding_box(b);
  EXPECT_NEAR(box.size().x(), 10.0, 1e-9);
  EXPECT_NEAR(box.size().y(), 6.0, 1e-9);
}

TEST(GenerateModel, TwoBoxesShareOneInterface) {
  const BRep b = generate_model("two_boxes");
  int interfaces = 0;
  for (SurfaceId s = 0; s < b.num_surfaces(); ++s) {
    const Surface& surf = b.surfaces[static_cast<std::size_t>(s)];
    if (surf.outer == kNone) continue;
    ++interfaces;
    EXPECT_NE(surf.inner, surf.outer);
    EXPECT_NEAR(surface_area(b, s), 2.0, 1e-9);  // [0.5,1.5] x [0,2]
    // The normal points out of `inner` into `outer`: from the big box (x < 2) to the small one (x > 2).
    const Triangle& t = surf.triangles.front();
    const Vec3 n = (b.points[static_cast<std::size_t>(t[1])] - b.points[static_cast<std::size_t>(t[0])])
                       .cross(b.points[static_cast<std::size_t>(t[2])] - b.points[static_cast<std::size_t>(t[0])]);
    const double big_side = n.x() > 0 ? 1.0 : -1.0;
    const VolumeId big = (test::shell_volume(b, surf.inner) > test::shell_volume(b, surf.outer)) ? surf.inner : surf.outer;
    EXPECT_EQ(big_side > 0, big == surf.inner);
  }
  EXPECT_EQ(interfaces, 1);
  EXPECT_NEAR(test::shell_volume(b, 0) + test::shell_volume(b, 1), 12.0, 1e-9);
}

TEST(GenerateModel, EveryModelIsWatertightAndOriented) {
  for (const std::string& name : generated_model_names()) {
    const BRep b = generate_model(name);
    test::expect_watertight(b, name);
    for (VolumeId v = 0; v < b.num_volumes(); ++v) EXPECT_GT(test::shell_volume(b, v), 0.0) << name;
    if (b.num_volumes() == 1) {
      for (const Surface& s : b.surfaces) {
        EXPECT_EQ(s.inner, 0) << name;
        EXPECT_EQ(s.outer, kNone) << name;
      }
      for (const Curve& c : b.curves) EXPECT_EQ(c.surfaces.size(), 2u) << name;
    }
  }
}

TEST(GenerateModel, VolumeMatchesExactWithinTessellationTolerance) {
  for (const std::string& name : generated_model_names()) {
    const BRep b = generate_model(name);
    double vol = 0.0;
    for (VolumeId v = 0; v < b.num_volumes(); ++v) vol += enclosed_volume(b, v);
    // A chordal deflection d moves the surface by at most d: the volume by at most area * d.
    const double tol = test::total_area(b) * b.info.tessellation_deflection + 1e-9;
    EXPECT_NEAR(vol, exact_volume(name), tol) << name;
    EXPECT_GT(b.info.tessellation_deflection, 0.0);
  }
}

TEST(GenerateModel, FinerDeflectionGivesMoreTrianglesAndCloserVolume) {
  ImportOptions coarse, fine;
  coarse.deflection = 0.05;
  fine.deflection = 0.002;
  const BRep a = generate_model("sphere", coarse), b = generate_model("sphere", fine);
  EXPECT_DOUBLE_EQ(a.info.tessellation_deflection, 0.05);
  EXPECT_DOUBLE_EQ(b.info.tessellation_deflection, 0.002);
  EXPECT_GT(b.surfaces[0].triangles.size(), a.surfaces[0].triangles.size());
  const double exact = exact_volume("sphere");
  EXPECT_LT(std::abs(enclosed_volume(b, 0) - exact), std::abs(enclosed_volume(a, 0) - exact));
  // Every pool point lies on the sphere; triangle centroids within the deflection of it.
  for (const Vec3& p : b.points) EXPECT_NEAR(p.norm(), 1.0, 1e-7);
  for (const Triangle& t : b.surfaces[0].triangles) {
    const Vec3 c = (b.points[static_cast<std::size_t>(t[0])] + b.points[static_cast<std::size_t>(t[1])] +
                    b.points[static_cast<std::size_t>(t[2])]) / 3.0;
    EXPECT_LE(1.0 - c.norm(), 1.5 * 0.002);
  }
}

TEST(GenerateModel, CellSizeSetsTheDeflection) {
  ImportOptions o;
  o.cell_size = 0.1;
  EXPECT_DOUBLE_EQ(generate_model("cylinder", o).info.tessellation_deflection, 0.01);
}

TEST(GenerateModel, IsDeterministic) {
  const BRep a = generate_model("lbracket"), b = generate_model("lbracket");
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) EXPECT_EQ(a.points[i], b.points[i]);
  ASSERT_EQ(a.num_surfaces(), b.num_surfaces());
  for (SurfaceId s = 0; s < a.num_surfaces(); ++s)
    EXPECT_EQ(a.surfaces[static_cast<std::size_t>(s)].triangles, b.surfaces[static_cast<std::size_t>(s)].triangles);
}

TEST(GenerateModel, UnknownNameThrows) {
  try {
    generate_model("dodecahedron");
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("dodecahedron"), std::string::npos);
  }
  const fs::path dir = test::temp_dir("generate_unknown");
  EXPECT_THROW(write_generated_step("dodecahedron", dir / "x.step"), InvalidInput);
  EXPECT_FALSE(fs::exists(dir / "x.step"));
  EXPECT_THROW(write_generated_step("box", dir / "no_such_folder" / "x.step"), IOError);
}

/// The written STEP read back by OpenCASCADE directly (not through hexembed): its mass properties.
double occt_volume(const fs::path& path) {
  STEPControl_Reader reader;
  if (reader.ReadFile(path.string().c_str()) != IFSelect_RetDone) return -1.0;
  reader.TransferRoots();
  GProp_GProps props;
  BRepGProp::VolumeProperties(reader.OneShape(), props);
  return props.Mass();
}

TEST(GenerateModel, StepRoundTripKeepsCountsAndVolume) {
  const fs::path dir = test::temp_dir("generate_roundtrip");
  for (const std::string& name : generated_model_names()) {
    const fs::path file = dir / (name + ".step");
    write_generated_step(name, file);
    ASSERT_TRUE(fs::exists(file)) << name;
    {
      std::ifstream in(file);
      std::string first;
      std::getline(in, first);
      EXPECT_EQ(first.rfind("ISO-10303-21;", 0), 0u) << name;
    }
    const BRep generated = generate_model(name);
    const BRep imported = import_cad(file);
    const Counts g = counts(generated), i = counts(imported);
    EXPECT_EQ(i.vertices, g.vertices) << name;
    EXPECT_EQ(i.curves, g.curves) << name;
    EXPECT_EQ(i.surfaces, g.surfaces) << name;
    EXPECT_EQ(i.volumes, g.volumes) << name;
    EXPECT_EQ(imported.info.format, "STEP");
    EXPECT_EQ(imported.info.length_unit, "mm");
    // Enclosed volume vs OpenCASCADE's exact mass of the file, within the tessellation tolerance.
    double vol = 0.0;
    for (VolumeId v = 0; v < imported.num_volumes(); ++v) vol += enclosed_volume(imported, v);
    const double tol = test::total_area(imported) * imported.info.tessellation_deflection + 1e-9;
    EXPECT_NEAR(vol, occt_volume(file), tol) << name;
    EXPECT_NEAR(occt_volume(file), exact_volume(name), 1e-6 * exact_volume(name)) << name;
  }
  // Nothing but the finished files is left in the folder (the writes were atomic).
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++files;
    EXPECT_EQ(e.path().extension(), ".step") << e.path();
  }
  EXPECT_EQ(files, static_cast<int>(generated_model_names().size()));
}

}  // namespace
}  // namespace hexembed
