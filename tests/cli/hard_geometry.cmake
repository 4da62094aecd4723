# Hard-but-valid geometry (issue 20), each meshed in quad and in tri mode
# and checked against its model file with VTK's reader
# (tests/cli/check_mesh_area.py: per-domain area from the file's own
# coordinates, every cell convex and counter-clockwise, wells are nodes),
# besides the report's invariants (check_report.py):
#   wedge_1deg, wedge_1deg_in_square: a graded 1-degree wedge, alone and
#     meeting a second domain along an interface
#   hole_near_edge: a hole 0.05 from the outer edge (spacing 5)
#   holes_close: two holes 0.05 apart (spacing 5)
# and the straight-edged regression models of tests/cli/regression_models.cmake.
aq_python_with(_aq_areapy "import vtk" AQ_VTK_PYTHON)
if(NOT _aq_areapy)
  add_test(NAME cli_hard_geometry COMMAND sh -c "echo 'no Python with VTK (Debian: python3-vtk9)'; exit 1")
  return()
endif()
set(_hg_models wedge_1deg wedge_1deg_in_square hole_near_edge holes_close
  hole_touches_outer holes_touch well_near_corner_0p28_0p4 well_near_corner_0p4_2
  well_near_corner_0p4_0p1 wells_cluster_09 wells_cluster_12 wells_cluster_16)
foreach(_m ${_hg_models})
  foreach(_e quad tri)
    set(_o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/hard_${_m}_${_e})
    set(_f ${AQ_CLI_DATA}/models/${_m}.aqm)
    set(_smin 0.5)
    if(_m MATCHES "^wedge_1deg$")
      set(_smin 0.3) # the 1-degree tip: its last edges are 0.35 of the spacing
    endif()
    add_test(NAME cli_hard_geometry_${_m}_${_e}
      COMMAND sh -c "rm -rf '${_o}' && '$<TARGET_FILE:aqmesh>' '${_f}' -o '${_o}' --elements ${_e} --quiet && '${Python3_EXECUTABLE}' '${CMAKE_CURRENT_LIST_DIR}/check_report.py' '${_o}' --elements ${_e} --spacing-min ${_smin} && '${_aq_areapy}' '${CMAKE_CURRENT_LIST_DIR}/check_mesh_area.py' '${_f}' '${_o}' --elements ${_e}")
    set_tests_properties(cli_hard_geometry_${_m}_${_e} PROPERTIES LABELS quick)
  endforeach()
endforeach()
