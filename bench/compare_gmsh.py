#!/usr/bin/python3
"""Side by side with gmsh's all-hex mesh (tetrahedra split into hexahedra, Mesh.SubdivisionAlgorithm = 2).

For each model: hexembed's final mesh (default settings, or --cells N) and a gmsh mesh of about the
same number of hexes (the tetrahedral size is searched until the hex count is within 25 %), both
judged by ../shared/tools/hexcheck.py (its Verdict scaled Jacobian: min, mean, inverted). gmsh is a
test oracle here, run through /usr/bin/python3; it is never linked into hexembed.

    bench/compare_gmsh.py [--hexembed build/hexembed] [--cells N] MODEL...
"""
import argparse, json, os, re, subprocess, sys, tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CHECK = os.path.join(HERE, "..", "..", "shared", "tools", "hexcheck.py")


def hexcheck(path):
    out = subprocess.run(["/usr/bin/python3", CHECK, path, "--json"], capture_output=True, text=True).stdout
    figures = {}
    for line in out.splitlines():
        if line.startswith("{"):
            figures = json.loads(line)
    return figures


def gmsh_hexes(model, size, out):
    import gmsh
    gmsh.initialize(["x"], readConfigFiles=False)
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.model.occ.importShapes(model)
    gmsh.model.occ.synchronize()
    gmsh.option.setNumber("Mesh.MeshSizeMax", size)
    gmsh.option.setNumber("Mesh.MeshSizeMin", size / 4)
    gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 2)  # tets -> 4 hexes each
    gmsh.model.mesh.generate(3)
    types, tags, _ = gmsh.model.mesh.getElements(3)
    n = sum(len(t) for ty, t in zip(types, tags) if ty == 5)
    gmsh.write(out)
    gmsh.finalize()
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("models", nargs="+")
    ap.add_argument("--hexembed", default=os.path.join(HERE, "..", "build", "hexembed"))
    ap.add_argument("--cells", type=int, default=0, help="hexembed --cells (default: its own choice)")
    a = ap.parse_args()
    tmp = tempfile.mkdtemp()
    print(f"{'model':28} {'hexembed hexes':>14} {'min SJ':>7} {'mean':>6} {'inv':>4} | {'gmsh hexes':>10} {'min SJ':>7} {'mean':>6} {'inv':>4} | higher min")
    for model in a.models:
        name = os.path.basename(model)
        ours = os.path.join(tmp, "ours.msh")
        cmd = [a.hexembed, "mesh", model, "-o", ours, "-q"] + (["--cells", str(a.cells)] if a.cells else [])
        rc = subprocess.run(cmd, capture_output=True, text=True)
        if rc.returncode != 0 or not os.path.exists(ours):
            print(f"{name:28} hexembed failed: {rc.stderr.strip().splitlines()[-1] if rc.stderr.strip() else rc.returncode}")
            continue
        f = hexcheck(ours)
        n = f.get("hexes", 0)
        # gmsh: search the size for a similar hex count (hexes grow as size^-3).
        import gmsh
        gmsh.initialize(["x"], readConfigFiles=False)
        gmsh.model.occ.importShapes(model)
        gmsh.model.occ.synchronize()
        box = gmsh.model.getBoundingBox(-1, -1)
        gmsh.finalize()
        diag = sum((box[i + 3] - box[i]) ** 2 for i in range(3)) ** 0.5
        size, theirs, m = diag / 20, os.path.join(tmp, "gmsh.msh"), 0
        for _ in range(8):
            m = gmsh_hexes(model, size, theirs)
            if 0.75 * n <= m <= 1.25 * n:
                break
            size *= (m / n) ** (1 / 3)
        g = hexcheck(theirs)
        ours_min, theirs_min = f.get("min_scaled_jacobian", float("nan")), g.get("min_scaled_jacobian", float("nan"))
        print(f"{name:28} {n:14d} {ours_min:7.3f} {f.get('mean_scaled_jacobian', 0):6.3f} {f.get('inverted', 0):4d} | "
              f"{g.get('hexes', 0):10d} {theirs_min:7.3f} {g.get('mean_scaled_jacobian', 0):6.3f} {g.get('inverted', 0):4d} | "
              f"{'hexembed' if ours_min > theirs_min else 'gmsh'}")
        sys.stdout.flush()


if __name__ == "__main__":
    main()
