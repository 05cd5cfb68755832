#pragma once
/// @file mesh_readers.hpp
/// Readers of triangle-mesh files (STL ASCII and binary, Wavefront OBJ, OFF, PLY ASCII and binary
/// little/big endian) into raw points and triangles, before any welding or checking (that is
/// `brep_from_triangles` in import.hpp).
///
/// Every reader exists twice: from a file (throws IOError when the file cannot be read) and from a
/// buffer in memory (used by the fuzz targets and tests). Both throw InvalidInput, with a message that
/// starts with `source` (the file name) and names the line (text formats) or byte offset (binary
/// data), for truncated or garbled content, an index out of range or a non-finite coordinate. The
/// buffer readers throw nothing else (no allocation is sized from a count in the file before the
/// data for it has been seen to exist).
///
/// Polygons with more than three corners are fan-triangulated from their first corner. Coordinates
/// are returned as they are in the file (model units).

#include "hexembed/brep/brep.hpp"

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace hexembed {

/// The raw content of a triangle-mesh file.
struct RawMesh {
  std::vector<Vec3> points;           ///< model units, in file order (STL: three per triangle)
  std::vector<Triangle> triangles;    ///< indices into `points`, 0-based, orientation as in the file
  /// Empty, or one group id per triangle (OBJ `o`/`g`/`usemtl` combinations, in order of first
  /// use). Left empty when the file uses fewer than two groups.
  std::vector<Index> groups;
  std::vector<std::string> group_names;  ///< per group id: e.g. "body/steel" (the o, g, usemtl names)
  std::string format;                    ///< "STL", "OBJ", "OFF" or "PLY"
  std::string encoding;                  ///< "ascii", "binary", "binary_little_endian", "binary_big_endian"
  std::vector<std::string> warnings;     ///< tolerated oddities (trailing bytes, skipped elements)
};

/// STL, ASCII (`solid ... facet normal ... outer loop vertex ...`) or binary (80-byte header, uint32
/// count, 50 bytes per triangle). A file is binary when its size is exactly 84 + 50 n for the count n
/// in its header, even if it starts with "solid"; otherwise ASCII when it starts with "solid".
RawMesh read_stl(std::string_view data, const std::string& source);
RawMesh read_stl(const std::filesystem::path& path);

/// Wavefront OBJ: `v x y z [w]` and `f` lines (`f 1 2 3`, `f 1/2/3`, `f 1//3`, negative = relative
/// indices, polygons); `o`, `g` and `usemtl` define the groups; other statements are ignored.
/// An index must name a vertex defined on an earlier line.
RawMesh read_obj(std::string_view data, const std::string& source);
RawMesh read_obj(const std::filesystem::path& path);

/// OFF (also COFF, NOFF, CNOFF, STOFF: the extra per-vertex columns are ignored): header, counts
/// `nv nf ne`, nv vertex lines, nf face lines `n i1 ... in [colour]`; `#` starts a comment.
RawMesh read_off(std::string_view data, const std::string& source);
RawMesh read_off(const std::filesystem::path& path);

/// PLY, `format ascii`, `binary_little_endian` or `binary_big_endian`: element `vertex` with float
/// or double (or integer) properties x, y, z; element `face` with a list property `vertex_indices`
/// (or `vertex_index`) of any integer count and index types; other properties and elements skipped.
RawMesh read_ply(std::string_view data, const std::string& source);
RawMesh read_ply(const std::filesystem::path& path);

/// The reader for a lower-case extension (".stl", ".obj", ".off", ".ply") applied to `path`.
/// Throws InvalidInput for another extension, IOError when unreadable.
RawMesh read_triangle_mesh_file(const std::filesystem::path& path);

/// The triangle-mesh extensions known, lower case with the dot.
std::vector<std::string> triangle_mesh_extensions();

/// Reads a whole file into memory. Throws IOError (message starts with the file name).
std::string read_file_bytes(const std::filesystem::path& path);

}  // namespace hexembed
