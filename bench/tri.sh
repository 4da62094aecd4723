#!/bin/sh
# bench/tri.sh -- build bench_tri in Release (build folder: $1, default
# build-tri) and print its table: triangles, CPU seconds, triangles/s,
# peak MB, bytes/triangle, plus wall time and the CPU time of each stage.
set -e
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build-tri}
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" --target bench_tri -j2 >/dev/null
"$build/bench/bench_tri" ${2:-1200000}
