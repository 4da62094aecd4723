# Valid models that once failed (issue 20): each meshes in quad and in tri
# mode, and the report's invariants hold (tests/cli/check_report.py).
#   well_curve: a well between a curved interface's chord and its arc
#   hole_touches_outer, holes_touch: holes touching a loop at one vertex
#   well_near_corner_*, wells_cluster_*: wells next to a corner, quads folded
#     after the repair rounds (the last four positions: even after the
#     untangling smoother, until the boundary's spacing was limited by
#     the distance to a near well)
set(_aq_regr_models well_curve hole_touches_outer holes_touch
  well_near_corner_0p28_0p4 well_near_corner_0p4_2 well_near_corner_0p4_0p1
  well_near_corner_0p28_0p28 well_near_corner_0p5_0p1 well_near_corner_0p5_0p2
  well_near_corner_0p5_0p28
  wells_cluster_09 wells_cluster_12 wells_cluster_16)
foreach(_m ${_aq_regr_models})
  foreach(_e quad tri)
    set(_o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/regr_${_m}_${_e})
    add_test(NAME cli_regression_${_m}_${_e}
      COMMAND sh -c "rm -rf '${_o}' && '$<TARGET_FILE:aqmesh>' '${AQ_CLI_DATA}/models/${_m}.aqm' -o '${_o}' --elements ${_e} --quiet && '${Python3_EXECUTABLE}' '${CMAKE_CURRENT_LIST_DIR}/check_report.py' '${_o}' --elements ${_e}")
    set_tests_properties(cli_regression_${_m}_${_e} PROPERTIES LABELS quick)
  endforeach()
endforeach()
