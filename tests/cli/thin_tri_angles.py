"""Smallest angle of the triangles of a tri-mode mesh2d.vtu away from the
model's points (issue 20 item 3): every triangle that touches none of the
model file's points must have all its angles >= MIN_DEG.

Independent of aqmesh: the points come from the model file's `point`
lines, the mesh from VTK's reader.  Every model point (a corner of the
input, whatever its angle) must be a mesh node; the triangles touching one
are exempt (a thin wedge's tip triangle is as thin as the wedge).

usage: thin_tri_angles.py MODEL.aqm OUTDIR [MIN_DEG]   (exit 1 on failure)
"""
import math
import sys

import vtk


def model_points(path):
    pts = []
    with open(path) as f:
        for line in f:
            t = line.split('#')[0].split()
            if t and t[0] == 'point':
                pts.append((float(t[2]), float(t[3])))
    return pts


def angles(a, b, c):
    out = []
    for o, u, w in ((a, b, c), (b, c, a), (c, a, b)):
        ux, uy, wx, wy = u[0] - o[0], u[1] - o[1], w[0] - o[0], w[1] - o[1]
        out.append(math.degrees(math.atan2(abs(ux * wy - uy * wx), ux * wx + uy * wy)))
    return out


def main():
    model, outdir = sys.argv[1], sys.argv[2]
    min_deg = float(sys.argv[3]) if len(sys.argv) > 3 else 20.0
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(outdir + '/mesh2d.vtu')
    r.Update()
    g = r.GetOutput()
    xy = [g.GetPoint(i)[:2] for i in range(g.GetNumberOfPoints())]
    # model points as mesh nodes: the nearest node, within a relative 1e-9
    span = max(max(abs(p[0]) for p in xy), max(abs(p[1]) for p in xy), 1.0)
    grid = {}
    for i, p in enumerate(xy):
        grid.setdefault((round(p[0] / span, 7), round(p[1] / span, 7)), []).append(i)
    corners = set()
    for p in model_points(model):
        best = None
        for dx in (-1e-7, 0, 1e-7):
            for dy in (-1e-7, 0, 1e-7):
                for i in grid.get((round(p[0] / span + dx, 7), round(p[1] / span + dy, 7)), []):
                    d = math.hypot(xy[i][0] - p[0], xy[i][1] - p[1])
                    if d <= 1e-9 * span and (best is None or d < best[0]):
                        best = (d, i)
        if best is None:
            print(f"FAIL: model point {p} is no mesh node")
            return 1
        corners.add(best[1])
    ntri = nfree = 0
    worst = (180.0, None)
    for e in range(g.GetNumberOfCells()):
        c = g.GetCell(e)
        if c.GetCellType() != vtk.VTK_TRIANGLE:
            print("FAIL: a cell that is not a triangle (run with --elements tri)")
            return 1
        ids = [c.GetPointId(k) for k in range(3)]
        ntri += 1
        if corners & set(ids):
            continue
        nfree += 1
        a = min(angles(*(xy[i] for i in ids)))
        if a < worst[0]:
            worst = (a, [xy[i] for i in ids])
    print(f"{model}: {ntri} triangles, {nfree} away from the model's points, "
          f"smallest angle there {worst[0]:.2f} deg (want >= {min_deg})")
    if nfree == 0 or worst[0] < min_deg:
        print(f"FAIL: worst triangle {worst[1]}")
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
