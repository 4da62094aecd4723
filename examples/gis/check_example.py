#!/usr/bin/env python3
"""check_example.py GPKG MESHDIR [LAYER]: how far the mesh of an imported
model lies from the GIS data: for every edge of mesh2d.vtu on a domain
border (the outline or an interface), the distance of its end nodes and of
its midpoint to the nearest segment of the original zone rings; and the
mesh figures of report.json.  Prints one line."""
import json
import os
import sys

import numpy as np
import vtk
from osgeo import ogr

gpkg, mesh = sys.argv[1], sys.argv[2]
layer = sys.argv[3] if len(sys.argv) > 3 else None
ds = ogr.Open(gpkg)
lyr = ds.GetLayerByName(layer) if layer else ds.GetLayer(0)
segs = []
for f in lyr:
    g = f.GetGeometryRef()
    polys = [g] if g.GetGeometryType() in (ogr.wkbPolygon, ogr.wkbPolygon25D) else [g.GetGeometryRef(i) for i in range(g.GetGeometryCount())]
    for p in polys:
        for i in range(p.GetGeometryCount()):
            r = p.GetGeometryRef(i)
            pts = np.array([r.GetPoint_2D(k) for k in range(r.GetPointCount())])
            segs.append(np.hstack([pts[:-1], pts[1:]]))
S = np.vstack(segs)
A, B = S[:, :2], S[:, 2:]
AB = B - A
L2 = np.maximum((AB ** 2).sum(1), 1e-300)


def dist(p):
    u = np.clip(((p - A) * AB).sum(1) / L2, 0, 1)
    return np.sqrt(((A + u[:, None] * AB - p) ** 2).sum(1)).min()


r = vtk.vtkXMLUnstructuredGridReader()
r.SetFileName(os.path.join(mesh, "mesh2d.vtu"))
r.Update()
g = r.GetOutput()
dom = g.GetCellData().GetArray("DomainIDs")
owner = {}
for c in range(g.GetNumberOfCells()):
    cell = g.GetCell(c)
    ids = [cell.GetPointId(k) for k in range(cell.GetNumberOfPoints())]
    for a, b in zip(ids, ids[1:] + ids[:1]):
        owner.setdefault((min(a, b), max(a, b)), set()).add(int(dom.GetValue(c)))
# an edge is on a border when its elements lie in two domains, or it has one element
count = {}
for c in range(g.GetNumberOfCells()):
    cell = g.GetCell(c)
    ids = [cell.GetPointId(k) for k in range(cell.GetNumberOfPoints())]
    for a, b in zip(ids, ids[1:] + ids[:1]):
        count[(min(a, b), max(a, b))] = count.get((min(a, b), max(a, b)), 0) + 1
border = [e for e in owner if count[e] == 1 or len(owner[e]) == 2]
P = lambda i: np.array(g.GetPoint(i)[:2])
dn = max(max(dist(P(a)), dist(P(b))) for a, b in border)
dm = max(dist((P(a) + P(b)) / 2) for a, b in border)
rep = json.load(open(os.path.join(mesh, "report.json")))
sj = min(d["sj_min"] for d in rep["domains"])
tl = sum(d["triangles_left"] for d in rep["domains"])
print("mesh: %d quads, %d triangles left, worst scaled Jacobian %.3f; %d border edges: nodes within "
      "%.3f of the data, edge midpoints within %.3f" % (rep["mesh2d"]["quads"], tl, sj, len(border), dn, dm))
