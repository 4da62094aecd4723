"""Smallest angle of the triangles of a tri-mode mesh2d.vtu away from the
model's sharp corners (issue 20 item 3: "a minimum angle >= 20 degrees away
from input corners under 40"): every angle of every triangle must be
>= MIN_DEG, except the angle at a model point whose corner in the
triangle's domain is under SHARP_DEG (40).

Independent of aqmesh: the points come from the model file's `point`
lines, the mesh and its domains (DomainIDs) from VTK's reader, a corner
is the sum of the angles at the point of its domain's triangles.  Every
model point must be a mesh node.  Only the sharp corner's own angle is
exempt (a thin wedge's tip triangle is as thin as the wedge); the other
angles of a triangle at a model point count, and so do all angles at a
model point of a wider corner (the square around a thin wedge meets the
tip at 89 degrees, and its triangles there must not be squashed: the
first rule, which exempted every triangle touching a model point, let a
fix pass that made 1-degree angles there).

With --domain-corners (models whose reaches have a width), the corners
also include every node on a domain's boundary whose corner in that domain
is under SHARP_DEG: the river stage makes the banks and the junction
polygons, whose corners are not in the model file; a boundary node's
corner is the turn of the domain's boundary there, which the boundary
nodes fix, not the triangles.  Model points that are no mesh node (the
centrelines of such reaches, inside their strips) are then skipped.

usage: thin_tri_angles.py [--domain-corners] MODEL.aqm OUTDIR [MIN_DEG]
       (exit 1 on failure)
"""
import math
import sys

import vtk

SHARP_DEG = 40.0  # issue 20: "away from input corners under 40"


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


def domain_boundary_nodes(g, dom):
    """Nodes on an edge that only one triangle of its domain has."""
    count = {}
    for e in range(g.GetNumberOfCells()):
        c = g.GetCell(e)
        ids = [c.GetPointId(k) for k in range(c.GetNumberOfPoints())]
        for k in range(len(ids)):
            key = (min(ids[k], ids[k - 1]), max(ids[k], ids[k - 1]), dom.GetValue(e))
            count[key] = count.get(key, 0) + 1
    return {i for (a, b, d), n in count.items() if n == 1 for i in (a, b)}


def main():
    args = sys.argv[1:]
    domain_corners = '--domain-corners' in args
    args = [a for a in args if a != '--domain-corners']
    model, outdir = args[0], args[1]
    min_deg = float(args[2]) if len(args) > 2 else 20.0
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
        if best is None and domain_corners:
            continue
        if best is None:
            print(f"FAIL: model point {p} is no mesh node")
            return 1
        corners.add(best[1])
    dom = g.GetCellData().GetArray('DomainIDs')
    if dom is None:
        print("FAIL: no DomainIDs in mesh2d.vtu")
        return 1
    tris, corner = [], {}
    if domain_corners:
        corners |= domain_boundary_nodes(g, dom)
    for e in range(g.GetNumberOfCells()):
        c = g.GetCell(e)
        if c.GetCellType() != vtk.VTK_TRIANGLE:
            print("FAIL: a cell that is not a triangle (run with --elements tri)")
            return 1
        ids = [c.GetPointId(k) for k in range(3)]
        an = angles(*(xy[i] for i in ids))
        tris.append((ids, an, dom.GetValue(e)))
        for k in range(3):
            if ids[k] in corners:
                key = (ids[k], dom.GetValue(e))
                corner[key] = corner.get(key, 0.0) + an[k]
    sharp = {key for key, a in corner.items() if a < SHARP_DEG}
    nexempt = 0
    worst = (180.0, None)
    for ids, an, d in tris:
        for k in range(3):
            if (ids[k], d) in sharp:
                nexempt += 1
            elif an[k] < worst[0]:
                worst = (an[k], [xy[i] for i in ids])
    print(f"{model}: {len(tris)} triangles, {nexempt} angles at {len(sharp)} sharp corners "
          f"exempt, smallest other angle {worst[0]:.2f} deg (want >= {min_deg})")
    if not tris or worst[0] < min_deg:
        print(f"FAIL: worst triangle {worst[1]}")
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
