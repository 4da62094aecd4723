#!/usr/bin/env python3
"""The mesh is the same whatever the number of threads (issue 19 item 3).

threads.py AQMESH OUTDIR MODEL.aqm...

Meshes every model in quad and tri mode with --threads 1, 2 and 3
(--compress none, so that the .vtu files are plain bytes) and compares
the 2- and 3-thread output folders with the 1-thread one: every file byte
for byte, except report.json, which must be equal once its wall times
("seconds") and its thread counts ("threads", "triangle_threads") are
left out.  The thread counts themselves are checked: the run asked for
1, 2 or 3 threads and, in tri mode on a model of two or more domains, that
many (at most one per domain) made the domains' triangles (else the
comparison would not show anything); in quad mode none (one mesh of the
whole, aq_tri_domains.h).  Exit 0 when all agree, 1 with the differences
named.
"""
import json
import os
import subprocess
import sys


def run(aqmesh, model, out, elements, threads):
    cmd = [aqmesh, model, "-o", out, "-q", "--elements", elements,
           "--compress", "none", "--threads", str(threads)]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SystemExit("FAILED: %s\n%s" % (" ".join(cmd), r.stderr))


def files(folder):
    out = []
    for root, _, names in os.walk(folder):
        for n in names:
            out.append(os.path.relpath(os.path.join(root, n), folder))
    return sorted(out)


THREADS = (1, 2, 3)


def threads_ok(label, rep, asked, elements):
    """The thread counts a run reports: asked for, and the triangles'."""
    nd = len(rep.get("domains", []))
    want = min(asked, nd) if nd >= 2 and elements == "tri" else 0
    t, tt = rep.get("threads"), rep.get("triangle_threads")
    if t != asked or tt != want:
        return ["%s: the %d-thread run reports threads %s, triangle_threads %s "
                "(%d domains: %d expected)" % (label, asked, t, tt, nd, want)]
    return []


def compare(a, b, label, elements, asked):
    bad = []
    fa, fb = files(a), files(b)
    if fa != fb:
        return ["%s: the runs wrote different files: %s / %s" % (label, fa, fb)]
    for f in fa:
        pa, pb = os.path.join(a, f), os.path.join(b, f)
        if f == "report.json":
            ra, rb = json.load(open(pa)), json.load(open(pb))
            bad += threads_ok(label, ra, 1, elements) + threads_ok(label, rb, asked, elements)
            for r in (ra, rb):
                for k in ("threads", "triangle_threads", "seconds"):
                    r.pop(k, None)
            if ra != rb:
                keys = sorted(k for k in set(ra) | set(rb) if ra.get(k) != rb.get(k))
                bad.append("%s: report.json differs in %s" % (label, keys))
        else:
            with open(pa, "rb") as x, open(pb, "rb") as y:
                if x.read() != y.read():
                    bad.append("%s: %s differs" % (label, f))
    return bad


def main():
    if len(sys.argv) < 4:
        raise SystemExit(__doc__)
    aqmesh, outdir, models = sys.argv[1], sys.argv[2], sys.argv[3:]
    bad = []
    for model in models:
        name = os.path.splitext(os.path.basename(model))[0]
        for elements in ("quad", "tri"):
            label = "%s %s" % (name, elements)
            outs = []
            for t in THREADS:
                o = os.path.join(outdir, "%s_%s_t%d" % (name, elements, t))
                run(aqmesh, model, o, elements, t)
                outs.append(o)
            diff = []
            for o, t in zip(outs[1:], THREADS[1:]):
                diff += compare(outs[0], o, "%s (1 and %d threads)" % (label, t), elements, t)
            print("%s: %s" % (label, "SAME" if not diff else "DIFFERS"))
            bad += diff
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
