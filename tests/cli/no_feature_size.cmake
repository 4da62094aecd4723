# The hard regression models (regression_models.cmake) with the feature
# size off (--no-feature-size), quad mode: the spacing near the wells and
# holes then stays the model's, the triangles there are slivers, and the
# fix upstream that made these models mesh is out of play.  The quad
# stage's own safety net must still give an all-quad mesh that agrees
# with the model file (tests/cli/check_mesh_area.py: areas from the
# file's coordinates, every cell convex and counter-clockwise, wells are
# nodes) and a report whose invariants hold.  Label sweep.
aq_python_with(_aq_nfs_py "import vtk" AQ_VTK_PYTHON)
if(NOT _aq_nfs_py)
  add_test(NAME cli_no_feature_size COMMAND sh -c "echo 'no Python with VTK (Debian: python3-vtk9)'; exit 1")
  set_tests_properties(cli_no_feature_size PROPERTIES LABELS sweep)
  return()
endif()
set(_aq_nfs_models
  well_near_corner_0p28_0p4 well_near_corner_0p4_2 well_near_corner_0p4_0p1
  well_near_corner_0p28_0p28 well_near_corner_0p5_0p1 well_near_corner_0p5_0p2
  well_near_corner_0p5_0p28
  wells_cluster_09 wells_cluster_12 wells_cluster_16 hole_near_edge holes_close)
set(_cmd "true")
foreach(_m ${_aq_nfs_models})
  set(_f ${AQ_CLI_DATA}/models/${_m}.aqm)
  set(_o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/nfs_${_m})
  set(_cmd "${_cmd} && echo ${_m} && rm -rf '${_o}' && '$<TARGET_FILE:aqmesh>' '${_f}' -o '${_o}' --elements quad --no-feature-size --quiet && '${Python3_EXECUTABLE}' '${CMAKE_CURRENT_LIST_DIR}/check_report.py' '${_o}' --elements quad --spacing-min 0.3 && '${_aq_nfs_py}' '${CMAKE_CURRENT_LIST_DIR}/check_mesh_area.py' '${_f}' '${_o}' --elements quad")
endforeach()
add_test(NAME cli_no_feature_size COMMAND sh -c "${_cmd}")
set_tests_properties(cli_no_feature_size PROPERTIES LABELS sweep)
