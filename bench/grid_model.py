#!/usr/bin/env python3
"""Write a benchmark geometry twice: as an aqmesh model (.aqm) and as a gmsh
.geo with the same points, edges, sub-domains and spacing.

  grid_model.py N SIZE SPACING OUT_BASENAME

An N x N grid of square sub-domains over a SIZE x SIZE basin; every point
has the same spacing.  Interior grid points are characteristic points
(four domains meet there), so parity control is exercised."""
import sys

n, size, h, base = int(sys.argv[1]), float(sys.argv[2]), float(sys.argv[3]), sys.argv[4]
pid = lambda i, j: 1 + j * (n + 1) + i
with open(base + ".aqm", "w") as f:
    f.write("aqmesh 1\n# benchmark: %d x %d grid of domains, %g x %g, spacing %g\n" % (n, n, size, size, h))
    for j in range(n + 1):
        for i in range(n + 1):
            f.write("point %d %.6f %.6f %g\n" % (pid(i, j), size * i / n, size * j / n, h))
    for j in range(n):
        for i in range(n):
            f.write("domain d%d_%d material %d\n" % (i, j, 1 + j * n + i))
            f.write("loop %d %d %d %d\n" % (pid(i, j), pid(i + 1, j), pid(i + 1, j + 1), pid(i, j + 1)))
with open(base + ".geo", "w") as f:
    f.write("// benchmark: same geometry as %s.aqm\n" % base.split("/")[-1])
    for j in range(n + 1):
        for i in range(n + 1):
            f.write("Point(%d) = {%.6f, %.6f, 0, %g};\n" % (pid(i, j), size * i / n, size * j / n, h))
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
            c = [pid(i, j), pid(i + 1, j), pid(i + 1, j + 1), pid(i, j + 1)]
            ids = [line(c[k], c[(k + 1) % 4]) for k in range(4)]
            s += 1
            f.write("Curve Loop(%d) = {%s};\nPlane Surface(%d) = {%d};\n" % (s, ", ".join(map(str, ids)), s, s))
