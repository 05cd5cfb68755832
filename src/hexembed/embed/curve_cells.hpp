#pragma once
/// @file curve_cells.hpp
/// Curve embedding, second part (paper section 4.2, Fig. 9): at every grid edge of a curve's chain,
/// the two faces bounding the volume's cells there go to the curve's two surfaces (the seeds of the
/// surface fronts of 4.3). The cells themselves come from the labelled cells (`label_cells`): the
/// paper's choice of J cells per edge (eq. 3) forced edge by edge made non-manifold blocks at
/// turns, see docs/embedding.md.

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

/// A contiguous run of the cells around a grid edge: positions first..first+count-1 (cyclically)
/// in the order of BaseGrid::edge_cells.
struct CellRun {
  int first = 0;
  int count = 1;
};

/// The two faces bounding a run at edge e: [0] before the run's first cell, [1] after its last
/// (kNoGrid off the grid), in the order of BaseGrid::edge_faces.
std::array<GridIndex, 2> run_faces(const BaseGrid& grid, GridIndex edge, const CellRun& run);

/// Options of `claim_curve_faces`.
struct CurveCellOptions {
  ProgressFn progress;
};

/// For cells decided before the curves (labelled cells, see label_cells): at every edge of every
/// embedded curve, the two boundary faces are claimed for the curve's two surfaces, each the one
/// on the side of the surface's direction at the curve (DihedralFrame). An edge that is not a
/// manifold boundary edge, or whose faces are owned by others, is a per-curve diagnostic.
EmbedReport claim_curve_faces(const BRepQuery& query, const CurveEmbedding& curves, Embedding& embedding,
                              const CurveCellOptions& options = {});

}  // namespace hexembed
