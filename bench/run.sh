#!/usr/bin/env bash
# bench/run.sh -- build aqmesh in Release and print the benchmark tables.
#
#   bash bench/run.sh [SPACING]
#
# 1. the stage benchmarks (bench_tri, bench_quad, bench_extrude), each of
#    which prints its own table;
# 2. the whole 2D pipeline of the aqmesh program on a 3 x 3 grid of domains
#    (1000 x 1000, default spacing 1.5: about 1 million triangles, 500,000
#    quads), and, when gmsh is installed, the same geometry through gmsh
#    (Frontal-Delaunay 6 and Delaunay 5; recombination with Blossom (1) and
#    Blossom full-quad (3)), with quality measured by bench_msh_quality the
#    same way aqmesh measures its own.
# Timings are wall-clock seconds on this machine; peak memory from
# /usr/bin/time when available.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(dirname "$here")
build=${AQ_BENCH_BUILD:-$root/build-bench}
h=${1:-1.5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBUILD_TESTING=OFF >/dev/null
cmake --build "$build" -j2 >/dev/null

for b in bench_tri bench_quad bench_extrude; do
  if [ -x "$build/bench/$b" ]; then
    echo "== $b"
    "$build/bench/$b"
    echo
  fi
done

python3 "$here/grid_model.py" 3 1000 "$h" "$work/grid"
timer() { if [ -x /usr/bin/time ]; then /usr/bin/time -f "%e %M" "$@" 2>"$work/time" >/dev/null; tail -1 "$work/time"; else local t0=$(date +%s.%N); "$@" >/dev/null 2>&1; echo "$(echo "$(date +%s.%N) - $t0" | bc) 0"; fi; }

echo "== whole 2D pipeline, 3x3 domains, 1000 x 1000, spacing $h"
printf '%-28s %10s %10s %10s %7s %7s %8s %9s %9s %8s\n' mesher tris_left quads nodes sj_min sj_mean sj>=0.5 irregular seconds peak_MB
read -r secs kb < <(timer "$build/aqmesh" "$work/grid.aqm" -o "$work/aq" --quiet)
python3 - "$work/aq/report.json" "$secs" "$kb" <<'PY'
import json, sys
r = json.load(open(sys.argv[1])); d = r["domains"]
q = sum(x["quads"] for x in d); tl = sum(x["triangles_left"] for x in d)
smin = min(x["sj_min"] for x in d); smean = sum(x["sj_mean"] * x["quads"] for x in d) / q
ge = sum(x["sj_ge_0_5"] * x["quads"] for x in d) / q
irr = sum(x["irregular_share"] * x["quads"] for x in d) / q
print("%-28s %10d %10d %10d %7.3f %7.3f %8.3f %9.3f %9.2f %8.0f" % ("aqmesh", tl, q, r["mesh2d"]["nodes"], smin, smean, ge, irr, float(sys.argv[2]), int(sys.argv[3]) / 1024))
PY
if command -v gmsh >/dev/null; then
  for cfg in "6 0" "5 0" "6 1" "6 3"; do
    set -- $cfg
    args=(-setnumber Mesh.Algorithm "$1")
    name="gmsh alg $1"
    if [ "$2" != 0 ]; then
      args+=(-setnumber Mesh.RecombineAll 1 -setnumber Mesh.RecombinationAlgorithm "$2")
      [ "$2" = 1 ] && name="$name blossom" || name="$name full-quad"
    fi
    read -r secs kb < <(timer gmsh -2 "$work/grid.geo" -o "$work/g.msh" -format msh2 "${args[@]}")
    read -r nt nq nn smin smean ge irr < <("$build/bench/bench_msh_quality" "$work/g.msh")
    printf '%-28s %10d %10d %10d %7.3f %7.3f %8.3f %9.3f %9.2f %8.0f\n' "$name" "$nt" "$nq" "$nn" "$smin" "$smean" "$ge" "$irr" "$secs" "$((kb / 1024))"
  done
else
  echo "(gmsh not installed: apt-get install gmsh to compare)"
fi
