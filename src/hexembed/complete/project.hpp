#pragma once
/// @file project.hpp
/// Projection of the owned nodes onto their geometry (paper section 5): vertex nodes onto their
/// vertices, curve nodes onto their curves spread evenly by arc length, surface nodes onto their
/// surfaces and relaxed on them; interior nodes relaxed after.

#include "hexembed/brep/query.hpp"
#include "hexembed/core/progress.hpp"
#include "hexembed/mesh/hex_mesh.hpp"

#include <string>
#include <vector>

namespace hexembed {

/// Options of `project_boundary`.
struct ProjectOptions {
  /// Jacobi rounds of "move to the mean of the quad neighbours, project back" for surface nodes.
  int surface_relax_iterations = 30;
  /// Jacobi rounds of Laplacian relaxation (mean of the hex-edge neighbours) for interior nodes.
  int volume_relax_iterations = 20;
  /// Guarded interior relaxation: in each round a node takes the mean of its neighbours only when
  /// no hex at it then falls below its allowance, and moves of neighbours that together still
  /// break a hex are put back. A hex's allowance is `guard_floor`, or lower where a hex sharing a
  /// node with it is lower already before the round. So the worst scaled Jacobian never falls below
  /// min(its value before, floor): with a floor of 0 the relaxation inverts nothing that was valid
  /// next to valid hexes. At a re-entrant curve the plain Laplacian pulls the nodes next to the
  /// curve into the notch, out of the volume. Off by default: `complete_mesh` turns it on for its
  /// second attempt (see CompleteOptions).
  bool guard_volume_relax = false;
  double guard_floor = 0.0;  ///< scaled Jacobian, in [-1, 1]
  ProgressFn progress;
};

/// What `project_boundary` did (distances in model units).
struct ProjectReport {
  double max_vertex_move = 0.0;   ///< largest move of a vertex node
  double max_curve_move = 0.0;    ///< largest move of a curve node
  double max_surface_move = 0.0;  ///< largest move of a surface node (first projection)
  std::vector<std::string> notes;  ///< curves whose lines are not one chain (left where they are)
};

/// Moves the nodes of `mesh` onto the B-Rep `query.brep()`: `mesh.topology` must have been made
/// from that B-Rep (same ids, as `mesh_from_embedding` does). A curve's nodes are placed, in chain
/// order from its start vertex (or, for a closed curve without one, from the node nearest its
/// first point, in its direction): on an open curve half way between equal arc-length steps and
/// the arc length of the node's closest point (kept increasing along the chain), on a closed one
/// at equal steps. Surface nodes go to the closest point of their own surface's facets. Results do not depend on thread
/// count. Throws InvalidInput when the mesh's entity counts differ from the B-Rep's.
ProjectReport project_boundary(const BRepQuery& query, HexMesh& mesh, const ProjectOptions& options = {});

/// The point at arc length `s` (model units, clamped to the curve) along curve c's polyline (its
/// length is `curve_length` of brep/finalize.hpp).
Vec3 curve_point_at(const BRep& brep, CurveId c, double s);

}  // namespace hexembed
