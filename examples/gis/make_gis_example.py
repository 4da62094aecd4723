#!/usr/bin/env python3
"""make_gis_example.py [OUTDIR]: a small synthetic basin as GIS data, the way
a modeller's data arrive (default OUTDIR: this script's folder):

  basin.gpkg  (GeoPackage, EPSG:32633, WGS 84 / UTM zone 33N)
    zones    five zone polygons (geology), fields name, mat, spacing; borders
             digitised every ~5 m, and one zone's ring densified to ~2 m so
             that neighbours do not share all vertices
    rivers   the river network along zone borders: a main river and two
             tributaries meeting it at junctions; field name, width (empty:
             on the interface)
    wells    three pumping wells, field name
    heads    a fixed-head line on the western outline, field head
  dem.tif    a DEM (GeoTIFF, 100 m cells, same CRS) covering the basin
  layers.txt the surfaces and layers for `aqmesh import --layers`

Then: aqmesh import basin.gpkg --layer zones ... -o basin_gis.aqm (see
README, "From GIS data").  Made with GDAL's Python bindings (python3-gdal);
the zones are made of the outline's arcs and the river lines, so the data
are a true partition, as a GIS with topology holds them (but one zone's
ring is densified, so its neighbours lack some of its vertices).
"""
import math
import os
import sys

from osgeo import gdal, ogr, osr

gdal.UseExceptions()
ogr.UseExceptions()
OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
X0, Y0 = 500000.0, 5300000.0  # the basin's centre in UTM 33N
A, B = 5000.0, 3000.0          # outline half-axes


def outline_pt(t):
    """The outline: an ellipse with a little digitising wobble."""
    r = 1 + 0.03 * math.sin(5 * t) + 0.01 * math.sin(17 * t)
    return (X0 + A * r * math.cos(t), Y0 + B * r * math.sin(t))


def wiggle(p0, p1, amp, waves, n):
    """A wavy line from p0 to p1 (n points)."""
    dx, dy = p1[0] - p0[0], p1[1] - p0[1]
    L = math.hypot(dx, dy)
    nx, ny = -dy / L, dx / L
    pts = []
    for i in range(n + 1):
        s = i / n
        off = amp * math.sin(waves * math.pi * s) * math.sin(math.pi * s) + 0.3 * amp * math.sin(7.3 * math.pi * s) * math.sin(math.pi * s)
        pts.append((p0[0] + s * dx + off * nx, p0[1] + s * dy + off * ny))
    return pts


def outline_f(p):
    """Outline parameter t of p, and > 0 outside the outline."""
    u, v = (p[0] - X0) / A, (p[1] - Y0) / B
    t = math.atan2(v, u)
    r = 1 + 0.03 * math.sin(5 * t) + 0.01 * math.sin(17 * t)
    return t, math.hypot(u, v) - r


def clip(pts, mouths):
    """The part of a line inside the outline, ended exactly on the outline
    (the crossing found by bisection, recorded in mouths)."""
    inside = [outline_f(p)[1] < 0 for p in pts]
    out = []
    for i, p in enumerate(pts):
        if i > 0 and inside[i] != inside[i - 1]:
            a, b = pts[i - 1], p
            for _ in range(60):
                m = ((a[0] + b[0]) / 2, (a[1] + b[1]) / 2)
                if (outline_f(m)[1] < 0) == inside[i - 1]:
                    a = m
                else:
                    b = m
            t = outline_f(a)[0] % (2 * math.pi)
            q = outline_pt(t)  # on the outline's own curve
            mouths.append((t, q))
            out.append(q)
        if inside[i]:
            out.append(p)
    return out


def arc(outline, n, t0, t1, p0, p1):
    """The outline from p0 (parameter t0) counter-clockwise to just before p1."""
    pts = [p0]
    step = 2 * math.pi / n
    t1 = t1 if t1 > t0 else t1 + 2 * math.pi
    i = int(math.floor(t0 / step)) + 1
    while i * step < t1:
        pts.append(outline[i % n])
        i += 1
    return pts


def polygon(ring, hole=None):
    g = ogr.Geometry(ogr.wkbPolygon)
    for r in [ring] + ([hole] if hole else []):
        lr = ogr.Geometry(ogr.wkbLinearRing)
        for x, y in r + r[:1]:
            lr.AddPoint_2D(x, y)
        g.AddGeometry(lr)
    return g


def linestring(pts):
    g = ogr.Geometry(ogr.wkbLineString)
    for x, y in pts:
        g.AddPoint_2D(x, y)
    return g


def main():
    os.makedirs(OUT, exist_ok=True)
    srs = osr.SpatialReference()
    srs.ImportFromEPSG(32633)
    nout = 6000  # ~5 m apart on a 30 km outline
    outline = [outline_pt(2 * math.pi * i / nout) for i in range(nout)]

    # the river network, drawn beyond the outline and clipped to it
    j1, j2 = (X0 - 800, Y0 + 150), (X0 + 1500, Y0 - 200)
    main_ = wiggle((X0 - 5600, Y0 - 300), j1, 250, 2, 800) + wiggle(j1, j2, 200, 3, 500)[1:] + \
        wiggle(j2, (X0 + 5600, Y0 + 400), 250, 2, 900)[1:]
    trib_n = wiggle((X0 - 1500, Y0 + 3600), j1, 300, 3, 700)
    trib_s = wiggle((X0 + 2600, Y0 - 3600), j2, 250, 2, 700)
    mouths = []  # (outline parameter, point)
    main_ = clip(main_, mouths)
    trib_n = clip(trib_n, mouths)
    trib_s = clip(trib_s, mouths)
    (tw, mw), (te, me), (tn, nn), (ts, ss) = mouths  # main west, main east, north spring, south spring
    k1, k2 = main_.index(j1), main_.index(j2)
    # the zones as rings of the outline's arcs and the rivers (a partition:
    # neighbours share these very vertices, as in a GIS with topology)
    rings = {
        "NorthEast": arc(outline, nout, te, tn, me, nn) + trib_n[:-1] + main_[k1:-1],
        "NorthWest": arc(outline, nout, tn, tw, nn, mw) + main_[:k1] + trib_n[::-1][:-1],
        "SouthWest": arc(outline, nout, tw, ts, mw, ss) + trib_s[:-1] + main_[k2:0:-1],
        "SouthEast": arc(outline, nout, ts, te, ss, me) + main_[:k2:-1] + trib_s[::-1][:-1],
    }
    # a clay lens inside the south-east zone: a hole there, filled by a zone of its own
    lens_c = (X0 + 3000, Y0 - 1400)
    lens = [(lens_c[0] + 600 * math.cos(2 * math.pi * i / 240), lens_c[1] + 300 * math.sin(2 * math.pi * i / 240))
            for i in range(240)]
    zones = []
    for nm, r in rings.items():
        z = polygon(r, lens[::-1] if nm == "SouthEast" else None)
        if nm == "NorthEast":
            z.Segmentize(2.0)  # its own, denser vertices: the neighbours lack them
        zones.append((nm, z))
    drv = ogr.GetDriverByName("GPKG")
    path = os.path.join(OUT, "basin.gpkg")
    if os.path.exists(path):
        os.remove(path)
    ds = drv.CreateDataSource(path)
    lz = ds.CreateLayer("zones", srs, ogr.wkbPolygon)
    for f, t in (("name", ogr.OFTString), ("mat", ogr.OFTInteger), ("spacing", ogr.OFTReal)):
        lz.CreateField(ogr.FieldDefn(f, t))
    mats = {"NorthWest": 1, "NorthEast": 2, "SouthWest": 3, "SouthEast": 4}
    for nm, z in zones:
        f = ogr.Feature(lz.GetLayerDefn())
        f.SetGeometry(z)
        f.SetField("name", nm)
        f.SetField("mat", mats[nm])
        if nm == "SouthEast":
            f.SetField("spacing", 150.0)
        lz.CreateFeature(f)
    f = ogr.Feature(lz.GetLayerDefn())
    f.SetGeometry(polygon(lens))
    f.SetField("name", "ClayLens")
    f.SetField("mat", 5)
    f.SetField("spacing", 80.0)
    lz.CreateFeature(f)

    lr = ds.CreateLayer("rivers", srs, ogr.wkbLineString)
    lr.CreateField(ogr.FieldDefn("name", ogr.OFTString))
    lr.CreateField(ogr.FieldDefn("width", ogr.OFTReal))
    # the main river in three reaches (west mouth to the first junction,
    # between the junctions, to the east mouth), each fork from its spring to
    # its junction
    reaches = [("MainUpper", main_[:k1 + 1]), ("MainMiddle", main_[k1:k2 + 1]),
               ("MainLower", main_[k2:]), ("NorthFork", trib_n), ("SouthFork", trib_s)]
    for nm, pts in reaches:
        f = ogr.Feature(lr.GetLayerDefn())
        f.SetGeometry(linestring(pts))
        f.SetField("name", nm)
        lr.CreateFeature(f)

    lw = ds.CreateLayer("wells", srs, ogr.wkbPoint)
    lw.CreateField(ogr.FieldDefn("name", ogr.OFTString))
    for nm, (x, y) in (("W1", (X0 - 2500, Y0 + 1200)), ("W2", (X0 + 2500, Y0 + 1300)),
                       ("W3", (X0 - 1800, Y0 - 1500))):
        f = ogr.Feature(lw.GetLayerDefn())
        g = ogr.Geometry(ogr.wkbPoint)
        g.AddPoint_2D(x, y)
        f.SetGeometry(g)
        f.SetField("name", nm)
        lw.CreateFeature(f)

    lh = ds.CreateLayer("heads", srs, ogr.wkbLineString)
    lh.CreateField(ogr.FieldDefn("head", ogr.OFTReal))
    # the outline's own vertices from 160 to 200 degrees (the west end)
    k0, k1 = int(nout * 160 / 360), int(nout * 200 / 360)
    f = ogr.Feature(lh.GetLayerDefn())
    f.SetGeometry(linestring(outline[k0:k1 + 1]))
    f.SetField("head", 180.0)
    lh.CreateFeature(f)
    ds = None

    # the DEM: 100 m cells over the basin and a margin
    nx, ny, cell = 120, 80, 100.0
    ox, oy = X0 - 6000, Y0 + 4000
    tif = os.path.join(OUT, "dem.tif")
    r = gdal.GetDriverByName("GTiff").Create(tif, nx, ny, 1, gdal.GDT_Float32)
    r.SetGeoTransform((ox, cell, 0, oy, 0, -cell))
    r.SetProjection(srs.ExportToWkt())
    band = r.GetRasterBand(1)
    import array
    vals = array.array("f")
    for j in range(ny):
        for i in range(nx):
            x, y = ox + (i + 0.5) * cell - X0, oy - (j + 0.5) * cell - Y0
            vals.append(200 + 0.004 * x + 12 * abs(y) / 1000 + 8 * math.sin(x / 900) * math.cos(y / 700))
    band.WriteRaster(0, 0, nx, ny, vals.tobytes())
    r = None
    with open(os.path.join(OUT, "layers.txt"), "w") as f:
        f.write("# surfaces and layers of the GIS example (paths relative to the model file)\n"
                "surface top raster dem.tif\n"
                "surface mid constant 120\n"
                "surface base constant 60\n"
                "layer aquifer top mid sublayers 2 material domain\n"
                "layer aquitard mid base sublayers 1 material 10\n")
    print("wrote %s, %s, layers.txt in %s" % (path, tif, OUT))


main()
