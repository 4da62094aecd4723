# The same mesh whatever the number of threads (issue 19 item 3): the
# examples with two and five domains and the basin benchmark's model
# (bench/basin_model.py, four domains) meshed with --threads 1 and 2, in
# quad and tri mode, give the same files byte for byte and the same
# report.json but for its wall times and thread counts (tests/cli/threads.py).
set(_aq_thr_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out/threads)
add_test(NAME cli_threads_same_mesh
  COMMAND sh -c "rm -rf '${_aq_thr_out}' && mkdir -p '${_aq_thr_out}' && '${Python3_EXECUTABLE}' '${PROJECT_SOURCE_DIR}/bench/basin_model.py' 20000 '${_aq_thr_out}/basin20k' && '${Python3_EXECUTABLE}' '${CMAKE_CURRENT_LIST_DIR}/threads.py' '$<TARGET_FILE:aqmesh>' '${_aq_thr_out}' '${AQ_EXAMPLES}/basin.aqm' '${AQ_EXAMPLES}/two_domains.aqm' '${_aq_thr_out}/basin20k.aqm'")
set_tests_properties(cli_threads_same_mesh PROPERTIES LABELS quick)
