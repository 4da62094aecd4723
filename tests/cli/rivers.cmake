# CLI tests of the river outputs: rivers.json next to the meshes, with the
# mapping rules of shared, split and width rivers (tests/cli/check_report.py
# --rivers), and all-quad river strips when they are filled.
find_package(Python3 COMPONENTS Interpreter)
set(_aq_check ${CMAKE_CURRENT_LIST_DIR}/check_report.py)
set(_rout ${CMAKE_CURRENT_BINARY_DIR}/cli_out/rivers)
add_test(NAME cli_rivers_shared
  COMMAND sh -c "rm -rf '${_rout}/shared' && '$<TARGET_FILE:aqmesh>' '${AQ_EXAMPLES}/three_reaches.aqm' -o '${_rout}/shared' --quiet && '${Python3_EXECUTABLE}' '${_aq_check}' '${_rout}/shared' --rivers --layers")
add_test(NAME cli_rivers_width_filled
  COMMAND sh -c "rm -rf '${_rout}/width' && '$<TARGET_FILE:aqmesh>' '${AQ_EXAMPLES}/three_reaches_width.aqm' -o '${_rout}/width' --quiet && '${Python3_EXECUTABLE}' '${_aq_check}' '${_rout}/width' --rivers --layers")
# the same basin with split river nodes: a copy of the example with the option
add_test(NAME cli_rivers_split
  COMMAND sh -c "rm -rf '${_rout}/split' && mkdir -p '${_rout}/split' && sed 's/^option river-nodes.*//' '${AQ_EXAMPLES}/three_reaches.aqm' > '${_rout}/split.aqm' && echo 'option river-nodes split' >> '${_rout}/split.aqm' && '$<TARGET_FILE:aqmesh>' '${_rout}/split.aqm' -o '${_rout}/split' --quiet && '${Python3_EXECUTABLE}' '${_aq_check}' '${_rout}/split' --rivers --layers")
