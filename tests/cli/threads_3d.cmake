# --threads (issue 19): the outputs are the same for every thread count.
# The basin example (layers, rivers, a well) with 1 and 2 threads, without
# compression: every .vtu and rivers.json byte for byte, report.json apart
# from its timings and thread count.  A bad count is refused.
set(_th ${CMAKE_CURRENT_BINARY_DIR}/cli_out/threads3d)
add_test(NAME cli_threads_same_3d_outputs
  COMMAND sh -c "rm -rf '${_th}' && for n in 1 2; do '$<TARGET_FILE:aqmesh>' '${AQ_EXAMPLES}/basin.aqm' -o '${_th}/t'$n --threads $n --compress none --quiet || exit 1; done && for f in mesh2d.vtu mesh3d.vtu mesh3d_top.vtu mesh3d_bottom.vtu rivers.json; do cmp '${_th}/t1/'$f '${_th}/t2/'$f || exit 1; done && for n in 1 2; do grep -v '\"threads\"' '${_th}/t'$n/report.json | sed -n '/\"seconds\"/q;p' > '${_th}/r'$n; done && cmp '${_th}/r1' '${_th}/r2' && test -s '${_th}/r1'")
set_tests_properties(cli_threads_same_3d_outputs PROPERTIES LABELS quick)
add_test(NAME cli_threads_bad_count_is_refused
  COMMAND sh -c "out=$('$<TARGET_FILE:aqmesh>' --threads 0 2>&1); test $? -eq 2 && echo \"$out\" | grep -q -- '--threads takes a number of threads from 1 to 256'")
set_tests_properties(cli_threads_bad_count_is_refused PROPERTIES LABELS quick)
