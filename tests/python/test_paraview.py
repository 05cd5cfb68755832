"""ParaView (pvpython from Debian's python3-paraview, offscreen) opens the .exo and .vtu hexembed writes:
its Exodus reader offers one element block per volume, one side set per surface and one node set per curve
and per vertex, named as hexembed names them, each with the cells hexembed put in it; its VTU reader finds
every node, the hexes, quads, lines and vertex cells, and the ownership and quality arrays. The model: the
bundled two boxes (2 volumes, 13 surfaces, 26 curves, 16 vertices) at 10 cells. Skipped (exit 77) without
pvpython."""

import json
import os
import unittest

import numpy as np

import hexembed
import support

PVPYTHON = None


class ParaView(unittest.TestCase):
    def test_counts(self):
        m = hexembed.mesh(os.path.join(support.SOURCE, "examples", "two_boxes.step"), cells=10)
        self.assertTrue(m.ok)
        d = support.temp_dir(self)
        exo, vtu = os.path.join(d, "m.exo"), os.path.join(d, "m.vtu")
        m.write(exo)
        m.write(vtu)
        p = support.run([PVPYTHON, "--force-offscreen-rendering", os.path.join(os.path.dirname(__file__), "pv_counts.py"),
                         exo, vtu], timeout=300)
        self.assertEqual(p.returncode, 0, p.stderr[-3000:])
        seen = json.loads(p.stdout.strip().splitlines()[-1])
        names, c = m.set_names, m.entity_counts
        e = seen["exodus"]
        self.assertEqual(e["blocks"], names["volume"])
        self.assertEqual(e["side_sets"], names["surface"])
        captured = [n for n, v in zip(names["vertex"], m.vertex_nodes) if v >= 0]
        self.assertEqual(e["node_sets"], names["curve"] + captured)
        want = {}
        want.update(zip(names["volume"], np.bincount(m.hex_volume, minlength=c["volume"]).tolist()))
        want.update(zip(names["surface"], np.bincount(m.quad_surface, minlength=c["surface"]).tolist()))  # sides
        want.update((n, len(np.unique(m.lines[m.line_curve == k]))) for k, n in enumerate(names["curve"]))
        want.update((n, 1) for n in captured)
        self.assertEqual(e["cells"], want)
        v = seen["vtu"]
        self.assertEqual(v["points"], len(m.nodes))
        self.assertEqual(v["cell_types"], {"12": len(m.hexes), "9": len(m.quads), "3": len(m.lines),
                                           "1": len(captured)})
        for a in ("owner_dim", "owner_id", "scaled_jacobian", "condition", "edge_ratio"):
            self.assertIn(a, v["cell_arrays"])
        self.assertEqual(sorted(v["point_arrays"]), ["owner_dim", "owner_id"])
        print(f"ParaView: {len(e['blocks'])} blocks, {len(e['side_sets'])} side sets, {len(e['node_sets'])} node sets "
              f"(hexembed: {c['volume']} volumes, {c['surface']} surfaces, {c['curve']} curves + {len(captured)} "
              f"vertices); VTU {v['points']} points, cells {v['cell_types']}")


if __name__ == "__main__":
    PVPYTHON = support.require_program("pvpython")
    support.main()
