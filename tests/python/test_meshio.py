"""Independent readers of the four formats hexembed writes (meshio for MSH, Exodus II, INP and VTU; gmsh for
MSH) see the mesh the Python module holds: the same points, the hexes per volume, the quads per surface, the
lines per curve, the vertex points, and the groups named per entity. The model: the bundled two boxes (2
volumes sharing a surface, 13 surfaces, 26 curves, 16 vertices) at 10 cells, final stage."""

import os
import unittest
import warnings

import numpy as np

import hexembed
import support


class Readers(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.m = m = hexembed.mesh(os.path.join(support.SOURCE, "examples", "two_boxes.step"), cells=10)
        assert m.ok
        c = m.entity_counts
        cls.names = m.set_names
        cls.hexes = np.bincount(m.hex_volume, minlength=c["volume"])
        cls.quads = np.bincount(m.quad_surface, minlength=c["surface"])
        cls.lines = np.bincount(m.line_curve, minlength=c["curve"])
        cls.curve_nodes = [len(np.unique(m.lines[m.line_curve == k])) for k in range(c["curve"])]
        # Per group name, how many cells (or nodes, for node sets) the entity owns.
        cls.cells_of = {}
        for kind, counts in (("volume", cls.hexes), ("surface", cls.quads), ("curve", cls.lines),
                             ("vertex", (m.vertex_nodes >= 0).astype(int))):
            cls.cells_of.update(zip(cls.names[kind], counts.tolist()))
        cls.nodes_of = dict(zip(cls.names["curve"], cls.curve_nodes))
        cls.nodes_of.update((n, 1) for n, v in zip(cls.names["vertex"], m.vertex_nodes) if v >= 0)
        cls.dir = support.tempfile.mkdtemp(prefix="hexembed_readers_")
        for f in ("msh", "exo", "inp", "vtu"):
            m.write(os.path.join(cls.dir, "m." + f))

    @classmethod
    def tearDownClass(cls):
        support.shutil.rmtree(cls.dir, ignore_errors=True)

    def read(self, ext):
        meshio = support.require_module(self, "meshio")
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return meshio.read(os.path.join(self.dir, "m." + ext))

    def total(self, mesh, kind):
        return sum(len(c.data) for c in mesh.cells if c.type == kind)

    def assert_points(self, mesh, ordered=True):
        """The file's points are the mesh's nodes (in node order, or as a set where the reader reorders them)."""
        self.assertEqual(len(mesh.points), len(self.m.nodes))
        a, b = np.asarray(mesh.points, dtype=float), np.asarray(self.m.nodes)
        if not ordered:
            a, b = a[np.lexsort(a.T[::-1])], b[np.lexsort(b.T[::-1])]
        self.assertTrue(np.allclose(a, b, rtol=0, atol=1e-12))

    def test_msh(self):
        r = self.read("msh")
        self.assert_points(r, ordered=False)  # meshio lists the points block by block (entity by entity)
        for kind, n in (("hexahedron", len(self.m.hexes)), ("quad", len(self.m.quads)), ("line", len(self.m.lines)),
                        ("vertex", int((self.m.vertex_nodes >= 0).sum()))):
            self.assertEqual(self.total(r, kind), n, kind)
        # MSH keeps the CAD names as they are (the two boxes' volumes are "1" and "2"), "curve_3" style otherwise.
        cad = self.m.names
        want = {(cad[kind][i] or f"{kind}_{i + 1}"): self.cells_of[safe]
                for kind in ("vertex", "curve", "surface", "volume") for i, safe in enumerate(self.names[kind])}
        sizes = {name: sum(len(x) for x in blocks if x is not None) for name, blocks in r.cell_sets.items()
                 if name != "gmsh:bounding_entities"}
        self.assertEqual(sizes, want)

    def test_exodus(self):
        r = self.read("exo")
        self.assert_points(r)
        self.assertEqual([len(c.data) for c in r.cells if c.type == "hexahedron"], self.hexes.tolist())
        self.assertEqual({k: len(v) for k, v in r.point_sets.items()}, self.nodes_of)

    def test_inp(self):
        r = self.read("inp")
        self.assert_points(r)
        self.assertEqual({k: sum(len(x) for x in v) for k, v in r.cell_sets.items()},
                         dict(zip(self.names["volume"], self.hexes.tolist())))
        self.assertEqual({k: len(v) for k, v in r.point_sets.items()}, self.nodes_of)

    def test_vtu(self):
        r = self.read("vtu")
        self.assert_points(r)
        blocks = {c.type: i for i, c in enumerate(r.cells)}
        owner = r.cell_data["owner_id"]
        self.assertEqual(owner[blocks["hexahedron"]].tolist(), self.m.hex_volume.tolist())
        self.assertEqual(owner[blocks["quad"]].tolist(), self.m.quad_surface.tolist())
        self.assertEqual(owner[blocks["line"]].tolist(), self.m.line_curve.tolist())
        self.assertTrue(np.allclose(r.cell_data["scaled_jacobian"][blocks["hexahedron"]], self.m.scaled_jacobian))

    def test_gmsh(self):
        gmsh = support.require_module(self, "gmsh")
        gmsh.initialize(["gmsh"], readConfigFiles=False)
        self.addCleanup(gmsh.finalize)
        gmsh.option.setNumber("General.Terminal", 0)
        gmsh.open(os.path.join(self.dir, "m.msh"))
        c = self.m.entity_counts
        self.assertEqual([len(gmsh.model.getEntities(d)) for d in range(4)],
                         [c["vertex"], c["curve"], c["surface"], c["volume"]])
        for dim, tag in gmsh.model.getEntities(3):
            types, elements, _ = gmsh.model.mesh.getElements(dim, tag)
            self.assertEqual(list(types), [5])  # hexahedra
            self.assertEqual(len(elements[0]), self.hexes[tag - 1])
        self.assertEqual(len(gmsh.model.getPhysicalGroups()), sum(c.values()))


if __name__ == "__main__":
    support.main()
