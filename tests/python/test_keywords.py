"""The keyword options of hexembed.mesh (python/keywords.cpp): the signature and defaults from MeshOptions,
wrong keywords and types refused, the base stage and None for options that are not set."""

import inspect
import unittest

import hexembed
import support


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


if __name__ == "__main__":
    support.main()
