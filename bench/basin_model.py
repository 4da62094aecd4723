#!/usr/bin/env python3
"""Write a basin-like benchmark geometry twice: as an aqmesh model (.aqm)
and as a gmsh .geo with the same points, edges, sub-domains and spacing.

  basin_model.py QUADS OUT_BASENAME

The basin is what a groundwater model looks like, not a lattice: a
smooth outline (one closed B-spline through NOUT points), four sub-domains
separated by a tree of interfaces with bends (some of them curves), three
river reaches on those interfaces that meet at two junctions, a spacing
graded from RIVER_H (on the rivers and at the well) to OUTER_H (on the
outline), and a pumping well.  QUADS sets the size: the outline is scaled
so that aqmesh's all-quad mesh has roughly that many quadrilaterals
(QUADS_PER_AREA, measured on this geometry).

gmsh gets the same points with the same mesh sizes; its outline is a
`Spline` through the same points (gmsh's interpolating spline, not
aqmesh's chord-length B-spline: the two curves differ by a small fraction
of a spacing), the interfaces the same straight lines and splines, and
the well an embedded point."""
import math
import sys

NOUT = 48             # outline points (a multiple of 4; dense enough that aqmesh's
                       # B-spline and gmsh's Spline through them nearly agree)
RIVER_H = 0.3          # spacing on the rivers and at the well (model units)
OUTER_H = 0.8          # spacing on the outline
ZONE_H = 0.55          # spacing on the interface that is not a river
QUADS_PER_AREA = 4.58  # aqmesh quads per unit area of this geometry (measured)
BASE_AREA = 6.96e3     # area of the outline below at scale 1 (measured)

USAGE = "usage: basin_model.py QUADS OUT_BASENAME"
try:
    target, base = float(sys.argv[1]), sys.argv[2]
except (IndexError, ValueError):
    sys.exit(USAGE)
if not target > 0:
    sys.exit(USAGE + " (QUADS > 0)")
scale = math.sqrt(target / (QUADS_PER_AREA * BASE_AREA))

pts = {}   # id -> (x, y, spacing)


def pt(pid, x, y, h):
    pts[pid] = (scale * x, scale * y, h)


# the outline: NOUT points on a lobed oval, about 110 x 80 at scale 1
for k in range(NOUT):
    a = 2 * math.pi * k / NOUT
    r = 1.0 + 0.12 * math.cos(3 * a) + 0.05 * math.sin(5 * a)
    pt(1 + k, 55 * r * math.cos(a), 40 * r * math.sin(a), OUTER_H)
# outline points where interfaces end: S (outlet, bottom), W (west),
# N (north), E (east)
E, N, W, S = 1, 1 + NOUT // 4, 1 + NOUT // 2, 1 + 3 * NOUT // 4
for p in (S, W, N, E):
    x, y, _ = pts[p]
    pts[p] = (x, y, RIVER_H)
# junctions and interface bends
pt(120, 2, -8, RIVER_H)      # junction J1
pt(121, 10, 12, RIVER_H)     # junction J2
pt(122, -1, -24, RIVER_H)    # on reach Lower (outlet S -> J1)
pt(123, 3, -16, RIVER_H)
pt(124, 4, -1, RIVER_H)      # on reach Middle (J1 -> J2), a curve
pt(125, 8, 6, RIVER_H)
pt(126, 24, 11, RIVER_H)     # on reach East (J2 -> 1), a curve
pt(127, 38, 7, RIVER_H)
pt(128, -20, -6, ZONE_H)     # zone border J1 -> 9, not a river
pt(129, -36, -3, ZONE_H)
pt(130, 8, 24, ZONE_H)       # zone border J2 -> 5, not a river
pt(131, 6, 33, ZONE_H)
pt(140, -22, 18, RIVER_H)   # the well, in the north-west zone

lower = [S, 122, 123, 120]
middle = [120, 124, 125, 121]
east = [121, 126, 127, E]
west_border = [120, 128, 129, W]
north_border = [121, 130, 131, N]
outline = list(range(1, NOUT + 1))


def arc(a, b):
    """Outline points from a to b counter-clockwise (both included)."""
    i, j = outline.index(a), outline.index(b)
    return outline[i:j + 1] if i <= j else outline[i:] + outline[:j + 1]


# domains, each loop as a closed list of point ids
rev = lambda c: list(reversed(c))
domains = [
    ("south_east", 1, arc(S, E)[:-1] + rev(east)[:-1] + rev(middle)[:-1] + rev(lower)[:-1]),
    ("north_east", 2, arc(E, N)[:-1] + rev(north_border)[:-1] + east[:-1]),
    ("north_west", 3, arc(N, W)[:-1] + rev(west_border)[:-1] + middle[:-1] + north_border[:-1]),
    ("south_west", 4, arc(W, S)[:-1] + lower[:-1] + west_border[:-1]),
]
curves = [outline + [1], middle, east]   # the outline is one closed B-spline
rivers = [("Lower", lower), ("Middle", middle), ("East", east)]

desc = "basin benchmark, target %d quads (scale %.4g)" % (target, scale)
with open(base + ".aqm", "w") as f:
    f.write("aqmesh 1\n# %s: 4 domains, 3 river reaches meeting at 2 junctions,\n"
            "# spacing graded %g (rivers, well) to %g (outline), one well\n"
            % (desc, RIVER_H, OUTER_H))
    for p in sorted(pts):
        x, y, h = pts[p]
        f.write("point %d %.9g %.9g %g\n" % (p, x, y, h))
    for c in curves:
        f.write("curve %s\n" % " ".join(map(str, c)))
    for name, mat, loop in domains:
        f.write("domain %s material %d\nloop %s\n" % (name, mat, " ".join(map(str, loop))))
    for name, chain in rivers:
        f.write("river %s %s\n" % (name, " ".join(map(str, chain))))
    f.write("well 140\n")

with open(base + ".geo", "w") as f:
    f.write("// %s: the geometry of %s.aqm\n" % (desc, base.split("/")[-1]))
    for p in sorted(pts):
        x, y, h = pts[p]
        f.write("Point(%d) = {%.9g, %.9g, 0, %g};\n" % (p, x, y, h))
    # gmsh curves: the outline in four splines between the interface ends,
    # Middle and East as splines, the other chains as polylines
    curves_geo = []   # (gmsh id, point chain)

    def add(kind, chain):
        curves_geo.append((len(curves_geo) + 1, chain))
        f.write("%s(%d) = {%s};\n" % (kind, len(curves_geo), ", ".join(map(str, chain))))

    def polyline(chain):
        for a, b in zip(chain, chain[1:]):
            add("Line", [a, b])

    for a, b in ((S, E), (E, N), (N, W), (W, S)):
        add("Spline", arc(a, b))
    add("Spline", middle)
    add("Spline", east)
    polyline(lower)
    polyline(west_border)
    polyline(north_border)

    def loop_curves(loop):
        """The loop as a sequence of the curves above, each matched point by
        point, forward (+id) or backward (-id)."""
        ids, i, n = [], 0, len(loop)
        closed = loop + loop[:1]
        while i < n:
            for cid, chain in curves_geo:
                m = len(chain)
                seg = closed[i:i + m]
                if seg == chain or seg == chain[::-1]:
                    ids.append(cid if seg == chain else -cid)
                    i += m - 1
                    break
            else:
                sys.exit("basin_model.py: no gmsh curve from point %d" % closed[i])
        return ids

    for s, (name, mat, loop) in enumerate(domains, 1):
        f.write("Curve Loop(%d) = {%s};\nPlane Surface(%d) = {%d};\n"
                % (s, ", ".join(map(str, loop_curves(loop))), s, s))
    f.write("Point{140} In Surface{3};\n")
