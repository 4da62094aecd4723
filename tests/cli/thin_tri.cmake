# Tri mode along thin features (issue 20 item 3): a graded 1-degree wedge,
# a thin strip, a thin lens under a curve and a needle triangle (two thin
# tips) meshed with --elements tri; every angle is >= 20 degrees but those
# at model points whose corner is under 40 degrees
# (tests/cli/thin_tri_angles.py: the model file's points and VTK's reading
# of mesh2d.vtu and its DomainIDs).  Before the thin-tip limit
# (aq_feature.c) the wedge had 47 triangles under 20 degrees away from its
# tip, the worst 0.98 (lens 5.3, needle 2.3).  The graded wedges of 0.5 to
# 3 degrees inside a square (a second domain around the wedge, the wedge's
# upper side an interface) kept a fan of 10.6 to 16.8 degree triangles in
# the square at the node where its boundary steps from the tip edge to
# edges 1 / sin(angle) times shorter, until the graded fans
# (src2d/tri/aq_tri_fan.c); so did the 1-degree wedge turned by 33
# degrees (12.5), inside a larger square (13.0) and the needle and the
# lens as inner loops of a square (12.3, 15.1);
# a fix that squashed the square's triangles at the tip (1.2 degrees at
# its 89-degree corner) passed the first rule, which exempted every
# triangle touching a model point.  Label quick.
aq_python_with(_aq_tt_py "import vtk" AQ_VTK_PYTHON)
if(NOT _aq_tt_py)
  add_test(NAME cli_thin_tri COMMAND sh -c "echo 'no Python with VTK (Debian: python3-vtk9)'; exit 1")
  return()
endif()
set(_cmd "true")
foreach(_m wedge_1deg thin_strip thin_lens_curve thin_needle wedge_0p5deg_in_square
    wedge_1deg_in_square wedge_1p5deg_in_square wedge_2deg_in_square wedge_3deg_in_square
    wedge_1deg_turned_in_square wedge_1deg_inside_square needle_in_square lens_in_square)
  set(_f ${AQ_CLI_DATA}/models/${_m}.aqm)
  set(_o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/thin_tri_${_m})
  set(_cmd "${_cmd} && rm -rf '${_o}' && '$<TARGET_FILE:aqmesh>' '${_f}' -o '${_o}' --elements tri --compress none --quiet && '${_aq_tt_py}' '${CMAKE_CURRENT_LIST_DIR}/thin_tri_angles.py' '${_f}' '${_o}' 20")
endforeach()
# Reaches with a width (--domain-corners: the corners the river stage
# makes from the banks count as input corners): basin_junction_spike, a
# junction polygon with a 7.7-degree spike whose far side an edge at the
# spike's point hid, so that one side of the spike kept its frozen tip
# and the other was graded from the width (13.1 degrees beside the spike
# until the tip was shortened on both sides, aq_feature.c).
foreach(_m basin_junction_spike)
  set(_f ${AQ_CLI_DATA}/models/${_m}.aqm)
  set(_o ${CMAKE_CURRENT_BINARY_DIR}/cli_out/thin_tri_${_m})
  set(_cmd "${_cmd} && rm -rf '${_o}' && '$<TARGET_FILE:aqmesh>' '${_f}' -o '${_o}' --elements tri --compress none --quiet && '${_aq_tt_py}' '${CMAKE_CURRENT_LIST_DIR}/thin_tri_angles.py' --domain-corners '${_f}' '${_o}' 20")
endforeach()
add_test(NAME cli_thin_tri COMMAND sh -c "${_cmd}")
