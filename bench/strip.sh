#!/usr/bin/env bash
# bench/strip.sh [AQMESH] -- the cost stays linear (issue 20): mesh a strip
# two spacings wide with 2*10^4 and with 2*10^5 boundary points
# (bench/strip_model.py), best wall-clock time of 2 runs each, and print both
# times and their ratio.  Ten times the points must take at most 15 times
# as long (O(n log n) gives about 11); exit status 1 when the ratio is larger.
# AQMESH defaults to build/aqmesh of this tree.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
bin=${1:-$(dirname "$here")/build/aqmesh}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
best() { # best of 2 wall-clock seconds of meshing $1
  local b=""
  for _ in 1 2; do
    local t0 t1
    t0=$(date +%s.%N)
    "$bin" "$1" -o "$work/out" -q >/dev/null
    t1=$(date +%s.%N)
    b=$(python3 -c "import sys; t=$t1-$t0; b='$b'; print(t if not b or t<float(b) else b)")
  done
  echo "$b"
}
python3 "$here/strip_model.py" 20000 "$work/small.aqm"
python3 "$here/strip_model.py" 200000 "$work/large.aqm"
small=$(best "$work/small.aqm")
large=$(best "$work/large.aqm")
python3 - "$small" "$large" <<'PY'
import sys
s, l = float(sys.argv[1]), float(sys.argv[2])
r = l / s
print("strip 2e4 boundary points: %.2f s" % s)
print("strip 2e5 boundary points: %.2f s" % l)
print("ratio: %.1f (limit 15)" % r)
sys.exit(0 if r <= 15 else 1)
PY
