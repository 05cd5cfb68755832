/// @file generate.cpp
/// The project's parametric models, built with OpenCASCADE (BRepPrimAPI, BRepAlgoAPI,
/// BRepFilletAPI) and turned into a B-Rep through the same path as imported files.

#include "hexembed/cad/generate.hpp"

#include "hexembed/cad/occt_brep.hpp"
#include "hexembed/core/atomic_file.hpp"
#include "hexembed/core/errors.hpp"

#include <BRepAlgoAPI_Cut.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepFilletAPI_MakeFillet.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <ShapeFix_Solid.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>
#include <TopoDS_Vertex.hxx>
#include <gp_Ax2.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <array>
#include <cmath>
#include <mutex>
#include <numbers>
#include <string>
#include <vector>

namespace hexembed {

namespace {

using XY = std::array<double, 2>;

/// Extrusion of a planar polygon: `profile` maps each 2D point into 3D, `dir` is the extrusion.
TopoDS_Shape polygon_prism(const std::vector<gp_Pnt>& profile, const gp_Vec& dir) {
  BRepBuilderAPI_MakePolygon poly;
  for (const gp_Pnt& p : profile) poly.Add(p);
  poly.Close();
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(poly.Wire(), Standard_True).Face();
  return BRepPrimAPI_MakePrism(face, dir).Shape();
}

/// A pyramid over a regular n-gon of circumradius 1 in z = 0 (a corner on +x), apex (0, 0, 1):
/// n + 1 planar faces sewn into a closed shell; the apex has valence n.
TopoDS_Shape pyramid(int n) {
  std::vector<gp_Pnt> base;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    base.emplace_back(std::cos(a), std::sin(a), 0.0);
  }
  const gp_Pnt apex(0.0, 0.0, 1.0);
  BRepBuilderAPI_Sewing sewing(1e-7);
  BRepBuilderAPI_MakePolygon bottom;
  for (const gp_Pnt& p : base) bottom.Add(p);
  bottom.Close();
  sewing.Add(BRepBuilderAPI_MakeFace(bottom.Wire(), Standard_True).Face());
  for (int k = 0; k < n; ++k) {
    BRepBuilderAPI_MakePolygon side(base[static_cast<std::size_t>(k)], base[static_cast<std::size_t>((k + 1) % n)],
                                    apex, Standard_True);
    sewing.Add(BRepBuilderAPI_MakeFace(side.Wire(), Standard_True).Face());
  }
  sewing.Perform();
  TopExp_Explorer ex(sewing.SewedShape(), TopAbs_SHELL);
  if (!ex.More()) throw InvalidInput("pyramid" + std::to_string(n) + ": sewing the faces made no shell");
  ShapeFix_Solid fix;
  return fix.SolidFromShell(TopoDS::Shell(ex.Current()));
}

/// The paper's Fig. 2 style C-shape: 10 x 6 x 3, arms 1 thick, and a post on the lower arm's tip
/// that leaves a 0.6 gap below the upper arm.
TopoDS_Shape cshape() {
  const std::vector<XY> xy = {{0, 0}, {10, 0}, {10, 4.4}, {9, 4.4}, {9, 1}, {1, 1}, {1, 5}, {10, 5}, {10, 6}, {0, 6}};
  std::vector<gp_Pnt> profile;
  for (const XY& p : xy) profile.emplace_back(p[0], p[1], 0.0);
  return polygon_prism(profile, gp_Vec(0, 0, 3));
}

/// L-bracket: an L profile in the xz plane (base 6 x 1, upright 1 x 5) extruded 4 along y, the
/// inner corner edge filleted with radius 0.5, and a vertical through hole of radius 0.6 in the base.
TopoDS_Shape lbracket() {
  const std::vector<XY> xz = {{0, 0}, {6, 0}, {6, 1}, {1, 1}, {1, 5}, {0, 5}};
  std::vector<gp_Pnt> profile;
  for (const XY& p : xz) profile.emplace_back(p[0], 0.0, p[1]);
  const TopoDS_Shape l = polygon_prism(profile, gp_Vec(0, 4, 0));
  BRepFilletAPI_MakeFillet fillet(l);
  for (TopExp_Explorer ex(l, TopAbs_EDGE); ex.More(); ex.Next()) {
    const TopoDS_Edge& e = TopoDS::Edge(ex.Current());
    const gp_Pnt a = BRep_Tool::Pnt(TopExp::FirstVertex(e)), b = BRep_Tool::Pnt(TopExp::LastVertex(e));
    const bool inner_corner = std::abs(a.X() - 1) < 1e-9 && std::abs(a.Z() - 1) < 1e-9 && std::abs(b.X() - 1) < 1e-9 &&
                              std::abs(b.Z() - 1) < 1e-9;
    if (inner_corner) {
      fillet.Add(0.5, e);
      break;
    }
  }
  fillet.Build();
  if (!fillet.IsDone()) throw InvalidInput("lbracket: the fillet failed");
  const TopoDS_Shape hole = BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(3.75, 2.0, -1.0), gp_Dir(0, 0, 1)), 0.6, 3.0).Shape();
  BRepAlgoAPI_Cut cut(fillet.Shape(), hole);
  if (!cut.IsDone()) throw InvalidInput("lbracket: cutting the hole failed");
  TopExp_Explorer ex(cut.Shape(), TopAbs_SOLID);
  return ex.More() ? ex.Current() : cut.Shape();
}

/// Two boxes as separate solids that touch: [0,2]^3 and [2,4] x [0.5,1.5] x [0,2]. They are
/// imprinted on import like any assembly (the big box's x = 2 face is split in three).
TopoDS_Shape two_boxes() {
  BRep_Builder b;
  TopoDS_Compound c;
  b.MakeCompound(c);
  b.Add(c, BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(2, 2, 2)).Shape());
  b.Add(c, BRepPrimAPI_MakeBox(gp_Pnt(2, 0.5, 0), gp_Pnt(4, 1.5, 2)).Shape());
  return c;
}

TopoDS_Shape make_shape(const std::string& name) {
  try {
    if (name == "box") return BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), gp_Pnt(2, 1.5, 1)).Shape();
    if (name == "pyramid4") return pyramid(4);
    if (name == "pyramid5") return pyramid(5);
    if (name == "pyramid6") return pyramid(6);
    if (name == "pyramid7") return pyramid(7);
    if (name == "cshape") return cshape();
    if (name == "cylinder") return BRepPrimAPI_MakeCylinder(1.0, 2.0).Shape();
    if (name == "sphere") return BRepPrimAPI_MakeSphere(1.0).Shape();
    if (name == "torus") return BRepPrimAPI_MakeTorus(2.0, 0.6).Shape();
    if (name == "lbracket") return lbracket();
    if (name == "two_boxes") return two_boxes();
  } catch (const Standard_Failure& e) {
    throw InvalidInput(name + ": OpenCASCADE failed to build the model: " + e.GetMessageString());
  }
  std::string known;
  for (const std::string& n : generated_model_names()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidInput("unknown generated model '" + name + "' (known: " + known + ")");
}

}  // namespace

std::vector<std::string> generated_model_names() {
  return {"box", "pyramid4", "pyramid5", "pyramid6", "pyramid7", "cshape",
          "cylinder", "sphere", "torus", "lbracket", "two_boxes"};
}

BRep generate_model(const std::string& name, const ImportOptions& options) {
  occt::silence_messages();
  occt::ShapeInput in;
  in.shape = make_shape(name);
  in.info.source = name;
  in.info.format = "generated";
  return occt::shape_to_brep(std::move(in), options);
}

void write_generated_step(const std::string& name, const std::filesystem::path& path) {
  occt::silence_messages();
  const TopoDS_Shape shape = make_shape(name);
  AtomicFile file(path);
  file.close_stream();
  try {
    std::lock_guard<std::mutex> lock(occt::exchange_mutex());
    STEPControl_Controller::Init();  // registers the parameters, read when the writer is made
    Interface_Static::SetCVal("xstep.cascade.unit", "MM");
    Interface_Static::SetCVal("write.step.unit", "MM");
    STEPControl_Writer writer;
    if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone)
      throw InvalidInput(path.string() + ": OpenCASCADE could not translate model '" + name + "' to STEP");
    if (writer.Write(file.temp_path().string().c_str()) != IFSelect_RetDone)
      throw IOError(path.string() + ": cannot write the STEP file");
  } catch (const Standard_Failure& e) {
    throw IOError(path.string() + ": writing STEP failed: " + e.GetMessageString());
  }
  file.commit();
}

}  // namespace hexembed
