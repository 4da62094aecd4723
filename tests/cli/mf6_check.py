#!/usr/bin/env python3
"""Run MODFLOW 6 on an aqmesh --mf6 export and check what it computed.

usage: mf6_check.py OUT [--mf6 PATH] [--linear] [--series XI K1 K2] [--pinch]

OUT is aqmesh's output folder (OUT/mf6 is run).  The mf6 program is the
environment variable AQ_MF6, else PATH given with --mf6 (the shared tools
folder), else mf6 on PATH; without one the test is skipped (exit 77).
Always: "Normal termination of simulation" and every budget's PERCENT
DISCREPANCY within 0.01 %.  --linear: heads 10 and 0 on the west and east
boundaries with one K, so the heads must be linear in x to 1e-6;
--series: two materials meeting at x = XI, heads against the
series-resistance solution to 1e-6; --pinch: the grid must have IDOMAIN -1
cells.  Standard library only."""
import os
import re
import shutil
import struct
import subprocess
import sys
import time

BUDGET_BOUND = 0.01  # percent
HEAD_BOUND = 1e-6


def find_mf6(shared):
    for cand in (os.environ.get("AQ_MF6"), shared, shutil.which("mf6")):
        if cand and os.path.isfile(cand) and os.access(cand, os.X_OK):
            return cand
    return None


def read_disv(path):
    """NLAY, NCPL, centroids [(x, y)] and IDOMAIN [layer][cell] of model.disv."""
    text = open(path).read()
    nlay = int(re.search(r"^\s*NLAY\s+(\d+)", text, re.M).group(1))
    ncpl = int(re.search(r"^\s*NCPL\s+(\d+)", text, re.M).group(1))
    cells = text.split("BEGIN cell2d")[1].split("END cell2d")[0].split()
    xy, i = [], 0
    while i < len(cells):
        nv = int(cells[i + 3])
        xy.append((float(cells[i + 1]), float(cells[i + 2])))
        i += 4 + nv
    ido = text.split("IDOMAIN LAYERED")[1].split("END griddata")[0]
    vals = [int(v) for v in ido.replace("INTERNAL FACTOR 1", " ").split()]
    assert len(xy) == ncpl and len(vals) == nlay * ncpl, "model.disv: bad sizes"
    return nlay, ncpl, xy, [vals[k * ncpl:(k + 1) * ncpl] for k in range(nlay)]


def read_heads(path, nlay, ncpl):
    """Heads [layer][cell] of the last time step (MODFLOW 6 binary head file)."""
    data = open(path, "rb").read()
    heads, off = {}, 0
    while off < len(data):
        kstp, kper, pertim, totim, text, ncol, nrow, ilay = struct.unpack_from("<iidd16siii", data, off)
        off += 52
        n = ncol * nrow
        heads[ilay] = struct.unpack_from("<%dd" % n, data, off)
        off += 8 * n
    assert sorted(heads) == list(range(1, nlay + 1)), "head file: layers %s" % sorted(heads)
    assert all(len(h) == ncpl for h in heads.values())
    return [heads[k + 1] for k in range(nlay)]


def chd_x(sim, xy):
    """Mean centroid x of the fixed-head cells of each boundary name."""
    xs = {}
    path = os.path.join(sim, "model.chd")
    body = open(path).read().split("BEGIN period 1")[1].split("END period")[0]
    for line in body.splitlines():
        w = line.split()
        if w:
            xs.setdefault(w[3], []).append(xy[int(w[1]) - 1][0])
    return {k: sum(v) / len(v) for k, v in xs.items()}


def run(sim, mf6):
    t0 = time.monotonic()
    p = subprocess.run([mf6], cwd=sim, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    dt = time.monotonic() - t0
    lst = open(os.path.join(sim, "mfsim.lst")).read() if os.path.exists(os.path.join(sim, "mfsim.lst")) else ""
    if "Normal termination of simulation" not in lst:
        sys.exit("FAIL: mf6 did not terminate normally (exit %d):\n%s" % (p.returncode, p.stdout[-3000:]))
    disc = [abs(float(v)) for v in re.findall(r"PERCENT DISCREPANCY =\s*([-+.\dEe]+)",
                                               open(os.path.join(sim, "model.lst")).read())]
    if not disc:
        sys.exit("FAIL: model.lst has no budget (PERCENT DISCREPANCY)")
    if max(disc) > BUDGET_BOUND:
        sys.exit("FAIL: budget discrepancy %.4g %% > %g %%" % (max(disc), BUDGET_BOUND))
    return dt, max(disc)


def worst_error(heads, ido, xy, exact):
    worst = 0.0
    for k, layer in enumerate(heads):
        for c, h in enumerate(layer):
            if ido[k][c] > 0:
                worst = max(worst, abs(h - exact(xy[c][0])))
    return worst


def linear_error(heads, ido, xy, xs):
    xw, xe = xs["west"], xs["east"]
    return worst_error(heads, ido, xy, lambda x: 10.0 * (xe - x) / (xe - xw))


def series_error(heads, ido, xy, xs, xi, k1, k2):
    xw, xe = xs["west"], xs["east"]
    q = 10.0 / ((xi - xw) / k1 + (xe - xi) / k2)  # Darcy flux through both materials
    return worst_error(heads, ido, xy, lambda x: 10.0 - q * (x - xw) / k1 if x <= xi else q * (xe - x) / k2)


def main(argv):
    out, args = argv[1], argv[2:]
    shared = args[args.index("--mf6") + 1] if "--mf6" in args else None
    mf6 = find_mf6(shared)
    if not mf6:
        print("SKIP: no MODFLOW 6 program (set AQ_MF6, or put it at %s or on PATH)" % shared)
        return 77
    sim = os.path.join(out, "mf6")
    leftovers = [f for f in os.listdir(out) if f.startswith("mf6.")]
    if leftovers:
        sys.exit("FAIL: temporary folders left: %s" % leftovers)
    dt, disc = run(sim, mf6)
    nlay, ncpl, xy, ido = read_disv(os.path.join(sim, "model.disv"))
    npass = sum(v < 0 for layer in ido for v in layer)
    msg = "mf6 %s: NLAY %d NCPL %d, %d IDOMAIN -1 cells, normal termination in %.3f s, " \
          "budget discrepancy %.2g %%" % (sim, nlay, ncpl, npass, dt, disc)
    if "--pinch" in args and npass == 0:
        sys.exit("FAIL: " + msg + ": no IDOMAIN -1 cell in a pinch-out model")
    err = None
    if "--linear" in args or "--series" in args:
        heads = read_heads(os.path.join(sim, "model.hds"), nlay, ncpl)
        xs = chd_x(sim, xy)
        if "--linear" in args:
            err = linear_error(heads, ido, xy, xs)
        else:
            i = args.index("--series")
            err = series_error(heads, ido, xy, xs, *[float(v) for v in args[i + 1:i + 4]])
        msg += ", worst head error %.3g" % err
    print(msg)
    if err is not None and err > HEAD_BOUND:
        sys.exit("FAIL: head error %.3g > %g" % (err, HEAD_BOUND))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
