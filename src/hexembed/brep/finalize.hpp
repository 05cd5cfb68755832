#pragma once
/// @file finalize.hpp
/// Derives the B-Rep's adjacency and vertex stars from the plain data an importer fills, and
/// validates it (the checks every importer needs, so they live in one place).

#include "hexembed/brep/brep.hpp"
#include "hexembed/core/progress.hpp"

namespace hexembed {

/// Options of `finalize_brep`.
struct FinalizeOptions {
  /// Name used in error messages (usually the input file name).
  std::string source;
  /// Relative tolerance (of the bounding-box diagonal) below which a model's volume counts as zero.
  double zero_volume_tolerance = 1e-9;
  ProgressFn progress;
};

/// Completes and validates a B-Rep in place.
///
/// Inputs an importer must fill: `points`; `vertices[*].point`; `curves[*].points/start/end`;
/// `surfaces[*].triangles/inner/outer`; `volumes[*].surfaces`; names optional, `loops` optional.
/// Derived here: `Curve::surfaces` (from the triangles along each curve), `Vertex::curves`,
/// `Surface::loops` (when empty), `Vertex::stars` (paper 4.1: the cyclic order of curves and surfaces
/// about each vertex, one per adjacent volume, from the oriented triangle fans at the vertex point).
/// Degenerate triangles (a repeated corner index) are dropped.
///
/// Throws InvalidInput (message starts with `source`) for: a non-finite coordinate; an index out of
/// range; an empty surface; a shell that is not closed (a triangle edge used once per volume, named
/// with its surface and location); a non-manifold edge (used more than twice in one volume); a curve
/// whose polyline does not run along triangle edges; a volume with zero or negative enclosed volume.
void finalize_brep(BRep& brep, const FinalizeOptions& options = {});

/// Signed volume enclosed by volume `v`'s surface uses (divergence theorem), model units cubed.
double enclosed_volume(const BRep& brep, VolumeId v);

/// Total length of a curve polyline, model units.
double curve_length(const BRep& brep, CurveId c);

/// Area of a surface, model units squared.
double surface_area(const BRep& brep, SurfaceId s);

}  // namespace hexembed
