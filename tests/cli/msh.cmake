# CLI tests of --msh / --msh-ascii (tests/cli/msh.py): gmsh's Python API
# reads mesh2d.msh and mesh3d.msh back and they are held to the .vtu files,
# rivers.json and report.json of the same run (read with VTK), with gmsh's
# own Jacobians.  On the basin (binary, quads; ASCII, wedges; split river
# nodes), a model that pinches out (hexahedra, wedges, pyramids,
# tetrahedra), three reaches with a width, and a model without layers.
# The Python is $AQ_GMSH_PYTHON, the configured Python3 or /usr/bin/python3
# (Debian's, where python3-gmsh installs); without gmsh and VTK the tests
# are skipped and say why (CI installs both: .ci/test.sh).
aq_python_with(_aq_gmshpy "import gmsh, vtk" AQ_GMSH_PYTHON)
set(_msh ${CMAKE_CURRENT_LIST_DIR}/msh.py)
set(_mshout ${CMAKE_CURRENT_BINARY_DIR}/cli_out/msh)
# An example is meshed with its `boundary` chains of tests/data/mf6/ (the
# physical curves boundary_NAME) where it has them.
function(aq_msh_test name model args)
  get_filename_component(base ${model} NAME)
  set(extra "")
  if(EXISTS ${AQ_CLI_DATA}/mf6/${base}-extra)
    set(extra "'${AQ_CLI_DATA}/mf6/${base}-extra'")
  endif()
  if(_aq_gmshpy)
    set(cmd "rm -rf '${_mshout}/${name}' && mkdir -p '${_mshout}' && cat '${model}' ${extra} > '${_mshout}/${name}.aqm' && ${ARGN} '$<TARGET_FILE:aqmesh>' '${_mshout}/${name}.aqm' -o '${_mshout}/${name}' --quiet ${args} && '${_aq_gmshpy}' '${_msh}' '${_mshout}/${name}'")
  else()
    set(cmd "echo 'SKIPPED: no Python with gmsh and VTK (Debian: python3-gmsh python3-vtk9; or set AQ_GMSH_PYTHON and reconfigure)'; exit 77")
  endif()
  add_test(NAME cli_msh_${name} COMMAND sh -c "${cmd}")
  set_tests_properties(cli_msh_${name} PROPERTIES LABELS quick SKIP_RETURN_CODE 77)
endfunction()
aq_msh_test(basin ${AQ_EXAMPLES}/basin.aqm "--msh")
aq_msh_test(basin_tri_ascii ${AQ_EXAMPLES}/basin.aqm "--msh-ascii --elements tri")
aq_msh_test(basin_split ${AQ_EXAMPLES}/basin.aqm "--msh" "echo 'option river-nodes split' >> '${_mshout}/basin_split.aqm' &&")
aq_msh_test(zones_pinch ${AQ_CLI_DATA}/models/zones_pinch.aqm "--msh")
aq_msh_test(zones_pinch_tri ${AQ_CLI_DATA}/models/zones_pinch.aqm "--msh-ascii --elements tri")
aq_msh_test(three_reaches_width ${AQ_EXAMPLES}/three_reaches_width.aqm "--msh")
aq_msh_test(two_holes_2d ${AQ_CLI_DATA}/good/two_holes.aqm "--msh")
# ASCII and binary files of one run read back the same: gmsh writes both
# out again as ASCII, byte for byte equal
if(_aq_gmshpy)
  add_test(NAME cli_msh_ascii_equals_binary
    COMMAND sh -c "rm -rf '${_mshout}/ab' && '$<TARGET_FILE:aqmesh>' '${AQ_EXAMPLES}/basin.aqm' -o '${_mshout}/ab/b' --quiet --msh && '$<TARGET_FILE:aqmesh>' '${AQ_EXAMPLES}/basin.aqm' -o '${_mshout}/ab/a' --quiet --msh-ascii && '${_aq_gmshpy}' '${_msh}' --same '${_mshout}/ab/a' '${_mshout}/ab/b'")
  set_tests_properties(cli_msh_ascii_equals_binary PROPERTIES LABELS quick)
else()
  message(STATUS "gmsh tests (cli_msh_*) will be skipped: no Python with gmsh and VTK")
endif()
