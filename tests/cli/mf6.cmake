# CLI tests of --mf6 (issue 17): MODFLOW 6 runs each export to normal
# termination with every budget discrepancy within 0.01 %, reproduces
# linear heads and the series-resistance solution to 1e-6, and runs a
# pinch-out model with its IDOMAIN -1 cells (tests/cli/mf6_check.py, which
# finds mf6 through AQ_MF6, the shared tools folder or PATH, and skips with
# exit 77 where there is none).  Refusals write nothing.
find_package(Python3 COMPONENTS Interpreter)
set(_mf6_check ${CMAKE_CURRENT_LIST_DIR}/mf6_check.py)
set(_mf6_bin ${PROJECT_SOURCE_DIR}/../shared/tools/mf6/mf6)
set(_mout ${CMAKE_CURRENT_BINARY_DIR}/cli_out/mf6)
set(_mmodels ${AQ_CLI_DATA}/models)
function(aq_mf6_test name model)
  string(JOIN " " _extra ${ARGN})
  add_test(NAME cli_mf6_${name}
    COMMAND sh -c "rm -rf '${_mout}/${name}' && '$<TARGET_FILE:aqmesh>' '${model}' -o '${_mout}/${name}' --mf6 --quiet && '${Python3_EXECUTABLE}' '${_mf6_check}' '${_mout}/${name}' --mf6 '${_mf6_bin}' ${_extra}")
  set_tests_properties(cli_mf6_${name} PROPERTIES SKIP_RETURN_CODE 77)
endfunction()
# each example with its conductivities and fixed heads (tests/data/mf6/:
# the examples stay as they are, the metamorphic tests rewrite their text)
foreach(ex basin two_domains three_reaches three_reaches_width)
  set(_m ${_mout}/${ex}.aqm)
  add_test(NAME cli_mf6_${ex}
    COMMAND sh -c "rm -rf '${_mout}/${ex}' && mkdir -p '${_mout}' && cat '${AQ_EXAMPLES}/${ex}.aqm' '${AQ_CLI_DATA}/mf6/${ex}.aqm-extra' > '${_m}' && '$<TARGET_FILE:aqmesh>' '${_m}' -o '${_mout}/${ex}' --mf6 --quiet && '${Python3_EXECUTABLE}' '${_mf6_check}' '${_mout}/${ex}' --mf6 '${_mf6_bin}'")
  set_tests_properties(cli_mf6_${ex} PROPERTIES SKIP_RETURN_CODE 77)
endforeach()
aq_mf6_test(linear ${_mmodels}/mf6_linear.aqm --linear)
aq_mf6_test(series ${_mmodels}/mf6_series.aqm --series 50 1 0.1)
aq_mf6_test(pinch ${_mmodels}/mf6_pinch.aqm --pinch)

# an --mf6 run twice into one folder replaces mf6/ whole
add_test(NAME cli_mf6_rerun
  COMMAND sh -c "rm -rf '${_mout}/rerun' && '$<TARGET_FILE:aqmesh>' '${_mmodels}/mf6_linear.aqm' -o '${_mout}/rerun' --mf6 -q && touch '${_mout}/rerun/mf6/stale' && '$<TARGET_FILE:aqmesh>' '${_mmodels}/mf6_linear.aqm' -o '${_mout}/rerun' --mf6 -q && test ! -e '${_mout}/rerun/mf6/stale' && test -f '${_mout}/rerun/mf6/model.disv' && test -z \"$(ls '${_mout}/rerun' | grep 'mf6\\.')\"")

# refusals: file, line and reason; no output folder
add_test(NAME cli_mf6_no_layers
  COMMAND sh -c "rm -rf '${_mout}/nolayers'; '$<TARGET_FILE:aqmesh>' '${_mmodels}/nest.aqm' -o '${_mout}/nolayers' --mf6 -q 2> '${_mout}-nolayers.err'; test $? -eq 1 && grep -q 'nest.aqm:1: .*--mf6 needs layers' '${_mout}-nolayers.err' && test ! -e '${_mout}/nolayers'")
add_test(NAME cli_mf6_bad_boundary
  COMMAND sh -c "rm -rf '${_mout}/badb' && mkdir -p '${_mout}' && sed 's/^boundary east head 0 2 3/boundary east head 0 1 3/' '${_mmodels}/mf6_linear.aqm' > '${_mout}/badb.aqm' && ! '$<TARGET_FILE:aqmesh>' '${_mout}/badb.aqm' -o '${_mout}/badb' --mf6 -q 2> '${_mout}/badb.err' && grep -q 'badb.aqm:18: .*not on the outer boundary' '${_mout}/badb.err' && test ! -e '${_mout}/badb'")
add_test(NAME cli_mf6_bad_k
  COMMAND sh -c "rm -rf '${_mout}/badk' && mkdir -p '${_mout}' && sed 's/^material 1 k 2.5/material 1 k 0/' '${_mmodels}/mf6_linear.aqm' > '${_mout}/badk.aqm' && ! '$<TARGET_FILE:aqmesh>' '${_mout}/badk.aqm' -o '${_mout}/badk' --mf6 -q 2> '${_mout}/badk.err' && grep -q 'badk.aqm:16: .*k must be > 0' '${_mout}/badk.err' && test ! -e '${_mout}/badk'")
