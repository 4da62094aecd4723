#!/usr/bin/env python3
"""boundary_sets.py DIR -- check the 3D outputs of an aqmesh run with VTK,
independently of aqmesh's own code:

  * mesh3d.vtu: cell data MaterialIDs, DomainIDs, LayerIDs, SublayerIDs
    (Int32) and point data ReachIDs, WellIDs (Int32, -1 or an id that
    report.json names);
  * the boundary meshes listed in report.json ("boundary_sets") together
    cover VTK's own outer surface of mesh3d.vtu (vtkGeometryFilter) exactly
    once: the same faces, and areas that add up to the surface's area;
  * in every boundary mesh, bulk_node_ids (point data), bulk_element_ids
    and bulk_face_ids (cell data) are UInt64 (what OpenGeoSys reads), each
    face's nodes are the nodes of face bulk_face_ids of cell
    bulk_element_ids in OpenGeoSys's face tables, and its normal points out
    of that cell; top faces point up, bottom faces down, lateral faces
    sideways.
Prints the counts; exits non-zero on the first failure."""
import json
import os
import sys

import vtk


def vtk_to_list(a):
    """The values of a VTK array (no numpy needed)."""
    nc = a.GetNumberOfComponents()
    if nc == 1:
        return [a.GetTuple1(i) if a.GetDataType() in (vtk.VTK_DOUBLE, vtk.VTK_FLOAT) else int(a.GetTuple1(i))
                for i in range(a.GetNumberOfTuples())]
    return [a.GetTuple(i) for i in range(a.GetNumberOfTuples())]

# OpenGeoSys MeshLib face tables (HexRule8, PrismRule6, PyramidRule5,
# TetRule4), in OpenGeoSys's local node numbers; its prism nodes 0-2 are
# VTK wedge nodes 3-5 and the other way round (VtkMeshConverter).
OGS = {
    12: [[0, 3, 2, 1], [0, 1, 5, 4], [1, 2, 6, 5], [2, 3, 7, 6], [3, 0, 4, 7], [4, 5, 6, 7]],
    13: [[0, 2, 1], [0, 1, 4, 3], [1, 2, 5, 4], [2, 0, 3, 5], [3, 4, 5]],
    14: [[0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4], [0, 3, 2, 1]],
    10: [[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
}
PRISM_TO_VTK = [3, 4, 5, 0, 1, 2]


def fail(msg):
    print("boundary_sets: FAIL:", msg)
    sys.exit(1)


def read(path):
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    g = r.GetOutput()
    if g.GetNumberOfPoints() == 0:
        fail(f"{path}: no points read")
    return g


def array(attr, name, vtk_type, path):
    a = attr.GetArray(name)
    if a is None:
        fail(f"{path}: no array {name}")
    if a.GetDataTypeAsString() != vtk_type and a.GetDataType() != getattr(vtk, vtk_type):
        fail(f"{path}: {name} is {a.GetDataTypeAsString()}, not {vtk_type}")
    return vtk_to_list(a)


def cell_nodes(g, c):
    ids = g.GetCell(c).GetPointIds()
    return [ids.GetId(k) for k in range(ids.GetNumberOfIds())]


def ogs_face(g, c, f):
    t = g.GetCellType(c)
    nodes = cell_nodes(g, c)
    if t not in OGS or f >= len(OGS[t]):
        fail(f"cell {c} of type {t} has no face {f}")
    loc = OGS[t][f]
    if t == 13:
        loc = [PRISM_TO_VTK[k] for k in loc]
    return [nodes[k] for k in loc]


def normal(pts, ids):
    """Area vector (Newell) of a polygon."""
    n = [0.0, 0.0, 0.0]
    o = pts[ids[0]]
    for j in range(1, len(ids) - 1):
        a = [pts[ids[j]][k] - o[k] for k in range(3)]
        b = [pts[ids[j + 1]][k] - o[k] for k in range(3)]
        n[0] += 0.5 * (a[1] * b[2] - a[2] * b[1])
        n[1] += 0.5 * (a[2] * b[0] - a[0] * b[2])
        n[2] += 0.5 * (a[0] * b[1] - a[1] * b[0])
    return n


def area(g):
    f = vtk.vtkCellSizeFilter()
    f.SetInputData(g)
    f.SetComputeArea(True)
    f.SetComputeSum(True)
    f.Update()
    return f.GetOutput().GetFieldData().GetArray("Area").GetTuple1(0)


def main(out):
    rep = json.load(open(os.path.join(out, "report.json")))
    m = read(os.path.join(out, "mesh3d.vtu"))
    for name in ("MaterialIDs", "DomainIDs", "LayerIDs", "SublayerIDs"):
        array(m.GetCellData(), name, "VTK_INT", "mesh3d.vtu")
    names = rep["names"]
    for name, key in (("ReachIDs", "reaches"), ("WellIDs", "wells")):
        a = array(m.GetPointData(), name, "VTK_INT", "mesh3d.vtu")
        bad = [v for v in set(a) if v != -1 and not 0 <= v < len(names[key])]
        if bad:
            fail(f"{name} has ids {bad[:5]} that report.json does not name")
        print(f"mesh3d.vtu: {name}: {sum(1 for v in a if v >= 0)} nodes marked")
    mats = set(array(m.GetCellData(), "MaterialIDs", "VTK_INT", "mesh3d.vtu"))
    if not mats <= {int(k) for k in names["materials"]}:
        fail(f"materials {sorted(mats)} not all named in report.json")

    # VTK's outer surface of the 3D mesh, keyed by sorted original node ids
    gf = vtk.vtkGeometryFilter()
    gf.SetInputData(m)
    gf.PassThroughPointIdsOn()
    gf.Update()
    surf = gf.GetOutput()
    orig = vtk_to_list(surf.GetPointData().GetArray(gf.GetOriginalPointIdsName()))
    want = {}
    for c in range(surf.GetNumberOfCells()):
        ids = surf.GetCell(c).GetPointIds()
        key = tuple(sorted(int(orig[ids.GetId(k)]) for k in range(ids.GetNumberOfIds())))
        want[key] = want.get(key, 0) + 1
    surf_area = area(surf)

    pts = vtk_to_list(m.GetPoints().GetData())
    got, total_area = {}, 0.0
    for s in rep["boundary_sets"]:
        path = os.path.join(out, s["file"])
        b = read(path)
        bn = array(b.GetPointData(), "bulk_node_ids", "VTK_UNSIGNED_LONG_LONG", path)
        be = array(b.GetCellData(), "bulk_element_ids", "VTK_UNSIGNED_LONG_LONG", path)
        bf = array(b.GetCellData(), "bulk_face_ids", "VTK_UNSIGNED_LONG_LONG", path)
        if b.GetNumberOfCells() != s["faces"]:
            fail(f"{path}: {b.GetNumberOfCells()} faces, report.json says {s['faces']}")
        for k in range(b.GetNumberOfCells()):
            t = b.GetCellType(k)
            if t not in (vtk.VTK_TRIANGLE, vtk.VTK_QUAD):
                fail(f"{path}: face {k} has type {t}")
            face = [int(bn[v]) for v in cell_nodes(b, k)]
            ref = ogs_face(m, int(be[k]), int(bf[k]))
            if face != ref:
                fail(f"{path}: face {k} {face} is not face {bf[k]} {ref} of cell {be[k]}")
            key = tuple(sorted(face))
            got[key] = got.get(key, 0) + 1
            n = normal(pts, face)
            c = cell_nodes(m, int(be[k]))
            cc = [sum(pts[v][i] for v in c) / len(c) for i in range(3)]
            fc = [sum(pts[v][i] for v in face) / len(face) for i in range(3)]
            if sum(n[i] * (fc[i] - cc[i]) for i in range(3)) <= 0:
                fail(f"{path}: face {k} points into cell {be[k]}")
            horiz = (n[0] ** 2 + n[1] ** 2) ** 0.5
            if s["kind"] == "top" and not n[2] > horiz:
                fail(f"{path}: face {k} of the top does not face up: {n}")
            if s["kind"] == "bottom" and not -n[2] > horiz:
                fail(f"{path}: face {k} of the bottom does not face down: {n}")
            if s["kind"] == "lateral" and abs(n[2]) > 1e-9 * (horiz + abs(n[2])):
                fail(f"{path}: lateral face {k} is not vertical: {n}")
        a = area(b)
        if abs(a - s["area"]) > 1e-9 * a:
            fail(f"{path}: VTK's area {a} differs from report.json's {s['area']}")
        total_area += a
        print(f"{s['file']}: {b.GetNumberOfCells()} faces, {b.GetNumberOfPoints()} nodes, area {a:.10g}")
    if got != want:
        missing = [k for k in want if got.get(k, 0) != want[k]][:3]
        extra = [k for k in got if want.get(k, 0) != got[k]][:3]
        fail(f"boundary meshes differ from VTK's surface: missing {missing}, extra {extra} "
             f"({sum(got.values())} faces against {sum(want.values())})")
    if abs(total_area - surf_area) > 1e-9 * surf_area:
        fail(f"areas add up to {total_area}, VTK's surface has {surf_area}")
    print(f"boundary meshes: {sum(got.values())} faces cover VTK's surface of mesh3d.vtu "
          f"once, area {total_area:.12g} (surface {surf_area:.12g})")


if __name__ == "__main__":
    main(sys.argv[1])
