#!/usr/bin/env bash
# output_folder.sh AQMESH GRID_MODEL_PY WORK CASE: a run's outputs appear
# together or not at all (cli/aq_outdir.h).  CASE is one of
#   term|int  a run stopped by the signal while it writes: the folder holds
#             the earlier run's complete set or the new one, no temporaries
#   kill      SIGKILL leaves a staging folder; the next run removes it
#   dirfile   a folder where a file should go is replaced with the file
#   foreign   the user's files in the folder are kept, aqmesh's earlier ones
#             go; a foreign folder in it, or "-o .", is refused
#   full      a full disk (a small tmpfs, root only; else skipped, 77):
#             "No space left on device" with the file, nothing left behind
set -u
aq=$1 grid=$2 work=$3 case=$4
examples=$(cd "$(dirname "$grid")/../examples" && pwd)
fail() { echo "FAIL: $*"; exit 1; }
rm -rf "$work" && mkdir -p "$work" || exit 1
cd "$work" || exit 1

# a model whose writing takes a second or more: 110k quads, 450k hexahedra
big_model() {
  python3 "$grid" 8 1000 3 big >/dev/null || fail "grid_model.py"
  printf 'surface top constant 100\nsurface base constant 0\nlayer aq top base sublayers 4 material 10\n' >> big.aqm
}
# sums of every file under $1 but report.json (it holds timings)
sums() { (cd "$1" && find . -type f ! -name report.json | sort | xargs md5sum); }
no_temporaries() {
  local left; left=$(find . -name '*.tmp-*' -o -name '*.old-*')
  [ -z "$left" ] || fail "temporaries left: $left"
}
# start a run into out, wait until it has written mesh2d.svg (it writes
# mesh3d.vtu then), send signal $1
stop_while_writing() {
  "$aq" big.aqm -o out >log 2>&1 &
  local pid=$! i=0
  until grep -q 'wrote out/mesh2d.svg' log; do
    sleep 0.02; i=$((i + 1))
    [ $i -lt 3000 ] || fail "the run never wrote mesh2d.vtu: $(cat log)"
    kill -0 $pid 2>/dev/null || fail "the run ended before it was stopped: $(cat log)"
  done
  kill -"$1" $pid
  wait $pid
  echo $?
}

case $case in
term|int)
  big_model
  # the earlier run: another model, so the two sets differ in every file
  "$aq" "$examples/two_domains.aqm" -o out -q || fail "first run"
  sums out > old.sums
  sig=TERM; [ "$case" = int ] && sig=INT
  rc=$(stop_while_writing $sig)
  sums out > now.sums
  if cmp -s now.sums old.sums; then echo "old set, whole"
  else # the signal came after the swap: then it must be the new set, whole
    "$aq" big.aqm -o new -q || fail "reference run"
    sums new > new.sums
    cmp -s now.sums new.sums || { diff old.sums now.sums; fail "out holds a mix of two runs"; }
    echo "new set, whole"
  fi
  python3 -c "import json,sys; json.load(open('out/report.json'))" || fail "report.json"
  no_temporaries
  [ "$rc" -ne 0 ] || fail "the stopped run exited 0: $(cat log)"
  grep -q "stopped by signal" log || fail "no message: $(cat log)"
  ;;
kill)
  big_model
  stop_while_writing KILL >/dev/null
  stage=$(ls -d out.tmp-* 2>/dev/null) || fail "SIGKILL left no staging folder (test cannot see the cleanup)"
  # the child dies with its parent (PR_SET_PDEATHSIG): wait until it has exited
  child=${stage#out.tmp-}; child=${child%%-*}
  for i in $(seq 100); do
    st=$(sed 's/.*) \(.\).*/\1/' /proc/$child/stat 2>/dev/null) || break
    [ "$st" = Z ] && break; sleep 0.1
  done
  "$aq" "$examples/two_domains.aqm" -o out -q || fail "next run"
  no_temporaries
  [ -f out/report.json ] || fail "next run wrote no report.json" ;;
dirfile)
  mkdir -p out/report.json/inside out/mesh2d.svg
  "$aq" -o out -q || fail "run with folders in place of files"
  [ -f out/report.json ] && [ -f out/mesh2d.svg ] || fail "files not in place"
  no_temporaries ;;
foreign)
  "$aq" -o out -q || fail "first run"
  echo mine > out/notes.txt; ln -s notes.txt out/link
  "$aq" "$examples/two_domains.aqm" -o out -q || fail "run into a folder with the user's files"
  [ "$(cat out/notes.txt)" = mine ] && [ -L out/link ] || fail "the user's files were not kept"
  [ -f out/rivers.json ] && fail "rivers.json of the earlier run (with rivers) is still there"
  mkdir out/results
  "$aq" -o out -q 2>log && fail "a folder with a foreign folder was replaced"
  grep -q "the folder 'results'" log || fail "message: $(cat log)"
  [ -d out/results ] && [ -f out/notes.txt ] || fail "folder changed"
  rmdir out/results
  (cd out && "$aq" -o . -q 2>../log2) && fail "-o . accepted"
  grep -q "needs a name of its own" log2 || fail "message for '.': $(cat log2)"
  no_temporaries ;;
full)
  [ "$(id -u)" = 0 ] || { echo "not root: no tmpfs, skipped"; exit 77; }
  mkdir disk
  models=$(cd "$examples/../tests/data/models" && pwd)
  # 60k fills up in mesh2d.vtu (VTK's writer), 300k in a JSON file, 40k
  # with --mf6 --msh in a MODFLOW file or a .msh
  for run in "60k $examples/basin.aqm" "300k $examples/basin.aqm" \
             "40k $models/mf6_linear.aqm --mf6 --msh"; do
    set -- $run; size=$1; shift
    mount -t tmpfs -o size=$size tmpfs disk 2>/dev/null || { echo "cannot mount tmpfs, skipped"; exit 77; }
    "$aq" "$@" -o disk/out -q 2>log; rc=$?
    left=$(ls -A disk); umount disk
    [ $rc -eq 1 ] || fail "exit $rc on a full disk: $(cat log)"
    grep -q "^disk/out/[^ ]*: error: cannot write: No space left on device$" log || fail "message: $(cat log)"
    [ -z "$left" ] || fail "left on the full disk: $left"
    echo "$size: $(cat log)"
  done ;;
*) fail "unknown case $case" ;;
esac
echo "ok: $case"
