# CLI tests of the 3D outputs for simulators (tests/cli/boundary_sets.py,
# with VTK's Python reader): the boundary meshes cover VTK's own surface of
# mesh3d.vtu once, with OpenGeoSys's bulk ids; river and well columns and
# materials are named in report.json.  On the basin example (rivers, a
# well), its split-river twin in tri mode, and a model whose top layer
# pinches out and takes its zones' materials (quad and tri).
aq_python_with(_aq_vtkpy "import vtk" AQ_VTK_PYTHON)
set(_bs ${CMAKE_CURRENT_LIST_DIR}/boundary_sets.py)
set(_bout ${CMAKE_CURRENT_BINARY_DIR}/cli_out/bsets)
if(NOT _aq_vtkpy)
  # no silent skip: the test fails and says what is missing
  add_test(NAME cli_boundary_sets COMMAND sh -c "echo 'no Python with VTK (Debian: python3-vtk9)'; exit 1")
  return()
endif()
function(aq_bsets_test name model args)
  add_test(NAME cli_boundary_sets_${name}
    COMMAND sh -c "rm -rf '${_bout}/${name}' && '$<TARGET_FILE:aqmesh>' '${model}' -o '${_bout}/${name}' --quiet ${args} && '${_aq_vtkpy}' '${_bs}' '${_bout}/${name}'")
  set_tests_properties(cli_boundary_sets_${name} PROPERTIES LABELS quick)
endfunction()
aq_bsets_test(basin ${AQ_EXAMPLES}/basin.aqm "")
aq_bsets_test(zones_pinch ${AQ_CLI_DATA}/models/zones_pinch.aqm "")
aq_bsets_test(zones_pinch_tri ${AQ_CLI_DATA}/models/zones_pinch.aqm "--elements tri")
add_test(NAME cli_boundary_sets_basin_split_tri
  COMMAND sh -c "rm -rf '${_bout}/split' && mkdir -p '${_bout}' && cp '${AQ_EXAMPLES}/basin.aqm' '${_bout}/split.aqm' && echo 'option river-nodes split' >> '${_bout}/split.aqm' && '$<TARGET_FILE:aqmesh>' '${_bout}/split.aqm' -o '${_bout}/split' --elements tri --quiet && '${_aq_vtkpy}' '${_bs}' '${_bout}/split'")
set_tests_properties(cli_boundary_sets_basin_split_tri PROPERTIES LABELS quick)
# --compress applies to every .vtu: zlib everywhere, readable by zlib-only readers
add_test(NAME cli_compress_every_vtu
  COMMAND sh -c "rm -rf '${_bout}/zlib' && '$<TARGET_FILE:aqmesh>' '${AQ_CLI_DATA}/models/zones_pinch.aqm' -o '${_bout}/zlib' --quiet --compress zlib && n=0 && for f in '${_bout}/zlib'/*.vtu; do n=$((n+1)); grep -aq 'compressor=\"vtkZLibDataCompressor\"' \"$f\" || { echo \"$f is not zlib\"; exit 1; }; done && test $n -eq 6 && '${_aq_vtkpy}' '${_bs}' '${_bout}/zlib'")
set_tests_properties(cli_compress_every_vtu PROPERTIES LABELS quick)
