#!/usr/bin/env python3
"""Write a benchmark geometry twice: as an aqmesh model (.aqm) and as a gmsh
.geo with the same points, edges, sub-domains and spacing.

  grid_model.py N SIZE SPACING OUT_BASENAME [--distort SEED]

An N x N grid of square sub-domains over a SIZE x SIZE basin; every point
has the same spacing.  Interior grid points are characteristic points
(four domains meet there), so parity control is exercised.

--distort SEED moves every grid point (the outer ones too) by a
pseudo-random offset of up to DISTORT (22%) of a cell in x and in y,
drawn from Python's random.Random(SEED) so a seed always gives the same
model, and then rotates the whole grid by 20 degrees about its centre.
The domains become general convex quadrilaterals whose sides have unequal
lengths, so the number of spacing-long segments on a domain's boundary is
odd on some domains.  Every domain is checked to be convex with corner
angles between 30 and 150 degrees."""
import math
import random
import sys

DISTORT = 0.22      # largest offset, as a share of a cell, in x and in y
ROTATE_DEG = 20.0   # rotation of the whole grid about its centre

USAGE = "usage: grid_model.py N SIZE SPACING OUT_BASENAME [--distort SEED]"
args = sys.argv[1:]
seed = None
try:
    if "--distort" in args:
        k = args.index("--distort")
        seed = int(args[k + 1])
        del args[k:k + 2]
    if len(args) != 4:
        raise ValueError
    n, size, h, base = int(args[0]), float(args[1]), float(args[2]), args[3]
except (ValueError, IndexError):
    sys.exit(USAGE + "\n(N and SEED integers, SIZE and SPACING numbers)")
if n < 1 or not size > 0 or not h > 0:
    sys.exit(USAGE + "\n(N >= 1, SIZE and SPACING > 0)")
pid = lambda i, j: 1 + j * (n + 1) + i

xy = {}
for j in range(n + 1):
    for i in range(n + 1):
        xy[pid(i, j)] = (size * i / n, size * j / n)
if seed is not None:
    rng = random.Random(seed)
    cell = size / n
    for p in sorted(xy):
        x, y = xy[p]
        xy[p] = (x + rng.uniform(-DISTORT, DISTORT) * cell, y + rng.uniform(-DISTORT, DISTORT) * cell)
    c, s, mid = math.cos(math.radians(ROTATE_DEG)), math.sin(math.radians(ROTATE_DEG)), size / 2
    for p in xy:
        x, y = xy[p][0] - mid, xy[p][1] - mid
        xy[p] = (mid + c * x - s * y, mid + s * x + c * y)

corners = lambda i, j: [pid(i, j), pid(i + 1, j), pid(i + 1, j + 1), pid(i, j + 1)]
for j in range(n):
    for i in range(n):
        q = [xy[p] for p in corners(i, j)]
        for k in range(4):  # the loop runs counter-clockwise: every turn is to the left
            a, b, d = q[k - 1], q[k], q[(k + 1) % 4]
            u, v = (b[0] - a[0], b[1] - a[1]), (d[0] - b[0], d[1] - b[1])
            turn = math.degrees(math.atan2(u[0] * v[1] - u[1] * v[0], u[0] * v[0] + u[1] * v[1]))
            if not 30 <= 180 - turn <= 150:
                sys.exit("grid_model.py: domain d%d_%d has a corner of %.1f degrees" % (i, j, 180 - turn))

desc = "%d x %d grid of domains, %g x %g, spacing %g" % (n, n, size, size, h)
if seed is not None:
    desc += ", distorted (seed %d, offsets up to %g of a cell, rotated %g degrees)" % (seed, DISTORT, ROTATE_DEG)
with open(base + ".aqm", "w") as f:
    f.write("aqmesh 1\n# benchmark: %s\n" % desc)
    for p in sorted(xy):
        f.write("point %d %.6f %.6f %g\n" % (p, xy[p][0], xy[p][1], h))
    for j in range(n):
        for i in range(n):
            f.write("domain d%d_%d material %d\n" % (i, j, 1 + j * n + i))
            f.write("loop %s\n" % " ".join(map(str, corners(i, j))))
with open(base + ".geo", "w") as f:
    f.write("// benchmark: same geometry as %s.aqm (%s)\n" % (base.split("/")[-1], desc))
    for p in sorted(xy):
        f.write("Point(%d) = {%.6f, %.6f, 0, %g};\n" % (p, xy[p][0], xy[p][1], h))
    lines = {}
    def line(a, b):
        key = (min(a, b), max(a, b))
        if key not in lines:
            lines[key] = len(lines) + 1
            f.write("Line(%d) = {%d, %d};\n" % (lines[key], key[0], key[1]))
        return lines[key] if a < b else -lines[key]
    s = 0
    for j in range(n):
        for i in range(n):
            c = corners(i, j)
            ids = [line(c[k], c[(k + 1) % 4]) for k in range(4)]
            s += 1
            f.write("Curve Loop(%d) = {%s};\nPlane Surface(%d) = {%d};\n" % (s, ", ".join(map(str, ids)), s, s))
