"""hexembed: all-hexahedral meshes of CAD models in which every B-Rep vertex, curve, surface and volume
owns its own nodes, lines, quads and hexes (feature embedding in a Cartesian grid).

    import hexembed
    m = hexembed.mesh("part.step", cells=20)       # keyword options as `hexembed mesh` has them
    print(m.ok, m.hexes.shape, m.quality["min_scaled_jacobian"])
    m.write("part.exo"); m.write("part.inp", inp_element="C3D8I", inp_surface_nodes=True)
    mm = m.to_meshio()                               # needs meshio (not a dependency of hexembed)

Errors: ValueError (bad input or options), OSError (a file that cannot be read or written),
TopologyError, ResourceError, Cancelled and MeshingFailed (RuntimeError subclasses), each with the
one-line message the command line prints.
"""

import inspect as _inspect

from . import _hexembed
from ._hexembed import (Cancelled, MeshingFailed, MeshResult, ResourceError, TopologyError,
                        __version__, option_defaults)

__all__ = ["mesh", "option_defaults", "MeshResult", "Cancelled", "MeshingFailed", "ResourceError",
           "TopologyError", "__version__"]

for _e in (Cancelled, MeshingFailed, ResourceError, TopologyError):
    _e.__module__ = __name__


def mesh(path, **options):
    return _hexembed.mesh(path, **options)


mesh.__doc__ = _hexembed.mesh.__doc__
# The signature help() shows, from the one table of options in the extension (python/keywords.cpp).
mesh.__signature__ = _inspect.Signature(
    [_inspect.Parameter("path", _inspect.Parameter.POSITIONAL_OR_KEYWORD),
     _inspect.Parameter("progress", _inspect.Parameter.KEYWORD_ONLY, default=None),
     _inspect.Parameter("threads", _inspect.Parameter.KEYWORD_ONLY, default=None)] +
    [_inspect.Parameter(name, _inspect.Parameter.KEYWORD_ONLY, default=value)
     for name, value in option_defaults().items()])

_KINDS = ("vertex", "curve", "surface", "volume")


def _to_meshio(self):
    """The mesh as a meshio.Mesh: cell blocks hexahedron, quad, line and vertex (one per captured B-Rep
    vertex), cell data "owner_id" (the B-Rep entity of each cell), point data "owner_dim" and "owner_id",
    and a cell set per entity named as in the files (set_names; a name used by an entity of a lower
    dimension gets "_<kind>" appended). Imports meshio here: meshio is not needed otherwise."""
    import meshio
    import numpy as np

    vertex_ids = np.flatnonzero(self.vertex_nodes >= 0).astype(np.int32)
    blocks = [("hexahedron", self.hexes, self.hex_volume, "volume"),
              ("quad", self.quads, self.quad_surface, "surface"),
              ("line", self.lines, self.line_curve, "curve"),
              ("vertex", self.vertex_nodes[vertex_ids].reshape(-1, 1), vertex_ids, "vertex")]
    cell_sets = {}
    names = self.set_names
    for kind in _KINDS:  # lower dimensions first: they keep their names on a clash
        owner_block = next(i for i, b in enumerate(blocks) if b[3] == kind)
        owner = blocks[owner_block][2]
        for entity, name in enumerate(names[kind]):
            key = name if name not in cell_sets else f"{name}_{kind}"
            cell_sets[key] = [np.flatnonzero(owner == entity) if i == owner_block else np.zeros(0, dtype=np.int64)
                              for i in range(len(blocks))]
    owner = np.asarray(self.node_owner)
    return meshio.Mesh(np.asarray(self.nodes), [(b[0], np.asarray(b[1])) for b in blocks],
                       point_data={"owner_dim": owner[:, 0], "owner_id": owner[:, 1]},
                       cell_data={"owner_id": [np.asarray(b[2]) for b in blocks]},
                       cell_sets=cell_sets)


MeshResult.to_meshio = _to_meshio
