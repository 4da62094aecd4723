#!/usr/bin/env python3
"""import_gis.py AQMESH OUTDIR [CASE ...]: `aqmesh import` on GIS fixtures
made here with GDAL (osgeo.ogr, from WKT), each imported model meshed with
the normal `aqmesh` run.

Every accepted fixture is checked against its own data, not against the
importer's intermediate results: the written .aqm is parsed here (points,
loops, rivers, wells, boundaries), its shared borders must be interface
edges (each used by exactly two domains), report.json must show zero
triangles left in every domain, and the mesh boundary (mesh2d.vtu, read
with VTK) must lie within the simplification tolerance of the original
border.  Refused fixtures must name the feature id and a location.
"""
import json
import math
import os
import resource
import subprocess
import sys
import time

from osgeo import ogr, osr

AQ, OUT = sys.argv[1], sys.argv[2]
ONLY = sys.argv[3:]
os.makedirs(OUT, exist_ok=True)
for _f in os.listdir(OUT):  # fixtures of an earlier run
    if _f.endswith(".gpkg"):
        os.remove(os.path.join(OUT, _f))
ogr.UseExceptions()
osr.UseExceptions()
FAILED = []


def layer_file(path, name, gtype, feats, epsg=32633, fields=()):
    """A one-layer GeoPackage: feats = [(wkt, {field: value})]."""
    drv = ogr.GetDriverByName("GPKG")
    if os.path.exists(path):
        ds = ogr.Open(path, 1)
    else:
        ds = drv.CreateDataSource(path)
    srs = None
    if epsg:
        srs = osr.SpatialReference()
        srs.ImportFromEPSG(epsg)
        srs.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    lyr = ds.CreateLayer(name, srs, gtype)
    for fname, ftype in fields:
        lyr.CreateField(ogr.FieldDefn(fname, ftype))
    for wkt, attrs in feats:
        f = ogr.Feature(lyr.GetLayerDefn())
        f.SetGeometry(ogr.CreateGeometryFromWkt(wkt))
        for k, v in attrs.items():
            f.SetField(k, v)
        lyr.CreateFeature(f)
    ds = None
    return path


def poly(*rings):
    return "POLYGON(" + ",".join("(" + ",".join("%.10g %.10g" % p for p in r + [r[0]]) + ")"
                                 for r in rings) + ")"


def line(pts):
    return "LINESTRING(" + ",".join("%.10g %.10g" % p for p in pts) + ")"


def run(args):
    """Exit code, stderr and the CPU seconds (user + system) the program
    took: CPU time, not wall time, so that a loaded machine (CI runs the
    tests two at a time) does not fail the import's time limit."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    p = subprocess.run([AQ] + args, capture_output=True, text=True)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    return p.returncode, p.stderr, cpu


def parse_aqm(path):
    m = {"points": {}, "domains": [], "rivers": [], "wells": [], "boundaries": [], "curves": [],
         "crs": None}
    for ln in open(path):
        t = ln.split("#")[0].split()
        if not t:
            continue
        if t[0] == "point":
            m["points"][int(t[1])] = (float(t[2]), float(t[3]), float(t[4]))
        elif t[0] == "domain":
            m["domains"].append({"name": t[1], "material": int(t[3]), "loops": []})
        elif t[0] == "loop":
            m["domains"][-1]["loops"].append([int(x) for x in t[1:]])
        elif t[0] == "river":
            w = float(t[3]) if t[2] == "width" else 0
            m["rivers"].append((t[1], w, [int(x) for x in t[(4 if w else 2):]]))
        elif t[0] == "well":
            m["wells"].append(int(t[1]))
        elif t[0] == "boundary":
            m["boundaries"].append((t[1], float(t[3]), [int(x) for x in t[4:]]))
        elif t[0] == "curve":
            m["curves"].append([int(x) for x in t[1:]])
        elif t[0] == "crs":
            m["crs"] = ln.split(None, 1)[1].strip()
    return m


def edge_uses(m):
    uses = {}
    for dom in m["domains"]:
        for lp in dom["loops"]:
            for a, b in zip(lp, lp[1:] + lp[:1]):
                k = (min(a, b), max(a, b))
                uses[k] = uses.get(k, 0) + 1
    return uses


def seg_dist(p, a, b):
    dx, dy = b[0] - a[0], b[1] - a[1]
    l2 = dx * dx + dy * dy
    s = 0 if l2 == 0 else max(0, min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2))
    return math.hypot(p[0] - a[0] - s * dx, p[1] - a[1] - s * dy)


def dist_polyline(p, pl):
    return min(seg_dist(p, a, b) for a, b in zip(pl, pl[1:]))


def mesh(model, name):
    """Mesh with the normal run; return (report, mesh2d grid)."""
    out = os.path.join(OUT, name + "_mesh")
    rc, err, _ = run([model, "-o", out, "--quiet"])
    check(rc == 0, name, "aqmesh on the imported model failed: " + err)
    if rc:
        return None, None
    rep = json.load(open(os.path.join(out, "report.json")))
    for d in rep["domains"]:
        check(d["triangles_left"] == 0, name, "domain %s: %d triangles left" % (d["name"], d["triangles_left"]))
    import vtk
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(os.path.join(out, "mesh2d.vtu"))
    r.Update()
    return rep, r.GetOutput()


def mesh_edges_between(grid, doms):
    """Edges of the 2D mesh whose two elements lie in domains doms[0] and doms[1]
    (doms[1] None: outline edges of doms[0])."""
    dom = grid.GetCellData().GetArray("DomainIDs")
    owner = {}
    for c in range(grid.GetNumberOfCells()):
        cell = grid.GetCell(c)
        ids = [cell.GetPointId(k) for k in range(cell.GetNumberOfPoints())]
        for a, b in zip(ids, ids[1:] + ids[:1]):
            owner.setdefault((min(a, b), max(a, b)), []).append(int(dom.GetValue(c)))
    out = []
    for (a, b), o in owner.items():
        if (doms[1] is None and o == [doms[0]]) or sorted(o) == sorted(doms):
            out.append((grid.GetPoint(a)[:2], grid.GetPoint(b)[:2]))
    return out


def check(ok, name, msg):
    if not ok:
        FAILED.append("%s: %s" % (name, msg))
        print("FAIL %s: %s" % (name, msg))


def imp(name, zones, extra=(), expect_ok=True, want=(), model=None):
    model = model or os.path.join(OUT, name + ".aqm")
    if os.path.exists(model):
        os.remove(model)
    rc, err, secs = run(["import", zones, "-o", model] + list(extra))
    if expect_ok:
        check(rc == 0, name, "import failed: " + err)
    else:
        check(rc == 1, name, "import should be refused, rc %d: %s" % (rc, err))
        check(not os.path.exists(model), name, "a refused import wrote the model")
        msg = err.split("error:", 1)[-1]  # not the file name
        for w in want:
            check(w in msg, name, "message lacks %r: %s" % (w, err))
    return model, err, secs


def square(x0, y0, x1, y1):
    return [(x0, y0), (x1, y0), (x1, y1), (x0, y1)]


def two_squares(name, dx=0.0, left_extra=((100, 25), (100, 50)), right_extra=((100, 30), (100, 70))):
    """A = [0,100]^2 with its own vertices on x = 100, B = [100,200]x[0,100]
    shifted by dx in x, with other vertices on its left side."""
    a = [(0, 0), (100, 0)] + list(left_extra) + [(100, 100), (0, 100)]
    b = [(100 + dx, 0), (200, 0), (200, 100), (100 + dx, 100)] + [(x + dx, y) for x, y in sorted(right_extra, key=lambda p: -p[1])]
    path = os.path.join(OUT, name + ".gpkg")
    if os.path.exists(path):
        os.remove(path)
    return layer_file(path, "zones", ogr.wkbPolygon,
                      [(poly(a), {"mat": 1, "name": "A"}), (poly(b), {"mat": 2, "name": "B"})],
                      fields=(("mat", ogr.OFTInteger), ("name", ogr.OFTString)))


ZOPT = ["--material-field", "mat", "--name-field", "name", "--spacing", "10"]


def case_shared_border():
    z = two_squares("shared")
    model, err, _ = imp("shared", z, ZOPT)
    m = parse_aqm(model)
    uses = edge_uses(m)
    inter = [k for k, n in uses.items() if n == 2]
    ys = sorted(m["points"][i][1] for k in inter for i in k)
    check(len(m["domains"]) == 2 and m["domains"][1]["material"] == 2, "shared", "domains %r" % m["domains"])
    check(inter and min(ys) == 0 and max(ys) == 100, "shared", "the shared border is not one interface chain: %r" % inter)
    check(m["crs"] == "EPSG:32633", "shared", "crs %r" % m["crs"])
    rep, grid = mesh(model, "shared")
    if grid:
        e = mesh_edges_between(grid, (0, 1))
        worst = max(abs(p[0] - 100) for ab in e for p in ab)
        check(e and worst < 1e-6, "shared", "interface of the mesh off x = 100 by %g" % worst)


def case_gap_overlap():
    for name, dx, ok, word in (("gap_small", 0.05, True, ""), ("gap_big", 2.0, False, "gap"),
                               ("overlap_small", -0.05, True, ""), ("overlap_big", -2.0, False, "overlap")):
        z = two_squares(name, dx)
        model, err, _ = imp(name, z, ZOPT + ["--snap", "0.1"], ok, want=(word, "feature") if not ok else ())
        if ok:
            m = parse_aqm(model)
            check(sum(1 for n in edge_uses(m).values() if n == 2) >= 1, name, "no interface after snapping")
            mesh(model, name)
        else:
            check(any(c.isdigit() for c in err.split("near")[-1] + err.split(" at ")[-1]), name,
                  "no location in: " + err)


def case_hole_filled():
    path = os.path.join(OUT, "hole.gpkg")
    if os.path.exists(path):
        os.remove(path)
    outer = square(0, 0, 100, 100)
    hole = list(reversed(square(40, 40, 60, 60)))
    mp = "MULTIPOLYGON((" + poly(outer, hole)[8:-1] + "),(" + poly(square(150, 0, 200, 50))[8:-1] + "))"
    layer_file(path, "zones", ogr.wkbUnknown,
               [(mp, {"mat": 1}), (poly(square(40, 40, 60, 60)), {"mat": 2})],
               fields=(("mat", ogr.OFTInteger),))
    model, err, _ = imp("hole", path, ["--material-field", "mat", "--spacing", "5"])
    m = parse_aqm(model)
    mats = [d["material"] for d in m["domains"]]
    check(mats == [1, 1, 2], "hole", "domains per part: materials %r" % mats)
    check(len(m["domains"][0]["loops"]) == 2, "hole", "the hole is not a hole of the first part")
    check(sum(1 for n in edge_uses(m).values() if n == 2) == 4, "hole", "the hole's four sides are not interfaces")
    mesh(model, "hole")


def case_long_border():
    """5,000 vertices 1 m apart on a wavy border, spacing 100 m."""
    n, L = 5000, 5000.0
    border = [(L * i / n, 200 + 60 * math.sin(2 * math.pi * i / 2500.0) + 15 * math.sin(2 * math.pi * i / 700.0))
              for i in range(n + 1)]
    a = [(0, 0), (L, 0)] + list(reversed(border))
    b = border + [(L, 600), (0, 600)]
    path = os.path.join(OUT, "long.gpkg")
    if os.path.exists(path):
        os.remove(path)
    layer_file(path, "zones", ogr.wkbPolygon, [(poly(a), {}), (poly(b), {})])
    model, err, secs = imp("long", path, ["--spacing", "100"])
    m = parse_aqm(model)
    npts = len(m["points"])
    check(npts < 200, "long", "%d points written for a 5000-vertex border" % npts)
    check(secs < 1.0, "long", "import took %.2f s of CPU" % secs)
    rep, grid = mesh(model, "long")
    worst_node = worst_mid = 0.0
    if grid:
        e = mesh_edges_between(grid, (0, 1))
        worst_node = max(dist_polyline(p, border) for ab in e for p in ab)
        worst_mid = max(dist_polyline(((ab[0][0] + ab[1][0]) / 2, (ab[0][1] + ab[1][1]) / 2), border) for ab in e)
        tol = 0.1 * 100
        check(worst_node <= tol, "long", "a mesh node on the border is %.3f m off it (tolerance %g)" % (worst_node, tol))
        q = rep["mesh2d"]
        sj = min(d["sj_min"] for d in rep["domains"])
        print("long border: features 2, vertices read %d, points written %d, curves %d, import %.3f s; "
              "mesh %d quads, %d triangles left, worst scaled Jacobian %.3f; border: nodes within %.3f m, "
              "edge midpoints within %.3f m" % (2 * n + 6, npts, len(m["curves"]), secs, q["quads"],
                                                sum(d["triangles_left"] for d in rep["domains"]), sj,
                                                worst_node, worst_mid))


def case_rivers_wells_boundary():
    z = two_squares("rwb")
    r = layer_file(os.path.join(OUT, "rwb.gpkg"), "rivers", ogr.wkbLineString,
                   [(line([(100, 0), (100.00004, 50), (100, 100)]), {"rname": "Main"})],
                   fields=(("rname", ogr.OFTString),))
    layer_file(r, "wells", ogr.wkbPoint, [("POINT(50 50)", {}), ("POINT(150 20)", {})])
    layer_file(r, "bc", ogr.wkbLineString, [(line([(0, 0), (0, 100)]), {"head": 12.5})],
               fields=(("head", ogr.OFTReal),))
    model, err, _ = imp("rwb", z, ZOPT + ["--rivers", r, "--river-layer", "rivers", "--river-name-field", "rname",
                                          "--wells", r, "--well-layer", "wells", "--boundaries", r,
                                          "--boundary-layer", "bc"])
    m = parse_aqm(model)
    check(len(m["rivers"]) == 1 and m["rivers"][0][0] == "Main", "rwb", "rivers %r" % m["rivers"])
    if m["rivers"]:
        ys = [m["points"][i][1] for i in m["rivers"][0][2]]
        xs = [m["points"][i][0] for i in m["rivers"][0][2]]
        check(ys[0] == 0 and ys[-1] == 100 and max(abs(x - 100) for x in xs) < 1e-3, "rwb", "river points %r" % ys)
    check(len(m["wells"]) == 2, "rwb", "wells %r" % m["wells"])
    check(len(m["boundaries"]) == 1 and m["boundaries"][0][1] == 12.5, "rwb", "boundaries %r" % m["boundaries"])
    if m["boundaries"]:
        check(all(m["points"][i][0] == 0 for i in m["boundaries"][0][2]), "rwb", "boundary off x = 0")
    mesh(model, "rwb")
    # with a width
    rw = layer_file(os.path.join(OUT, "rwidth.gpkg"), "rivers", ogr.wkbLineString,
                    [(line([(100, 0), (100, 100)]), {"w": 4.0})], fields=(("w", ogr.OFTReal),))
    model, err, _ = imp("rwidth", z, ZOPT + ["--rivers", rw, "--width-field", "w"])
    m = parse_aqm(model)
    check(len(m["rivers"]) == 1 and m["rivers"][0][1] == 4.0, "rwidth", "rivers %r" % m["rivers"])
    mesh(model, "rwidth")
    # across a zone: refused with its feature id
    rx = layer_file(os.path.join(OUT, "rcross.gpkg"), "rivers", ogr.wkbLineString,
                    [(line([(0, 50), (100, 50)]), {})])
    imp("rcross", z, ZOPT + ["--rivers", rx], False, want=("river feature 1", "split the zone"))


def case_crs():
    z = two_squares("crs")
    # the river along the border, given in WGS 84 (degrees): reprojected
    src, dst = osr.SpatialReference(), osr.SpatialReference()
    src.ImportFromEPSG(32633)
    dst.ImportFromEPSG(4326)
    for s in (src, dst):
        s.SetAxisMappingStrategy(osr.OAMS_TRADITIONAL_GIS_ORDER)
    ct = osr.CoordinateTransformation(src, dst)
    # the zones sit at easting 0..200 (far off the zone's centre, still valid)
    pts = [ct.TransformPoint(100.0, y)[:2] for y in (0.0, 50.0, 100.0)]
    r = layer_file(os.path.join(OUT, "crs_riv.gpkg"), "rivers", ogr.wkbLineString,
                   [("LINESTRING(" + ",".join("%.12f %.12f" % p for p in pts) + ")", {})], epsg=4326)
    model, err, _ = imp("crs", z, ZOPT + ["--rivers", r, "--snap", "0.01"])
    check("reprojected from EPSG:4326 to EPSG:32633" in err, "crs", "no reprojection message: " + err)
    m = parse_aqm(model)
    check(len(m["rivers"]) == 1, "crs", "the reprojected river is not on the border")
    mesh(model, "crs")
    # geographic zones: refused, or reprojected with --crs
    g = layer_file(os.path.join(OUT, "geo.gpkg"), "zones", ogr.wkbPolygon,
                   [(poly([(15.0, 48.0), (15.01, 48.0), (15.01, 48.01), (15.0, 48.01)]), {})], epsg=4326)
    imp("geo", g, ["--spacing", "50"], False, want=("geographic", "--crs"))
    model, err, _ = imp("geo_utm", g, ["--spacing", "50", "--crs", "EPSG:32633"])
    m = parse_aqm(model)
    xs = [p[0] for p in m["points"].values()]
    check(m["crs"] == "EPSG:32633" and min(xs) > 400000, "geo_utm", "not reprojected: %r" % xs[:3])
    rc, err2, _ = run([model, "-o", os.path.join(OUT, "geo_utm_mesh"), "--quiet"])
    check(rc == 0 and os.path.exists(os.path.join(OUT, "geo_utm_mesh", "mesh2d.prj")), "geo_utm", "no mesh2d.prj: " + err2)
    # a model whose crs is geographic is refused by the program itself
    geo_model = os.path.join(OUT, "geo_model.aqm")
    with open(geo_model, "w") as f:
        f.write(open(model).read().replace("crs EPSG:32633", "crs EPSG:4326"))
    rc, err3, _ = run([geo_model, "-o", os.path.join(OUT, "geo_model_mesh"), "--quiet"])
    check(rc == 1 and "geographic" in err3, "geo_model", "a geographic crs was meshed: " + err3)


def case_strip():
    """A 3 m strip between two wavy borders at spacing 100 m: simplified at
    10 m the two borders would cross; the import tightens them until the
    model reader and the discretisation accept them."""
    n = 2000
    b1 = [(i * 1.0, 100 + 20 * math.sin(i / 50.0)) for i in range(n + 1)]
    b2 = [(x, y + 3 + 2 * math.sin(x / 7.0)) for x, y in b1]
    path = os.path.join(OUT, "strip.gpkg")
    layer_file(path, "zones", ogr.wkbPolygon,
               [(poly([(0, 0), (n, 0)] + list(reversed(b1))), {}), (poly(b1 + list(reversed(b2))), {}),
                (poly(b2 + [(n, 300), (0, 300)]), {})])
    model, err, secs = imp("strip", path, ["--spacing", "100"])
    import re
    kept = re.search(r"(\d+) vertices kept where borders would cross, (\d+) tightenings", err)
    check(kept and int(kept.group(1)) + int(kept.group(2)) > 0, "strip", "no refinement reported: " + err)
    npts = len(parse_aqm(model)["points"])
    check(npts < 400, "strip", "%d points written for the strip (refined too far)" % npts)
    mesh(model, "strip")
    # the tightening is local: the strip narrow (3 m) only for x < 500, 200 m
    # wide past x = 1000; the borders there keep about the points they keep
    # when the strip is wide everywhere (halving a whole border's tolerance
    # twice would keep twice as many on these 20 m waves)
    far = {}
    for name, narrow in (("strip_local", True), ("strip_wide", False)):
        ramp = lambda x: 0.0 if not narrow else max(0.0, min(1.0, (x - 500) / 500.0))
        c2 = [(x, y + (3 + 2 * math.sin(x / 7.0)) * (1 - ramp(x)) + 200 * ramp(x) if narrow else y + 200)
              for x, y in b1]
        path = os.path.join(OUT, name + ".gpkg")
        layer_file(path, "zones", ogr.wkbPolygon,
                   [(poly([(0, 0), (n, 0)] + list(reversed(b1))), {}), (poly(b1 + list(reversed(c2))), {}),
                    (poly(c2 + [(n, 500), (0, 500)]), {})])
        model, err, _ = imp(name, path, ["--spacing", "100"])
        m = parse_aqm(model)
        far[name] = sum(1 for p in m["points"].values() if 1200 < p[0] < n and 0 < p[1] < 500)
        if narrow:
            mesh(model, name)
    print("strip: %d points; border far from the narrow part: %d points (%d when wide everywhere)" %
          (npts, far["strip_local"], far["strip_wide"]))
    check(far["strip_local"] <= far["strip_wide"] + 2, "strip_local",
          "the border far from the narrow part keeps %d points, %d when the strip is wide everywhere" %
          (far["strip_local"], far["strip_wide"]))


def case_example():
    """examples/gis: the script's GeoPackage, imported as examples/gis/import.sh
    does, meshed; the mesh's borders within the largest tolerance (1/10 of
    the 200 m spacing) of the data."""
    here = os.path.dirname(os.path.abspath(__file__))
    ex = os.path.join(here, "..", "..", "examples", "gis")
    d = os.path.join(OUT, "example")
    subprocess.run([sys.executable, os.path.join(ex, "make_gis_example.py"), d], check=True, capture_output=True)
    model, err, secs = imp("example", os.path.join(d, "basin.gpkg"),
                           ["--layer", "zones", "--material-field", "mat", "--name-field", "name", "--spacing", "200",
                            "--spacing-field", "spacing", "--rivers", os.path.join(d, "basin.gpkg"), "--river-layer",
                            "rivers", "--river-name-field", "name", "--width-field", "width", "--wells",
                            os.path.join(d, "basin.gpkg"), "--well-layer", "wells", "--well-spacing", "40",
                            "--boundaries", os.path.join(d, "basin.gpkg"), "--boundary-layer", "heads",
                            "--head-field", "head", "--layers", os.path.join(d, "layers.txt")],
                           model=os.path.join(d, "basin_gis.aqm"))  # beside dem.tif, which layers.txt names
    m = parse_aqm(model)
    check(len(m["domains"]) == 5 and len(m["rivers"]) == 5 and len(m["wells"]) == 3 and len(m["boundaries"]) == 1,
          "example", "domains %d rivers %d wells %d boundaries %d" % (len(m["domains"]), len(m["rivers"]),
                                                                     len(m["wells"]), len(m["boundaries"])))
    rep, grid = mesh(model, "example")
    if rep:
        check(rep.get("mesh3d") is not None, "example", "no 3D mesh")
        p = subprocess.run([sys.executable, os.path.join(ex, "check_example.py"), os.path.join(d, "basin.gpkg"),
                            os.path.join(OUT, "example_mesh"), "zones"], capture_output=True, text=True)
        print("example: import %.3f s, %d points; %s" % (secs, len(m["points"]), p.stdout.strip()))
        far = float(p.stdout.split("nodes within ")[1].split()[0]) if "nodes within" in p.stdout else 1e9
        check(far <= 20.0, "example", "mesh border %.3f from the data (tolerance 20)" % far)
        # the crs in the outputs: field data CRS of both .vtu files, and mesh2d.prj
        import vtk
        for f in ("mesh2d.vtu", "mesh3d.vtu", "mesh3d_top.vtu", "mesh3d_lateral_SouthEast.vtu"):
            r = vtk.vtkXMLUnstructuredGridReader()
            r.SetFileName(os.path.join(OUT, "example_mesh", f))
            r.Update()
            a = r.GetOutput().GetFieldData().GetAbstractArray("CRS")
            check(a is not None and "UTM zone 33N" in a.GetValue(0), "example", "%s: no CRS field data" % f)
        prj = open(os.path.join(OUT, "example_mesh", "mesh2d.prj")).read()
        check("UTM_Zone_33N" in prj, "example", "mesh2d.prj: " + prj[:80])
        # MODFLOW 6 has no CRS option: the simulation gets mf6/model.prj
        rc, err, _ = run([model, "-o", os.path.join(OUT, "example_mf6"), "--quiet", "--mf6"])
        mprj = os.path.join(OUT, "example_mf6", "mf6", "model.prj")
        check(rc == 0 and os.path.exists(mprj) and "UTM_Zone_33N" in open(mprj).read(), "example",
              "no mf6/model.prj with the crs: " + err)
    # a DEM in another CRS than the model's is refused by the program
    from osgeo import gdal
    gdal.UseExceptions()
    gdal.Translate(os.path.join(d, "dem34.tif"), os.path.join(d, "dem.tif"), outputSRS="EPSG:32634")
    other = os.path.join(d, "basin_dem34.aqm")
    with open(other, "w") as f:
        f.write(open(model).read().replace("raster dem.tif", "raster dem34.tif"))
    rc, err, _ = run([other, "-o", os.path.join(OUT, "example_dem34"), "--quiet"])
    check(rc == 1 and "gdalwarp" in err and ":" in err, "example", "a raster in another CRS was used: " + err)
    # ... and reprojected by the import: the DEM warped to EPSG:32634 comes back
    gdal.Warp(os.path.join(d, "dem34w.tif"), os.path.join(d, "dem.tif"), dstSRS="EPSG:32634")
    with open(os.path.join(d, "layers34.txt"), "w") as f:
        f.write(open(os.path.join(d, "layers.txt")).read().replace("raster dem.tif", "raster dem34w.tif"))
    m34 = os.path.join(d, "basin_dem34w.aqm")
    _, err, _ = imp("example_dem34w", os.path.join(d, "basin.gpkg"),
                    ["--layer", "zones", "--spacing", "200", "--layers", os.path.join(d, "layers34.txt")], model=m34)
    check("reprojected to EPSG:32633" in err and "raster dem34w_EPSG_32633.tif" in open(m34).read(), "example",
          "the DEM was not reprojected: " + err)
    mesh(m34, "example_dem34w")


def loop_area(m, lp):
    pts = [m["points"][i] for i in lp]
    return 0.5 * abs(sum(p[0] * q[1] - q[0] * p[1] for p, q in zip(pts, pts[1:] + pts[:1])))


def mesh_area(grid):
    a = 0.0
    for c in range(grid.GetNumberOfCells()):
        cell = grid.GetCell(c)
        pts = [grid.GetPoint(cell.GetPointId(k))[:2] for k in range(cell.GetNumberOfPoints())]
        a += 0.5 * abs(sum(p[0] * q[1] - q[0] * p[1] for p, q in zip(pts, pts[1:] + pts[:1])))
    return a


def figures(name, m, rep, err, features):
    tris = sum(d["triangles_left"] for d in rep["domains"])
    sj = min(d["sj_min"] for d in rep["domains"])
    print("%s: features read %s, points written %d, domains %d; mesh %d quads, %d triangles left, "
          "worst scaled Jacobian %.3f" % (name, features, len(m["points"]), len(m["domains"]),
                                          rep["mesh2d"]["quads"], tris, sj))


def case_cut():
    """Rivers with a width through the inside of a zone: the zone is cut
    along the line into two domains of its material, the river an
    interface between them; one ending inside the zone, one without a
    width, and one along the outline are refused."""
    path = os.path.join(OUT, "cut.gpkg")
    layer_file(path, "zones", ogr.wkbPolygon, [(poly(square(0, 0, 200, 100)), {"mat": 3, "name": "Zone"})],
               fields=(("mat", ogr.OFTInteger), ("name", ogr.OFTString)))
    W = 4.0
    riv = lambda lname, pts, w: layer_file(path, lname, ogr.wkbLineString, [(line(pts), {"w": w} if w else {})],
                                           fields=(("w", ogr.OFTReal),))
    riv("straight", [(100, 0), (100, 50), (100, 100)], W)
    riv("dangling", [(100, 0), (100, 60)], W)
    riv("nowidth", [(100, 0), (100, 100)], None)
    riv("outline", [(0, 0), (200, 0)], W)
    riv("beyond", [(100, -20), (100, 100)], W)
    opts = ["--material-field", "mat", "--name-field", "name", "--spacing", "10", "--rivers", path,
            "--width-field", "w", "--river-layer"]
    model, err, _ = imp("cut_straight", path, ["--layer", "zones"] + opts + ["straight"])
    m = parse_aqm(model)
    names = sorted(d["name"] for d in m["domains"])
    check(names == ["Zone_a", "Zone_b"] and all(d["material"] == 3 for d in m["domains"]), "cut_straight",
          "domains %r" % m["domains"])
    area = sum(loop_area(m, d["loops"][0]) for d in m["domains"])
    check(abs(area - 20000) < 1e-6, "cut_straight", "the pieces' areas sum to %.9g, not 20000" % area)
    check(len(m["rivers"]) == 1 and m["rivers"][0][1] == W, "cut_straight", "rivers %r" % m["rivers"])
    if m["rivers"]:
        pts = [m["points"][i] for i in m["rivers"][0][2]]
        check(all(abs(p[0] - 100) < 1e-9 for p in pts) and {pts[0][1], pts[-1][1]} == {0.0, 100.0},
              "cut_straight", "river points %r" % pts)
        uses = edge_uses(m)
        rv = m["rivers"][0][2]
        check(all(uses.get((min(a, b), max(a, b))) == 2 for a, b in zip(rv, rv[1:])), "cut_straight",
              "a river edge is no interface")
    check("cut along it" in err, "cut_straight", "no log line for the cut: " + err)
    rep, grid = mesh(model, "cut_straight")  # the run's river oracle checks rivers.json (rc 0)
    if grid:
        a = mesh_area(grid)  # the overland mesh ends at the banks: the strip W x 100 is not meshed
        check(abs(a - (20000 - W * 100)) < 1e-6 * 20000, "cut_straight", "mesh area %.9g, want %.9g" % (a, 20000 - W * 100))
        check(os.path.exists(os.path.join(OUT, "cut_straight_mesh", "rivers.json")), "cut_straight", "no rivers.json")
        figures("cut_straight", m, rep, err, "1 zone, 1 river")
    imp("cut_dangling", path, ["--layer", "zones"] + opts + ["dangling"], False,
        want=("river feature 1", "ends inside zone Zone", "100.000 60.000", "extend the line"))
    imp("cut_nowidth", path, ["--layer", "zones"] + opts + ["nowidth"], False, want=("river feature 1", "no width", "--width-field"))
    imp("cut_beyond", path, ["--layer", "zones"] + opts + ["beyond"], False,
        want=("river feature 1", "100.000 -20.000", "outside every zone", "clip"))
    imp("cut_outline", path, ["--layer", "zones"] + opts + ["outline"], False,
        want=("river feature 1", "outer boundary", "--boundaries"))
    # along a border between two zones, then through the second one
    z = two_squares("cut_mixed")
    rm = layer_file(os.path.join(OUT, "cut_mixed_riv.gpkg"), "rivers", ogr.wkbLineString,
                    [(line([(100, 0), (100, 40), (160, 40), (200, 40)]), {"w": W})], fields=(("w", ogr.OFTReal),))
    model, err, _ = imp("cut_mixed", z, ZOPT + ["--rivers", rm, "--width-field", "w"])
    m = parse_aqm(model)
    names = sorted(d["name"] for d in m["domains"])
    check(names == ["A", "B_a", "B_b"], "cut_mixed", "domains %r" % names)
    area = sum(loop_area(m, d["loops"][0]) for d in m["domains"] if d["name"] != "A")
    check(abs(area - 10000) < 1e-6, "cut_mixed", "B's pieces' areas sum to %.9g, not 10000" % area)
    rep, grid = mesh(model, "cut_mixed")
    if grid:
        figures("cut_mixed", m, rep, err, "2 zones, 1 river")
    # digitised beside the border (0.05 off, the snap tolerance 0.01): no
    # sliver zone, refused with the place
    rb = layer_file(os.path.join(OUT, "cut_beside.gpkg"), "rivers", ogr.wkbLineString,
                    [(line([(100.05, 0), (100.05, 100)]), {"w": W})], fields=(("w", ogr.OFTReal),))
    imp("cut_beside", z, ZOPT + ["--rivers", rb, "--width-field", "w"], False,
        want=("river feature 1", "runs 0.05 from the border of zone B at 100.050", "--snap"))
    # a bent river through a zone with a hole and its neighbour, crossed by
    # a second one: four cuts, the hole kept in the piece it lies in
    path = os.path.join(OUT, "cut_net.gpkg")
    layer_file(path, "zones", ogr.wkbPolygon,
               [(poly(square(0, 0, 100, 100), list(reversed(square(20, 20, 40, 40)))), {"mat": 1, "name": "A"}),
                (poly(square(100, 0, 200, 100)), {"mat": 2, "name": "B"})],
               fields=(("mat", ogr.OFTInteger), ("name", ogr.OFTString)))
    layer_file(path, "rivers", ogr.wkbLineString,
               [(line([(0, 50), (30, 55), (60, 45), (100, 52), (140, 58), (200, 60)]), {"w": 3.0}),
                (line([(150, 0), (150, 100)]), {"w": 2.0})], fields=(("w", ogr.OFTReal),))
    model, err, _ = imp("cut_net", path, ["--layer", "zones", "--material-field", "mat", "--name-field", "name",
                                          "--spacing", "5", "--rivers", path, "--river-layer", "rivers",
                                          "--width-field", "w"])
    m = parse_aqm(model)
    names = [d["name"] for d in m["domains"]]
    check(sorted(names) == ["A_a", "A_b", "B_a", "B_b", "B_c", "B_d"], "cut_net", "domains %r" % names)
    for zone, want in (("A", 10000 - 400), ("B", 10000)):
        got = sum(loop_area(m, d["loops"][0]) - sum(loop_area(m, h) for h in d["loops"][1:])
                  for d in m["domains"] if d["name"].startswith(zone + "_"))
        check(abs(got - want) < 1e-6, "cut_net", "zone %s's pieces: area %.9g, want %g" % (zone, got, want))
    uses = edge_uses(m)
    for rname, w, rv in m["rivers"]:
        check(all(uses.get((min(a, b), max(a, b))) == 2 for a, b in zip(rv, rv[1:])), "cut_net",
              "river %s: an edge is no interface" % rname)
    rep, grid = mesh(model, "cut_net")
    if grid:
        figures("cut_net", m, rep, err, "2 zones (one with a hole), 2 rivers")


def case_wide_gaps():
    """Gaps wider than the spacing (the gap window looks only up to half
    of it) between zones that touch elsewhere: enclosed by the two zones,
    refused with a point on its border and both feature ids; open to the
    outside, the outline (accepted, meshed)."""
    for name, b, ok in (("gap_enclosed", [(100, 0), (200, 0), (200, 100), (100, 100), (100, 80), (130, 80), (130, 20),
                                          (100, 20)], False),
                        ("gap_open", [(100, 0), (200, 0), (200, 100), (130, 100), (130, 20), (100, 20)], True)):
        path = os.path.join(OUT, name + ".gpkg")
        layer_file(path, "zones", ogr.wkbPolygon, [(poly(square(0, 0, 100, 100)), {}), (poly(b), {})])
        model, err, _ = imp(name, path, ["--spacing", "10"], ok,
                            want=() if ok else ("gap between zones", "belongs to no zone"))
        if ok:
            m = parse_aqm(model)
            inter = [k for k, n in edge_uses(m).items() if n == 2]
            ys = sorted(m["points"][i][1] for k in inter for i in k)
            check(ys and min(ys) == 0 and max(ys) == 20 and all(m["points"][i][0] == 100 for k in inter for i in k),
                  name, "the interface is not x = 100, y 0..20: %r" % inter)
            rep, grid = mesh(model, name)
            if grid:
                a = mesh_area(grid)
                check(abs(a - (10000 + 100 * 100 - 30 * 80)) < 1e-6 * 20000, name, "mesh area %.9g" % a)
                figures(name, m, rep, err, "2 zones")
        else:
            import re
            at = re.search(r"passes (-?[0-9.]+) (-?[0-9.]+)", err)
            on = at and (abs(float(at.group(1)) - 100) < 1e-6 or abs(float(at.group(1)) - 130) < 1e-6 or
                         float(at.group(2)) in (20.0, 80.0))
            check(on, name, "the location is not on the gap's border: " + err)
            check("features 1 and 2" in err or "features 2 and 1" in err, name, "not both feature ids: " + err)


CASES = {"example": case_example, "strip": case_strip, "shared": case_shared_border, "gap_overlap": case_gap_overlap, "hole": case_hole_filled,
         "long": case_long_border, "rwb": case_rivers_wells_boundary, "crs": case_crs, "cut": case_cut, "gaps": case_wide_gaps}
for k, fn in CASES.items():
    if not ONLY or k in ONLY:
        try:
            fn()
        except Exception as e:  # a crash of the test itself is a failure too
            FAILED.append("%s: %r" % (k, e))
            print("FAIL %s: %r" % (k, e))
print("%d failure(s)" % len(FAILED))
sys.exit(1 if FAILED else 0)
