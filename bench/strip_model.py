#!/usr/bin/env python3
"""Write a long strip two spacings wide whose outline is N model points.

  strip_model.py N OUT.aqm

The strip is N/2 spacings long (spacing 1) and 2 high; every boundary
point is a point of the file, listed in one loop, so the reader, the
river-width step and the boundary stages all see N points.  bench/strip.sh
meshes two sizes and prints the ratio of their times (issue 20: every
stage must stay O(n log n) in the number of points)."""
import sys

if len(sys.argv) != 3:
    sys.exit("usage: strip_model.py N OUT.aqm")
n = int(sys.argv[1])
half = max(n // 2, 2)
with open(sys.argv[2], "w") as f:
    f.write("aqmesh 1\n# strip of %d boundary points, 2 spacings wide\n" % (2 * half))
    for i in range(half):
        f.write("point %d %d 0 1\n" % (i + 1, i))
    for i in range(half):
        f.write("point %d %d 2 1\n" % (half + i + 1, half - 1 - i))
    f.write("domain strip material 1\nloop")
    for i in range(2 * half):
        f.write(" %d" % (i + 1))
    f.write("\nsurface top constant 0\nsurface bottom constant -10\n")
    f.write("layer aquifer top bottom sublayers 1 material 1\n")
