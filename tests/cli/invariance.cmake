# Position and scale invariance (issue 14 item 4): every model meshed after
# translating it by (1e6, -5e6) and (-3e5, 2.7e6) and after scaling it by
# 1e-3 and 1e3 gives per-domain counts within 0.5% (or 1 element) of the
# original's, in quad and tri mode (tests/cli/invariance.py; today they are
# identical).  Models: the examples, some of tests/data/good
# and generated ones (tests/tools/aq_randmodel_dump).
find_package(Python3 COMPONENTS Interpreter)
set(_aq_inv ${CMAKE_CURRENT_LIST_DIR}/invariance.py)
set(_aq_inv_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out/invariance)
add_test(NAME cli_invariance_examples
  COMMAND sh -c "rm -rf '${_aq_inv_out}/ex' && '${Python3_EXECUTABLE}' '${_aq_inv}' '$<TARGET_FILE:aqmesh>' '${_aq_inv_out}/ex' '${AQ_EXAMPLES}'/*.aqm '${AQ_CLI_DATA}/good/grid_2x2.aqm' '${AQ_CLI_DATA}/good/two_holes.aqm' '${AQ_CLI_DATA}/good/wells.aqm' '${AQ_CLI_DATA}/models/odd_enclosed.aqm'")
add_test(NAME cli_invariance_generated
  COMMAND sh -c "rm -rf '${_aq_inv_out}/gen' && mkdir -p '${_aq_inv_out}/gen/models' && '$<TARGET_FILE:aq_randmodel_dump>' '${_aq_inv_out}/gen/models' 2 2 && '${Python3_EXECUTABLE}' '${_aq_inv}' '$<TARGET_FILE:aqmesh>' '${_aq_inv_out}/gen' '${_aq_inv_out}/gen/models'/*.aqm")
# The check can fail: meshed in world coordinates (--no-frame), the
# two-domain example gives 77 quads in domain B and 81 when translated.
add_test(NAME cli_invariance_no_frame_differs
  COMMAND sh -c "rm -rf '${_aq_inv_out}/nf'; out=$('${Python3_EXECUTABLE}' '${_aq_inv}' '$<TARGET_FILE:aqmesh>' '${_aq_inv_out}/nf' --arg=--no-frame '${AQ_EXAMPLES}/two_domains.aqm'); st=$?; echo \"$out\"; test $st -eq 1 && echo \"$out\" | grep -q 'two_domains quad shift_1e6_m5e6: DIFFERS'")
