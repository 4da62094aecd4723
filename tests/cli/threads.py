#!/usr/bin/env python3
"""The mesh is the same whatever the number of threads (issue 19 item 3).

threads.py AQMESH OUTDIR MODEL.aqm...

Meshes every model in quad and tri mode with --threads 1 and --threads 2
(--compress none, so that the .vtu files are plain bytes) and compares the
two output folders: every file byte for byte, except report.json, which
must be equal once its wall times ("seconds") and its thread counts
("threads", "domain_threads") are left out.  The thread counts themselves
are checked: the run asked for 1 or 2 threads and, with 2 threads on a
model of two or more domains, 2 meshed the domains (else the comparison
would not show anything).  Exit 0 when
all agree, 1 with the differences named.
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


def compare(a, b, label, threads_b):
    bad = []
    fa, fb = files(a), files(b)
    if fa != fb:
        return ["%s: the runs wrote different files: %s / %s" % (label, fa, fb)]
    for f in fa:
        pa, pb = os.path.join(a, f), os.path.join(b, f)
        if f == "report.json":
            ra, rb = json.load(open(pa)), json.load(open(pb))
            ta, tb = ra.pop("threads", None), rb.pop("threads", None)
            da, db = ra.pop("domain_threads", None), rb.pop("domain_threads", None)
            ra.pop("seconds", None)
            rb.pop("seconds", None)
            nd = len(ra.get("domains", []))
            if ta != 1 or da != 1:
                bad.append("%s: the 1-thread run reports threads %s, domain_threads %s" %
                           (label, ta, da))
            if tb != threads_b or db != min(threads_b, nd):
                bad.append("%s: the %d-thread run reports threads %s, domain_threads %s "
                           "(%d domains)" % (label, threads_b, tb, db, nd))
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
            for t in (1, 2):
                o = os.path.join(outdir, "%s_%s_t%d" % (name, elements, t))
                run(aqmesh, model, o, elements, t)
                outs.append(o)
            diff = compare(outs[0], outs[1], label, 2)
            print("%s: %s" % (label, "SAME" if not diff else "DIFFERS"))
            bad += diff
    for b in bad:
        print(b)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
