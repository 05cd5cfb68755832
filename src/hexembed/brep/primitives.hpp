#pragma once
/// @file primitives.hpp
/// Hand-built faceted B-Reps (no CAD kernel): boxes, box assemblies and box-shaped lattices of
/// volumes. Used by tests and benchmarks of every module, and as a tiny reference of how an importer
/// fills a `BRep` (see finalize.hpp). All returned B-Reps are finalized (adjacency, loops, stars).
///
/// Numbering (fixed, tests may rely on it), for a lattice with `nx, ny, nz` cells:
/// - vertices: lattice nodes that end a curve, in node order (i fastest, then j, then k);
///   for a single box vertex `ix + 2*iy + 4*iz` is the corner at (ix ? hi.x : lo.x, ...);
/// - curves: lattice edges where surfaces meet, axis-major (all x edges, then y, then z), then by
///   the edge's lower node in node order; each runs from its lower to its higher node. For a
///   single box: curves 0-3 run along x at (iy, iz) = (0,0), (1,0), (0,1), (1,1); 4-7 along y at
///   (ix, iz) in the same order; 8-11 along z at (ix, iy);
/// - surfaces: lattice faces between cells of different volumes (outside counts as `kNone`),
///   axis-major, then by the face's lower node in node order. For a single box: 0: x = lo,
///   1: x = hi, 2: y = lo, 3: y = hi, 4: z = lo, 5: z = hi;
/// - a surface between two volumes has inner = the smaller id, outer = the larger; between a volume
///   and the outside inner = the volume, outer = kNone; triangles are oriented accordingly.
/// - volumes: the labels used, 0..max label (every id in between must be used).

#include "hexembed/brep/brep.hpp"

#include <array>
#include <vector>

namespace hexembed {

/// A faceted axis-aligned box [lo, hi] (model units): 8 vertices, 12 curves (polylines of
/// `divisions` equal segments), 6 surfaces (each a `divisions` x `divisions` grid of quads split
/// into 2 triangles, sharing the pool points along curves), 1 volume. Finalized.
/// Throws InvalidInput if `divisions` < 1 or the box is empty in some axis.
BRep box_brep(const Vec3& lo, const Vec3& hi, int divisions = 1);

/// Two unit boxes [0,1]^3 (volume 0) and [1,2]x[0,1]^2 (volume 1) sharing the face x = 1:
/// 12 vertices, 20 curves, 11 surfaces, 2 volumes; the shared surface (id 1, normal +x) has
/// inner = 0, outer = 1. `divisions` as in `box_brep`. Finalized.
BRep two_box_brep(int divisions = 1);

/// A rectilinear lattice of cells, each labelled with a volume id or kNone (empty: outside, or a
/// cavity when enclosed). `planes[a]` are the strictly increasing cell boundaries along axis a
/// (model units; at least 2 each); `cell_volume` has one label per cell, cell (i, j, k) at
/// `i + nx*(j + ny*k)`. Every lattice face between two different labels becomes its own surface, every
/// lattice edge on a surface a curve (numbering above). Each face is triangulated as a `divisions`
/// x `divisions` grid. Finalized with source "lattice". Throws InvalidInput on bad sizes, planes,
/// labels (the used labels must be 0..n-1), or when no cell is labelled.
BRep lattice_brep(const std::array<std::vector<double>, 3>& planes, const std::vector<VolumeId>& cell_volume,
                  int divisions = 1);

}  // namespace hexembed
