# `aqmesh import` on GIS fixtures made by tests/cli/import_gis.py with GDAL's
# Python bindings (from WKT): shared borders with different vertices, gaps
# and overlaps below and above the snap tolerance, a multipolygon whose hole
# another zone fills, a 5,000-vertex border, rivers (along a border, with a
# width, across a zone: refused), wells, a boundary, a layer in another CRS
# (reprojected), geographic zones (refused; reprojected with --crs); and in
# cli_import_gis_cut, rivers with a width through zones (the zone cut along
# them; ending inside a zone, along the outline: refused) and gaps wider
# than the spacing (enclosed: refused; open to the outside: the outline).  Every
# accepted model is meshed by the normal run (zero triangles left).  Needs
# Python with osgeo and vtk (Debian: python3-gdal python3-vtk9); skipped
# without them, and without GDAL in the build.
aq_python_with(_aq_gdalpy "from osgeo import ogr; import vtk" AQ_GDAL_PYTHON)
# Three tests (the cases split so that each stays a few seconds): the
# fixtures, the cuts, and the examples/gis basin.
foreach(part "fixtures;shared gap_overlap hole long strip rwb crs" "cut;cut gaps" "example;example")
  list(GET part 0 name)
  list(GET part 1 cases)
  if(_aq_gdalpy AND AQ_WITH_GDAL_FOUND)
    set(cmd "'${_aq_gdalpy}' '${CMAKE_CURRENT_LIST_DIR}/import_gis.py' '$<TARGET_FILE:aqmesh>' '${CMAKE_CURRENT_BINARY_DIR}/cli_out/import_gis_${name}' ${cases}")
  else()
    set(cmd "echo 'SKIPPED: no GDAL in the build, or no Python with osgeo and vtk (Debian: python3-gdal python3-vtk9)'; exit 77")
  endif()
  add_test(NAME cli_import_gis_${name} COMMAND sh -c "${cmd}")
  set_tests_properties(cli_import_gis_${name} PROPERTIES LABELS quick SKIP_RETURN_CODE 77)
endforeach()
