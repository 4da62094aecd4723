# Valid models that once failed or are hard (issue 20): each meshes in quad
# and in tri mode, the report's invariants hold (tests/cli/check_report.py),
# and, for the straight-edged ones, the mesh agrees with the model file as
# VTK's reader sees it (tests/cli/check_mesh_area.py: per-domain area from
# the file's own coordinates, every cell convex and counter-clockwise,
# wells are nodes).
#   well_curve: a well between a curved interface's chord and its arc
#     (curved: no area check)
#   hole_touches_outer, holes_touch: holes touching a loop at one vertex
#   well_near_corner_*, wells_cluster_*: wells next to a corner, quads folded
#     after the repair rounds (the last four positions: even after the
#     untangling smoother, until the boundary's spacing was limited by
#     the distance to a near well)
#   wedge_1deg, wedge_1deg_in_square: a graded 1-degree wedge, alone and
#     meeting a second domain along an interface
#   hole_near_edge: a hole 0.05 from the outer edge (spacing 5)
#   holes_close: two holes 0.05 apart (spacing 5)
#   river_width_corner: a width river turning by 0.038 degrees, under
#     AQ_RIVER_STRAIGHT_SIN, where the river oracle once refused the bank
#     node joining the two offset lines (width: no area check; instead
#     tests/cli/check_river_banks.py checks every bank node of rivers.json
#     against the file's centreline: clear of the river, on a bank line)
#   basin_width_step: the basin with a width on every reach, two of them
#     meeting nearly straight with different widths, whose mitre made a
#     junction polygon with 1-degree corners (the same checks)
#   basin_junction_spike, river_width_junction_sliver: junction polygons
#     with corners under 8 degrees where the quad stage folds and only its
#     safety net (the split of the whole triangle mesh) makes quads: the
#     rivers' 1D network maps the middles it adds on the banks (the same
#     checks)
#   basin_strip_residual: a residual triangle of a river strip stranded
#     without a partner, now given to the safety net's split (the same
#     checks)
#   thin_strip_pinch: a model point 2.6e-7 m from the edge across a 0.5 m
#     strip (the quad stage once made 6,904 quads with sj 0.000 there
#     through its safety net, and failed with --no-feature-size)
#   pinch_far_end_net: a model point 1e-4 m from the edge across a 0.4 m
#     strip, whose far end went to the safety net with --no-feature-size
#     (sj 0.0001, a corner of 180 degrees): the same checks here, the
#     floors in test_quad_floors
#   pinch_wide_gap_net: a model point 1e-2 m from the edge across a 0.4
#     m strip, not split there, whose quads went to the safety net with
#     --no-feature-size (sj 0.015, a corner of 179.1 degrees): the same
#     checks here, the floors in test_quad_floors
#   pinch_w03_feature_floor: a model point 1e-4 m from the edge across a
#     0.3 m strip, whose ladder quad at the point had sj 0.284 and a
#     corner of 163.5 degrees with the feature-size limit: the same checks
#     here, the floors in test_quad_floors
#   thin_strip_kink_river, thin_strip_kink_river_split: a width-0 river
#     (river-nodes shared, split) on the pinch's interface, where the quad
#     stage adds a node (once the safety net's split halved every edge):
#     tests/cli/check_river_line.py checks that every mesh node on
#     the river is a 1D node (VTK's reading of the mesh against the file's
#     polyline) and, split, that the banks are apart, besides the area check
aq_python_with(_aq_areapy "import vtk" AQ_VTK_PYTHON)
if(NOT _aq_areapy)
  # no silent skip: the test fails and says what is missing
  add_test(NAME cli_regression_models COMMAND sh -c "echo 'no Python with VTK (Debian: python3-vtk9)'; exit 1")
  return()
endif()
set(_aq_regr_models well_curve hole_touches_outer holes_touch
  well_near_corner_0p28_0p4 well_near_corner_0p4_2 well_near_corner_0p4_0p1
  well_near_corner_0p28_0p28 well_near_corner_0p5_0p1 well_near_corner_0p5_0p2
  well_near_corner_0p5_0p28
  wells_cluster_09 wells_cluster_12 wells_cluster_16
  wedge_1deg wedge_1deg_in_square hole_near_edge holes_close river_width_corner basin_width_step
  basin_junction_spike river_width_junction_sliver basin_strip_residual
  thin_strip_pinch pinch_far_end_net pinch_wide_gap_net pinch_w03_feature_floor
  thin_strip_kink_river thin_strip_kink_river_split)
foreach(_m ${_aq_regr_models})
  set(_f ${AQ_CLI_DATA}/models/${_m}.aqm)
  set(_smin 0.5)
  if(_m STREQUAL "wedge_1deg")
    set(_smin 0.3) # the 1-degree tip: its last edges are 0.35 of the spacing
  endif()
  foreach(_e quad tri)
    set(_o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/regr_${_m}_${_e})
    set(_cmd "rm -rf '${_o}' && '$<TARGET_FILE:aqmesh>' '${_f}' -o '${_o}' --elements ${_e} --quiet && '${Python3_EXECUTABLE}' '${CMAKE_CURRENT_LIST_DIR}/check_report.py' '${_o}' --elements ${_e} --spacing-min ${_smin}")
    if(_m MATCHES "^(river_width_corner|basin_width_step|basin_junction_spike|river_width_junction_sliver|basin_strip_residual)$")
      set(_cmd "${_cmd} --rivers && '${_aq_areapy}' '${CMAKE_CURRENT_LIST_DIR}/check_river_banks.py' '${_f}' '${_o}'")
    elseif(_m MATCHES "^thin_strip_kink_river")
      set(_cmd "${_cmd} --rivers && '${_aq_areapy}' '${CMAKE_CURRENT_LIST_DIR}/check_river_line.py' '${_f}' '${_o}' && '${_aq_areapy}' '${CMAKE_CURRENT_LIST_DIR}/check_mesh_area.py' '${_f}' '${_o}' --elements ${_e}")
    elseif(NOT _m STREQUAL "well_curve")
      set(_cmd "${_cmd} && '${_aq_areapy}' '${CMAKE_CURRENT_LIST_DIR}/check_mesh_area.py' '${_f}' '${_o}' --elements ${_e}")
    endif()
    add_test(NAME cli_regression_${_m}_${_e} COMMAND sh -c "${_cmd}")
    set_tests_properties(cli_regression_${_m}_${_e} PROPERTIES LABELS quick)
  endforeach()
endforeach()
