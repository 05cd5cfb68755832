"""Run by pvpython (ParaView's Python, offscreen) from test_paraview.py: what ParaView's readers find in an
Exodus II file and a VTU file, printed as one JSON line: the element blocks, side sets and node sets the
Exodus reader offers, the cells of each once loaded, and the VTU's points, cells per VTK type and arrays."""

import json
import sys

from paraview import servermanager
from paraview.simple import ExodusIIReader, XMLUnstructuredGridReader


def exodus(path):
    r = ExodusIIReader(FileName=[path])
    r.UpdatePipelineInformation()
    out = {"blocks": list(r.ElementBlocks.Available), "side_sets": list(r.SideSetArrayStatus.Available),
           "node_sets": list(r.NodeSetArrayStatus.Available)}
    r.ElementBlocks = out["blocks"]
    r.SideSetArrayStatus = out["side_sets"]
    r.NodeSetArrayStatus = out["node_sets"]
    r.UpdatePipeline()
    data = servermanager.Fetch(r)
    cells = {}
    it = data.NewIterator()
    it.InitTraversal()
    while not it.IsDoneWithTraversal():
        cells[it.GetCurrentMetaData().Get(data.NAME())] = it.GetCurrentDataObject().GetNumberOfCells()
        it.GoToNextItem()
    out["cells"] = cells
    return out


def vtu(path):
    r = XMLUnstructuredGridReader(FileName=[path])
    r.UpdatePipeline()
    g = servermanager.Fetch(r)
    types = {}
    for i in range(g.GetNumberOfCells()):
        t = str(g.GetCellType(i))
        types[t] = types.get(t, 0) + 1
    cd, pd = g.GetCellData(), g.GetPointData()
    return {"points": g.GetNumberOfPoints(), "cell_types": types,
            "cell_arrays": [cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())],
            "point_arrays": [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())]}


print(json.dumps({"exodus": exodus(sys.argv[1]), "vtu": vtu(sys.argv[2])}))
