"""CalculiX (ccx, Debian's calculix-ccx) solves hexembed's INP decks:
 - a cantilever bar 10 x 1 x 1 (a box generated here, its faces named OBJ groups), meshed by hexembed (final
   stage), written as INP with C3D8I elements and a node set per surface: the end "clamp" fixed through its
   node set, the end "tip" loaded by a shear force P spread over its quads (area-weighted nodal forces): the
   mean tip deflection is within 2 % of beam theory (Euler-Bernoulli P L^3 / 3EI, and Timoshenko with the
   shear term P L / (k G A)), and the reaction at the clamp balances P;
 - a CAD part (../shared/models/visible/asi_box-corner-cut-fillet.stp, skipped when absent): its lowest
   surface fixed through its node set, its highest loaded by a pressure on its element surface (*DLOAD on the
   *SURFACE hexembed wrote): ccx solves with no error or warning (no element with a non-positive Jacobian),
   the reaction equals the pressure times the loaded quads' area, and the loaded surface moves down.
Skipped (exit 77) without ccx."""

import os
import re
import unittest

import numpy as np

import hexembed
import support

CCX = None


def solve(folder, job, deck):
    """Writes `deck` as folder/job.inp, runs ccx on it; returns (its output, the .dat text)."""
    with open(os.path.join(folder, job + ".inp"), "w") as f:
        f.write(deck)
    p = support.run([CCX, "-i", job], cwd=folder, env=dict(os.environ, OMP_NUM_THREADS="1"), timeout=300)
    out = p.stdout + p.stderr
    assert p.returncode == 0, out[-3000:]
    with open(os.path.join(folder, job + ".dat")) as f:
        return out, f.read()


def dat_block(dat, title):
    """The number rows of the .dat block whose heading starts with `title` (e.g. 'displacements' for a set)."""
    m = re.search(re.escape(title) + r"[^\n]*\n\s*\n((?:\s*[-+0-9.E]+(?:\s+[-+0-9.E]+)+\s*\n)+)", dat)
    assert m, f"no '{title}' block in the .dat:\n{dat[:2000]}"
    return np.array([[float(x) for x in line.split()] for line in m.group(1).strip().splitlines()])


def assert_clean(test, out):
    """No error or warning from ccx (a bad element is an '*ERROR ... nonpositive jacobian')."""
    test.assertNotRegex(out, r"\*ERROR|\*WARNING|nonpositive|negative jacobian", out[-3000:])
    test.assertIn("Job finished", out)


def quad_areas(m, surface):
    """(quads of `surface`, their areas)."""
    q = m.quads[m.quad_surface == surface]
    p = m.nodes[q]
    return q, 0.5 * np.linalg.norm(np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1]), axis=1)


class Cantilever(unittest.TestCase):
    L, B, H = 10.0, 1.0, 1.0
    E, NU, P = 210000.0, 0.3, 1.0

    def test_tip_deflection(self):
        d = support.temp_dir(self)
        model = os.path.join(d, "bar.obj")
        support.write_box_obj(model, (self.L, self.B, self.H), ["clamp", "tip", "front", "back", "bottom", "top"])
        m = hexembed.mesh(model, cell_size=0.25)
        self.assertTrue(m.ok)
        m.write(os.path.join(d, "bar_mesh.inp"), inp_element="C3D8I", inp_surface_nodes=True)
        names = m.set_names["surface"]
        tip = names.index("tip")
        # A uniform shear traction on the tip as nodal forces: each quad's share (a quarter of its area) to its nodes.
        quads, areas = quad_areas(m, tip)
        self.assertAlmostEqual(areas.sum(), self.B * self.H, places=9)
        force = np.zeros(len(m.nodes))
        for q, a in zip(quads, areas):
            force[q] += self.P * a / 4 / areas.sum()
        loads = "".join(f"{n + 1}, 3, {-force[n]:.15g}\n" for n in np.flatnonzero(force))
        out, dat = solve(d, "bar", f"""*INCLUDE, INPUT=bar_mesh.inp
*MATERIAL, NAME=STEEL
*ELASTIC
{self.E}, {self.NU}
*SOLID SECTION, ELSET={m.set_names['volume'][0]}, MATERIAL=STEEL
*STEP
*STATIC
*BOUNDARY
clamp, 1, 3
*CLOAD
{loads}*NODE PRINT, NSET=tip
U
*NODE PRINT, NSET=clamp, TOTALS=ONLY
RF
*END STEP
""")
        assert_clean(self, out)
        u = dat_block(dat, "displacements (vx,vy,vz) for set TIP")
        tip_nodes = np.unique(quads)
        self.assertEqual(sorted(u[:, 0].astype(int) - 1), sorted(tip_nodes.tolist()))
        deflection = -u[:, 3].mean()
        inertia = self.B * self.H ** 3 / 12
        euler = self.P * self.L ** 3 / (3 * self.E * inertia)
        shear = self.P * self.L / (5 / 6 * self.E / (2 * (1 + self.NU)) * self.B * self.H)
        timoshenko = euler + shear
        print(f"cantilever: {len(m.hexes)} C3D8I hexes; tip deflection {deflection:.6g}; Euler-Bernoulli {euler:.6g} "
              f"({100 * (deflection / euler - 1):+.2f} %), Timoshenko {timoshenko:.6g} "
              f"({100 * (deflection / timoshenko - 1):+.2f} %)")
        self.assertLess(abs(deflection / euler - 1), 0.02)
        self.assertLess(abs(deflection / timoshenko - 1), 0.02)
        reaction = dat_block(dat, "total force (fx,fy,fz) for set CLAMP")[0]
        self.assertAlmostEqual(reaction[2], self.P, places=6)


class CadPart(unittest.TestCase):
    MODEL = os.path.join(support.SHARED, "models", "visible", "asi_box-corner-cut-fillet.stp")

    def test_named_surfaces(self):
        if not os.path.exists(self.MODEL):
            self.skipTest(f"{self.MODEL} absent (the shared models are not in a user's clone)")
        d = support.temp_dir(self)
        m = hexembed.mesh(self.MODEL, cells=16)
        self.assertTrue(m.ok)
        m.write(os.path.join(d, "part_mesh.inp"), inp_element="C3D8I", inp_surface_nodes=True)
        names = m.set_names["surface"]
        heights = [m.nodes[np.unique(m.quads[m.quad_surface == s])][:, 2].mean() for s in range(len(names))]
        fixed, loaded = int(np.argmin(heights)), int(np.argmax(heights))
        _, areas = quad_areas(m, loaded)
        out, dat = solve(d, "part", f"""*INCLUDE, INPUT=part_mesh.inp
*MATERIAL, NAME=ALUMINIUM
*ELASTIC
70000., 0.33
*SOLID SECTION, ELSET={m.set_names['volume'][0]}, MATERIAL=ALUMINIUM
*STEP
*STATIC
*BOUNDARY
{names[fixed]}, 1, 3
*DLOAD
{names[loaded]}, P, 1.
*NODE PRINT, NSET={names[loaded]}
U
*NODE PRINT, NSET={names[fixed]}, TOTALS=ONLY
RF
*END STEP
""")
        assert_clean(self, out)
        reaction = dat_block(dat, f"total force (fx,fy,fz) for set {names[fixed].upper()}")[0]
        u = dat_block(dat, f"displacements (vx,vy,vz) for set {names[loaded].upper()}")
        print(f"{os.path.basename(self.MODEL)}: {len(m.hexes)} C3D8I hexes, {names[fixed]} fixed, {names[loaded]} "
              f"under pressure 1 on {areas.sum():.6g}: reaction {reaction[2]:.6g}, mean displacement "
              f"{u[:, 3].mean():.4g}")
        self.assertAlmostEqual(reaction[2] / areas.sum(), 1.0, places=6)
        self.assertTrue(np.all(np.isfinite(u[:, 1:])))
        self.assertTrue(np.all(u[:, 3] < 0), "the loaded surface does not move down")


if __name__ == "__main__":
    CCX = support.require_program("ccx")
    support.main()
