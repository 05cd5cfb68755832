// Tests of cad/sewing.cpp: a box whose six faces are written to IGES as separate trimmed surfaces,
// each moved out along its normal. Gaps of 1e-4 of the box's size sew at a grown tolerance (named in
// the warning) into a solid that meshes and passes hexcheck; gaps of 1e-2 stay open and the error
// says how many free edges there are, how long, and where the first is. hexcheck judges the mesh
// against the box the faces came from (gmsh does not sew the IGES surfaces).
#include "hexembed/cad/import.hpp"

#include "brep_checks.hpp"
#include "hexembed/brep/finalize.hpp"
#include "hexembed/brep/query.hpp"
#include "hexembed/complete/complete.hpp"
#include "hexembed/core/errors.hpp"
#include "hexembed/embed/embed_features.hpp"
#include "hexembed/io/msh.hpp"
#include "hexembed/mesh/from_embedding.hpp"
#include "test_support.hpp"

#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_Transform.hxx>
#include <BRepGProp_Face.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRep_Tool.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <IGESControl_Controller.hxx>
#include <IGESControl_Writer.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Writer.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <gp_Trsf.hxx>

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

namespace hexembed {
namespace {

namespace fs = std::filesystem;

constexpr double kSize = 10.0;

/// The faces of the box [0, 10]^3, each moved out along its normal by `gap`, as IGES surfaces.
fs::path write_gapped_box(const fs::path& file, double gap) {
  IGESControl_Controller::Init();
  EXPECT_TRUE(Interface_Static::SetIVal("write.iges.brep.mode", 0));  // trimmed surfaces, no solid entity
  IGESControl_Writer writer("MM", 0);
  const TopoDS_Shape box = BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(kSize, kSize, kSize)).Shape();
  for (TopExp_Explorer ex(box, TopAbs_FACE); ex.More(); ex.Next()) {
    const TopoDS_Face& f = TopoDS::Face(ex.Current());
    // The outward normal at the face's middle.
    BRepGProp_Face props(f);
    double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
    props.Bounds(u0, u1, v0, v1);
    gp_Pnt p;
    gp_Vec n;
    props.Normal(0.5 * (u0 + u1), 0.5 * (v0 + v1), p, n);
    gp_Trsf move;
    move.SetTranslation(gp_Vec(n.Normalized()) * gap);
    EXPECT_TRUE(writer.AddShape(BRepBuilderAPI_Transform(f, move, Standard_True).Shape()));
  }
  writer.ComputeModel();
  EXPECT_TRUE(writer.Write(file.string().c_str()));
  return file;
}

TEST(Sewing, FacesMovedApartByATenThousandthSewAtAGrownToleranceAndMesh) {
  const fs::path dir = test::temp_dir("sewing_gap");
  const fs::path file = write_gapped_box(dir / "box.igs", 1e-4 * kSize);
  const BRep b = import_cad(file);
  EXPECT_EQ(b.num_vertices(), 8);
  EXPECT_EQ(b.num_curves(), 12);
  EXPECT_EQ(b.num_surfaces(), 6);
  ASSERT_EQ(b.num_volumes(), 1);
  EXPECT_NEAR(enclosed_volume(b, 0), kSize * kSize * kSize, 1e-2 * kSize * kSize * kSize);
  test::expect_watertight(b, "box.igs");
  std::string note;
  for (const std::string& w : b.info.warnings)
    if (w.find("sewed 6 IGES surfaces into 1 solid(s)") != std::string::npos) note = w;
  EXPECT_NE(note.find("at tolerance 0.00173 (0.0001 of the diagonal; the default 1.73e-05 left"), std::string::npos)
      << note;

  // It meshes: the base mesh embeds, completes and passes the independent checker.
  ImportOptions io;
  io.cell_size = kSize / 8;
  const BRep m = import_cad(file, io);
  const BRepQuery query(m);
  GridOptions go;
  go.cell_size = kSize / 8;
  for (VertexId v = 0; v < m.num_vertices(); ++v) go.plane_points.push_back(m.vertex_point(v));
  Embedding emb(make_grid(m.points, {}, go));
  const EmbedReport er = embed_features(query, emb);
  ASSERT_TRUE(er.ok()) << (er.failures.empty() ? "" : er.failures.front().reason);
  HexMesh mesh = mesh_from_embedding(m, emb);
  (void)complete_mesh(query, mesh);
  write_msh(mesh, dir / "box.msh");
  if (!test::have_python_oracles() || test::hexcheck_path().empty())
    GTEST_SKIP() << "hexcheck.py or python3-gmsh absent";
  // gmsh reads the IGES surfaces unsewn: the checker gets the box they were cut from, as STEP.
  STEPControl_Writer writer;
  ASSERT_EQ(
      writer.Transfer(BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(kSize, kSize, kSize)).Shape(), STEPControl_AsIs),
      IFSelect_RetDone);
  ASSERT_EQ(writer.Write((dir / "box.step").string().c_str()), IFSelect_RetDone);
  std::string out;
  EXPECT_EQ(test::run_hexcheck(dir / "box.msh", dir / "box.step", "--min-sj 0.2", &out), 0) << out;
}

TEST(Sewing, FacesThatMeetSewAtTheDefaultTolerance) {
  const fs::path dir = test::temp_dir("sewing_closed");
  const BRep b = import_cad(write_gapped_box(dir / "box.igs", 0.0));
  ASSERT_EQ(b.num_volumes(), 1);
  bool plain = false;
  for (const std::string& w : b.info.warnings) plain |= w == "sewed 6 IGES surfaces into 1 solid(s)";
  EXPECT_TRUE(plain);
}

TEST(Sewing, WideGapsStayOpenAndTheErrorSaysWhereTheFreeEdgesAre) {
  const fs::path dir = test::temp_dir("sewing_open");
  const fs::path file = write_gapped_box(dir / "box.igs", 1e-2 * kSize);
  try {
    import_cad(file);
    FAIL() << "the open faces were accepted";
  } catch (const InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(file.string() + ": ", 0), 0u) << m;
    EXPECT_NE(m.find("the IGES surfaces do not close a solid after sewing up to tolerance 0.0177 (0.001 of the "
                     "diagonal): 6 open shell(s), 24 free edges of total length 240, the first at ("),
              std::string::npos)
        << m;
  }
}

}  // namespace
}  // namespace hexembed
