# A raster path is relative to the model file's folder, also when the model
# itself is named by a relative path through a folder (the river-width
# stage re-reads the model as text and once resolved the path a second
# time: models/models/../rasters/plane.asc).
set(_rel_out ${CMAKE_CURRENT_BINARY_DIR}/cli_out/raster_relative)
if(AQ_WITH_GDAL_FOUND)
  set(_rel_expect "test $st -eq 0 && '${Python3_EXECUTABLE}' '${CMAKE_CURRENT_LIST_DIR}/check_report.py' '${_rel_out}'")
else()
  set(_rel_expect "test $st -eq 1 && echo \"$out\" | grep -q 'built without GDAL'")
endif()
add_test(NAME cli_raster_relative_to_relative_model
  COMMAND ${CMAKE_COMMAND} -E chdir ${AQ_CLI_DATA}
    sh -c "rm -rf '${_rel_out}'; out=$('$<TARGET_FILE:aqmesh>' models/raster_relative.aqm -o '${_rel_out}' --quiet 2>&1); st=$?; echo \"$out\"; ${_rel_expect}")
set_tests_properties(cli_raster_relative_to_relative_model PROPERTIES LABELS quick)
