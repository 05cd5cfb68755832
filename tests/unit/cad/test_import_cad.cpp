// Tests of cad/import_cad.cpp (and the shared shape -> B-Rep path in occt_brep.cpp): files are
// written here with OpenCASCADE's own writers (STEP with XCAF names, IGES surfaces, BREP), read
// back through `import_cad`, and checked for topology, watertightness, names, units, orientation
// and the errors of bad input.
#include "hexembed/cad/import.hpp"

#include "brep_checks.hpp"
#include "hexembed/brep/finalize.hpp"
#include "hexembed/cad/generate.hpp"
#include "hexembed/core/errors.hpp"
#include "occt_fixtures.hpp"
#include "test_support.hpp"

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepTools.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Controller.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <Standard_Version.hxx>
#include <TDF_Label.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Face.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <gp_Pln.hxx>
#include <gp_Trsf.hxx>

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace hexembed {
namespace {

namespace fs = std::filesystem;
using test::new_doc;
using test::write_xcaf_step;

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The face of `shape` whose points all have z == `z`.
TopoDS_Face face_at_z(const TopoDS_Shape& shape, double z) {
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) {
    bool all = true;
    for (TopExp_Explorer v(ex.Current(), TopAbs_VERTEX); v.More(); v.Next())
      all &= std::abs(BRep_Tool::Pnt(TopoDS::Vertex(v.Current())).Z() - z) < 1e-9;
    if (all) return TopoDS::Face(ex.Current());
  }
  return {};
}

/// Runs `f`, expecting an exception of type E whose message starts with `path`.
template <class E, class F>
void expect_error_naming(const fs::path& path, F&& f) {
  try {
    f();
    ADD_FAILURE() << path << ": no exception";
  } catch (const E& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path.string(), 0), 0u) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << path << ": wrong exception type: " << e.what();
  }
}

TEST(ImportCad, StepKeepsSolidAndFaceNames) {
  const fs::path dir = test::temp_dir("import_names");
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(3, 2, 1)).Shape();
  Handle(TDocStd_Document) doc = new_doc();
  Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  const TDF_Label part = tool->AddShape(box, Standard_False);
  TDataStd_Name::Set(part, "block");
  const TDF_Label lid = tool->AddSubShape(part, face_at_z(box, 1.0));
  ASSERT_FALSE(lid.IsNull());
  TDataStd_Name::Set(lid, "lid");
  write_xcaf_step(doc, dir / "named.step");
  XCAFApp_Application::GetApplication()->Close(doc);

  const BRep b = import_cad(dir / "named.step");
  ASSERT_EQ(b.num_volumes(), 1);
  EXPECT_EQ(b.volumes[0].name, "block");
  int named = 0;
  for (const Surface& s : b.surfaces) {
    if (s.name.empty()) continue;
    ++named;
    EXPECT_EQ(s.name, "lid");
    for (const Triangle& t : s.triangles)
      for (Index p : t) EXPECT_NEAR(b.points[static_cast<std::size_t>(p)].z(), 1.0, 1e-9);
  }
  EXPECT_EQ(named, 1);
  EXPECT_EQ(b.num_vertices(), 8);
  EXPECT_EQ(b.num_curves(), 12);
  EXPECT_EQ(b.num_surfaces(), 6);
  EXPECT_EQ(b.info.format, "STEP");
  EXPECT_EQ(b.info.length_unit, "mm");
  EXPECT_DOUBLE_EQ(b.info.unit_to_metre, 0.001);
}

TEST(ImportCad, AssemblyInstancesArePlacedImprintedAndNamed) {
  // One part "cube" instanced twice, touching along the full face x = 1.
  const fs::path dir = test::temp_dir("import_assembly");
  Handle(TDocStd_Document) doc = new_doc();
  Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  const TDF_Label assembly = tool->NewShape();
  TDataStd_Name::Set(assembly, "pair");
  const TDF_Label cube = tool->AddShape(BRepPrimAPI_MakeBox(1.0, 1.0, 1.0).Shape(), Standard_False);
  TDataStd_Name::Set(cube, "cube");
  gp_Trsf shift;
  shift.SetTranslation(gp_Vec(1, 0, 0));
  tool->AddComponent(assembly, cube, TopLoc_Location());
  tool->AddComponent(assembly, cube, TopLoc_Location(shift));
  tool->UpdateAssemblies();
  write_xcaf_step(doc, dir / "pair.step");
  XCAFApp_Application::GetApplication()->Close(doc);

  const BRep b = import_cad(dir / "pair.step");
  ASSERT_EQ(b.num_volumes(), 2);
  EXPECT_EQ(b.num_vertices(), 12);  // 8 + the 4 far corners
  EXPECT_EQ(b.num_curves(), 20);    // 12 + 8
  EXPECT_EQ(b.num_surfaces(), 11);  // 6 + 5: the contact face is one surface
  EXPECT_EQ(b.info.kernel_solids, 2);
  for (const Volume& v : b.volumes) EXPECT_EQ(v.name, "cube");
  int shared = 0;
  for (const Surface& s : b.surfaces) shared += s.outer != kNone;
  EXPECT_EQ(shared, 1);
  const Box3 box = bounding_box(b);
  EXPECT_NEAR(box.hi.x(), 2.0, 1e-9);
  test::expect_watertight(b, "pair.step");
  EXPECT_NEAR(test::shell_volume(b, 0), 1.0, 1e-9);
  EXPECT_NEAR(test::shell_volume(b, 1), 1.0, 1e-9);
}

TEST(ImportCad, SeparateInstancesShareTheirTessellationButNotTheirPoints) {
  // Two instances of one part far apart: untouched by imprinting, so both use the same kernel
  // faces (one triangulation) under different locations.
  const fs::path dir = test::temp_dir("import_instances");
  Handle(TDocStd_Document) doc = new_doc();
  Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  const TDF_Label assembly = tool->NewShape();
  const TDF_Label cyl = tool->AddShape(BRepPrimAPI_MakeCylinder(1.0, 2.0).Shape(), Standard_False);
  gp_Trsf far;
  far.SetTranslation(gp_Vec(5, 0, 0));
  tool->AddComponent(assembly, cyl, TopLoc_Location());
  tool->AddComponent(assembly, cyl, TopLoc_Location(far));
  tool->UpdateAssemblies();
  write_xcaf_step(doc, dir / "two.step");
  XCAFApp_Application::GetApplication()->Close(doc);

  const BRep b = import_cad(dir / "two.step");
  ASSERT_EQ(b.num_volumes(), 2);
  EXPECT_EQ(b.num_vertices(), 4);
  EXPECT_EQ(b.num_curves(), 4);
  EXPECT_EQ(b.num_surfaces(), 6);
  test::expect_watertight(b, "two.step");
  const double v0 = test::shell_volume(b, 0), v1 = test::shell_volume(b, 1);
  EXPECT_NEAR(v0, v1, 1e-9);
  EXPECT_GT(v0, 6.0);
  // The second copy is the first one moved by 5 along x.
  std::set<std::array<long, 3>> a, c;
  auto key = [](const Vec3& p) { return std::array<long, 3>{std::lround(p.x() * 1e6), std::lround(p.y() * 1e6), std::lround(p.z() * 1e6)}; };
  for (const SurfaceUse& su : b.volumes[0].surfaces)
    for (const Triangle& t : b.surfaces[static_cast<std::size_t>(su.surface)].triangles)
      for (Index p : t) a.insert(key(b.points[static_cast<std::size_t>(p)]));
  for (const SurfaceUse& su : b.volumes[1].surfaces)
    for (const Triangle& t : b.surfaces[static_cast<std::size_t>(su.surface)].triangles)
      for (Index p : t) c.insert(key(b.points[static_cast<std::size_t>(p)] - Vec3(5, 0, 0)));
  EXPECT_EQ(a, c);
}

TEST(ImportCad, OverlappingSolidsAreRejectedNamingBoth) {
  const fs::path dir = test::temp_dir("import_overlap");
  Handle(TDocStd_Document) doc = new_doc();
  Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  TDataStd_Name::Set(tool->AddShape(BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(2, 2, 2)).Shape(), Standard_False), "alpha");
  TDataStd_Name::Set(tool->AddShape(BRepPrimAPI_MakeBox(gp_Pnt(1, 1, 1), gp_Pnt(3, 3, 3)).Shape(), Standard_False), "beta");
  write_xcaf_step(doc, dir / "overlap.step");
  XCAFApp_Application::GetApplication()->Close(doc);
  try {
    import_cad(dir / "overlap.step");
    FAIL() << "overlap accepted";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind((dir / "overlap.step").string(), 0), 0u) << m;
    EXPECT_NE(m.find("alpha"), std::string::npos) << m;
    EXPECT_NE(m.find("beta"), std::string::npos) << m;
    EXPECT_NE(m.find("overlap"), std::string::npos) << m;
  }
  // A solid inside another one overlaps too.
  BRep_Builder bb;
  TopoDS_Compound nested;
  bb.MakeCompound(nested);
  bb.Add(nested, BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(4, 4, 4)).Shape());
  bb.Add(nested, BRepPrimAPI_MakeBox(gp_Pnt(1, 1, 1), gp_Pnt(2, 2, 2)).Shape());
  ASSERT_TRUE(BRepTools::Write(nested, (dir / "nested.brep").string().c_str()));
  EXPECT_THROW(import_cad(dir / "nested.brep"), InvalidInput);
}

TEST(ImportCad, IgesSurfacesAreSewnIntoASolid) {
  const fs::path dir = test::temp_dir("import_iges");
  IGESControl_Controller::Init();
  ASSERT_TRUE(Interface_Static::SetIVal("write.iges.brep.mode", 0));  // trimmed surfaces, no solid entity
  IGESControl_Writer writer("MM", 0);
  ASSERT_TRUE(writer.AddShape(BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(4, 2, 1)).Shape()));
  writer.ComputeModel();
  ASSERT_TRUE(writer.Write((dir / "box.igs").string().c_str()));

  const BRep b = import_cad(dir / "box.igs");
  EXPECT_EQ(b.info.format, "IGES");
  EXPECT_EQ(b.num_vertices(), 8);
  EXPECT_EQ(b.num_curves(), 12);
  EXPECT_EQ(b.num_surfaces(), 6);
  ASSERT_EQ(b.num_volumes(), 1);
  EXPECT_NEAR(enclosed_volume(b, 0), 8.0, 1e-6);
  bool sewn = false;
  for (const std::string& w : b.info.warnings) sewn |= w.find("sew") != std::string::npos;
  EXPECT_TRUE(sewn);
  EXPECT_EQ(b.info.length_unit, "mm");
  test::expect_watertight(b, "box.igs");
}

TEST(ImportCad, BrepFileHasNoUnitAndMergesSeams) {
  const fs::path dir = test::temp_dir("import_brep");
  const TopoDS_Shape cyl = BRepPrimAPI_MakeCylinder(0.5, 3.0).Shape();
  ASSERT_TRUE(BRepTools::Write(cyl, (dir / "cyl.brep").string().c_str()));
  const BRep b = import_cad(dir / "cyl.brep");
  EXPECT_EQ(b.info.format, "BREP");
  EXPECT_TRUE(b.info.length_unit.empty());
  EXPECT_EQ(b.info.unit_to_metre, 0.0);
  EXPECT_EQ(b.num_vertices(), 2);
  EXPECT_EQ(b.num_curves(), 2);
  EXPECT_EQ(b.num_surfaces(), 3);
  EXPECT_EQ(b.info.kernel_vertices, 2);
  EXPECT_EQ(b.info.kernel_edges, 3);
  EXPECT_EQ(b.info.kernel_faces, 3);
  EXPECT_EQ(b.info.seam_edges, 1);
  // The seam is gone: no two pool points coincide (each seam node is one point).
  std::set<std::array<double, 3>> seen;
  for (const Vec3& p : b.points) EXPECT_TRUE(seen.insert({p.x(), p.y(), p.z()}).second) << p.transpose();
  test::expect_watertight(b, "cyl.brep");
}

TEST(ImportCad, InsideOutSolidIsReversed) {
  const fs::path dir = test::temp_dir("import_reversed");
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(2.0, 2.0, 2.0).Shape().Reversed();
  ASSERT_TRUE(BRepTools::Write(box, (dir / "rev.brep").string().c_str()));
  const BRep b = import_cad(dir / "rev.brep");
  EXPECT_NEAR(enclosed_volume(b, 0), 8.0, 1e-9);
  bool warned = false;
  for (const std::string& w : b.info.warnings) warned |= w.find("inside out") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(ImportCad, InchFileIsConvertedToMillimetres) {
  const fs::path dir = test::temp_dir("import_inch");
  STEPControl_Controller::Init();
  ASSERT_TRUE(Interface_Static::SetCVal("write.step.unit", "INCH"));
  STEPControl_Writer writer;
  writer.Transfer(BRepPrimAPI_MakeBox(25.4, 50.8, 25.4).Shape(), STEPControl_AsIs);
  ASSERT_EQ(writer.Write((dir / "inch.step").string().c_str()), IFSelect_RetDone);
  Interface_Static::SetCVal("write.step.unit", "MM");
  ASSERT_NE(read_bytes(dir / "inch.step").find("INCH"), std::string::npos);

  const BRep b = import_cad(dir / "inch.step");
  const Box3 box = bounding_box(b);
  EXPECT_NEAR(box.size().y(), 50.8, 1e-6);
  EXPECT_EQ(b.info.length_unit, "mm");
  bool warned = false;
  for (const std::string& w : b.info.warnings) warned |= w.find("INCH") != std::string::npos;
  EXPECT_TRUE(warned);
}

TEST(ImportCad, DeflectionDefaultsToAThousandthOfTheDiagonal) {
  const fs::path dir = test::temp_dir("import_deflection");
  write_generated_step("cylinder", dir / "c.step");
  const BRep b = import_cad(dir / "c.step");
  const double diag = bounding_box(b).size().norm();
  EXPECT_NEAR(b.info.tessellation_deflection, 1e-3 * diag, 1e-5 * diag);  // the kernel box has a tolerance gap
  ImportOptions o;
  o.deflection = 0.0005;
  const BRep fine = import_cad(dir / "c.step", o);
  EXPECT_DOUBLE_EQ(fine.info.tessellation_deflection, 0.0005);
  std::size_t coarse_tris = 0, fine_tris = 0;
  for (const Surface& s : b.surfaces) coarse_tris += s.triangles.size();
  for (const Surface& s : fine.surfaces) fine_tris += s.triangles.size();
  EXPECT_GT(fine_tris, coarse_tris);
  // Curve points lie on the circles; segment midpoints within the deflection of them.
  for (const Curve& c : fine.curves)
    for (std::size_t i = 0; i + 1 < c.points.size(); ++i) {
      const Vec3 m = 0.5 * (fine.points[static_cast<std::size_t>(c.points[i])] + fine.points[static_cast<std::size_t>(c.points[i + 1])]);
      EXPECT_LE(1.0 - m.head<2>().norm(), 1.5 * 0.0005);
    }
}

TEST(ImportCad, ImportIsDeterministic) {
  const fs::path dir = test::temp_dir("import_determinism");
  write_generated_step("lbracket", dir / "l.step");
  const BRep a = import_cad(dir / "l.step"), b = import_cad(dir / "l.step");
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) ASSERT_EQ(a.points[i], b.points[i]);
  for (SurfaceId s = 0; s < a.num_surfaces(); ++s)
    EXPECT_EQ(a.surfaces[static_cast<std::size_t>(s)].triangles, b.surfaces[static_cast<std::size_t>(s)].triangles);
  for (CurveId c = 0; c < a.num_curves(); ++c)
    EXPECT_EQ(a.curves[static_cast<std::size_t>(c)].points, b.curves[static_cast<std::size_t>(c)].points);
}

TEST(ImportCad, ProgressIsReportedAndCanCancel) {
  const fs::path dir = test::temp_dir("import_progress");
  write_generated_step("box", dir / "b.step");
  ImportOptions o;
  std::map<std::string, double> last;
  bool monotone = true, in_range = true;
  o.progress = [&](std::string_view stage, double f) {
    auto [it, fresh] = last.emplace(std::string(stage), f);
    monotone &= fresh || f >= it->second;
    in_range &= f >= 0.0 && f <= 1.0;
    it->second = f;
    return true;
  };
  import_cad(dir / "b.step", o);
  EXPECT_TRUE(monotone);
  EXPECT_TRUE(in_range);
  ASSERT_TRUE(last.count("import"));
  EXPECT_DOUBLE_EQ(last["import"], 1.0);
  o.progress = [](std::string_view, double f) { return f < 0.5; };
  EXPECT_THROW(import_cad(dir / "b.step", o), Cancelled);
}

TEST(ImportCad, BadInputThrowsNamingTheFile) {
  const fs::path dir = test::temp_dir("import_bad");
  write_generated_step("lbracket", dir / "good.step");
  const std::string good = read_bytes(dir / "good.step");

  write_bytes(dir / "empty.step", "");
  write_bytes(dir / "truncated.step", good.substr(0, good.size() * 6 / 10));
  std::mt19937 rng(7);
  std::string garbage(4000, '\0');
  for (char& c : garbage) c = static_cast<char>(rng() & 0xff);
  write_bytes(dir / "garbled.step", garbage);
  // Looks like STEP at both ends, nonsense in between.
  write_bytes(dir / "garbled_body.step",
              "ISO-10303-21;\nHEADER;\n" + garbage.substr(0, 2000) + "\nENDSEC;\nEND-ISO-10303-21;\n");
  // An entity defined twice (OpenCASCADE's parser would read uninitialised memory), a face bound
  // whose type name is damaged (the solid would silently lose a face), a reference cycle.
  {
    const std::size_t at = good.find("\n#10 =");
    const std::size_t end = good.find('\n', at + 1);
    ASSERT_NE(at, std::string::npos);
    write_bytes(dir / "duplicate.step", good.substr(0, end) + good.substr(at, end - at) + good.substr(end));
    std::string damaged = good;
    const std::size_t fb = damaged.find("FACE_BOUND(");
    ASSERT_NE(fb, std::string::npos);
    damaged[fb] = '2';
    write_bytes(dir / "damaged.step", damaged);
    std::string cyclic = good;
    const std::size_t v = cyclic.find("= VECTOR('',#");
    ASSERT_NE(v, std::string::npos);
    const std::size_t id = cyclic.rfind("\n#", v) + 1;
    const std::string self = cyclic.substr(id, cyclic.find(' ', id) - id);  // "#123"
    const std::size_t ref = v + std::string("= VECTOR('',").size();
    cyclic.replace(ref, cyclic.find(',', ref) - ref, self);
    write_bytes(dir / "cyclic.step", cyclic);
  }
  write_bytes(dir / "garbled.igs", garbage);
  write_bytes(dir / "garbled.brep", garbage);
  write_bytes(dir / "model.xyz", good);

  testing::internal::CaptureStdout();
  testing::internal::CaptureStderr();
  for (const char* name : {"empty.step", "truncated.step", "garbled.step", "garbled_body.step", "duplicate.step",
                           "damaged.step", "cyclic.step", "garbled.igs", "garbled.brep", "model.xyz"}) {
    SCOPED_TRACE(name);
    expect_error_naming<InvalidInput>(dir / name, [&] { import_cad(dir / name); });
  }
  for (const char* name : {"duplicate.step", "damaged.step", "cyclic.step"}) {
    try {
      import_cad(dir / name);
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("garbled STEP"), std::string::npos) << e.what();
    }
  }
  expect_error_naming<IOError>(dir / "missing.step", [&] { import_cad(dir / "missing.step"); });
  expect_error_naming<IOError>(dir, [&] { import_cad(dir); });
  // The readers' state survives the failures: the good file still imports.
  EXPECT_EQ(import_cad(dir / "good.step").num_volumes(), 1);
  const std::string out = testing::internal::GetCapturedStdout();
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_TRUE(out.empty()) << "printed on stdout: " << out.substr(0, 500);
  EXPECT_TRUE(err.empty()) << "printed on stderr: " << err.substr(0, 500);
}

TEST(ImportCad, StepWithoutSolidThrows) {
  const fs::path dir = test::temp_dir("import_nosolid");
  STEPControl_Writer writer;
  writer.Transfer(BRepBuilderAPI_MakeFace(gp_Pln(), 0, 1, 0, 1).Face(), STEPControl_AsIs);
  ASSERT_EQ(writer.Write((dir / "face.step").string().c_str()), IFSelect_RetDone);
  try {
    import_cad(dir / "face.step");
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    // A face model is sewn like IGES surfaces; one square closes nothing, its four edges stay free.
    const std::string m = e.what();
    EXPECT_NE(m.find("the STEP faces do not close a solid after sewing"), std::string::npos) << m;
    EXPECT_NE(m.find("4 free edges of total length 4, the first at ("), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace hexembed
