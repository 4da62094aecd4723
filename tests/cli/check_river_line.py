#!/usr/bin/env python3
"""Check the 1D nodes of an aqmesh run's width-0 rivers against the model
file and the mesh as VTK reads it, not against the run's own river oracle:
the reach polylines from the file's `point` and `river NAME ...`
statements (straight edges only), the nodes and cells from DIR/mesh2d.vtu,
the mapping from DIR/rivers.json.

  check_river_line.py MODEL.aqm DIR

For every width-0 reach:
  - the mesh nodes lying on its polyline (within EPS of the model's size)
    are, position for position, exactly its 1D nodes, in order along the
    polyline: a mesh node the quad stage added on a river edge (the
    safety net's middles) is a 1D node too, and the 1D network has no
    node the mesh lacks;
  - every overland entry is a mesh node at its 1D node's position, used
    by a cell of the entry's domain;
  - with `option river-nodes split`, the two banks are apart: at an inner
    1D node the entries are different mesh nodes, and no mesh node at an
    inner 1D node's position is used by cells of two domains.
The check then mutates the mapping (one inner 1D node dropped, one split
entry given the other bank's node) and must catch both, so that it can
fail.  Exit 1 with a message on the first failure."""
import copy
import json
import math
import os
import sys

import vtk
from vtk.util.numpy_support import vtk_to_numpy

EPS = 1e-9  # relative to the model's bounding box diagonal


class Bad(Exception):
    pass


def read_model(path):
    pts, rivers, split, names = {}, [], False, []
    for line in open(path):
        w = line.split("#")[0].split()
        if not w:
            continue
        if w[0] == "point":
            pts[w[1]] = (float(w[2]), float(w[3]))
        elif w[0] == "river":
            rest = w[2:]
            width = 0.0
            if rest and rest[0] == "width":
                width = float(rest[1])
                rest = rest[2:]
            rivers.append((w[1], width, rest))
        elif w[0] == "domain":
            names.append(w[1])
        elif w[0] == "option" and len(w) >= 3 and w[1] == "river-nodes":
            split = w[2] == "split"
    return pts, rivers, split, names


def read_mesh(out):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(out, "mesh2d.vtu"))
    r.Update()
    g = r.GetOutput()
    xy = vtk_to_numpy(g.GetPoints().GetData())[:, :2]
    dom = vtk_to_numpy(g.GetCellData().GetArray("DomainIDs"))  # file order, from 0
    cells = [[g.GetCell(c).GetPointId(k) for k in range(g.GetCell(c).GetNumberOfPoints())]
             for c in range(g.GetNumberOfCells())]
    return xy, cells, dom


def along(poly, p, tol):
    """Arc length of p along poly if p lies on it (within tol), else None."""
    s = 0.0
    for (ax, ay), (bx, by) in zip(poly, poly[1:]):
        dx, dy = bx - ax, by - ay
        L = math.hypot(dx, dy)
        t = ((p[0] - ax) * dx + (p[1] - ay) * dy) / (L * L)
        if -1e-12 <= t <= 1 + 1e-12:
            d = abs((p[0] - ax) * dy - (p[1] - ay) * dx) / L
            if d <= tol:
                return s + t * L
        s += L
    return None


def check(model, rv, xy, cells, dom, names):
    pts, rivers, split, _ = model
    allp = list(pts.values())
    diag = math.hypot(max(p[0] for p in allp) - min(p[0] for p in allp),
                      max(p[1] for p in allp) - min(p[1] for p in allp))
    tol = EPS * diag
    users = {}
    for c, cell in enumerate(cells):
        for v in cell:
            users.setdefault(v, set()).add(names[int(dom[c])])
    reaches = {r["name"]: r for r in rv["reaches"]}
    nchecked = 0
    for name, width, ids in rivers:
        if width > 0:
            continue
        poly = [pts[i] for i in ids]
        r = reaches.get(name)
        if r is None:
            raise Bad(f"reach {name} missing from rivers.json")
        on = {}
        for v in range(len(xy)):
            s = along(poly, xy[v], tol)
            if s is not None:
                on.setdefault(round(s / tol), []).append(v)
        mesh_s = sorted(on)
        node_s = []
        for k, n in enumerate(r["nodes"]):
            s = along(poly, (n["x"], n["y"]), tol)
            if s is None:
                raise Bad(f"reach {name}: 1D node {k} is off the polyline")
            node_s.append(round(s / tol))
            for e in n["overland"]:
                v = e["node"]
                if math.hypot(xy[v][0] - n["x"], xy[v][1] - n["y"]) > tol:
                    raise Bad(f"reach {name}: 1D node {k}: entry {v} is not at the node")
                if e["domain"] not in users.get(v, ()):
                    raise Bad(f"reach {name}: 1D node {k}: no cell of {e['domain']} uses {v}")
            inner = 0 < k < len(r["nodes"]) - 1
            if split and inner:
                nodes = [e["node"] for e in n["overland"]]
                if len(set(nodes)) != len(nodes) or len(nodes) < 2:
                    raise Bad(f"reach {name}: 1D node {k}: the banks share a mesh node")
        if node_s != sorted(node_s) and node_s != sorted(node_s, reverse=True):
            raise Bad(f"reach {name}: the 1D nodes are not in order along the polyline")
        if sorted(set(node_s)) != [s for s in mesh_s if min(node_s) <= s <= max(node_s)]:
            raise Bad(f"reach {name}: {len(set(node_s))} 1D nodes, but {len(mesh_s)} mesh "
                      "positions on the polyline")
        if split:
            for s in mesh_s:
                if s in (min(node_s), max(node_s)):
                    continue
                for v in on[s]:
                    if len(users.get(v, ())) > 1:
                        raise Bad(f"reach {name}: mesh node {v} on the river joins two domains")
        nchecked += len(r["nodes"])
    return nchecked


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        sys.exit(2)
    model = read_model(sys.argv[1])
    rv = json.load(open(os.path.join(sys.argv[2], "rivers.json")))
    xy, cells, dom = read_mesh(sys.argv[2])
    names = model[3]
    try:
        n = check(model, rv, xy, cells, dom, names)
    except Bad as e:
        print("check_river_line: " + str(e))
        sys.exit(1)
    if n == 0:
        print("check_river_line: no width-0 reach to check")
        sys.exit(1)
    # mutations: each must be caught
    for what in ("drop", "bank"):
        m = copy.deepcopy(rv)
        r = next(r for r in m["reaches"] if r["width"] == 0 and len(r["nodes"]) > 2)
        if what == "drop":
            del r["nodes"][len(r["nodes"]) // 2]
        else:
            if not model[2]:
                continue
            ov = r["nodes"][len(r["nodes"]) // 2]["overland"]
            ov[1]["node"] = ov[0]["node"]
        try:
            check(model, m, xy, cells, dom, names)
        except Bad:
            continue
        print(f"check_river_line: the '{what}' mutation was not caught")
        sys.exit(1)
    print(f"check_river_line: {sys.argv[2]} ok ({n} 1D nodes of width-0 reaches)")


if __name__ == "__main__":
    main()
