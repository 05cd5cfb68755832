#pragma once
/// @file pillow.hpp
/// Boundary sheet insertion ("pillowing", paper section 5; Mitchell and Tautges, "Pillowing
/// doublets: refining a mixed finite element mesh", 1995): a layer of hexes along the boundary of
/// each volume, so that no hex keeps two faces on one surface or faces on two surfaces at a curve.

#include "hexembed/core/progress.hpp"
#include "hexembed/mesh/hex_mesh.hpp"

#include <string>
#include <vector>

namespace hexembed {

/// Options of `pillow_surfaces`.
struct PillowOptions {
  ProgressFn progress;
};

/// What `pillow_surfaces` did.
struct PillowReport {
  Index new_nodes = 0;  ///< inner copies made (one per boundary node per volume it bounds)
  Index new_hexes = 0;  ///< one per boundary or interface quad and side
};

/// Inserts one sheet of hexes inside every volume along all of its boundary and interface quads.
/// For each volume v and each node n on a quad bounding v, a copy n_v is made a quarter of the way
/// from n to the mean centre of v's hexes at n, owned by v; v's hexes use n_v in place of n; each quad q bounding v
/// gets a new hex of v between q (its outer face, whose nodes keep their surface, curve and vertex ownership) and the
/// copies of its nodes. The quads and lines keep their nodes, so the ownership of the boundary is unchanged; projection
/// and smoothing (project.hpp, optimize.hpp) then shape the sheet. At an interface each side gets its own sheet. Node
/// and hex order are deterministic (copies in volume, then node order; new hexes after the old ones, in quad order).
/// Throws std::logic_error (via validate_arrays) for an inconsistent mesh.
PillowReport pillow_surfaces(HexMesh& mesh, const PillowOptions& options = {});

/// True when quad q of `mesh` has two edges on one curve (consecutive edges of a staircase along
/// it). Projected onto a straight or smooth curve, such a quad has a straight angle: a corner whose
/// scaled Jacobian is 0 whatever the smoothing does.
bool quad_folds_on_curve(const HexMesh& mesh, Index q);

/// Curve pillowing: for every surface with a quad that `quad_folds_on_curve`, a sheet of hexes
/// around the layer of hexes under the surface (the shrink set: the hexes with a face on one of its
/// quads, from one side), ending on the surface along its bounding curves. On the surface this is a
/// ring of new quads along its rim, each with one edge on a curve, so that no quad keeps two edges
/// on a curve. Convex corner quads (two edges on two curves at a vertex) stay out of the layer: the
/// sheet runs around them, so a vertex keeps one hex per surface rather than two. Call after `pillow_surfaces` (the
/// layers under different surfaces are then disjoint). The nodes of the sheet are copied (a quarter of the way into the
/// layer): rim nodes of the surface become surface nodes, the others interior nodes. Deterministic (surfaces in id
/// order). `report.new_nodes/new_hexes` count what this call added; the returned `surfaces` how many surfaces got a
/// sheet. An interface (a volume on both sides) gets one two-sided layer, the hexes under its quads on both sides: its
/// quads are inside that layer and move with it, the sheet crosses the interface along the rim, and each sheet hex
/// belongs to the volume of the layer hex it caps; the new rim quads are faces shared by the two sides' sheet hexes.
PillowReport pillow_curves(HexMesh& mesh, const PillowOptions& options = {}, Index* surfaces = nullptr);

}  // namespace hexembed
