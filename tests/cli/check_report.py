#!/usr/bin/env python3
"""Check the invariants of an aqmesh output folder.

  check_report.py DIR [--elements quad|tri] [--layers] [--spacing-min R]

report.json: every domain has an even boundary edge count, every loop an
even edge count, the kinds are known, and (quad) zero triangles left with
quad counts that add up; (tri, VTK's Python module at hand, river nodes
not split) each domain's node count is the number of points its cells use
in mesh2d.vtu as VTK reads it; mesh2d.vtu and mesh2d.svg exist and are not
empty; with --layers, mesh3d.vtu exists; with a mesh3d block, the volume
oracle's figures are there, every layer within its bound and the layers'
cells adding up to the mesh's.  Exit 1 with a message on the
first broken invariant."""
import json, os, sys

def fail(msg):
    print("check_report: " + msg)
    sys.exit(1)

out = sys.argv[1]
elements = "quad"
if "--elements" in sys.argv:
    elements = sys.argv[sys.argv.index("--elements") + 1]
r = json.load(open(os.path.join(out, "report.json")))
for f in ["mesh2d.vtu", "mesh2d.svg"] + (["mesh3d.vtu"] if "--layers" in sys.argv else []):
    p = os.path.join(out, f)
    if not os.path.isfile(p) or os.path.getsize(p) == 0:
        fail("missing or empty " + f)
leftovers = [f for f in os.listdir(out) if ".tmp-" in f]
if leftovers:
    fail("temporary files left: %s" % leftovers)
sr = r["boundary"]["spacing_ratio"]
# --spacing-min R: the shortest boundary edge may be R of its spacing (at a
# very sharp input corner the two sides' last edges before the tip meet
# the feature-size grading; default 0.5)
smin = float(sys.argv[sys.argv.index("--spacing-min") + 1]) if "--spacing-min" in sys.argv else 0.5
if not (0.85 <= sr["mean"] <= 1.2 and sr["min"] >= smin and sr["max"] <= 2.0):
    fail("spacing ratio out of bounds: %s" % sr)
quads = 0
for d in r["domains"]:
    if d["boundary_edges"] % 2:
        fail("domain %s has %d boundary edges (odd)" % (d["name"], d["boundary_edges"]))
    if sum(l["edges"] for l in d["loops"]) != d["boundary_edges"]:
        fail("domain %s: loop edges do not add up" % d["name"])
    for l in d["loops"]:
        if l["edges"] % 2:
            fail("domain %s has a loop with %d edges" % (d["name"], l["edges"]))
        if l["kind"] not in ("special", "common1", "common2", "common3"):
            fail("unknown loop kind " + l["kind"])
    if d["triangles"] % 2:
        fail("domain %s has an odd triangle count %d" % (d["name"], d["triangles"]))
    if elements == "quad":
        if d["triangles_left"] != 0:
            fail("domain %s: %d triangles left" % (d["name"], d["triangles_left"]))
        if d["quads"] <= 0:
            fail("domain %s: no quads" % d["name"])
        quads += d["quads"]
if elements == "quad":
    if r["mesh2d"]["triangles"] != 0 or r["mesh2d"]["quads"] != quads:
        fail("mesh2d counts disagree with the domains")
else:
    if r["mesh2d"]["quads"] != 0:
        fail("quads in a triangle mesh")
# tri mode: each domain's node count is the number of distinct points of
# its cells in mesh2d.vtu as VTK reads it (skipped without VTK's Python
# module, and with split river nodes, which add copies after the count)
try:
    import vtk
except ImportError:
    vtk = None
rv_path = os.path.join(out, "rivers.json")
split_nodes = os.path.isfile(rv_path) and json.load(open(rv_path)).get("river_nodes") == "split"
if elements == "tri" and vtk is not None and not split_nodes:
    rd = vtk.vtkXMLUnstructuredGridReader()
    rd.SetFileName(os.path.join(out, "mesh2d.vtu"))
    rd.Update()
    g = rd.GetOutput()
    dom = g.GetCellData().GetArray("DomainIDs")
    used = [set() for _ in r["domains"]]
    for c in range(g.GetNumberOfCells()):
        ids = g.GetCell(c).GetPointIds()
        used[int(dom.GetValue(c))].update(ids.GetId(k) for k in range(ids.GetNumberOfIds()))
    for d, u in zip(r["domains"], used):
        if d["nodes"] != len(u):
            fail("domain %s: report.json says %d nodes, its cells in mesh2d.vtu use %d" % (d["name"], d["nodes"], len(u)))
if "mesh3d" in r:
    m3 = r["mesh3d"]
    vo = m3.get("volume_oracle")
    if not vo or not vo["layers"]:
        fail("mesh3d without the volume oracle's figures")
    for l in vo["layers"]:
        if not (l["mesh"] >= 0 and l["expected"] >= 0 and l["rel_error"] <= l["bound_rel"] <= 2e-9):
            fail("layer %s: volume %s against %s (rel %s, bound %s)" % (l["name"], l["mesh"], l["expected"], l["rel_error"], l["bound_rel"]))
    if sum(l["cells"] for l in vo["layers"]) != m3["cells"]:
        fail("the layers' cells do not add up to the mesh's")
    if abs(sum(l["mesh"] for l in vo["layers"]) - vo["mesh"]) > 1e-9 * vo["mesh"]:
        fail("the layers' volumes do not add up to the total")
if "--rivers" in sys.argv:
    rv = json.load(open(os.path.join(out, "rivers.json")))
    split = rv["river_nodes"] == "split"
    if not rv["reaches"]:
        fail("rivers.json has no reach")
    for reach in rv["reaches"]:
        nodes = reach["nodes"]
        if len(nodes) < 2 or len(reach["elements"]) != len(nodes) - 1:
            fail("reach %s: %d nodes, %d elements" % (reach["name"], len(nodes), len(reach["elements"])))
        for n in nodes:
            ids = [o["node"] for o in n["overland"]]
            doms = [o["domain"] for o in n["overland"]]
            if not n["junction"] and len(ids) != 2:
                fail("reach %s: ordinary river node with %d overland nodes" % (reach["name"], len(ids)))
            if n["junction"] and len(ids) < 2:
                fail("reach %s: junction with %d overland nodes" % (reach["name"], len(ids)))
            if len(set(doms)) != len(doms):
                fail("reach %s: a domain mapped twice at one river node" % reach["name"])
            if split and len(set(ids)) != len(ids):
                fail("reach %s: split river node shares an overland node" % reach["name"])
            if not split and reach.get("width", 0) == 0 and len(set(ids)) != 1:
                fail("reach %s: shared river node maps to several nodes" % reach["name"])
print("check_report: %s ok (%d domains)" % (out, len(r["domains"])))
