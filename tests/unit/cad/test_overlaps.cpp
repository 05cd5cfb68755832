// Tests of cad/overlaps.cpp: interfering solids of an assembly. Two named boxes overlapping by a
// tenth of their size ("frame" [0,1]^3 and "clip" [0.9,1.9] x [0.3,1.3] x [0,1], common volume
// 0.07 around (0.95, 0.65, 0.5)) are written as STEP here; with OverlapPolicy::Error the import names
// both, the volume and the place; with Subtract the overlap stays with the solid of higher priority
// and the result is the assembly one would model by hand (written as STEP too and compared), which
// meshes and passes hexcheck.
#include "hexembed/cad/import.hpp"

#include "brep_checks.hpp"
#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/complete/complete.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/embed/embed_features.hpp"
#include "hexembed/io/msh.hpp"
#include "hexembed/mesh/from_embedding.hpp"
#include "occt_fixtures.hpp"
#include "test_support.hpp"

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <TDataStd_Name.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

namespace hexembed {
namespace {

namespace fs = std::filesystem;

TopoDS_Shape frame() { return BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(1, 1, 1)).Shape(); }
TopoDS_Shape clip() { return BRepPrimAPI_MakeBox(gp_Pnt(0.9, 0.3, 0), gp_Pnt(1.9, 1.3, 1)).Shape(); }

/// The clip as it is once the frame's part of it is cut away: an L-shaped prism, built directly.
TopoDS_Shape clip_without_overlap() {
  BRepBuilderAPI_MakePolygon poly;
  for (const auto& [x, y] :
       std::vector<std::pair<double, double>>{{1, 0.3}, {1.9, 0.3}, {1.9, 1.3}, {0.9, 1.3}, {0.9, 1}, {1, 1}})
    poly.Add(gp_Pnt(x, y, 0));
  poly.Close();
  return BRepPrimAPI_MakePrism(BRepBuilderAPI_MakeFace(poly.Wire(), Standard_True).Face(), gp_Vec(0, 0, 1)).Shape();
}

/// The frame as it is once the clip's part is cut away: an L-shaped prism, built directly.
TopoDS_Shape frame_without_overlap() {
  BRepBuilderAPI_MakePolygon poly;
  for (const auto& [x, y] :
       std::vector<std::pair<double, double>>{{0, 0}, {1, 0}, {1, 0.3}, {0.9, 0.3}, {0.9, 1}, {0, 1}})
    poly.Add(gp_Pnt(x, y, 0));
  poly.Close();
  return BRepPrimAPI_MakePrism(BRepBuilderAPI_MakeFace(poly.Wire(), Standard_True).Face(), gp_Vec(0, 0, 1)).Shape();
}

/// A STEP file of named solids, in this order.
fs::path write_assembly(const fs::path& file, const std::vector<std::pair<std::string, TopoDS_Shape>>& solids) {
  Handle(TDocStd_Document) doc = test::new_doc();
  Handle(XCAFDoc_ShapeTool) tool = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  for (const auto& [name, shape] : solids) TDataStd_Name::Set(tool->AddShape(shape, Standard_False), name.c_str());
  test::write_xcaf_step(doc, file);
  XCAFApp_Application::GetApplication()->Close(doc);
  return file;
}

ImportOptions subtract(std::vector<std::string> priority = {}) {
  ImportOptions o;
  o.overlaps = OverlapPolicy::Subtract;
  o.overlap_priority = std::move(priority);
  return o;
}

/// Total area of the surfaces between the two volumes.
double shared_area(const BRep& b) {
  double a = 0.0;
  for (const Surface& s : b.surfaces) {
    if (s.outer == kNone) continue;
    for (const Triangle& t : s.triangles)
      a += 0.5 * (b.points[static_cast<std::size_t>(t[1])] - b.points[static_cast<std::size_t>(t[0])])
                     .cross(b.points[static_cast<std::size_t>(t[2])] - b.points[static_cast<std::size_t>(t[0])])
                     .norm();
  }
  return a;
}

VolumeId volume_named(const BRep& b, const std::string& name) {
  for (VolumeId v = 0; v < b.num_volumes(); ++v)
    if (b.volumes[static_cast<std::size_t>(v)].name == name) return v;
  return kNone;
}

TEST(Overlaps, ErrorNamesBothSolidsTheVolumeAndThePlace) {
  const fs::path file =
      write_assembly(test::temp_dir("overlaps_error") / "pair.step", {{"frame", frame()}, {"clip", clip()}});
  try {
    import_cad(file);
    FAIL() << "the overlap was accepted";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(file.string() + ": ", 0), 0u) << m;
    EXPECT_NE(m.find("solid 1 'frame' and solid 2 'clip' overlap"), std::string::npos) << m;
    EXPECT_NE(m.find("common volume is 0.07 "), std::string::npos) << m;
    EXPECT_NE(m.find("(7 % of the smaller)"), std::string::npos) << m;
    EXPECT_NE(m.find("around (0.95, 0.65, 0.5)"), std::string::npos) << m;
    EXPECT_NE(m.find("--overlaps subtract"), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

TEST(Overlaps, SubtractGivesTheOverlapToTheFirstSolid) {
  const fs::path dir = test::temp_dir("overlaps_subtract");
  const BRep b = import_cad(write_assembly(dir / "pair.step", {{"frame", frame()}, {"clip", clip()}}), subtract());
  ASSERT_EQ(b.num_volumes(), 2);
  const VolumeId f = volume_named(b, "frame"), c = volume_named(b, "clip");
  ASSERT_NE(f, kNone);
  ASSERT_NE(c, kNone);
  EXPECT_NEAR(enclosed_volume(b, f), 1.0, 1e-6);
  EXPECT_NEAR(enclosed_volume(b, c), 0.93, 1e-6);
  // The clip's cut faces are imprinted on the frame: x = 1 over y in [0.3, 1] and y = 1 over x in [0.9, 1].
  EXPECT_NEAR(shared_area(b), 0.7 + 0.1, 1e-6);
  ASSERT_EQ(b.info.resolved_overlaps.size(), 1u);
  const ResolvedOverlap& r = b.info.resolved_overlaps.front();
  EXPECT_EQ(r.kept, "solid 1 'frame'");
  EXPECT_EQ(r.cut, "solid 2 'clip'");
  EXPECT_NEAR(r.volume, 0.07, 1e-9);
  EXPECT_NEAR((r.where - Vec3(0.95, 0.65, 0.5)).norm(), 0.0, 1e-9);
  bool noted = false;
  for (const std::string& w : b.info.warnings)
    noted |= w.find("cut by it, the overlap stays with solid 1 'frame'") != std::string::npos;
  EXPECT_TRUE(noted);
  test::expect_watertight(b, "subtracted pair");

  // The same B-Rep as the assembly modelled without the overlap.
  const BRep by_hand =
      import_cad(write_assembly(dir / "by_hand.step", {{"frame", frame()}, {"clip", clip_without_overlap()}}));
  EXPECT_EQ(b.num_vertices(), by_hand.num_vertices());
  EXPECT_EQ(b.num_curves(), by_hand.num_curves());
  EXPECT_EQ(b.num_surfaces(), by_hand.num_surfaces());
  EXPECT_NEAR(shared_area(b), shared_area(by_hand), 1e-6);
  EXPECT_TRUE(by_hand.info.resolved_overlaps.empty());
}

TEST(Overlaps, SubtractFollowsThePriorityByName) {
  const fs::path dir = test::temp_dir("overlaps_priority");
  const fs::path file = write_assembly(dir / "pair.step", {{"frame", frame()}, {"clip", clip()}});
  const BRep b = import_cad(file, subtract({"clip"}));
  ASSERT_EQ(b.num_volumes(), 2);
  EXPECT_NEAR(enclosed_volume(b, volume_named(b, "frame")), 0.93, 1e-6);
  EXPECT_NEAR(enclosed_volume(b, volume_named(b, "clip")), 1.0, 1e-6);
  ASSERT_EQ(b.info.resolved_overlaps.size(), 1u);
  EXPECT_EQ(b.info.resolved_overlaps.front().kept, "solid 2 'clip'");
  EXPECT_EQ(b.info.resolved_overlaps.front().cut, "solid 1 'frame'");
  const BRep by_hand =
      import_cad(write_assembly(dir / "by_hand.step", {{"frame", frame_without_overlap()}, {"clip", clip()}}));
  EXPECT_EQ(b.num_surfaces(), by_hand.num_surfaces());
  EXPECT_EQ(b.num_curves(), by_hand.num_curves());

  try {
    import_cad(file, subtract({"bracket"}));
    FAIL() << "an unknown priority name was accepted";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("no solid is named 'bracket'"), std::string::npos) << m;
    EXPECT_NE(m.find("'frame', 'clip'"), std::string::npos) << m;
  }
}

TEST(Overlaps, ASolidInsideAnotherBecomesItsCavityOrIsRefused) {
  const fs::path dir = test::temp_dir("overlaps_nested");
  const TopoDS_Shape block = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(4, 4, 4)).Shape();
  const TopoDS_Shape insert = BRepPrimAPI_MakeBox(gp_Pnt(1, 1, 1), gp_Pnt(2, 2, 2)).Shape();
  const fs::path file = write_assembly(dir / "nested.step", {{"block", block}, {"insert", insert}});
  // The block first: the insert would vanish.
  try {
    import_cad(file, subtract());
    FAIL() << "a vanishing solid was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("solid 2 'insert' lies inside solid 1 'block'"), std::string::npos)
        << e.what();
  }
  // The insert first: the block gets a cavity whose faces are the insert's.
  const BRep b = import_cad(file, subtract({"insert"}));
  ASSERT_EQ(b.num_volumes(), 2);
  EXPECT_NEAR(enclosed_volume(b, volume_named(b, "block")), 63.0, 1e-6);
  EXPECT_NEAR(enclosed_volume(b, volume_named(b, "insert")), 1.0, 1e-6);
  EXPECT_NEAR(shared_area(b), 6.0, 1e-6);
}

TEST(Overlaps, SubtractedAssemblyMeshesAndPassesHexcheck) {
  const fs::path dir = test::temp_dir("overlaps_mesh");
  const fs::path file = write_assembly(dir / "pair.step", {{"frame", frame()}, {"clip", clip()}});
  const fs::path model =
      write_assembly(dir / "subtracted.step", {{"frame", frame()}, {"clip", clip_without_overlap()}});
  ImportOptions io = subtract();
  io.cell_size = 0.05;
  const BRep b = import_model(file, io);
  const BRepQuery query(b);
  GridOptions go;
  go.cell_size = 0.05;
  for (VertexId v = 0; v < b.num_vertices(); ++v) go.plane_points.push_back(b.vertex_point(v));
  Embedding emb(make_grid(b.points, {}, go));
  const EmbedReport er = embed_features(query, emb);
  ASSERT_TRUE(er.ok()) << (er.failures.empty() ? "" : er.failures.front().reason);
  HexMesh mesh = mesh_from_embedding(b, emb);
  (void)complete_mesh(query, mesh);
  write_msh(mesh, dir / "pair.msh");
  if (!test::have_python_oracles() || test::hexcheck_path().empty())
    GTEST_SKIP() << "hexcheck.py or python3-gmsh absent";
  std::string out;
  EXPECT_EQ(test::run_hexcheck(dir / "pair.msh", model, "--min-sj 0.2", &out), 0) << out;
}

}  // namespace
}  // namespace hexembed
