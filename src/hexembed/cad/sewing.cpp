/// @file sewing.cpp
/// `sew_into_solids`: sewing with growing tolerances (see sewing.hpp).
#include "hexembed/cad/sewing.hpp"

#include "hexembed/cad/occt_brep.hpp"

#include <BRepAdaptor_Curve.hxx>
#include <BRepBndLib.hxx>
#include <BRepBuilderAPI_Sewing.hxx>
#include <BRepGProp.hxx>
#include <BRep_Builder.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <GProp_GProps.hxx>
#include <ShapeFix_Solid.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Compound.hxx>
#include <TopoDS_Edge.hxx>
#include <TopoDS_Shell.hxx>
#include <TopoDS_Solid.hxx>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace hexembed::occt {

namespace {

std::string num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.3g", v);
  return buf;
}

/// One sewing attempt: its solids and what stayed open.
struct Attempt {
  double tolerance = 0.0;
  double fraction = 0.0;  ///< of the diagonal
  TopoDS_Compound solids;
  Index closed = 0, open = 0;
  Index free_edges = 0;
  double free_length = 0.0;
  gp_Pnt first_free;
};

Attempt sew(const TopoDS_Shape& shape, double tolerance, double fraction) {
  Attempt a;
  a.tolerance = tolerance;
  a.fraction = fraction;
  BRepBuilderAPI_Sewing sewing(tolerance);
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) sewing.Add(ex.Current());
  sewing.Perform();
  const TopoDS_Shape sewn = sewing.SewedShape();
  BRep_Builder b;
  b.MakeCompound(a.solids);
  for (TopExp_Explorer ex(sewn, TopAbs_SHELL); ex.More(); ex.Next()) {
    const TopoDS_Shell& shell = TopoDS::Shell(ex.Current());
    if (!BRep_Tool::IsClosed(shell)) {
      ++a.open;
      continue;
    }
    ShapeFix_Solid fix;
    const TopoDS_Solid solid = fix.SolidFromShell(shell);
    if (solid.IsNull()) {
      ++a.open;
      continue;
    }
    b.Add(a.solids, solid);
    ++a.closed;
  }
  // A sewn shape of loose faces (nothing sewn at all) has no shell: each face is an open piece.
  if (a.closed == 0 && a.open == 0)
    for (TopExp_Explorer ex(sewn, TopAbs_FACE, TopAbs_SHELL); ex.More(); ex.Next()) ++a.open;
  a.free_edges = sewing.NbFreeEdges();
  for (int i = 1; i <= sewing.NbFreeEdges(); ++i) {
    const TopoDS_Edge& e = TopoDS::Edge(sewing.FreeEdge(i));
    GProp_GProps props;
    BRepGProp::LinearProperties(e, props);
    a.free_length += props.Mass();
    if (i == 1 && !BRep_Tool::Degenerated(e)) {
      const BRepAdaptor_Curve c(e);
      a.first_free = c.Value(0.5 * (c.FirstParameter() + c.LastParameter()));
    }
  }
  return a;
}

}  // namespace

TopoDS_Shape sew_into_solids(const TopoDS_Shape& shape, const std::string& source, const std::string& what,
                             ImportInfo& info) {
  if (!TopExp_Explorer(shape, TopAbs_FACE).More()) fail(source, "the file holds no surface or solid");
  Bnd_Box box;
  BRepBndLib::Add(shape, box, false);
  const double diagonal = box.IsVoid() ? 1.0 : std::sqrt(box.SquareExtent());
  Index faces = 0;
  for (TopExp_Explorer ex(shape, TopAbs_FACE); ex.More(); ex.Next()) ++faces;

  // Step 1: sew at growing tolerances until every shell closes.
  Attempt best, first, widest;
  bool have_best = false;
  for (const double fraction : kSewingTolerances) {
    Attempt a = sew(shape, std::max(1e-7, fraction * diagonal), fraction);
    if (fraction == kSewingTolerances[0]) first = a;
    if (!have_best || a.closed > best.closed) {
      best = a;
      have_best = true;
    }
    widest = a;
    if (a.open == 0 && a.closed > 0) break;
  }
  if (best.closed == 0) {
    std::string where;
    if (widest.free_edges > 0) {
      where = ", " + std::to_string(widest.free_edges) + " free edges of total length " + num(widest.free_length) +
              ", the first at (" + num(widest.first_free.X()) + ", " + num(widest.first_free.Y()) + ", " +
              num(widest.first_free.Z()) + ")";
    }
    fail(source, "the " + what + " do not close a solid after sewing up to tolerance " + num(widest.tolerance) + " (" +
                     num(widest.fraction) + " of the diagonal): " + std::to_string(widest.open) + " open shell(s)" +
                     where);
  }

  // Step 2: what was done, for the user.
  std::string note =
      "sewed " + std::to_string(faces) + " " + what + " into " + std::to_string(best.closed) + " solid(s)";
  if (best.fraction > kSewingTolerances[0])
    note += " at tolerance " + num(best.tolerance) + " (" + num(best.fraction) + " of the diagonal; the default " +
            num(first.tolerance) + " left " + std::to_string(first.open) + " shell(s) open)";
  if (best.open > 0) note += "; " + std::to_string(best.open) + " open shell(s) ignored";
  info.warnings.push_back(note);
  return best.solids;
}

}  // namespace hexembed::occt
