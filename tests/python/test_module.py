"""The module hexembed._hexembed (python/module.cpp): the library's exceptions as Python exceptions with the
command line's one-line messages (ValueError, OSError, hexembed.TopologyError), and write() refusing a mesh
that is not valid (hexembed.MeshingFailed)."""

import os
import unittest

import hexembed
import support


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


if __name__ == "__main__":
    support.main()
