#pragma once
/// @file import.hpp
/// Reading a model into a faceted B-Rep (`BRep`), by file extension:
///  - CAD through OpenCASCADE (`.step .stp .iges .igs .brep .brp`): tessellated with a chordal
///    deflection tied to the cell size, watertight (each edge's polyline shared by its faces), seam
///    edges merged away, degenerate edges (poles, apexes) collapsed, IGES surface sets sewn into a
///    solid, touching solids imprinted and glued into one cellular B-Rep, names kept where present,
///    the length unit reported;
///  - triangle meshes (`.stl` ASCII and binary, `.obj`, `.off`, `.ply` ASCII and binary): welded,
///    checked closed and manifold, oriented, and split into surfaces, curves and vertices by a
///    feature angle (OBJ groups become surfaces when present).
/// Every importer ends with `finalize_brep`.

#include "hexembed/brep/brep.hpp"
#include "hexembed/core/progress.hpp"

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace hexembed {

/// What an importer does when the model's surfaces cross each other (brep/self_intersect.hpp).
enum class SelfIntersectionPolicy {
  Error,   ///< throw InvalidInput naming the count, the first location and the entities there
  Report,  ///< record the figures in ImportInfo and go on (`hexembed info`)
  Skip,    ///< do not look (ImportInfo::self_intersections stays -1): the caller vouches for the surfaces
};

/// What the CAD importer does with solids of an assembly that overlap (interfere).
enum class OverlapPolicy {
  Error,     ///< throw InvalidInput naming both solids, the overlap's volume and where it is
  Subtract,  ///< give the overlap to one solid and cut the other by it (ImportInfo::resolved_overlaps)
};

/// Options of `import_model`.
struct ImportOptions {
  /// Chordal deflection of the CAD tessellation in model units; 0 = from `cell_size`
  /// (a tenth of a cell) or, without that, 1e-3 of the model's bounding-box diagonal.
  double deflection = 0.0;
  /// Angular deflection of the CAD tessellation, radians.
  double angular_deflection = 0.35;
  /// The cell size the model is meant for (model units), 0 = unknown.
  double cell_size = 0.0;
  /// When cell_size is 0 and this is > 0: the model will be meshed with this many cells along the
  /// longest side of its bounding box, so the importer takes cell_size = longest side / cells.
  std::int64_t cells = 0;
  /// Triangle meshes: the dihedral angle (degrees) above which an edge is a feature.
  double feature_angle_deg = 30.0;
  /// Triangle meshes: points closer than this fraction of the bounding-box diagonal are welded.
  double weld_tolerance = 1e-9;
  /// CAD assemblies: the fuzzy value for imprinting/gluing touching solids, fraction of the diagonal.
  double fuzzy = 1e-6;
  /// Crossing surfaces: an input error (the embedding assumes surfaces meet only along curves) or
  /// figures in ImportInfo. The check runs on the welded triangles of a mesh and on the tessellation
  /// of a CAD model, where only crossings deeper than the tessellation's deflection count (shallower
  /// ones are the chords of nearly tangent faces, not a fault of the model).
  SelfIntersectionPolicy self_intersections = SelfIntersectionPolicy::Error;
  /// CAD assemblies: solids that overlap are an input error, or resolved by a boolean cut
  /// (OpenCASCADE BRepAlgoAPI_Cut) before imprinting: the overlap stays with the solid of higher
  /// priority and is cut from the other.
  OverlapPolicy overlaps = OverlapPolicy::Error;
  /// Subtract: solid names (as `hexembed info` lists them), highest priority first; the solids not
  /// named rank after them in file order. A name that matches no solid is an InvalidInput.
  std::vector<std::string> overlap_priority;
  ProgressFn progress;
};

/// The formats known, as lower-case extensions with the dot.
std::vector<std::string> model_extensions();

/// True when `path`'s extension (in any case) is one of the CAD formats `import_cad` reads (which can
/// be tessellated again, finer); false for triangle meshes, unknown extensions and an empty path.
bool is_cad_model(const std::filesystem::path& path);

/// Reads `path` into a finalized B-Rep. Throws IOError (missing or unreadable file), InvalidInput
/// (unknown extension, empty, truncated or garbled file, open or non-manifold mesh, non-finite
/// coordinates, zero volume, overlapping solids, self-intersecting surfaces), each message starting
/// with the file name.
BRep import_model(const std::filesystem::path& path, const ImportOptions& options = {});

/// CAD import through OpenCASCADE (STEP, IGES, BREP); see `import_model`.
BRep import_cad(const std::filesystem::path& path, const ImportOptions& options = {});

/// Triangle-mesh import (STL, OBJ, OFF, PLY); see `import_model`.
BRep import_triangle_mesh(const std::filesystem::path& path, const ImportOptions& options = {});

/// The triangle-mesh pipeline on data already in memory (used by the readers and by tests):
/// weld, check, orient, split by feature angle into a B-Rep. `groups` (optional, one per triangle)
/// forces surface boundaries where the group changes. `source` names the data in messages.
BRep brep_from_triangles(std::vector<Vec3> points, std::vector<Triangle> triangles, std::vector<Index> groups,
                         const std::string& source, const ImportOptions& options = {});

}  // namespace hexembed
