#!/usr/bin/python3
"""Independent oracle for hexembed's CAD import: entity counts of CAD models through gmsh's
OpenCASCADE kernel, counted exactly as ../shared/tools/hexcheck.py's check_cad does.

For each file: import with gmsh.model.occ.importShapes (IGES surface sets are sewn into solids
with Geometry.OCCSewFaces/OCCMakeSolids, as hexembed does); more than one volume is fragmented
(imprinted, cellular topology); then
  feature curves = curves that are neither seams (a curve twice in one surface's boundary) nor
                   degenerate (length below 1e-9 of the bounding-box diagonal: poles, apexes);
  feature points = the end points of feature curves;
  surfaces, volumes = every surface and volume.

Usage: cad_counts.py FILE...   Prints one tab-separated line per file:
  FILE  points  curves  surfaces  volumes  flagged      or      FILE  ERROR  message
where `flagged` counts the feature curves (included in `curves`) that OpenCASCADE itself flags
degenerate although longer than the threshold (no 3D curve: gmsh's type "Unknown").
Other output (OpenCASCADE's readers print to stdout) has no tab-separated FILE prefix: skip it.
Exit status 0 (errors are reported per file), 2 when gmsh cannot be imported.
"""
import math
import os
import sys

try:
    import gmsh
except ImportError as e:  # pragma: no cover
    print(f"cannot import gmsh: {e}", file=sys.stderr)
    sys.exit(2)


def counts(path):
    gmsh.clear()
    gmsh.model.add("cad")
    iges = os.path.splitext(path)[1].lower() in (".igs", ".iges")
    gmsh.option.setNumber("Geometry.OCCSewFaces", 1 if iges else 0)
    gmsh.option.setNumber("Geometry.OCCMakeSolids", 1 if iges else 0)
    gmsh.model.occ.importShapes(path)
    vols = gmsh.model.occ.getEntities(3)
    if len(vols) > 1:  # STEP keeps no shared faces between solids: imprint them
        gmsh.model.occ.fragment(vols[:1], vols[1:])
    gmsh.model.occ.synchronize()
    ents = {d: [t for _, t in gmsh.model.getEntities(d)] for d in range(4)}
    bound = {}
    for d in (1, 2):
        for t in ents[d]:
            b = gmsh.model.getBoundary([(d, t)], combined=False, oriented=False, recursive=False)
            bound[(d, t)] = [abs(x) for _, x in b]
    seams = {c for s in ents[2] for c in bound[(2, s)] if bound[(2, s)].count(c) > 1}
    box = gmsh.model.getBoundingBox(-1, -1)
    diag = math.dist(box[:3], box[3:])
    degenerate = {c for c in ents[1] if gmsh.model.occ.getMass(1, c) < 1e-9 * diag}
    seams |= degenerate
    feature_curves = [c for c in ents[1] if c not in seams]
    feature_points = {p for c in feature_curves for p in bound[(1, c)]}
    # Of those, the ones OpenCASCADE flags degenerate although their length passes the test above
    # (a degenerate edge has no 3D curve: gmsh's type "Unknown"): reported apart.
    flagged = [c for c in feature_curves if gmsh.model.getType(1, c) == "Unknown"]
    return len(feature_points), len(feature_curves), len(ents[2]), len(ents[3]), len(flagged)


def main(argv):
    gmsh.initialize(readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.Verbosity", 0)
    for path in argv[1:]:
        try:
            p, c, s, v, k = counts(path)
            print(f"{path}\t{p}\t{c}\t{s}\t{v}\t{k}", flush=True)
        except Exception as e:  # one bad file must not hide the others
            print(f"{path}\tERROR\t{str(e).splitlines()[0] if str(e) else type(e).__name__}", flush=True)
    gmsh.finalize()
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
