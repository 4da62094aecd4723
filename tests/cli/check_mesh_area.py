#!/usr/bin/env python3
"""Check an aqmesh 2D mesh against its model file, not against the run's
own report: the model's straight-edged domains and mesh2d.vtu as VTK
reads it.

  check_mesh_area.py MODEL.aqm DIR [--elements quad|tri]

For each domain of MODEL (statements `point`, `domain`, `loop`; a model
with `curve` or a river with a width is refused: its area needs the
curves), the area of its outer loop minus its holes (shoelace, from the
file's coordinates) must equal the summed area of the cells with that
DomainIDs in DIR/mesh2d.vtu, to 1e-9 relative.  Every cell must be the
expected type, counter-clockwise, and (quads) strictly convex; every well
point must be a mesh node.  Exit 1 with a message on the first failure."""
import sys

import vtk
from vtk.util.numpy_support import vtk_to_numpy


def fail(msg):
    print("check_mesh_area: " + msg)
    sys.exit(1)


def read_model(path):
    pts, domains, wells = {}, [], []
    for raw in open(path, encoding="utf-8-sig"):
        t = raw.split("#", 1)[0].split()
        if not t:
            continue
        if t[0] == "point":
            pts[int(t[1])] = (float(t[2]), float(t[3]))
        elif t[0] == "domain":
            domains.append([])
        elif t[0] == "loop":
            domains[-1].append([int(x) for x in t[1:]])
        elif t[0] == "well":
            wells.append(int(t[1]))
        elif t[0] == "curve" or (t[0] == "river" and len(t) > 2 and t[2] == "width"):
            fail("%s: '%s' needs curved or widened areas, not supported here" % (path, t[0]))
    return pts, domains, wells


def shoelace(xy):
    n = len(xy)
    return 0.5 * sum(xy[i][0] * xy[(i + 1) % n][1] - xy[(i + 1) % n][0] * xy[i][1]
                     for i in range(n))


def main():
    model, out = sys.argv[1], sys.argv[2]
    elements = sys.argv[sys.argv.index("--elements") + 1] if "--elements" in sys.argv else "quad"
    pts, domains, wells = read_model(model)
    expected = []
    for loops in domains:
        a = [abs(shoelace([pts[i] for i in lp])) for lp in loops]
        expected.append(a[0] - sum(a[1:]))

    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(out + "/mesh2d.vtu")
    r.Update()
    g = r.GetOutput()
    xy = vtk_to_numpy(g.GetPoints().GetData())[:, :2]
    dom = vtk_to_numpy(g.GetCellData().GetArray("DomainIDs"))
    want = vtk.VTK_QUAD if elements == "quad" else vtk.VTK_TRIANGLE
    got = [0.0] * len(domains)
    for c in range(g.GetNumberOfCells()):
        cell = g.GetCell(c)
        if cell.GetCellType() != want:
            fail("cell %d has VTK type %d, expected %d" % (c, cell.GetCellType(), want))
        ids = [cell.GetPointId(k) for k in range(cell.GetNumberOfPoints())]
        p = [tuple(xy[i]) for i in ids]
        n = len(p)
        for k in range(n):
            a, b, q = p[k], p[(k + 1) % n], p[(k + 2) % n]
            cross = (b[0] - a[0]) * (q[1] - b[1]) - (b[1] - a[1]) * (q[0] - b[0])
            if not cross > 0:
                fail("cell %d is not convex and counter-clockwise at its corner %d: %s" % (c, k, p))
        got[int(dom[c])] += shoelace(p)
    for i, (e, m) in enumerate(zip(expected, got)):
        if abs(m - e) > 1e-9 * abs(e):
            fail("domain %d: the model's area %.12g, the mesh's %.12g" % (i, e, m))
    for w in wells:
        dist = ((xy[:, 0] - pts[w][0]) ** 2 + (xy[:, 1] - pts[w][1]) ** 2).min() ** 0.5
        if dist > 1e-9 * (1.0 + abs(pts[w][0]) + abs(pts[w][1])):
            fail("well %d at %s is not a mesh node (nearest %.3g away)" % (w, pts[w], dist))
    print("check_mesh_area: %d domains, %d cells, areas %s" %
          (len(domains), g.GetNumberOfCells(), ["%.9g" % a for a in got]))


main()
