#pragma once
/// @file overlaps.hpp
/// Internal to the cad module (OpenCASCADE types): interfering solids of an assembly. The general
/// fuse that imprints touching solids (occt_brep.cpp, step 2) also tells which of its pieces came
/// from two or more solids: those are the overlaps. With OverlapPolicy::Error they are reported
/// (both solids, the common volume and where it is); with OverlapPolicy::Subtract each solid is cut
/// by the overlapping solids of higher priority (BRepAlgoAPI_Cut) before imprinting again.

#include "hexembed/brep/brep.hpp"
#include "hexembed/cad/import.hpp"
#include "hexembed/cad/occt_brep.hpp"

#include <BOPAlgo_Builder.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS_Shape.hxx>
#include <gp_Pnt.hxx>

#include <memory>
#include <string>
#include <vector>

namespace hexembed::occt {

/// The general fuse of a list of solids and where each piece of it came from.
struct Fuse {
  std::unique_ptr<BOPAlgo_Builder> builder;
  TopTools_IndexedMapOfShape result;             ///< the fuse's solids (1-based)
  std::vector<std::vector<std::size_t>> owners;  ///< per result solid (index 1..n): the inputs it lies in
  std::vector<std::vector<int>> pieces;          ///< per input: its result solids
};

/// The general fuse (BOPAlgo_Builder, fuzzy value `fuzzy` in model units, serial, non-destructive)
/// of `solids`. Throws InvalidInput "<source>: imprinting ... failed" when OpenCASCADE reports errors.
Fuse general_fuse(const std::vector<TopoDS_Shape>& solids, double fuzzy, const std::string& source);

/// Two inputs of a fuse that overlap: the pieces lying in both.
struct Overlap {
  std::size_t a = 0, b = 0;  ///< input indices, a < b
  double volume = 0.0;       ///< the common volume (model units cubed)
  gp_Pnt where;              ///< the centre of mass of the largest common piece
};

/// Every overlapping pair of inputs of `fuse`, ordered by (a, b).
std::vector<Overlap> find_overlaps(const Fuse& fuse);

/// The error for the first overlap: "solid 1 'a' and solid 2 'b' overlap: their common volume is V
/// (P % of the smaller) around (x, y, z); --overlaps subtract gives it to one of them".
std::string overlap_message(const std::vector<TopoDS_Shape>& solids, const ShapeNames& names, const Overlap& o);

/// OverlapPolicy::Subtract: each solid that overlaps solids of higher priority (`priority` names
/// first, then file order) is replaced by itself minus those (their original shapes, so that a
/// region in three solids goes to the first of them). Names of the cut solids and of their faces are
/// carried over. Appends the pairs to `info.resolved_overlaps` and a warning per pair. Throws
/// InvalidInput when a priority name matches no solid, when a cut leaves nothing (the solid lies
/// inside one of higher priority) or several pieces, or when OpenCASCADE's cut fails.
void subtract_overlaps(std::vector<TopoDS_Shape>& solids, ShapeNames& names, const std::vector<Overlap>& overlaps,
                       const std::vector<std::string>& priority, double fuzzy, const std::string& source,
                       ImportInfo& info);

}  // namespace hexembed::occt
