#!/usr/bin/env python3
"""Checks of the pictures a run writes (tests/cli/pictures.cmake).

  pictures.py svg MODEL OUTDIR [--max-bytes N] [--big]
      OUTDIR/mesh2d.svg is well-formed XML (xml.etree) that scales (a
      viewBox, no fixed width or height); its title is MODEL's file name;
      its legend lists the model's domains by name, in file order, each with
      its material and the element count that VTK reads from
      OUTDIR/mesh2d.vtu; every river, fixed-head boundary and well of the
      model file is on the map; a scale bar is there.  --max-bytes bounds
      the file size; --big asks for the filled domains and the inset.
  pictures.py png PNG WIDTH HEIGHT
      PNG read by VTK's vtkPNGReader has that size and is not blank: pixel
      variance over AQ_MIN_VARIANCE and at least 5% of pixels not white.

The model file is parsed here on its own (statements `domain`, `river`,
`boundary`, `well`, `material`), not through aqmesh.
"""
import os
import re
import sys
import xml.etree.ElementTree as ET

SVG = "{http://www.w3.org/2000/svg}"
# A blank or single-colour picture has variance 0; a mesh drawing has
# thousands (white background, coloured cells, dark edges).
AQ_MIN_VARIANCE = 200.0


def fail(msg):
    print("FAIL: " + msg)
    sys.exit(1)


def read_model(path):
    doms, rivers, heads, wells = [], [], [], 0
    for line in open(path):
        t = line.split("#", 1)[0].split()
        if not t:
            continue
        if t[0] == "domain":
            doms.append((t[1], int(t[3])))
        elif t[0] == "river":
            rivers.append(t[1])
        elif t[0] == "boundary":
            heads.append(t[1])
        elif t[0] == "well":
            wells += 1
    return doms, rivers, heads, wells


def vtu_domain_counts(path, ndom):
    import vtk
    r = vtk.vtkXMLUnstructuredGridReader()
    r.SetFileName(path)
    r.Update()
    arr = r.GetOutput().GetCellData().GetArray("DomainIDs")
    counts = [0] * ndom
    for i in range(arr.GetNumberOfTuples()):
        counts[int(arr.GetTuple1(i))] += 1
    return counts


def text_of(el):
    return "".join(el.itertext())


def check_svg(model, outdir, max_bytes, big):
    path = os.path.join(outdir, "mesh2d.svg")
    size = os.path.getsize(path)
    root = ET.parse(path).getroot()
    if root.tag != SVG + "svg":
        fail("root is %s" % root.tag)
    if "viewBox" not in root.attrib or "width" in root.attrib or "height" in root.attrib:
        fail("the picture must scale: a viewBox and no fixed width/height (%s)" % root.attrib)
    title = root.find(SVG + "title")
    if title is None or title.text != os.path.basename(model):
        fail("title %r, expected the model's file name %r" %
             (None if title is None else title.text, os.path.basename(model)))
    doms, rivers, heads, wells = read_model(model)
    counts = vtu_domain_counts(os.path.join(outdir, "mesh2d.vtu"), len(doms))
    entries = [g for g in root.iter(SVG + "g") if g.get("class") == "legend-domain"]
    names = [text_of(t) for g in entries for t in g.iter(SVG + "tspan") if t.get("class") == "name"]
    if names != [d[0] for d in doms]:
        fail("legend names %s, model's domains %s" % (names, [d[0] for d in doms]))
    for (name, mat), cnt, g in zip(doms, counts, entries):
        txt = text_of(g)
        nums = [int(x) for x in re.findall(r"(\d+) (?:quads|triangles)", txt)]
        if "material %d," % mat not in txt or sum(nums) != cnt:
            fail("legend entry %r: expected material %d and %d elements (mesh2d.vtu)" % (txt, mat, cnt))
    labels = {c: sorted(text_of(t) for t in root.iter(SVG + "text") if t.get("class") == c)
              for c in ("river-label", "head-label")}
    if labels["river-label"] != sorted(rivers):
        fail("river labels %s, model's rivers %s" % (labels["river-label"], rivers))
    if sorted(l.split(" (head")[0] for l in labels["head-label"]) != sorted(heads):
        fail("fixed-head labels %s, model's boundaries %s" % (labels["head-label"], heads))
    nwell = sum(1 for g in root.iter(SVG + "g") if g.get("class") == "well")
    if nwell != wells:
        fail("%d wells drawn, model has %d" % (nwell, wells))
    ids = {e.get("id") for e in root.iter() if e.get("id")}
    if "scalebar" not in ids or "north" not in ids:
        fail("no scale bar or north arrow")
    if max_bytes and size > max_bytes:
        fail("mesh2d.svg is %d bytes, bound %d" % (size, max_bytes))
    has_inset = "inset" in ids
    if big != has_inset:
        fail("inset %s, expected %s (%d elements)" % (has_inset, big, sum(counts)))
    if big:
        fills = [i for i in ids if re.fullmatch(r"domain\d+", i)]
        if len(fills) != len(doms):
            fail("%d filled domains, model has %d" % (len(fills), len(doms)))
    print("ok: %s: %d bytes, %d domains %s, %d elements, %d rivers, %d fixed heads, %d wells%s" %
          (path, size, len(doms), names, sum(counts), len(rivers), len(heads), wells,
           ", inset" if has_inset else ""))


def check_png(path, width, height):
    import vtk
    if not os.path.exists(path):
        fail("%s missing" % path)
    r = vtk.vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    img = r.GetOutput()
    dims = img.GetDimensions()
    if (dims[0], dims[1]) != (width, height):
        fail("%s is %dx%d, expected %dx%d" % (path, dims[0], dims[1], width, height))
    arr = img.GetPointData().GetScalars()
    nc = arr.GetNumberOfComponents()
    raw = bytes(memoryview(arr))   # no numpy: python3-vtk9 does not need it
    rgb = b"".join(raw[c::nc] for c in range(min(nc, 3)))
    n = len(rgb)
    sq = [v * v for v in range(256)]
    mean = sum(rgb) / n
    var = sum(map(sq.__getitem__, rgb)) / n - mean * mean
    chan = [raw[c::nc] for c in range(min(nc, 3))]
    low = bytes(map(min, *chan)) if len(chan) > 1 else chan[0]
    nonwhite = sum(1 for v in low if v < 245) / len(low)
    if var < AQ_MIN_VARIANCE or nonwhite < 0.05:
        fail("%s looks blank: variance %.1f (bound %.0f), %.1f%% not white" %
             (path, var, AQ_MIN_VARIANCE, 100 * nonwhite))
    print("ok: %s %dx%d, variance %.0f, %.1f%% not white" % (path, width, height, var, 100 * nonwhite))


def main(argv):
    if len(argv) >= 3 and argv[0] == "svg":
        max_bytes = int(argv[argv.index("--max-bytes") + 1]) if "--max-bytes" in argv else 0
        check_svg(argv[1], argv[2], max_bytes, "--big" in argv)
    elif len(argv) == 4 and argv[0] == "png":
        check_png(argv[1], int(argv[2]), int(argv[3]))
    else:
        fail(__doc__)


if __name__ == "__main__":
    main(sys.argv[1:])
