# The same mesh whatever the number of threads (issue 19): in tri mode the
# domains' triangles are made on threads (aq_tri_domains.h).  The examples
# with two and five domains, a well in a multi-domain model, a thin strip
# (feature-size limit) and the basin benchmark's model (bench/basin_model.py,
# four domains) meshed with --threads 1, 2 and 3, in quad and tri mode, give
# the same files byte for byte and the same report.json but for its wall
# times and thread counts, which are checked too (tests/cli/threads.py:
# tri mode's triangles made by that many threads, at most one per domain;
# none in quad mode).
set(_aq_thr_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out/threads)
add_test(NAME cli_threads_same_mesh
  COMMAND sh -c "rm -rf '${_aq_thr_out}' && mkdir -p '${_aq_thr_out}' && '${Python3_EXECUTABLE}' '${PROJECT_SOURCE_DIR}/bench/basin_model.py' 20000 '${_aq_thr_out}/basin20k' > /dev/null && '${Python3_EXECUTABLE}' '${CMAKE_CURRENT_LIST_DIR}/threads.py' '$<TARGET_FILE:aqmesh>' '${_aq_thr_out}' '${AQ_EXAMPLES}/basin.aqm' '${AQ_EXAMPLES}/two_domains.aqm' '${PROJECT_SOURCE_DIR}/tests/data/models/well_curve.aqm' '${PROJECT_SOURCE_DIR}/tests/data/models/thin_strip.aqm' '${_aq_thr_out}/basin20k.aqm'")
set_tests_properties(cli_threads_same_mesh PROPERTIES LABELS quick)
