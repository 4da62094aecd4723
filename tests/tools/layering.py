#!/usr/bin/env python3
"""layering.py SRC [--edges]: check that the libraries above src2d/ depend on
each other in one direction only, and print the dependency graph.

The layers, from the top: cli (the program) -> io (every file written or
read) -> extrude (the 3D mesh and its pipeline) -> layers (surfaces and
the layer stack) -> src2d (the 2D generator; its own stage order is
checked by CMake, AQ_SRC2D_STAGES).  include/aqmesh.h gathers them all.

A file depends on another when it #includes it or calls a function
defined in it.  The check fails (exit 1) when
  - a file includes a header of a higher layer, or calls a function
    defined in a higher layer;
  - two files of src2d/, cli/, io/, extrude/ or layers/ depend on each other,
    directly or through others (a file cycle: a .c file depends on the
    headers it includes and on the .c files whose functions it calls).
With --edges the file-level edges are printed as well.
"""
import os
import re
import sys

RANK = {"src2d": 0, "layers": 1, "extrude": 2, "io": 3, "cli": 4, "include": 5}
CHECKED = ("src2d", "layers", "extrude", "io", "cli")


def strip(text):
    """Source text without comments and string literals."""
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    return re.sub(r'"(\\.|[^"\\\n])*"', '""', text)


def main():
    src = sys.argv[1]
    show_edges = "--edges" in sys.argv
    files = {}  # relative path -> text
    for top in RANK:
        for root, _, names in os.walk(os.path.join(src, top)):
            for n in names:
                if n.endswith((".c", ".h", ".cpp")):
                    p = os.path.relpath(os.path.join(root, n), src)
                    files[p] = open(os.path.join(src, p), errors="replace").read()
    header = {}  # basename -> path
    for p in files:
        if p.endswith(".h"):
            header[os.path.basename(p)] = p
    layer = lambda p: p.split(os.sep)[0]

    defined = {}  # function -> file that defines it
    defn = re.compile(r"^(?!static\b)[A-Za-z_][\w \t\*]*?\b(aq_\w+)\s*\([^;{]*\)\s*\{", re.M)
    for p, t in files.items():
        for m in defn.finditer(strip(t)):
            defined.setdefault(m.group(1), p)
    edges = {}  # (from file, to file or "src2d") -> reason
    errors = []
    inc = re.compile(r'^\s*#\s*include\s*"([^"]+)"', re.M)
    for p, t in sorted(files.items()):
        if layer(p) == "src2d":
            continue
        targets = []
        for m in inc.finditer(t):
            h = header.get(os.path.basename(m.group(1)))
            if h:
                targets.append((h, "includes " + os.path.basename(h)))
        calls = set() if p.endswith(".h") else set(re.findall(r"\b(aq_\w+)\s*\(", strip(t)))
        for m in calls:
            q = defined.get(m)
            if q and q != p:
                targets.append((q, "calls " + m))
        for q, why in targets:
            if RANK[layer(q)] > RANK[layer(p)]:
                errors.append("%s %s (%s is above %s)" % (p, why, layer(q), layer(p)))
            a, b = p, q
            if layer(b) == "src2d":
                b = "src2d"
            if a != b:
                edges.setdefault((a, b), why)

    # file cycles among the checked layers (depth-first search)
    graph = {}
    for a, b in edges:
        if layer(a) in CHECKED and layer(b) in CHECKED:
            graph.setdefault(a, set()).add(b)
    state, stack = {}, []

    def visit(n):
        state[n] = 1
        stack.append(n)
        for m in sorted(graph.get(n, ())):
            if state.get(m) == 1:
                cyc = stack[stack.index(m):] + [m]
                errors.append("file cycle: " + " -> ".join(cyc))
            elif m not in state:
                visit(m)
        stack.pop()
        state[n] = 2

    for n in sorted(graph):
        if n not in state:
            visit(n)

    mod = {}
    for a, b in edges:
        la, lb = layer(a), (b if b == "src2d" else layer(b))
        if la != lb:
            mod[(la, lb)] = mod.get((la, lb), 0) + 1
    print("layer edges (files that depend on the lower layer):")
    for (a, b), n in sorted(mod.items(), key=lambda e: (-RANK[e[0][0]], -RANK[e[0][1]])):
        print("  %s -> %s (%d)" % (a, b, n))
    if show_edges:
        print("file edges:")
        for (a, b), why in sorted(edges.items()):
            if layer(a) in CHECKED or layer(a) == "include":
                print("  %s -> %s   (%s)" % (a, b, why))
    for e in errors:
        print("layering: " + e)
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
