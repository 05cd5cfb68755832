#pragma once
/// @file curve_cells.hpp
/// Curve embedding, second part (paper section 4.2, Fig. 9): at every grid edge of a curve's chain,
/// the cells of the volume. Of the 4 cells around the edge, J (eq. 3, from the interior dihedral
/// angle theta between the curve's two surfaces) form a contiguous run starting in the quadrant of
/// the bisector B projected on the plane normal to the edge; the other cells are outside. The two
/// faces that bound the run are the surfaces' faces at the edge (the seeds of the surface fronts).
/// Conflicts between edges (common at 90-degree turns) are resolved in favour of the edge whose
/// direction best matches the curve tangent: edges are processed best-aligned first, and a later
/// edge takes the best run compatible with the cells already decided.

#include "hexembed/brep/query.hpp"
#include "hexembed/core/progress.hpp"
#include "hexembed/embed/curve_paths.hpp"
#include "hexembed/embed/embedding.hpp"

#include <array>
#include <vector>

namespace hexembed {

/// The geometry of a curve's two surfaces at a point (model units, unit vectors).
struct DihedralFrame {
  Vec3 tangent = Vec3::Zero();      ///< curve tangent
  Vec3 into_a = Vec3::Zero();       ///< direction into surface a, normal to the tangent
  Vec3 into_b = Vec3::Zero();       ///< direction into surface b
  double theta = 0.0;               ///< interior angle from a to b through the volume, radians, (0, 2pi)
  Vec3 bisector = Vec3::Zero();     ///< B: the interior bisector, normal to the tangent
  SurfaceId a = kNone, b = kNone;
};

/// For each curve segment, the triangles of the curve's surfaces on it: the facet geometry that
/// gives the two surfaces' directions at any point of the curve.
class CurveSides {
 public:
  /// Indexes every curve segment of `brep` (O(triangles)).
  explicit CurveSides(const BRep& brep);
  /// The dihedral frame of curve `c` at its closest point to model point `p`, for volume `v`.
  /// Throws TopologyError when the curve does not have two surfaces of `v` along it.
  [[nodiscard]] DihedralFrame frame(const BRepQuery& query, CurveId c, VolumeId v, const Vec3& p) const;

 private:
  const BRep& brep_;
  /// per curve, per segment: (surface, triangle) pairs on that segment
  std::vector<std::vector<std::vector<std::pair<SurfaceId, Index>>>> sides_;
};

/// A contiguous run of the 4 cells around a grid edge: quadrants first..first+count-1 (mod 4), in
/// the counter-clockwise order of Grid::edge_cells.
struct CellRun {
  int first = 0;
  int count = 1;
};

/// The run the paper prescribes for a frame: J cells (eq. 3) centred on the quadrant of the bisector
/// projected on the plane normal to the edge (`axis`); frame vectors in grid space.
CellRun ideal_run(const DihedralFrame& grid_frame, int axis);

/// All 12 runs ranked for a frame: fewer cells off J first, then closeness to the bisector.
std::array<CellRun, 12> ranked_runs(const DihedralFrame& grid_frame, int axis);

/// The two faces bounding a run at edge e: [0] before the run's first quadrant, [1] after its last
/// (kNoGrid off the grid). Counter-clockwise about the edge's +axis.
std::array<GridIndex, 2> run_faces(const Grid& grid, GridIndex edge, const CellRun& run);

/// Options of `embed_curve_cells`.
struct CurveCellOptions {
  ProgressFn progress;
};

/// Decides the cells (volume or kExcluded) around every edge of every embedded curve and claims the
/// two bounding faces for the curve's surfaces. Cells decided before (by the vertex stage) are kept.
/// An edge with no run compatible with them, or whose faces are owned by other surfaces, is a
/// per-curve diagnostic.
EmbedReport embed_curve_cells(const BRepQuery& query, const CurveEmbedding& curves, Embedding& embedding,
                              const CurveCellOptions& options = {});

/// For cells decided before the curves (labelled cells, see label_cells): at every edge of every
/// embedded curve, the two boundary faces are claimed for the curve's two surfaces, each the one
/// on the side of the surface's direction at the curve (DihedralFrame). An edge that is not a
/// manifold boundary edge, or whose faces are owned by others, is a per-curve diagnostic.
EmbedReport claim_curve_faces(const BRepQuery& query, const CurveEmbedding& curves, Embedding& embedding,
                              const CurveCellOptions& options = {});

}  // namespace hexembed
