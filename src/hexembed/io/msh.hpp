#pragma once
/// @file msh.hpp
/// Gmsh MSH 4.1 with ownership: `$Entities` lists the B-Rep's points, curves, surfaces and volumes
/// with their bounding entities; `$Nodes` holds each node in the block of the entity that owns it;
/// `$Elements` holds hexes (type 5) per volume, quads (3) per surface, lines (1) per curve and one
/// point element (15) per vertex. Entity tags are B-Rep id + 1; node and element tags start at 1.

#include "hexembed/mesh/hex_mesh.hpp"

#include <filesystem>
#include <string>
#include <string_view>

namespace hexembed {

/// Options of `write_msh`.
struct MshOptions {
  bool binary = false;  ///< binary MSH 4.1 (little-endian, 8-byte sizes) instead of ASCII
};

/// Writes `mesh` atomically (temporary file in the target folder, then rename), deterministic bytes:
///  - `$PhysicalNames`: one physical group per entity, physical tag = entity tag, named from the
///    topology or "vertex_3" / "curve_12" / "surface_5" / "volume_1" (numbered by tag) when unnamed
///    (names cut to 127 bytes, double quotes and control characters replaced);
///  - `$Entities`: every entity of the topology (also one without elements), boxes from its nodes,
///    curves bounded by start (+) and end (-) vertex (a closed curve through one vertex: both),
///    surfaces by their curves (+), volumes by their surfaces (- where the volume is the `outer`);
///  - `$Nodes`: one block per owning entity, dimension 0..3 then tag; node tag = node index + 1;
///  - `$Elements`: one point (15) per captured vertex, lines (1) per curve, quads (3) per surface,
///    hexes (5) per volume, in mesh order within each entity; element tags 1.. in block order.
/// Throws IOError when the file cannot be written; std::logic_error for an inconsistent mesh
/// (including a node without an owner).
void write_msh(const HexMesh& mesh, const std::filesystem::path& path, const MshOptions& options = {});

/// Reads an MSH 4.1 file (ASCII or binary, data size 8 or 4) with `$Entities` into a HexMesh.
///  - topology from `$Entities`: entity tags renumbered densely per dimension in order of appearance;
///    curve end points, surface bounding curves, volume bounding surfaces (repeats dropped); a
///    surface's {inner, outer} from the volumes bounding it (a positive sign makes a volume `inner`,
///    a negative one `outer`; a second volume of the same sign takes the free side); vertex points
///    from the point entities; names from `$PhysicalNames` through each entity's first physical tag
///    (the "vertex_3" style names `write_msh` makes up for unnamed entities read back as empty);
///  - nodes numbered by increasing node tag, each owned by the entity of its node block;
///  - elements grouped by entity in file order: points (15) set `vertex_node` (the first one of a
///    vertex), lines (1) on curves, quads (3) on surfaces, hexes (5) in volumes; other types refused.
/// Unknown sections are skipped. A file written by `write_msh` reads back equal to the mesh written,
/// up to the order of elements of different entities.
/// Throws IOError for a missing or unreadable file; InvalidInput naming the file, the line (ASCII) or
/// byte offset (binary data) and the section for anything truncated, garbled, not version 4.1, with
/// unsupported element types, or without `$Entities`. Counts are checked against the remaining file
/// size before anything is allocated.
HexMesh read_msh(const std::filesystem::path& path);

/// `read_msh` on the bytes of a file held in memory; `name` stands for the file in error messages.
/// Throws InvalidInput as `read_msh` does (never IOError).
HexMesh read_msh_data(std::string_view data, const std::string& name);

}  // namespace hexembed
