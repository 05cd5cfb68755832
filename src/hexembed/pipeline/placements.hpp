#pragma once
/// @file placements.hpp
/// The grid placements `mesh_model` tries and the comparison between them. The grid's offset is a
/// free choice (paper section 4 fixes only the cell size), and another offset often avoids a
/// configuration the first cannot embed or complete. In order:
///  0. planes through the most B-Rep vertices (GridOptions::plane_points = the vertices), so that
///     axis-parallel faces and their curves fall on grid planes;
///  1. centred on the model's box;
///  2. placement 0 moved by a quarter cell along each axis, so that no vertex (and no face through
///     vertices) lies on a grid plane or half way between two, where cell centres sit on the face
///     and the in-out decision is a tie;
///  3. planes through the centre of the model's box.
/// Only the first applies to a centred grid, a model without vertices or an in-out baseline.

#include "hexembed/brep/brep.hpp"
#include "hexembed/grid/grid.hpp"
#include "hexembed/pipeline/attempt.hpp"

#include <string_view>
#include <vector>

namespace hexembed {

/// What `make_grid` needs of the model, computed once for all placements: the points its triangles
/// use (the pool may hold unused ones) and the triangles' area-weighted normals (for alignment).
struct GridInput {
  std::vector<Vec3> points;
  std::vector<Vec3> normals;
};

/// The grid input of `brep` (model units).
GridInput grid_input(const BRep& brep);

/// "through the vertices", "centred on the box", "a quarter cell off the vertices", "through the
/// box's centre" for placements 0-3 (as the notes name them); "?" otherwise.
std::string_view placement_name(int placement);

/// How many placements apply: 4 when `first` has plane points and the method is the embedding, else 1.
int placement_count(const GridOptions& first, MeshMethod method);

/// The placements' grid options, `placement_count` of them: `first` (placement 0), then the others
/// from it; `first_grid` is the grid made from `first` (placement 2 is moved by a quarter of its
/// cell, in the model's frame).
std::vector<GridOptions> grid_placements(const BRep& brep, const GridOptions& first, const Grid& first_grid,
                                         MeshMethod method);

/// The comparison: attempts on `placements` in turn (only `run.options().placement` when that is
/// set), each when the ones before gave no valid mesh, on grids made from `input`; `first_grid` is
/// placement 0's grid (made once). With `compare_geometry` (the cell resolves every feature) a valid base mesh with
/// entities off their geometry (PlacementAttempt::off_geometry) sends the scan on too, and the valid ones are completed
/// fewest-off first. For the final stage valid base meshes are completed until one has no inverted hex. A vertex of
/// valence above 6 stops the scan (no placement can embed it). Returns the first valid completed attempt, else the best
/// failure (`better_attempt`); each placement given up is a note. Throws what `run_base` and `complete_attempt` throw.
PlacementAttempt choose_placement(MeshRun& run, const GridInput& input, const std::vector<GridOptions>& placements,
                                  const Grid& first_grid, bool compare_geometry);

}  // namespace hexembed
