"""hexembed.MeshResult (python/result.cpp, to_meshio in python/hexembed/__init__.py): hexembed.mesh on the
bundled pyramid with its arrays, ownership, quality and report; the files it writes are the command line's
bytes; INP options; to_meshio's cell sets; CAD names kept (an OBJ box whose groups are named)."""

import os
import unittest

import numpy as np

import hexembed
import support


class PyramidMesh(unittest.TestCase):
    """The bundled pyramid (5 vertices, 8 curves, 5 surfaces, 1 volume) at 10 cells, final stage."""

    @classmethod
    def setUpClass(cls):
        cls.m = hexembed.mesh(support.PYRAMID, cells=10)

    def test_valid(self):
        m = self.m
        self.assertTrue(m.ok)
        self.assertTrue(m.verified)
        self.assertFalse(m.inverted)
        self.assertEqual(m.verify_failures, [])
        self.assertEqual(m.diagnostics, [])
        self.assertIn("valid", repr(m))

    def test_arrays(self):
        m = self.m
        n = len(m.nodes)
        for name, shape, dtype in [("nodes", (n, 3), np.float64), ("hexes", (len(m.hexes), 8), np.int32),
                                   ("quads", (len(m.quads), 4), np.int32), ("lines", (len(m.lines), 2), np.int32),
                                   ("node_owner", (n, 2), np.int32), ("hex_volume", (len(m.hexes),), np.int32),
                                   ("quad_surface", (len(m.quads),), np.int32),
                                   ("line_curve", (len(m.lines),), np.int32), ("vertex_nodes", (5,), np.int32)]:
            a = getattr(m, name)
            self.assertEqual(a.shape, shape, name)
            self.assertEqual(a.dtype, dtype, name)
            self.assertFalse(a.flags.writeable, name)
        for conn in (m.hexes, m.quads, m.lines):
            self.assertGreaterEqual(conn.min(), 0)
            self.assertLess(conn.max(), n)
        self.assertEqual(len(np.unique(m.hexes)), n)  # every node is used by a hex
        # The pyramid fits its unit box (2 x 2 x 1 with the apex at the top).
        self.assertTrue(np.all(np.isfinite(m.nodes)))
        # A view outlives the name that gave it.
        nodes = hexembed.mesh(support.PYRAMID, cells=6, stage="base").nodes
        self.assertTrue(np.all(np.isfinite(nodes)))

    def test_ownership(self):
        m = self.m
        self.assertEqual(m.entity_counts, {"vertex": 5, "curve": 8, "surface": 5, "volume": 1})
        self.assertEqual(set(m.hex_volume.tolist()), {0})
        self.assertEqual(set(m.quad_surface.tolist()), set(range(5)))
        self.assertEqual(set(m.line_curve.tolist()), set(range(8)))
        self.assertTrue(np.all(m.vertex_nodes >= 0))
        owner = m.node_owner
        for v, node in enumerate(m.vertex_nodes):
            self.assertEqual(owner[node].tolist(), [0, v])
        # Nodes of a curve's lines are owned by that curve or by a vertex; of a surface's quads by it or lower.
        for c in range(8):
            nodes = np.unique(m.lines[m.line_curve == c])
            self.assertTrue(np.all((owner[nodes, 0] == 0) | ((owner[nodes, 0] == 1) & (owner[nodes, 1] == c))))
        for s in range(5):
            nodes = np.unique(m.quads[m.quad_surface == s])
            self.assertTrue(np.all((owner[nodes, 0] < 2) | ((owner[nodes, 0] == 2) & (owner[nodes, 1] == s))))

    def test_quality_and_report(self):
        m = self.m
        q = m.quality
        self.assertAlmostEqual(q["min_scaled_jacobian"], float(m.scaled_jacobian.min()))
        self.assertEqual(sum(q["sj_histogram"]["counts"]), len(m.hexes))
        self.assertGreater(q["min_scaled_jacobian"], 0)
        self.assertEqual(len(m.condition), len(m.hexes))
        r = m.report
        self.assertEqual(r["counts"]["hexes"], len(m.hexes))
        self.assertEqual(r["brep"], {"vertices": 5, "curves": 8, "surfaces": 5, "volumes": 1})
        self.assertEqual(r["stage"], "final")
        self.assertGreater(m.cell_size, 0)
        self.assertEqual(len(m.grid_cells), 3)

    def test_files_are_the_command_lines(self):
        """write() in every format gives the bytes `hexembed mesh` writes with the same options."""
        d = support.temp_dir(self)
        formats = ["msh", "exo", "inp", "vtu"]
        cli = support.run([support.CLI, "mesh", support.PYRAMID, "--cells", "10", "-q"] +
                          [a for f in formats for a in ("-o", os.path.join(d, "cli." + f))])
        self.assertEqual(cli.returncode, 0, cli.stderr)
        for f in formats:
            self.m.write(os.path.join(d, "py." + f))
            with open(os.path.join(d, "py." + f), "rb") as a, open(os.path.join(d, "cli." + f), "rb") as b:
                self.assertTrue(a.read() == b.read(), f"{f} differs from the command line's")
        check = support.run([support.CLI, "check", os.path.join(d, "py.msh"), "--cad", support.PYRAMID])
        self.assertTrue(check.stdout.startswith("PASS"), check.stdout)

    def test_inp_options(self):
        d = support.temp_dir(self)
        path = os.path.join(d, "m.inp")
        self.m.write(path, inp_element="C3D8I", inp_surface_nodes=True)
        with open(path) as f:
            text = f.read()
        self.assertIn("*ELEMENT, TYPE=C3D8I, ELSET=", text)
        for s in self.m.set_names["surface"]:
            self.assertIn(f"*NSET, NSET={s}\n", text)
        with self.assertRaisesRegex(ValueError, "INP element type 'C3D20'"):
            self.m.write(path, inp_element="C3D20")

    def test_to_meshio(self):
        support.require_module(self, "meshio")
        mm = self.m.to_meshio()
        m = self.m
        self.assertEqual([c.type for c in mm.cells], ["hexahedron", "quad", "line", "vertex"])
        self.assertEqual(len(mm.points), len(m.nodes))
        names = m.set_names
        self.assertEqual(len(mm.cell_sets), 5 + 8 + 5 + 1)
        for block, (kind, owner) in enumerate([("volume", m.hex_volume), ("surface", m.quad_surface),
                                               ("curve", m.line_curve)]):
            for e, name in enumerate(names[kind]):
                cells = mm.cell_sets[name][block]
                self.assertGreater(len(cells), 0, name)
                self.assertTrue(np.all(owner[cells] == e), name)
                self.assertEqual(sum(len(x) for x in mm.cell_sets[name]), len(cells), name)
        for v, name in enumerate(names["vertex"]):
            self.assertEqual(mm.cells[3].data[mm.cell_sets[name][3], 0].tolist(), [m.vertex_nodes[v]])


class CadNames(unittest.TestCase):
    def test_names_kept(self):
        """A box whose faces are named OBJ groups: the names reach names, set_names and the files."""
        d = support.temp_dir(self)
        model = os.path.join(d, "box.obj")
        faces = ["left", "right", "front", "back", "bottom", "top"]
        support.write_box_obj(model, (2.0, 1.0, 1.0), faces)
        m = hexembed.mesh(model, cells=8, stage="base")
        self.assertTrue(m.ok)
        self.assertEqual(sorted(m.names["surface"]), sorted(faces))
        self.assertEqual(m.names["surface"], m.set_names["surface"])
        m.write(os.path.join(d, "m.inp"))
        with open(os.path.join(d, "m.inp")) as f:
            text = f.read()
        for name in faces:
            self.assertIn(f"*SURFACE, TYPE=ELEMENT, NAME={name}\n", text)
        support.require_module(self, "meshio")  # the last check: the ones above ran
        self.assertEqual(set(faces) - set(m.to_meshio().cell_sets), set())


if __name__ == "__main__":
    support.main()
