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
  /// Progress hook, called with stage "finalize" (throws Cancelled when it returns false).
  ProgressFn progress;
};

/// Completes and validates a B-Rep in place.
///
/// Inputs an importer must fill: `points`; `vertices[*].point`; `curves[*].points/start/end`;
/// `surfaces[*].triangles/inner/outer`; `volumes[*].surfaces`; names optional, `loops` optional.
/// Derived here (always recomputed, so finalizing twice is harmless): `Curve::surfaces` (sorted,
/// from the triangles along each curve), `Vertex::curves` (sorted), `Vertex::stars`; and
/// `Surface::loops` only when empty (chained curve uses: after a use ending at point e the next
/// one starts where the surface's triangles, turned about e, first meet a curve again; loops in
/// order of their smallest use; the outer boundary runs counter-clockwise about the normal, holes
/// clockwise; a curve with the surface on both sides, e.g. a kept seam, is used once each way).
/// Stars (paper 4.1): for each vertex and each volume touching its point, the triangles at the
/// point, oriented outward from the volume (flipped for a reversed use), form a fan; it is walked in
/// orientation order ((p, a, b) is followed by (p, b, c), counter-clockwise about the outward
/// normal) and every fan edge that is the first or last segment of a curve ending at the vertex
/// enters the cycle, with the surface of the triangles after it. Each star starts at its smallest
/// curve id (its start end first). Stars are sorted by volume; a non-manifold vertex (several fans
/// in one volume) gets one star per fan; a fan crossing no curve gives a star with no curves and
/// its one surface. Repeated corner indices: degenerate triangles are dropped, consecutive
/// duplicates in a curve polyline are merged.
///
/// Throws InvalidInput (message starts with `source`, "B-Rep" when empty) for: a non-finite
/// coordinate; an index out of range; a surface with the same volume (or none) on both sides; a
/// volume use that contradicts the surface's inner/outer, or a surface not used by the volumes on
/// its sides; an empty surface; a curve with fewer than two distinct points (four for a closed
/// one), whose ends do not match its vertices, or an open curve without end vertices; two curves
/// or two vertices on one segment or point; a shell that is not closed (a triangle edge used once
/// per volume, named with its surface and location); a non-manifold edge (used more than twice in
/// one volume) or two triangles of a volume running the same way along an edge; a curve whose
/// polyline does not run along triangle edges, or does not bound the same surfaces all along; two
/// surfaces meeting along an edge that is on no curve; a volume with zero or negative enclosed
/// volume ("volume V encloses no volume"); a surface boundary that does not close into loops.
/// Cost: O(T log T) for T triangles.
void finalize_brep(BRep& brep, const FinalizeOptions& options = {});

/// Signed volume enclosed by volume `v`'s surface uses (divergence theorem), model units cubed.
double enclosed_volume(const BRep& brep, VolumeId v);

/// Total length of a curve polyline, model units.
double curve_length(const BRep& brep, CurveId c);

/// Area of a surface, model units squared.
double surface_area(const BRep& brep, SurfaceId s);

}  // namespace hexembed
