# CLI tests on the bundled examples: the program runs, writes every output,
# and the report's invariants hold (tests/cli/check_report.py).
find_package(Python3 COMPONENTS Interpreter)
set(_aq_check ${CMAKE_CURRENT_LIST_DIR}/check_report.py)
foreach(ex two_domains basin)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out/${ex})
  add_test(NAME cli_${ex}_quad
    COMMAND ${CMAKE_COMMAND} -E chdir ${CMAKE_CURRENT_BINARY_DIR}
      sh -c "rm -rf '${_out}' && '$<TARGET_FILE:aqmesh>' '${AQ_EXAMPLES}/${ex}.aqm' -o '${_out}' --quiet && '${Python3_EXECUTABLE}' '${_aq_check}' '${_out}'")
  add_test(NAME cli_${ex}_tri
    COMMAND sh -c "rm -rf '${_out}_tri' && '$<TARGET_FILE:aqmesh>' '${AQ_EXAMPLES}/${ex}.aqm' -o '${_out}_tri' --elements tri --quiet && '${Python3_EXECUTABLE}' '${_aq_check}' '${_out}_tri' --elements tri")
endforeach()
# No model argument: the bundled example.
add_test(NAME cli_default_example
  COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/cli_out/default' && '$<TARGET_FILE:aqmesh>' -o '${CMAKE_CURRENT_BINARY_DIR}/cli_out/default' --quiet && '${Python3_EXECUTABLE}' '${_aq_check}' '${CMAKE_CURRENT_BINARY_DIR}/cli_out/default'")
# Bad command lines are refused with status 2 and a hint; a missing model
# file with status 1, a message naming it, and no output folder.
add_test(NAME cli_bad_option COMMAND sh -c "out=$('$<TARGET_FILE:aqmesh>' --bogus 2>&1); st=$?; echo \"$out\"; test $st -eq 2 && echo \"$out\" | grep -q \"unknown option '--bogus'\"")
add_test(NAME cli_missing_model COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/cli_out/none'; rm -rf \"$d\"; out=$('$<TARGET_FILE:aqmesh>' /nonexistent/model.aqm -o \"$d\" 2>&1); st=$?; echo \"$out\"; test $st -eq 1 && test ! -e \"$d\" && echo \"$out\" | grep -q '/nonexistent/model.aqm: error:'")
# An enclosed domain with an odd loop: all-quad with parity control; without
# it the run must fail naming the domain, exit 1 and write nothing.
set(_odd ${AQ_CLI_DATA}/models/odd_enclosed.aqm)
add_test(NAME cli_odd_enclosed_parity
  COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/cli_out/odd' && '$<TARGET_FILE:aqmesh>' '${_odd}' -o '${CMAKE_CURRENT_BINARY_DIR}/cli_out/odd' --quiet && '${Python3_EXECUTABLE}' '${_aq_check}' '${CMAKE_CURRENT_BINARY_DIR}/cli_out/odd'")
add_test(NAME cli_odd_enclosed_no_parity COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/cli_out/odd_np'; rm -rf \"$d\"; out=$('$<TARGET_FILE:aqmesh>' '${_odd}' -o \"$d\" --no-parity-control 2>&1); st=$?; echo \"$out\"; test $st -eq 1 && test ! -e \"$d\" && echo \"$out\" | grep -q \"odd_enclosed.aqm:14: error: domain 'B': one residual triangle\"")
# The feature-size limit is on by default; --no-feature-size and
# `option feature-size no` turn it off (fewer boundary nodes on a thin strip).
set(_thin ${AQ_CLI_DATA}/models/thin_strip.aqm)
add_test(NAME cli_feature_size COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/cli_out/thin'; rm -rf \"$d\" \"$d\"_off \"$d\"_opt \"$d\".aqm; a=$('$<TARGET_FILE:aqmesh>' '${_thin}' -o \"$d\" 2>&1 | grep -o 'boundary: [0-9]*' | grep -o '[0-9][0-9]*'); b=$('$<TARGET_FILE:aqmesh>' '${_thin}' -o \"$d\"_off --no-feature-size 2>&1 | grep -o 'boundary: [0-9]*' | grep -o '[0-9][0-9]*'); (cat '${_thin}'; echo 'option feature-size no') > \"$d\".aqm; c=$('$<TARGET_FILE:aqmesh>' \"$d\".aqm -o \"$d\"_opt 2>&1 | grep -o 'boundary: [0-9]*' | grep -o '[0-9][0-9]*'); echo \"on: $a, flag: $b, option: $c\"; test -n \"$a\" && test -n \"$b\" && test \"$b\" = \"$c\" && test \"$a\" -gt \"$b\" && '${Python3_EXECUTABLE}' '${_aq_check}' \"$d\"")
