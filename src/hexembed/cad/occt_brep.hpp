#pragma once
/// @file occt_brep.hpp
/// Internal to the cad module (the one header that exposes OpenCASCADE types): the shared path
/// from an OpenCASCADE shape to hexembed's faceted B-Rep, used by `import_cad` (STEP, IGES, BREP)
/// and by `generate_model`, so that files and generated models are tessellated identically.
///
/// Steps (see `shape_to_brep`): collect the solids; imprint and glue them when there is more than
/// one (STEP keeps no face shared between solids); tessellate with BRepMesh; build one watertight
/// point pool (each kernel vertex one point, each edge one polyline shared by its faces, seam edges
/// merged, degenerate edges collapsed); orient the triangles per solid use; finalize.

#include "hexembed/brep/brep.hpp"
#include "hexembed/cad/import.hpp"

#include <NCollection_DataMap.hxx>
#include <TopTools_ShapeMapHasher.hxx>
#include <TopoDS_Shape.hxx>

#include <functional>
#include <mutex>
#include <string>

namespace hexembed::occt {

/// Names of solids and faces, keyed by the located shape (orientation ignored, as `IsSame`).
using ShapeNames = NCollection_DataMap<TopoDS_Shape, std::string, TopTools_ShapeMapHasher>;

/// What a reader (or a generator) hands to `shape_to_brep`.
struct ShapeInput {
  TopoDS_Shape shape;  ///< any shape holding the solids (a solid, a compound, a compsolid)
  ShapeNames names;    ///< optional names of solids and faces of `shape`
  ImportInfo info;     ///< pre-filled: source, format, length unit, warnings
};

/// Removes OpenCASCADE's default console printers once per process, so that no reader or algorithm
/// writes to stdout/stderr (the library never prints).
void silence_messages();

/// OpenCASCADE's data exchange (STEP/IGES readers and writers) keeps global state: hold this mutex
/// while using it.
std::mutex& exchange_mutex();

/// While alive, OpenCASCADE's signal handlers are installed (OSD::SetSignal) so that a crash inside
/// its readers or algorithms on damaged data (a null entity in a garbled STEP file) becomes a
/// Standard_Failure caught by the try/catch blocks OpenCASCADE places around each transfer, rather
/// than killing the process. The process's previous handlers are restored when the last guard (of
/// any thread) ends. Floating-point traps are not enabled. SIGINT, SIGTERM, SIGHUP and SIGQUIT are
/// left as the process had them (OpenCASCADE would swallow a SIGINT as a Ctrl-Break flag).
class SignalGuard {
 public:
  SignalGuard();
  ~SignalGuard();
  SignalGuard(const SignalGuard&) = delete;
  SignalGuard& operator=(const SignalGuard&) = delete;
};

/// Runs `body` so that a signal raised inside it (OpenCASCADE dereferencing a null entity of a
/// damaged file outside its own protected blocks) is thrown as a Standard_Failure from here instead
/// of ending the process. Needs a live SignalGuard. OpenCASCADE converts signals by longjmp: the
/// frames abandoned inside `body` are not unwound, so `body` must own nothing whose destructor
/// matters (leaks on this failure path are accepted). C++ exceptions pass through unchanged.
void catch_signals(const std::function<void()>& body);

/// Throws InvalidInput with the message "<source>: <what>".
[[noreturn]] void fail(const std::string& source, const std::string& what);

/// "solid 3" or "solid 3 'name'" (`i` 0-based; printed 1-based, as a user counts) for messages.
std::string solid_label(const ShapeNames& names, const TopoDS_Shape& solid, std::size_t i);

/// Converts the solids of `input.shape` into a finalized faceted B-Rep (model units as in the shape).
///
/// - More than one solid: imprinted with `BOPAlgo_Builder` (general fuse, fuzzy value
///   `options.fuzzy` times the bounding-box diagonal) so that a face shared by two solids is one
///   surface with both volumes on its sides; overlapping solids (also one inside another) are
///   rejected, naming both, or with `options.overlaps` = Subtract cut apart first (overlaps.hpp).
/// - A solid whose faces enclose a negative volume (inside out) is reversed, with a warning.
/// - Seams are edges used twice by one face; degenerate edges are BRep_Tool::Degenerated ones.
/// - Tessellated with `BRepMesh_IncrementalMesh`, chordal deflection `options.deflection`, else
///   `options.cell_size / 10`, else 1e-3 of the diagonal; angular deflection
///   `options.angular_deflection`.
/// - Curves are the edges that are neither seams nor degenerate; vertices the kernel vertices that
///   end at least one curve; one surface per kernel face, one volume per solid (input order).
///
/// OpenCASCADE's data exchange (STEP/IGES readers and writers) keeps global state: hold this mutex
/// while using it.
std::mutex& exchange_mutex();

/// Throws InvalidInput ("<source>: ...") when the shape holds no solid, solids overlap (and are not
/// to be subtracted), faces cross each other, a face cannot be tessellated, or the result fails
/// `finalize_brep`'s checks; Cancelled from the progress hook.
BRep shape_to_brep(ShapeInput input, const ImportOptions& options);

}  // namespace hexembed::occt
