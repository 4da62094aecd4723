#!/usr/bin/env bash
# bench/compare.sh REF -- before/after: the same models meshed, in one run,
# by aqmesh built from git revision REF and from the working tree (both
# Release), alternating, best of AQ_BENCH_REPEAT (default 3) runs each.
#
#   bash bench/compare.sh ddbe6fe
#
# Models: the 3 x 3 grid (about 1 million triangles, 500,000 quads), its
# distorted twin (about 200,000 triangles) and the bundled basin example
# (2D and 3D).  Prints, per model and mode, the stage seconds that
# report.json gives (boundary, triangles, quads, coverage check, 3D,
# write), the wall time and the CPU time (user + system: what a loaded
# machine does not inflate), for REF and for the tree, with the ratio
# new/ref of the CPU time; and whether the two meshes are the same size.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
ref=${1:?usage: bench/compare.sh REF}
reps=${AQ_BENCH_REPEAT:-3}
work=$(mktemp -d)
trap 'git -C "$root" worktree remove --force "$work/src" >/dev/null 2>&1 || true; rm -rf "$work"' EXIT

git -C "$root" worktree add --detach "$work/src" "$ref" >/dev/null 2>&1
for side in ref new; do
  src=$root; [ $side = ref ] && src=$work/src
  cmake -S "$src" -B "$work/build-$side" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF >/dev/null
  cmake --build "$work/build-$side" -j2 --target aqmesh >/dev/null
done
python3 "$here/grid_model.py" 3 1000 1.5 "$work/grid"
python3 "$here/grid_model.py" 3 1000 3.5 "$work/distorted" --distort 1

run() { # side model mode out -> prints "wall cpu" (cpu: user + system seconds)
  /usr/bin/time -f "%e %U %S" -o "$work/time" "$work/build-$1/aqmesh" "$2" -o "$4" --elements "$3" --quiet
  python3 -c "w, u, s = map(float, open('$work/time').read().split()[-3:]); print(w, u + s)"
}

printf '%-10s %-4s %-4s %8s %8s %8s %8s %8s %8s %8s %8s %10s %8s\n' model mode side boundary tris quads coverage 3D write wall cpu elements cpu/ref
for spec in "grid:$work/grid.aqm" "distorted:$work/distorted.aqm" "basin:$root/examples/basin.aqm"; do
  name=${spec%%:*}; model=${spec#*:}
  for mode in tri quad; do
    for i in $(seq "$reps"); do
      for side in ref new; do
        run $side "$model" $mode "$work/out-$side-$i" > "$work/wall-$side-$i"
        mv "$work/wall-$side-$i" "$work/out-$side-$i/wall"
      done
    done
    python3 - "$work" "$reps" "$name" "$mode" <<'PY'
import json, sys
work, reps, name, mode = sys.argv[1], int(sys.argv[2]), sys.argv[3], sys.argv[4]
keys = ["boundary", "triangles", "quads", "coverage_check", "layers_3d", "write"]
best = {}
for side in ("ref", "new"):
    rows = []
    for i in range(1, reps + 1):
        d = f"{work}/out-{side}-{i}"
        r = json.load(open(d + "/report.json"))
        t = r["seconds"]
        wall, cpu = map(float, open(d + "/wall").read().split())
        rows.append(([t.get(k, 0.0) for k in keys], wall, cpu,
                     r["mesh2d"]["triangles"] + r["mesh2d"]["quads"]))
    # best of the runs, stage by stage
    best[side] = ([min(x[0][k] for x in rows) for k in range(len(keys))],
                  min(x[1] for x in rows), min(x[2] for x in rows), rows[0][3])
for side in ("ref", "new"):
    s, wall, cpu, ne = best[side]
    ratio = "%8.2f" % (cpu / best["ref"][2]) if side == "new" and best["ref"][2] > 0 else "%8s" % ""
    print("%-10s %-4s %-4s %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %8.3f %10d %s" %
          (name, mode, side, s[0], s[1], s[2], s[3], s[4], s[5], wall, cpu, ne, ratio))
if best["ref"][3] != best["new"][3]:
    print("   (element counts differ: ref %d, new %d)" % (best["ref"][3], best["new"][3]))
PY
    rm -rf "$work"/out-*
  done
done
