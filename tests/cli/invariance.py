#!/usr/bin/env python3
"""Position, scale and curve-direction invariance of the 2D mesh.

Usage: invariance.py AQMESH OUTDIR [--tol REL] [--abs N] [--arg ARG]... MODEL.aqm...

For every model, writes transformed copies (translated by (1e6, -5e6) and
by (-3e5, 2.7e6); coordinates, spacings and river widths scaled by 1e-3 and
by 1e3; every curve listed backwards), meshes the original and every copy in quad and in tri mode, and
compares the per-domain counts (triangles, quads, nodes) from report.json.
Layer, surface and min-thickness statements are dropped (this is a 2D
study).  A count differs too much when it is more than max(ABS, REL * n)
away from the original's (defaults: 1 element, 0.5%).  Prints one line per
model and variant with the worst difference; exits 1 if any variant
differs too much or fails to mesh, 0 otherwise.  Every --arg is passed
on to aqmesh (e.g. --arg=--no-frame shows what the frame is for).
"""
import json
import os
import subprocess
import sys

VARIANTS = [
    ("shift_1e6_m5e6", 1.0, 1e6, -5e6),
    ("shift_m3e5_2.7e6", 1.0, -3e5, 2.7e6),
    ("scale_1e-3", 1e-3, 0.0, 0.0),
    ("scale_1e3", 1e3, 0.0, 0.0),
    ("curves_reversed", 1.0, 0.0, 0.0),   # every curve statement listed backwards
]


def transform(text, s, dx, dy, reverse_curves=False):
    """The model text with x -> s x + dx, y -> s y + dy, lengths -> s len;
    with reverse_curves, each `curve` lists its points backwards (the same
    curve: an outline curve against its loop once took 100 times too many
    boundary nodes)."""
    out = []
    for line in text.splitlines():
        body = line.split("#", 1)[0]
        tok = body.split()
        if not tok:
            out.append(line)
            continue
        kw = tok[0]
        if kw in ("layer", "surface"):
            continue
        if kw == "option" and len(tok) > 1 and tok[1] == "min-thickness":
            continue
        if kw == "point" and len(tok) == 5:
            x, y, h = float(tok[2]), float(tok[3]), float(tok[4])
            tok = [tok[0], tok[1], repr(s * x + dx), repr(s * y + dy), repr(s * h)]
        elif kw == "curve" and reverse_curves:
            tok = [tok[0]] + tok[1:][::-1]
        elif kw == "river" and len(tok) > 3 and tok[2] == "width":
            tok[3] = repr(s * float(tok[3]))
        out.append(" ".join(tok))
    return "\n".join(out) + "\n"


def strip_3d(text):
    return transform(text, 1.0, 0.0, 0.0)


EXTRA = []


def run(aqmesh, path, outdir, mode):
    cmd = [aqmesh, path, "-o", outdir, "-q"] + EXTRA
    if mode == "tri":
        cmd += ["--elements", "tri"]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        return None, p.stderr.strip()
    with open(os.path.join(outdir, "report.json")) as f:
        rep = json.load(f)
    # the test models are ordinary: their snapped frame must be valid
    want = "world" if "--no-frame" in EXTRA else "snapped"
    if rep.get("frame") != want:
        return None, "meshed in the %s frame, not %s" % (rep.get("frame"), want)
    counts = []
    for d in rep["domains"]:
        keys = ("triangles", "nodes") if mode == "tri" else ("quads", "nodes")
        counts.append({k: d.get(k, 0) for k in keys})
    return counts, ""


def main(argv):
    args = argv[1:]
    rel, absn = 0.005, 1
    if "--tol" in args:
        i = args.index("--tol")
        rel = float(args[i + 1])
        del args[i:i + 2]
    if "--abs" in args:
        i = args.index("--abs")
        absn = int(args[i + 1])
        del args[i:i + 2]
    for a in [a for a in args if a.startswith("--arg=")]:
        EXTRA.append(a[len("--arg="):])
        args.remove(a)
    aqmesh, outdir, models = args[0], args[1], args[2:]
    os.makedirs(outdir, exist_ok=True)
    bad = 0
    worst_all = {}
    for model in models:
        with open(model) as f:
            text = f.read()
        base = os.path.splitext(os.path.basename(model))[0]
        # The transformed copies are written next to the original so that
        # relative paths (rasters) would still resolve; they have none.
        orig_path = os.path.join(outdir, base + ".orig.aqm")
        with open(orig_path, "w") as f:
            f.write(strip_3d(text))
        for mode in ("quad", "tri"):
            ref, err = run(aqmesh, orig_path, os.path.join(outdir, base + ".orig." + mode), mode)
            if ref is None:
                print("%s %s original: FAILED: %s" % (base, mode, err))
                bad += 1
                continue
            for name, s, dx, dy in VARIANTS:
                vpath = os.path.join(outdir, "%s.%s.aqm" % (base, name))
                with open(vpath, "w") as f:
                    f.write(transform(text, s, dx, dy, name == "curves_reversed"))
                got, err = run(aqmesh, vpath, os.path.join(outdir, "%s.%s.%s" % (base, name, mode)), mode)
                if got is None:
                    print("%s %s %s: FAILED: %s" % (base, mode, name, err))
                    bad += 1
                    continue
                worst, worst_rel, where = 0, 0.0, ""
                ok = len(got) == len(ref)
                for i, (a, b) in enumerate(zip(ref, got)):
                    for k in a:
                        d = abs(a[k] - b[k])
                        r = d / max(1, a[k])
                        if d > max(absn, rel * a[k]):
                            ok = False
                        if r > worst_rel or (d > worst and r >= worst_rel):
                            worst, worst_rel, where = d, r, "domain %d %s %d->%d" % (i, k, a[k], b[k])
                key = (mode, name)
                if worst_rel >= worst_all.get(key, (0.0, ""))[0]:
                    worst_all[key] = (worst_rel, "%s: %s" % (base, where))
                print("%s %s %s: %s worst %d (%.3f%%) %s" %
                      (base, mode, name, "ok" if ok else "DIFFERS", worst, 100 * worst_rel, where))
                if not ok:
                    bad += 1
    print("worst per variant:")
    for key in sorted(worst_all):
        print("  %s %s: %.3f%% %s" % (key[0], key[1], 100 * worst_all[key][0], worst_all[key][1]))
    print("%d failure(s)" % bad)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
