#!/usr/bin/env python3
"""msh.py DIR -- read DIR/mesh2d.msh and DIR/mesh3d.msh back with gmsh's
Python API and hold them to the .vtu files and report.json of the same run
(read with VTK), independently of aqmesh's own code:

  * the nodes are the .vtu points, tag = index + 1, bit for bit;
  * every element of the .vtu is in the .msh with tag = index + 1, of the
    matching gmsh type, with the same nodes (2D: in the same order), in the
    physical group of its material (3D) or domain (2D); the counts per
    element type and per physical group are printed;
  * gmsh's own Jacobian determinant is positive at every corner (the apex
    of a pyramid excepted, where it vanishes by construction) and Gauss
    point of every 3D cell and 2D element; gmsh's determinant of a planar
    2D element is unsigned, so 2D elements are also held to a positive
    signed area (counter-clockwise, from gmsh's nodes);
  * 3D: the physical surfaces are report.json's boundary sets in order
    ("top", "bottom", "lateral_DOMAIN"), each face the face of the
    boundary mesh .vtu in the same order (so oriented out of the mesh);
  * 2D: one physical curve "reach_NAME" per reach of rivers.json, whose
    lines join, for each 1D element, the overland nodes of its two river
    nodes in the same domain; for a reach without width every line is an
    edge of the 2D mesh and its nodes sit at the two river nodes.
msh.py --same DIR1 DIR2 -- the .msh files of two runs (one binary, one
ASCII) read back the same: gmsh writes each out again as ASCII and the
results are equal byte for byte.
Exits non-zero on the first failure."""
import json
import os
import sys

import gmsh
import vtk

VTK_TO_GMSH = {12: 5, 13: 6, 14: 7, 10: 4, 5: 2, 9: 3}
GMSH_NAMES = {1: "lines", 2: "triangles", 3: "quadrangles", 4: "tetrahedra", 5: "hexahedra",
              6: "prisms", 7: "pyramids"}


def fail(msg):
    print("msh: FAIL:", msg)
    sys.exit(1)


def read_vtu(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    if g.GetNumberOfPoints() == 0:
        fail(f"{path}: no points read")
    return g


def vtu_cells(g):
    out = []
    for c in range(g.GetNumberOfCells()):
        ids = g.GetCell(c).GetPointIds()
        out.append((g.GetCellType(c), [ids.GetId(k) for k in range(ids.GetNumberOfIds())]))
    return out


def cell_array(g, name):
    a = g.GetCellData().GetArray(name)
    return [int(a.GetTuple1(i)) for i in range(a.GetNumberOfTuples())]


def point_array(g, name):
    a = g.GetPointData().GetArray(name)
    return [int(a.GetTuple1(i)) for i in range(a.GetNumberOfTuples())]


def check_nodes(path, g, dim):
    tags, coords, _ = gmsh.model.mesh.getNodes()
    n = g.GetNumberOfPoints()
    if sorted(tags) != list(range(1, n + 1)):
        fail(f"{path}: node tags are not 1..{n} ({len(tags)} nodes)")
    for k, t in enumerate(tags):
        p = g.GetPoint(int(t) - 1)
        q = coords[3 * k:3 * k + 3]
        if list(p[:dim]) != list(q[:dim]) or (dim == 2 and q[2] != 0.0):
            fail(f"{path}: node {t} at {q}, the .vtu has {p}")
    return n


def group_elements(dim, tag):
    """{gmsh type: [(element tag, [node tags])]} of physical group (dim, tag)."""
    out = {}
    for ent in gmsh.model.getEntitiesForPhysicalGroup(dim, tag):
        types, etags, ntags = gmsh.model.mesh.getElements(dim, ent)
        for t, et, nt in zip(types, etags, ntags):
            nn = len(nt) // max(len(et), 1)
            lst = out.setdefault(t, [])
            lst.extend((int(e), [int(x) for x in nt[k * nn:(k + 1) * nn]]) for k, e in enumerate(et))
    return out


def groups(dim):
    return [(t, gmsh.model.getPhysicalName(dim, t)) for d, t in gmsh.model.getPhysicalGroups(dim)]


def counts(els):
    return ", ".join(f"{len(v)} {GMSH_NAMES[t]}" for t, v in sorted(els.items()))


def check_jacobians(path, dim):
    """Positive determinant at the corners and Gauss points of every element."""
    worst = None
    for t in sorted(set(gmsh.model.mesh.getElementTypes(dim))):
        _, _, _, nn, corners, _ = gmsh.model.mesh.getElementProperties(t)
        if t == 7:  # pyramid: the apex is singular in gmsh's pyramid map
            corners = corners[:12]
        gauss, _ = gmsh.model.mesh.getIntegrationPoints(t, "Gauss2")
        for loc in (corners, gauss):
            _, det, _ = gmsh.model.mesh.getJacobians(t, loc)
            etags, _ = gmsh.model.mesh.getElementsByType(t)
            npts = len(loc) // 3
            for k, v in enumerate(det):
                if not v > 0:
                    fail(f"{path}: element {etags[k // npts]} ({GMSH_NAMES[t]}) has Jacobian {v} "
                         f"at local point {loc[3 * (k % npts):3 * (k % npts) + 3]}")
            worst = min([worst] + list(det)) if worst is not None else min(det)
    print(f"{os.path.basename(path)}: every Jacobian determinant positive (smallest {worst:.6g})")


def check_ccw(path):
    """2D: every element counter-clockwise (shoelace over gmsh's nodes)."""
    tags, coords, _ = gmsh.model.mesh.getNodes()
    xy = {int(t): (coords[3 * k], coords[3 * k + 1]) for k, t in enumerate(tags)}
    for t in (2, 3):
        etags, ntags = gmsh.model.mesh.getElementsByType(t)
        nn = t + 1
        for k, e in enumerate(etags):
            p = [xy[int(v)] for v in ntags[nn * k:nn * (k + 1)]]
            a = sum(p[i][0] * p[(i + 1) % nn][1] - p[(i + 1) % nn][0] * p[i][1] for i in range(nn))
            if not a > 0:
                fail(f"{path}: element {e} is not counter-clockwise (signed area {a / 2})")


def check_cells(path, groups_els, g, key, key_of_group):
    """Every .vtu cell once, in the group of its key, same type and nodes."""
    cells = vtu_cells(g)
    seen = [False] * len(cells)
    for gtag, els in groups_els.items():
        for t, lst in els.items():
            for etag, nodes in lst:
                c = etag - 1
                if not 0 <= c < len(cells) or seen[c]:
                    fail(f"{path}: element tag {etag} out of range or repeated")
                seen[c] = True
                vt, vn = cells[c]
                if VTK_TO_GMSH.get(vt) != t:
                    fail(f"{path}: element {etag} is gmsh type {t}, the .vtu cell is VTK type {vt}")
                same = sorted(nodes) == sorted(v + 1 for v in vn) if t >= 4 else nodes == [v + 1 for v in vn]
                if not same:
                    fail(f"{path}: element {etag} has nodes {nodes}, the .vtu cell {vn}")
                if key_of_group[gtag] != key[c]:
                    fail(f"{path}: element {etag} is in group {gtag}, its .vtu id is {key[c]}")
    if not all(seen):
        fail(f"{path}: .vtu cell {seen.index(False)} missing")


def check3d(out, rep):
    path = os.path.join(out, "mesh3d.msh")
    gmsh.open(path)
    g = read_vtu(os.path.join(out, "mesh3d.vtu"))
    nn = check_nodes(path, g, 3)
    mat = cell_array(g, "MaterialIDs")
    ids = sorted(set(mat))
    vols = groups(3)
    tags = [t for t, _ in vols]
    if tags != (ids if min(ids) > 0 else list(range(1, len(ids) + 1))):
        fail(f"{path}: physical volumes {tags}, materials {ids}")
    key_of, els3 = {}, {}
    for (t, name), m in zip(vols, ids):
        givers = rep["names"]["materials"][str(m)]
        if name != f"material_{m} ({', '.join(givers)})":
            fail(f"{path}: physical volume {t} is named '{name}', report.json: {givers}")
        key_of[t] = m
        els3[t] = group_elements(3, t)
        print(f"mesh3d.msh: physical volume {t} \"{name}\": {counts(els3[t])}")
    check_cells(path, els3, g, mat, key_of)
    surfs = groups(2)
    sets = rep["boundary_sets"]
    want = [s["kind"] if s["kind"] != "lateral" else "lateral_" + s["domain"] for s in sets]
    if [n for _, n in surfs] != want or [t for t, _ in surfs] != list(range(1, len(sets) + 1)):
        fail(f"{path}: physical surfaces {surfs}, boundary sets {want}")
    next_tag = g.GetNumberOfCells() + 1
    for (t, name), s in zip(surfs, sets):
        els = group_elements(2, t)
        b = read_vtu(os.path.join(out, s["file"]))
        bn = point_array(b, "bulk_node_ids")
        faces = [(VTK_TO_GMSH[vt], [bn[v] + 1 for v in vn]) for vt, vn in vtu_cells(b)]
        got = sorted(((et, gt, nodes) for gt, lst in els.items() for et, nodes in lst))
        if [(gt, nodes) for _, gt, nodes in got] != faces:
            fail(f"{path}: physical surface '{name}' differs from {s['file']}")
        if [et for et, _, _ in got] != list(range(next_tag, next_tag + len(got))):
            fail(f"{path}: face tags of '{name}' do not follow on")
        next_tag += len(got)
        print(f"mesh3d.msh: physical surface {t} \"{name}\": {counts(els)}")
    check_jacobians(path, 3)
    print(f"mesh3d.msh: {nn} nodes, {g.GetNumberOfCells()} cells, {next_tag - 1 - g.GetNumberOfCells()} faces")


def expected_lines(reach):
    """Pairs of 2D node tags of a reach, by the rule of aq_msh.h."""
    out = []
    nodes = reach["nodes"]
    for i, j in reach["elements"]:
        first = len(out)
        for a in nodes[i]["overland"]:
            for b in nodes[j]["overland"]:
                pair = [a["node"] + 1, b["node"] + 1]
                if a["domain"] == b["domain"] and pair[0] != pair[1] and pair not in out[first:]:
                    out.append(pair)
    return out


def check_rivers(path, g, base_tag):
    rj = json.load(open(os.path.join(os.path.dirname(path), "rivers.json")))
    curves = groups(1)
    want = ["reach_" + r["name"] for r in rj["reaches"]]
    if [n for _, n in curves[:len(want)]] != want:
        fail(f"{path}: physical curves {curves}, reaches {want}")
    edges = set()
    for _, vn in vtu_cells(g):
        for k in range(len(vn)):
            edges.add(frozenset((vn[k] + 1, vn[(k + 1) % len(vn)] + 1)))
    tag = base_tag
    for (t, name), r in zip(curves, rj["reaches"]):
        els = group_elements(1, t)
        lines = sorted(els.get(1, []))
        if [nodes for _, nodes in lines] != expected_lines(r) or (lines and lines[0][0] != tag):
            fail(f"{path}: physical curve '{name}' has lines {lines[:4]}..., rivers.json gives "
                 f"{expected_lines(r)[:4]}...")
        tag += len(lines)
        if r["width"] == 0:
            for _, nodes in lines:
                if frozenset(nodes) not in edges:
                    fail(f"{path}: line {nodes} of '{name}' is not an edge of the 2D mesh")
        print(f"mesh2d.msh: physical curve {t} \"{name}\": {counts(els)} "
              f"({len(r['elements'])} 1D elements, width {r['width']:g})")
    return tag, len(rj["reaches"])


def model_boundaries(path):
    """[(name, [(x, y) of each chain point])] of a model file."""
    pts, chains = {}, []
    for line in open(path):
        w = line.split("#")[0].split()
        if w and w[0] == "point":
            pts[w[1]] = (float(w[2]), float(w[3]))
        if w and w[0] == "boundary":
            chains.append((w[1], w[4:]))
    return [(name, [pts[i] for i in ids]) for name, ids in chains]


def check_chain(path, name, lines, chain, xy, outline):
    """lines: one path along the outline through the chain's points in order."""
    nbr = {}
    for _, (a, b) in lines:
        if frozenset((a, b)) not in outline:
            fail(f"{path}: line {a}-{b} of '{name}' is not an outline edge of the 2D mesh")
        pa, pb = xy[a], xy[b]
        nbr.setdefault(pa, []).append(pb)
        nbr.setdefault(pb, []).append(pa)
    at, prev, seen, order = chain[0], None, 0, [chain[0]]
    while True:
        nxt = [q for q in nbr.get(at, []) if q != prev]
        if len(nxt) != 1:
            break
        prev, at = at, nxt[0]
        seen += 1
        if at in chain:
            order.append(at)
    if seen != len(lines) or order != chain:
        fail(f"{path}: '{name}' is not one path through its points in order ({seen} of {len(lines)} "
             f"lines walked from the first point, points met {order}, chain {chain})")


def check_boundaries(path, g, curves, tag, rep):
    chains = model_boundaries(rep["model"])
    if [n for _, n in curves] != ["boundary_" + n for n, _ in chains]:
        fail(f"{path}: physical curves {curves} after the reaches, boundaries {[n for n, _ in chains]}")
    xy = {k + 1: tuple(g.GetPoint(k)[:2]) for k in range(g.GetNumberOfPoints())}
    use = {}
    for _, vn in vtu_cells(g):
        for k in range(len(vn)):
            e = frozenset((vn[k] + 1, vn[(k + 1) % len(vn)] + 1))
            use[e] = use.get(e, 0) + 1
    outline = {e for e, n in use.items() if n == 1}
    for (t, name), (_, chain) in zip(curves, chains):
        els = group_elements(1, t)
        lines = sorted(els.get(1, []))
        if not lines or lines[0][0] != tag:
            fail(f"{path}: physical curve '{name}' is empty or its tags do not follow on")
        tag += len(lines)
        check_chain(path, name, lines, chain, xy, outline)
        print(f"mesh2d.msh: physical curve {t} \"{name}\": {counts(els)} along {len(chain)} model points")


def check2d(out, rep):
    path = os.path.join(out, "mesh2d.msh")
    gmsh.open(path)
    g = read_vtu(os.path.join(out, "mesh2d.vtu"))
    nn = check_nodes(path, g, 2)
    dom = cell_array(g, "DomainIDs")
    surfs = groups(2)
    names = rep["names"]["domains"]
    if surfs != [(k + 1, n) for k, n in enumerate(names)]:
        fail(f"{path}: physical surfaces {surfs}, domains {names}")
    els2 = {t: group_elements(2, t) for t, _ in surfs}
    for t, name in surfs:
        print(f"mesh2d.msh: physical surface {t} \"{name}\": {counts(els2[t])}")
    check_cells(path, els2, g, dom, {t: t - 1 for t, _ in surfs})
    tag, nreach = g.GetNumberOfCells() + 1, 0
    if os.path.exists(os.path.join(out, "rivers.json")):
        tag, nreach = check_rivers(path, g, tag)
    check_boundaries(path, g, groups(1)[nreach:], tag, rep)
    check_jacobians(path, 2)
    check_ccw(path)
    print(f"mesh2d.msh: {nn} nodes, {g.GetNumberOfCells()} elements")


def same(a, b):
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("Mesh.Binary", 0)
    for f in ("mesh2d.msh", "mesh3d.msh"):
        text = []
        for d in (a, b):
            gmsh.open(os.path.join(d, f))
            gmsh.write(os.path.join(d, "again_" + f))
            text.append(open(os.path.join(d, "again_" + f), "rb").read())
        if text[0] != text[1]:
            fail(f"{f} of {a} and {b} read back differently")
        print(f"{f}: {a} and {b} read back the same ({len(text[0])} bytes as ASCII)")
    gmsh.finalize()


def main(out):
    rep = json.load(open(os.path.join(out, "report.json")))
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    check2d(out, rep)
    if os.path.exists(os.path.join(out, "mesh3d.vtu")):
        check3d(out, rep)
    elif os.path.exists(os.path.join(out, "mesh3d.msh")):
        fail("mesh3d.msh without mesh3d.vtu")
    gmsh.finalize()


if __name__ == "__main__":
    if sys.argv[1] == "--same":
        same(sys.argv[2], sys.argv[3])
    else:
        main(sys.argv[1])
