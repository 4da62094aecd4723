#!/usr/bin/env python3
"""pinch_sweep.py -- the 315 generated pinches of test_quad_floors' family,
meshed by a given aqmesh binary in quad mode, in both feature-size modes.

The models are test_quad_floors.c's pinch_model (a strip of width w and
40 long under a domain 8 wide, spacing graded 0.3 -> 3, the strip's lower
side's third point lifted to gap g under the upper side at share t of its
middle edge, turned by rot degrees): widths 0.3, 0.4, 0.5, 0.7, 1; shares
0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 0.935; gaps 1e-4, 1e-3, 1e-2; turns 30, -40,
150.  Every input corner is at least 90 degrees, so the floors are sj
>= 0.30 for every quad and no quad corner over 165 degrees at a boundary
node.  Per run, measured from mesh2d.vtu (VTK's reader): the worst scaled
Jacobian, the largest corner at a boundary node (an end of an edge in one
element or between two domains); from report.json: safety_net.

  pinch_sweep.py AQMESH OUTDIR [--keep]     prints one line per run, then
                                            the misses and nets per mode
Each run's mesh2d.vtu is kept as OUTDIR/<name>-<mode>.vtu with --keep (to
compare two binaries byte for byte).
"""
import json
import math
import os
import shutil
import subprocess
import sys

import vtk
from vtk.util.numpy_support import vtk_to_numpy

WIDTHS = (0.3, 0.4, 0.5, 0.7, 1.0)
SHARES = (0.2, 0.3, 0.4, 0.5, 0.6, 0.8, 0.935)
GAPS = (1e-4, 1e-3, 1e-2)
TURNS = (30.0, -40.0, 150.0)
SJ_FLOOR = 0.30
MAX_BND_DEG = 165.0


def pinch_model(w, t, g, rot):
    """The text of test_quad_floors.c's pinch_model(w, t, g, rot, 0)."""
    L = (0.0, 40.0 / 3.0, 80.0 / 3.0, 40.0)
    H = (0.3, 1.2, 2.1, 3.0)
    c, s = math.cos(math.radians(rot)), math.sin(math.radians(rot))
    out = ["aqmesh 1"]
    for k in range(12):
        x, y = L[k % 4], (0.0 if k < 4 else w if k < 8 else 8.0)
        if k == 2:
            x, y = L[1] + t * (L[2] - L[1]), w - g
        out.append("point %d %.9f %.9f %s" % (k + 1, c * x - s * y, s * x + c * y, "%g" % H[k % 4]))
    out += ["domain thin material 1", "loop 1 2 3 4 8 7 6 5",
            "domain wide material 2", "loop 5 6 7 8 12 11 10 9"]
    return "\n".join(out) + "\n"


def measure(vtu):
    """(worst sj, largest corner at a boundary node, degrees) of a 2D mesh."""
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(vtu)
    r.Update()
    g = r.GetOutput()
    p = vtk_to_numpy(g.GetPoints().GetData())
    dom = vtk_to_numpy(g.GetCellData().GetArray("DomainIDs"))
    cells = []
    for ci in range(g.GetNumberOfCells()):
        ids = g.GetCell(ci).GetPointIds()
        cells.append([ids.GetId(i) for i in range(ids.GetNumberOfIds())])
    edges = {}
    for ci, q in enumerate(cells):
        for i in range(len(q)):
            edges.setdefault(frozenset((q[i], q[(i + 1) % len(q)])), []).append(ci)
    bnd = set()
    for e, cs in edges.items():
        if len(cs) == 1 or dom[cs[0]] != dom[cs[1]]:
            bnd |= e
    sj, deg = 2.0, 0.0
    for q in cells:
        n = len(q)
        for i in range(n):
            a, b, c = p[q[i - 1]], p[q[i]], p[q[(i + 1) % n]]
            ux, uy, vx, vy = c[0] - b[0], c[1] - b[1], a[0] - b[0], a[1] - b[1]
            cr = ux * vy - uy * vx
            lu, lv = math.hypot(ux, uy), math.hypot(vx, vy)
            sj = min(sj, cr / (lu * lv) if lu > 0 and lv > 0 else -1.0)
            if q[i] in bnd:
                deg = max(deg, math.degrees(math.atan2(cr, ux * vx + uy * vy)) % 360.0)
    return sj, deg


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    exe, out = sys.argv[1], sys.argv[2]
    keep = "--keep" in sys.argv[3:]
    os.makedirs(out, exist_ok=True)
    tally = {}
    for w in WIDTHS:
        for t in SHARES:
            for g in GAPS:
                for rot in TURNS:
                    name = "pinch_w%g_t%g_g%g_r%g" % (w, t, g, rot)
                    model = os.path.join(out, name + ".aqm")
                    with open(model, "w") as f:
                        f.write(pinch_model(w, t, g, rot))
                    for mode, extra in (("fs", []), ("nofs", ["--no-feature-size"])):
                        run = os.path.join(out, "run")
                        shutil.rmtree(run, ignore_errors=True)
                        res = subprocess.run([exe, model, "-o", run, "-q"] + extra,
                                             capture_output=True, text=True)
                        miss = net = 0
                        if res.returncode != 0:
                            line, miss = "FAILED %s" % res.stderr.strip().splitlines()[-1:], 1
                        else:
                            sj, deg = measure(os.path.join(run, "mesh2d.vtu"))
                            rep = json.load(open(os.path.join(run, "report.json")))
                            net = int(any(d.get("safety_net", 0) for d in rep["domains"]))
                            miss = int(sj < SJ_FLOOR or deg > MAX_BND_DEG)
                            line = "sj %.4f bnd %.1f net %d" % (sj, deg, net)
                            if keep:
                                shutil.copy(os.path.join(run, "mesh2d.vtu"),
                                            os.path.join(out, "%s-%s.vtu" % (name, mode)))
                        print("%s %s %s%s" % (name, mode, line, " MISS" if miss else ""), flush=True)
                        m, n = tally.get(mode, (0, 0))
                        tally[mode] = (m + miss, n + net)
    for mode, (m, n) in sorted(tally.items()):
        print("%s: %d misses, %d nets" % (mode, m, n))


if __name__ == "__main__":
    main()
