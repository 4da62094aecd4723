# Progress on a terminal (issue 19): a run whose quad stage lasts over a
# second shows the live line "aqmesh: quads ... N s" when stderr is a
# terminal (script(1) gives it one), and never when stderr is a pipe, or
# with --quiet on a terminal (no output at all then).
set(_pg ${CMAKE_CURRENT_BINARY_DIR}/cli_out/progress)
add_test(NAME cli_progress_only_on_a_terminal
  COMMAND sh -c "rm -rf '${_pg}' && mkdir -p '${_pg}' && '${Python3_EXECUTABLE}' '${PROJECT_SOURCE_DIR}/bench/basin_model.py' 250000 '${_pg}/b' && script -qec \"'$<TARGET_FILE:aqmesh>' '${_pg}/b.aqm' -o '${_pg}/tty'\" /dev/null > '${_pg}/tty.log' && grep -q 'aqmesh: quads [.][.][.] [0-9.]* s' '${_pg}/tty.log' && '$<TARGET_FILE:aqmesh>' '${_pg}/b.aqm' -o '${_pg}/pipe' 2> '${_pg}/pipe.log' && grep -q 'quads: ' '${_pg}/pipe.log' && ! grep -q '[.][.][.] [0-9.]* s' '${_pg}/pipe.log' && script -qec \"'$<TARGET_FILE:aqmesh>' '${PROJECT_SOURCE_DIR}/examples/two_domains.aqm' -o '${_pg}/quiet' --quiet\" /dev/null > '${_pg}/quiet.log' && test ! -s '${_pg}/quiet.log'")
set_tests_properties(cli_progress_only_on_a_terminal PROPERTIES LABELS quick)
