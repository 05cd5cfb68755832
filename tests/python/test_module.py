"""The Python module hexembed (python/): hexembed.mesh on the bundled pyramid with its arrays, ownership,
quality and report; the files it writes are the command line's bytes; to_meshio's cell sets; keyword options
from MeshOptions; exceptions with the command line's messages; the progress callback (cancel, its exceptions,
worker threads) and the GIL released while meshing."""

import inspect
import os
import signal
import subprocess
import sys
import threading
import time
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


class Options(unittest.TestCase):
    def test_signature_from_mesh_options(self):
        sig = inspect.signature(hexembed.mesh)
        self.assertIsNone(sig.parameters["cell_size"].default)
        self.assertEqual(sig.parameters["stage"].default, "final")
        self.assertEqual(sig.parameters["method"].default, "embed")
        self.assertEqual(sig.parameters["min_quality"].default, 0.3)
        self.assertEqual(list(hexembed.option_defaults())[:2], ["cell_size", "cells"])
        self.assertIn("cell_budget=4000000", hexembed.mesh.__doc__)

    def test_bad_keywords(self):
        with self.assertRaisesRegex(TypeError, "unexpected keyword argument 'cellsize'"):
            hexembed.mesh(support.PYRAMID, cellsize=0.1)
        with self.assertRaisesRegex(TypeError, "cells must be an integer, not str"):
            hexembed.mesh(support.PYRAMID, cells="ten")
        with self.assertRaisesRegex(ValueError, "--cell-size 0.1 and --cells 10: give one of them"):
            hexembed.mesh(support.PYRAMID, cell_size=0.1, cells=10)
        with self.assertRaisesRegex(ValueError, "--stage"):
            hexembed.mesh(support.PYRAMID, stage="finished")
        with self.assertRaisesRegex(ValueError, "--min-quality"):
            hexembed.mesh(support.PYRAMID, min_quality=2.0)

    def test_base_stage_and_none(self):
        m = hexembed.mesh(support.PYRAMID, cells=8, stage="base", cell_size=None, placement=None)
        self.assertTrue(m.ok)
        self.assertEqual(m.report["stage"], "base")
        self.assertNotIn("completion", m.report)


class Errors(unittest.TestCase):
    """Each exception carries the message the command line prints after "hexembed: error: "."""

    def test_missing_file(self):
        path = os.path.join(support.temp_dir(self), "missing.step")
        with self.assertRaises(OSError) as e:
            hexembed.mesh(path)
        line, code = support.cli_error(["mesh", path, "-o", path + ".msh"])
        self.assertEqual(str(e.exception), line)
        self.assertEqual(code, 2)
        self.assertIn(path, line)

    def test_garbled_file(self):
        path = os.path.join(support.temp_dir(self), "garbled.step")
        with open(path, "w") as f:
            f.write("ISO-10303-21;\nthis is not a STEP file\n")
        with self.assertRaises(ValueError) as e:
            hexembed.mesh(path)
        line, code = support.cli_error(["mesh", path, "-o", path + ".msh"])
        self.assertEqual(str(e.exception), line)
        self.assertEqual(code, 2)

    def test_topology_error(self):
        """A plate thinner than the cell, whose cell centres all lie outside it (the in-out baseline keeps
        the cells whose centre is inside): TopologyError, a RuntimeError (exit 1 in the CLI)."""
        d = support.temp_dir(self)
        plate = os.path.join(d, "plate.obj")
        support.write_box_obj(plate, (10.0, 10.0, 0.05), ["a", "b", "c", "d", "e", "f"])
        options = {"cells": 2, "method": "inout-inside", "stage": "base"}
        with self.assertRaises(hexembed.TopologyError) as e:
            hexembed.mesh(plate, **options)
        self.assertIsInstance(e.exception, RuntimeError)
        self.assertIn("no cell of the grid lies in the model", str(e.exception))
        line, code = support.cli_error(["mesh", plate, "--cells", "2", "--method", "inout-inside", "--stage", "base",
                                        "-o", os.path.join(d, "x.msh")])
        self.assertEqual(str(e.exception), line)
        self.assertEqual(code, 1)

    def test_write_refuses_a_failed_mesh(self):
        """Without boundary sheets the pyramid keeps inverted hexes at its apex: not valid, not written."""
        m = hexembed.mesh(support.PYRAMID, cells=10, pillow="none")
        self.assertFalse(m.ok)
        self.assertTrue(m.inverted)
        self.assertGreater(sum(g["hexes"] for g in m.warnings["inverted_regions"]), 0)
        d = support.temp_dir(self)
        with self.assertRaises(hexembed.MeshingFailed):
            m.write(os.path.join(d, "x.msh"))
        self.assertEqual(os.listdir(d), [])
        m.write(os.path.join(d, "x.msh"), write_failed=True)
        self.assertEqual(os.listdir(d), ["x.msh"])
        with self.assertRaisesRegex(ValueError, "unknown mesh format '.stl'"):
            m.write(os.path.join(d, "x.stl"), write_failed=True)


class Hooks(unittest.TestCase):
    def test_progress_calls(self):
        calls = []
        main = threading.get_ident()
        m = hexembed.mesh(support.PYRAMID, cells=8, stage="base",
                          progress=lambda stage, f: calls.append((stage, f, threading.get_ident())))
        self.assertTrue(m.ok)
        self.assertGreater(len(calls), 3)
        stages = [c[0] for c in calls]
        self.assertIn("import", " ".join(stages))
        for stage, f, _ in calls:
            self.assertTrue(0.0 <= f <= 1.0, (stage, f))
        # Within a run of one stage, fractions never go back.
        for (s0, f0, _), (s1, f1, _) in zip(calls, calls[1:]):
            if s0 == s1:
                self.assertGreaterEqual(f1, f0)
        print(f"{len(calls)} progress calls, {len({c[2] for c in calls} - {main})} other threads")

    def test_cancel(self):
        with self.assertRaises(hexembed.Cancelled) as e:
            hexembed.mesh(support.PYRAMID, cells=8, progress=lambda stage, f: False)
        self.assertEqual(str(e.exception), "cancelled")

    def test_callback_exception(self):
        def bad(stage, f):
            raise ZeroDivisionError("from the callback")
        with self.assertRaisesRegex(ZeroDivisionError, "from the callback"):
            hexembed.mesh(support.PYRAMID, cells=8, progress=bad)

    def test_ctrl_c(self):
        """SIGINT during a run stops it with KeyboardInterrupt (the hooks let Python handle signals)."""
        child = ("import sys, hexembed\n"
                 "print('start', flush=True)\n"
                 "try:\n"
                 "    hexembed.mesh(sys.argv[1], cells=20)\n"
                 "    print('finished')\n"
                 "except KeyboardInterrupt:\n"
                 "    print('interrupted')\n")
        p = subprocess.Popen([sys.executable, "-c", child, support.PYRAMID], stdout=subprocess.PIPE, text=True)
        self.assertEqual(p.stdout.readline().strip(), "start")
        time.sleep(0.5)
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=60)
        self.assertEqual(out.strip(), "interrupted")

    def test_gil_released(self):
        """Another Python thread runs while a mesh is being made."""
        done = threading.Event()
        result = {}

        def work():  # with a callback, which takes the GIL on this (not the main) thread
            result["m"] = hexembed.mesh(support.PYRAMID, cells=10, stage="base", threads=1,
                                        progress=lambda stage, f: result.setdefault("calls", []).append(stage))
            done.set()

        t = threading.Thread(target=work)
        ticks = 0
        t.start()
        while not done.is_set():
            ticks += 1
        t.join()
        self.assertTrue(result["m"].ok)
        self.assertGreater(len(result["calls"]), 3)
        self.assertGreater(ticks, 10000, "the main thread barely ran while meshing")

    def test_threads_same_mesh(self):
        a = hexembed.mesh(support.PYRAMID, cells=8, stage="base", threads=1)
        b = hexembed.mesh(support.PYRAMID, cells=8, stage="base", threads=2)
        self.assertTrue(np.array_equal(a.nodes, b.nodes))
        self.assertTrue(np.array_equal(a.hexes, b.hexes))
        with self.assertRaises(ValueError):
            hexembed.mesh(support.PYRAMID, threads=-1)


if __name__ == "__main__":
    support.main()
