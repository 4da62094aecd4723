# CLI tests for refused model files (tests/data/bad/*.aqm).
#
# For each listed file two tests are registered:
#   cli_bad_<name>_fails  runs `aqmesh MODEL -o DIR` directly; WILL_FAIL TRUE,
#                         so it passes only when the program exits non-zero.
#   cli_bad_<name>_diag   runs the same through `sh -c`, with stderr sent to
#                         the captured output (2>&1) and stdout discarded, then
#                         prints "exit=<status>" and "OUTPUT-LEFT" if DIR
#                         exists.  PASS_REGULAR_EXPRESSION requires
#                         "<file name>:<line>: error: ..." followed by
#                         "exit=1"; FAIL_REGULAR_EXPRESSION rejects a left-over
#                         output folder.  (With PASS_REGULAR_EXPRESSION ctest
#                         ignores the exit status, hence the explicit echo.)
# The expected line is read from the file's own "# expect-line:" header, the
# same header that tests/unit/test_model_parse.c checks.
set(_aq_bad_cli
  01_unknown_statement
  04_duplicate_id
  13_loops_cross
  14_t_junction
  21_well_outside
  25_layers_not_chained
  29_raster_missing
  58_river_on_width_river
  59_spacing_below_resolution
  61_spacing_too_many_triangles)
foreach(_name ${_aq_bad_cli})
  set(_model ${AQ_CLI_DATA}/bad/${_name}.aqm)
  file(STRINGS ${_model} _hdr REGEX "^# expect-line: [0-9]+")
  string(REGEX REPLACE "^# expect-line: ([0-9]+).*" "\\1" _line "${_hdr}")
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out/bad_${_name})
  add_test(NAME cli_bad_${_name}_fails
    COMMAND $<TARGET_FILE:aqmesh> ${_model} -o ${_out}_direct)
  set_tests_properties(cli_bad_${_name}_fails PROPERTIES WILL_FAIL TRUE)
  add_test(NAME cli_bad_${_name}_diag
    COMMAND sh -c "rm -rf '${_out}'; '$<TARGET_FILE:aqmesh>' '${_model}' -o '${_out}' 2>&1 >/dev/null; echo \"exit=$?\"; if test -e '${_out}'; then echo OUTPUT-LEFT; fi")
  set_tests_properties(cli_bad_${_name}_diag PROPERTIES
    PASS_REGULAR_EXPRESSION "${_name}\\.aqm:${_line}: error: [^\n]*\nexit=1"
    FAIL_REGULAR_EXPRESSION "OUTPUT-LEFT")
endforeach()
