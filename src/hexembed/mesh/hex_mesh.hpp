#pragma once
/// @file hex_mesh.hpp
/// An unstructured all-hex mesh with ownership by B-Rep entities: flat arrays and integer ids.
///
/// Every node is classified on exactly one B-Rep entity, the lowest-dimensional one it lies on
/// (a vertex, else a curve, else a surface, else a volume). Hexes belong to volumes; the quads are
/// the boundary and interface faces, each on one surface; the lines are the mesh edges on curves.
/// Hex corner order is VTK's and Gmsh's (bottom face counter-clockwise seen from above, then top),
/// with a positive Jacobian for an untangled element. Quads are oriented with their normal pointing
/// out of the surface's `inner` volume. Coordinates are in model units.

#include "hexembed/core/types.hpp"

#include <array>
#include <string>
#include <vector>

namespace hexembed {

/// The B-Rep topology the mesh refers to: per entity its bounding entities and name. A mesh read
/// from a file carries this too ($Entities of MSH 4.1), so checking and writing need no B-Rep.
struct MeshTopology {
  Index num_vertices = 0;
  std::vector<std::vector<Index>> curve_vertices;    ///< per curve: its end vertices (0, 1 or 2)
  std::vector<std::vector<Index>> surface_curves;    ///< per surface: its bounding curves (no repeats)
  std::vector<std::vector<Index>> volume_surfaces;   ///< per volume: its bounding surfaces
  std::vector<std::array<Index, 2>> surface_volumes; ///< per surface: {inner, outer} (kNone = outside)
  std::vector<Vec3> vertex_points;                   ///< per vertex: its B-Rep position (model units)
  std::vector<std::string> vertex_names, curve_names, surface_names, volume_names;

  [[nodiscard]] Index num_curves() const { return static_cast<Index>(curve_vertices.size()); }
  [[nodiscard]] Index num_surfaces() const { return static_cast<Index>(surface_curves.size()); }
  [[nodiscard]] Index num_volumes() const { return static_cast<Index>(volume_surfaces.size()); }
};

/// The mesh. Plain data: fill it, or build it with `mesh_from_embedding`.
struct HexMesh {
  std::vector<Vec3> nodes;
  std::vector<EntityRef> node_owner;  ///< per node, the lowest-dimensional entity it lies on

  std::vector<std::array<Index, 8>> hexes;
  std::vector<Index> hex_volume;

  std::vector<std::array<Index, 4>> quads;
  std::vector<Index> quad_surface;

  std::vector<std::array<Index, 2>> lines;
  std::vector<Index> line_curve;

  std::vector<Index> vertex_node;  ///< per B-Rep vertex: its node, or kNone when not captured

  MeshTopology topology;

  [[nodiscard]] Index num_nodes() const { return static_cast<Index>(nodes.size()); }
  [[nodiscard]] Index num_hexes() const { return static_cast<Index>(hexes.size()); }
};

/// Throws std::logic_error if the arrays are inconsistent (sizes, index ranges, owner ids beyond
/// the topology). Cheap; used by writers before they write anything.
void validate_arrays(const HexMesh& mesh);

/// The 6 faces of a hex as corner indices into the hex (VTK order), each oriented outward.
inline constexpr std::array<std::array<int, 4>, 6> kHexFaces = {{
    {0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};

/// The 12 edges of a hex as corner indices.
inline constexpr std::array<std::array<int, 2>, 12> kHexEdges = {{
    {0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6}, {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}}};

}  // namespace hexembed
