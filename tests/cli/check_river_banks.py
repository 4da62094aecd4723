#!/usr/bin/env python3
"""Check the banks of an aqmesh run's rivers with a width against the model
file, not against the run's own river oracle: the centreline from the
file's `point` and `river NAME width W ...` statements, the bank nodes'
coordinates from DIR/mesh2d.vtu as VTK reads it, the mapping from
DIR/rivers.json.

  check_river_banks.py MODEL.aqm DIR

Every overland entry of every 1D node of a width reach, except at the
reach's ends and junctions, must be a bank node:
  - outside the river: no nearer than h (1 - EPS) to the centreline
    polyline (h = W/2);
  - on a bank line: within EPS h of the line of a centreline piece the 1D
    node lies on (either piece at a point), offset by h;
  - no farther than the widest mitre: h / cos(turn / 2) (1 + EPS) from
    the 1D node's piece, turn the reach's sharpest turn;
and the two entries of a node lie on opposite sides of that piece.  The
rule at a turn is thus only "on the offset line of a neighbouring piece
and clear of the river", whatever join the width stage chose (a mitre, or
one point between the two offset feet at a nearly straight turn).  The
check then mutates the mapping (one entry moved to its 1D node's nearest
mesh node, one bank's entry given the other bank's node) and must catch
both, so that it can fail.  Exit 1 with a message on the first failure."""
import json
import math
import os
import sys

import vtk
from vtk.util.numpy_support import vtk_to_numpy

EPS = 1e-6  # relative to h: straight-turn joins are off a line by <= 2.5e-7 h


def fail(msg):
    print("check_river_banks: " + msg)
    sys.exit(1)


def read_model(path):
    pts, rivers = {}, []
    for raw in open(path, encoding="utf-8-sig"):
        t = raw.split("#", 1)[0].split()
        if len(t) >= 4 and t[0] == "point":
            pts[int(t[1])] = (float(t[2]), float(t[3]))
        elif len(t) >= 4 and t[0] == "river" and t[2] == "width" and float(t[3]) > 0:
            rivers.append((t[1], float(t[3]), [int(x) for x in t[4:]]))
    return pts, rivers


def seg_dist(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    t = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / (dx * dx + dy * dy)
    t = min(1.0, max(0.0, t))
    return math.hypot(p[0] - a[0] - t * dx, p[1] - a[1] - t * dy)


def line_offset(p, a, b):
    """Signed distance of p from line a->b (+ left)."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    return (dx * (p[1] - a[1]) - dy * (p[0] - a[0])) / math.hypot(dx, dy)


def pieces_of(node, cl):
    """Centreline pieces (index i: cl[i]-cl[i+1]) the 1D node lies on."""
    out = []
    for i in range(len(cl) - 1):
        d = seg_dist(node, cl[i], cl[i + 1])
        if d <= 1e-9 * (1 + math.hypot(*cl[i])):
            out.append(i)
    return out


def max_turn(cl):
    worst = 0.0
    for i in range(1, len(cl) - 1):
        a = math.atan2(cl[i][1] - cl[i - 1][1], cl[i][0] - cl[i - 1][0])
        b = math.atan2(cl[i + 1][1] - cl[i][1], cl[i + 1][0] - cl[i][0])
        worst = max(worst, abs((b - a + math.pi) % (2 * math.pi) - math.pi))
    return worst


def problems(xy, reaches, model_rivers, pts):
    """The first broken rule, or None."""
    for name, width, ids in model_rivers:
        reach = [r for r in reaches if r["name"] == name]
        if len(reach) != 1:
            return "river %s: %d reaches of that name in rivers.json" % (name, len(reach))
        h = 0.5 * width
        cl = [pts[i] for i in ids]
        far = h / math.cos(0.5 * max_turn(cl)) * (1 + EPS)
        nodes = reach[0]["nodes"]
        for k, n in enumerate(nodes[1:-1], 1):
            if n["junction"]:
                continue
            p1 = (n["x"], n["y"])
            on = pieces_of(p1, cl)
            if not on:
                return "river %s: 1D node %d (%r) is not on the centreline" % (name, k, p1)
            sides = []
            for o in n["overland"]:
                q = xy[o["node"]]
                d = min(seg_dist(q, cl[i], cl[i + 1]) for i in range(len(cl) - 1))
                if d < h * (1 - EPS):
                    return ("river %s: 1D node %d: bank node %d at %r is %.9g from the centreline, "
                            "inside the river (h = %g)" % (name, k, o["node"], q, d, h))
                offs = [line_offset(q, cl[i], cl[i + 1]) for i in on]
                if min(abs(abs(f) - h) for f in offs) > EPS * h:
                    return ("river %s: 1D node %d: bank node %d at %r is off the bank lines of its "
                            "pieces by %.9g (h = %g)" % (name, k, o["node"], q,
                                                         min(abs(abs(f) - h) for f in offs), h))
                if min(abs(f) for f in offs) > far:
                    return "river %s: 1D node %d: bank node %d is farther than the widest mitre" % (
                        name, k, o["node"])
                sides.append(1 if offs[0] > 0 else -1)
            if sorted(sides) != [-1, 1]:
                return "river %s: 1D node %d: entries on sides %r, not one per bank" % (name, k, sides)
    return None


def main():
    model, out = sys.argv[1], sys.argv[2]
    pts, model_rivers = read_model(model)
    if not model_rivers:
        fail("%s has no river with a width" % model)
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(out, "mesh2d.vtu"))
    r.Update()
    xy = [tuple(p[:2]) for p in vtk_to_numpy(r.GetOutput().GetPoints().GetData())]
    reaches = json.load(open(os.path.join(out, "rivers.json")))["reaches"]
    bad = problems(xy, reaches, model_rivers, pts)
    if bad:
        fail(bad)
    nentries = sum(len(n["overland"]) for rc in reaches for n in rc["nodes"])
    # the check must be able to fail: break the mapping two ways
    name, _, ids = model_rivers[0]
    rc = [x for x in reaches if x["name"] == name][0]
    k = next(i for i, n in enumerate(rc["nodes"][1:-1], 1) if not n["junction"])
    n = rc["nodes"][k]
    saved = [dict(o) for o in n["overland"]]
    p1 = (n["x"], n["y"])
    n["overland"][0]["node"] = min(range(len(xy)), key=lambda v: math.hypot(xy[v][0] - p1[0], xy[v][1] - p1[1]))
    if not problems(xy, reaches, model_rivers, pts):
        fail("an entry moved to the mesh node nearest its 1D node went unnoticed")
    n["overland"] = [dict(o) for o in saved]
    n["overland"][0]["node"] = n["overland"][1]["node"]
    if not problems(xy, reaches, model_rivers, pts):
        fail("both banks' entries on one bank went unnoticed")
    print("check_river_banks: %s ok (%d rivers with a width, %d overland entries)" % (
        out, len(model_rivers), nentries))


main()
