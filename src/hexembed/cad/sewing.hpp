#pragma once
/// @file sewing.hpp
/// Internal to the cad module (OpenCASCADE types): faces without a solid (an IGES surface set, a STEP
/// shell model) sewn into closed shells and made solids, with tolerances that grow until the shells
/// close or a limit tied to the model's size is reached.

#include "hexembed/brep/brep.hpp"

#include <TopoDS_Shape.hxx>

#include <string>

namespace hexembed::occt {

/// Sewing tolerances tried, as fractions of the faces' bounding-box diagonal (each at least 1e-7 model
/// units): 1e-6 (faces that meet), then 1e-5, 1e-4 and 1e-3, the limit (gaps wider than a thousandth
/// of the model are modelling faults, not export noise, and sewing across them would merge real edges).
inline constexpr double kSewingTolerances[] = {1e-6, 1e-5, 1e-4, 1e-3};

/// Sews the faces of `shape` (BRepBuilderAPI_Sewing) at the tolerances of kSewingTolerances in turn,
/// stopping at the first that leaves no shell open, and turns the closed shells into solids
/// (ShapeFix_Solid). Returns a compound of the solids of the attempt that closed the most shells
/// (the first of those). Adds a warning to `info` naming the faces, solids and the tolerance used
/// (and the open shells ignored). Throws InvalidInput "<source>: the <what> do not close a solid after
/// sewing up to tolerance T (...): N open shell(s); K free edges of total length L, the first at
/// (x, y, z)" when no attempt closes a shell, or "<source>: the file holds no surface or solid" when
/// `shape` has no face.
TopoDS_Shape sew_into_solids(const TopoDS_Shape& shape, const std::string& source, const std::string& what,
                             ImportInfo& info);

}  // namespace hexembed::occt
