# CLI tests of the pictures (tests/cli/pictures.py, VTK's Python for the
# .vtu and PNG readers): mesh2d.svg of the basin with its fixed heads is
# valid XML whose legend names the model's domains, with their materials
# and element counts as in mesh2d.vtu, and marks every river, boundary and
# well; the basin refined to about 200,000 quads stays under 2 MB (filled
# domains and an inset); --png under xvfb-run writes mesh3d.png and
# mesh3d_section.png of the expected size, not blank, for the basin and a
# model whose top layer pinches out; without a display the run still
# succeeds, warns and writes no PNG; so it does when the picture module
# (aqmesh_render.so, io/aq_render_priv.h) cannot be loaded.
aq_python_with(_aq_picpy "import vtk" AQ_VTK_PYTHON)
set(_pic ${CMAKE_CURRENT_LIST_DIR}/pictures.py)
set(_picout ${CMAKE_CURRENT_BINARY_DIR}/cli_out/pictures)
if(NOT _aq_picpy)
  add_test(NAME cli_pictures COMMAND sh -c "echo 'no Python with VTK (Debian: python3-vtk9)'; exit 1")
  return()
endif()
set(_aq_bm6 "'${AQ_EXAMPLES}/basin.aqm' '${AQ_CLI_DATA}/mf6/basin.aqm-extra'")

add_test(NAME cli_pictures_svg_basin
  COMMAND sh -c "rm -rf '${_picout}/svg' && mkdir -p '${_picout}' && cat ${_aq_bm6} > '${_picout}/basin_mf6.aqm' && '$<TARGET_FILE:aqmesh>' '${_picout}/basin_mf6.aqm' -o '${_picout}/svg' --quiet && '${_aq_picpy}' '${_pic}' svg '${_picout}/basin_mf6.aqm' '${_picout}/svg'")
set_tests_properties(cli_pictures_svg_basin PROPERTIES LABELS quick)

# every spacing / 8: about 200,000 quads (the size bound of issue 21: 2 MB);
# without the layers, which the map does not show
add_test(NAME cli_pictures_svg_200k
  COMMAND sh -c "rm -rf '${_picout}/big' && mkdir -p '${_picout}' && awk '$1 == \"layer\" || $1 == \"surface\" { next } $1 == \"point\" { $5 = $5 / 8 } { print }' ${_aq_bm6} > '${_picout}/basin_200k.aqm' && '$<TARGET_FILE:aqmesh>' '${_picout}/basin_200k.aqm' -o '${_picout}/big' --quiet && '${_aq_picpy}' '${_pic}' svg '${_picout}/basin_200k.aqm' '${_picout}/big' --big --max-bytes 2000000")
set_tests_properties(cli_pictures_svg_200k PROPERTIES LABELS quick)  # about 7 s

# No display: the run succeeds, says why there is no picture, writes none.
add_test(NAME cli_pictures_png_no_display
  COMMAND sh -c "rm -rf '${_picout}/nodisp' && mkdir -p '${_picout}' && env -u DISPLAY '$<TARGET_FILE:aqmesh>' '${AQ_EXAMPLES}/basin.aqm' -o '${_picout}/nodisp' --quiet --png 2> '${_picout}/nodisp.err' && grep -q 'warning: no 3D picture' '${_picout}/nodisp.err' && test -f '${_picout}/nodisp/mesh3d.vtu' && ! test -e '${_picout}/nodisp/mesh3d.png'")
set_tests_properties(cli_pictures_png_no_display PROPERTIES LABELS quick)

# No picture module (AQMESH_RENDER_MODULE names a file that is not there):
# the same, and the warning names the file and the loader's reason.  With
# a display when there is one, so that the module is the only thing missing.
find_program(AQ_XVFB_RUN xvfb-run)
set(_aq_nomod_x "")
if(AQ_XVFB_RUN)
  set(_aq_nomod_x "'${AQ_XVFB_RUN}' -a")
endif()
set(_aq_nomod "rm -rf '${_picout}/nomod' && mkdir -p '${_picout}' && AQMESH_RENDER_MODULE='${_picout}/none/aqmesh_render.so' ${_aq_nomod_x} '$<TARGET_FILE:aqmesh>' '${AQ_EXAMPLES}/basin.aqm' -o '${_picout}/nomod' --quiet --png 2> '${_picout}/nomod.err' && cat '${_picout}/nomod.err' && grep -q 'warning: no 3D picture: cannot load the 3D picture module .*none/aqmesh_render.so: cannot open shared object file' '${_picout}/nomod.err' && test -f '${_picout}/nomod/mesh3d.vtu' && test -f '${_picout}/nomod/report.json' && ! test -e '${_picout}/nomod/mesh3d.png' && ! test -e '${_picout}/nomod/mesh3d_section.png'")
if(NOT AQ_WITH_VTK_RENDER_FOUND)
  set(_aq_nomod "echo 'SKIPPED: built without VTK rendering (no module to look for)'; exit 77")
endif()
add_test(NAME cli_pictures_png_no_module COMMAND sh -c "${_aq_nomod}")
set_tests_properties(cli_pictures_png_no_module PROPERTIES SKIP_RETURN_CODE 77)
set_tests_properties(cli_pictures_png_no_module PROPERTIES LABELS quick RESOURCE_LOCK aq_xvfb)

function(aq_png_test name model)
  if(NOT AQ_WITH_VTK_RENDER_FOUND)
    set(cmd "echo 'SKIPPED: built without VTK rendering'; exit 77")
  elseif(NOT AQ_XVFB_RUN)
    set(cmd "echo 'SKIPPED: no xvfb-run (Debian: xvfb xauth)'; exit 77")
  else()
    set(out "${_picout}/png_${name}")
    set(cmd "rm -rf '${out}' && '${AQ_XVFB_RUN}' -a -s '-screen 0 1600x1200x24' '$<TARGET_FILE:aqmesh>' '${model}' -o '${out}' --quiet --png && '${_aq_picpy}' '${_pic}' png '${out}/mesh3d.png' 1600 1000 && '${_aq_picpy}' '${_pic}' png '${out}/mesh3d_section.png' 1600 1000")
  endif()
  add_test(NAME cli_pictures_png_${name} COMMAND sh -c "${cmd}")
  # one X server at a time: xvfb-run -a picks its display number racily
  set_tests_properties(cli_pictures_png_${name} PROPERTIES LABELS quick SKIP_RETURN_CODE 77
    RESOURCE_LOCK aq_xvfb)
  if(AQ_SANITIZE)
    # Mesa's GL driver, which VTK loads for the picture, leaves 112 bytes
    # that LeakSanitizer finds only after the driver is unloaded, with no
    # frame to suppress it by: these two runs check memory errors and
    # undefined behaviour, not leaks (every other test checks leaks too)
    set_tests_properties(cli_pictures_png_${name} PROPERTIES
      ENVIRONMENT "ASAN_OPTIONS=abort_on_error=1:detect_leaks=0")
  endif()
endfunction()
aq_png_test(basin ${AQ_EXAMPLES}/basin.aqm)
aq_png_test(zones_pinch ${AQ_CLI_DATA}/models/zones_pinch.aqm)
# a bad --svg-elements is refused before any meshing: exit 2, the reason,
# no output folder
add_test(NAME cli_pictures_bad_svg_elements_is_refused
  COMMAND sh -c "rm -rf '${_picout}/badsvg' && out=$('$<TARGET_FILE:aqmesh>' '${AQ_EXAMPLES}/basin.aqm' -o '${_picout}/badsvg' --svg-elements 0 2>&1); test $? -eq 2 && echo \"$out\" | grep -q -- \"--svg-elements takes a positive element count, not '0'\" && test ! -e '${_picout}/badsvg'")
set_tests_properties(cli_pictures_bad_svg_elements_is_refused PROPERTIES LABELS quick)
