#pragma once
/// @file verify.hpp
/// Independent check that a hex mesh with ownership is topologically equivalent to its B-Rep
/// (paper section 2: each B-Rep entity of dimension r owns one contiguous set of mesh entities of
/// dimension r). Written apart from embed/ and sharing none of its code; it checks the same
/// properties as ../shared/tools/hexcheck.py:
///  - all hexes, no unused, duplicate or coincident nodes;
///  - each volume's hexes face-connected, its boundary a closed 2-manifold (every edge in two faces,
///    every node's link one cycle);
///  - every boundary or interface quad of the hex mesh is a quad of exactly one surface and no other
///    quad is one; each surface's quads edge-connected, its rim on the curves that bound it, every
///    bounding curve fully along it;
///  - edges where two surfaces meet lie on a curve; each curve one simple path between the nodes of
///    its vertices (a cycle when closed); each vertex one node at the end of its curves;
///  - node classification consistent with the elements each node lies on;
///  - with a B-Rep: entity counts match, bounding curves per surface match, Euler characteristic
///    of each surface patch equals that of its B-Rep surface, owned nodes near their entity.

#include "hexembed/brep/query.hpp"
#include "hexembed/mesh/hex_mesh.hpp"

#include <map>
#include <string>
#include <vector>

namespace hexembed {

/// Options of the checks.
struct VerifyOptions {
  double min_scaled_jacobian = -1e300;  ///< fail below this (default: report only)
  /// With a B-Rep: matching tolerance in median hex edge lengths (as hexcheck's --tol-cells).
  double tolerance_cells = 1.0;
  /// With a B-Rep and > 0: fail when a surface/curve/vertex node lies farther than this many cells
  /// from its entity (a finished mesh; as hexcheck's --max-dist-cells).
  double max_distance_cells = 0.0;
  /// Match mesh entities to B-Rep entities by geometry (true, for meshes from other tools) or take
  /// mesh entity i as B-Rep entity i (false: hexembed's own meshes).
  bool match_by_geometry = true;
  /// With a B-Rep and max_distance_cells > 0: allowed relative difference of the mesh volume and
  /// the B-Rep volume (as hexcheck's --max-volume-error).
  double max_volume_error = 0.05;
};

/// A B-Rep curve or surface whose mesh entity's owned nodes lie farther from it, on average, than the
/// matching tolerance: what a matching by geometry (hexcheck's) cannot pair with it. `id` is the
/// B-Rep entity's; `mean_cells` in median hex edges; `where` (model units) its owned node farthest
/// from it.
struct FarEntity {
  Dim dim = Dim::None;
  Index id = kNone;
  double mean_cells = 0.0;
  Vec3 where = Vec3::Zero();
};

/// How far the nodes a B-Rep entity owns lie from it: `id` is the B-Rep entity's; distances in median
/// hex edges (a vertex: of its node; a curve or surface: the mean and the largest over its nodes).
struct EntityDistance {
  Dim dim = Dim::None;
  Index id = kNone;
  double mean_cells = 0.0;
  double max_cells = 0.0;
};

/// The outcome: a list of failures (each one sentence, entities named by their 0-based ids; MSH tags
/// are id + 1) and figures: hexes, nodes, median_edge (model units), min/mean_scaled_jacobian,
/// inverted (hexes with scaled Jacobian <= 0), below_0.2, volume (model units cubed), empty_curves,
/// vertices/curves/surfaces/volumes (mesh topology); with a B-Rep also brep_vertices/brep_curves
/// (feature ones)/brep_surfaces/brep_volumes, max_surface_node_distance_cells,
/// max_curve_node_distance_cells, max_vertex_distance_cells (in median hex edges) and volume_ratio.
struct VerifyReport {
  std::vector<std::string> failures;
  std::map<std::string, double> figures;  ///< hexes, nodes, min_scaled_jacobian, ...
  std::vector<int> surface_euler;         ///< per mesh surface, V - E + F of its quads
  /// With a B-Rep, in either matching mode: the matched entities farther than tolerance_cells on
  /// average (by B-Rep id; none when the matching by geometry left them unmatched). A finding, not
  /// a failure: the topology may still be right while a feature is not resolved.
  std::vector<FarEntity> far_entities;
  /// With a B-Rep: the matched curved curves and surfaces that the mesh overhangs. A node overhangs
  /// its entity when the entity's closest point to it lies on the entity's boundary (an end of an
  /// open curve, a rim edge of a surface) while the node is off the entity; a projection onto a
  /// trimmed arc or a trimmed cylinder from there lands at the bound, or (a CAD kernel's extrema
  /// search over the trimmed range failing at the bound) anywhere on the entity. Listed when the
  /// mean distance, with each overhanging node counted at the entity's box diagonal (the worst
  /// such a projection can give), exceeds the tolerance; `mean_cells` is that pessimistic mean,
  /// `where` the first overhanging node. Straight curves and planar surfaces are never listed
  /// (their projections are exact past the bounds). A finding, not a failure.
  std::vector<FarEntity> overhangs;
  /// With a B-Rep: per matched vertex, curve and surface (vertices, curves, surfaces, each by B-Rep id)
  /// how far its owned nodes lie from it (what the report's entity table shows).
  std::vector<EntityDistance> distances;

  [[nodiscard]] bool ok() const { return failures.empty(); }
};

/// Checks the mesh on its own (its topology from `mesh.topology`). Never throws for a bad mesh: array
/// inconsistencies (indices out of range, size mismatches) are failures too, after which the other
/// checks are skipped. Scaled Jacobian: Verdict's hex definition, the minimum of the normalised
/// corner determinants at the 8 corners and of the principal axes at the centre.
VerifyReport verify_mesh(const HexMesh& mesh, const VerifyOptions& options = {});

/// `verify_mesh` plus matching against the B-Rep the mesh claims to represent (skipped when the mesh
/// checks cannot complete). Seam curves (bounding one surface twice) and degenerate curves are
/// optional in the matching. With `match_by_geometry` the entities are matched greedily by the mean
/// distance of (up to 200 of) their nodes, within tolerance_cells * median edge; otherwise mesh
/// entity i is B-Rep entity i and the counts must agree. Euler characteristics are compared with the
/// B-Rep surface's triangles; distances use `query` (closest_on_surface / closest_on_curve).
VerifyReport verify_against_brep(const HexMesh& mesh, const BRep& brep, const BRepQuery& query,
                                 const VerifyOptions& options = {});

}  // namespace hexembed
