# cmake --install puts the library, its public headers and a CMake package
# in a folder; a program outside the tree (tests/consumer) finds it with
# find_package(aqmesh), builds, and meshes an example all-quad.  With VTK
# rendering, the installed program opens the installed picture module
# (lib/aqmesh/aqmesh_render.so, found beside the program: the loader's
# LD_DEBUG=files trace shows it mapped, and not the build folder's) and
# the module runs (without a display, it is the module that says so).
set(_pkg ${CMAKE_CURRENT_BINARY_DIR}/install_test)
set(_aq_inst_png "")
if(AQ_WITH_VTK_RENDER_FOUND)
  set(_aq_inst_png " && test -f '${_pkg}/prefix/${CMAKE_INSTALL_LIBDIR}/aqmesh/aqmesh_render.so' && env -u DISPLAY LD_DEBUG=files '${_pkg}/prefix/${CMAKE_INSTALL_BINDIR}/aqmesh' '${AQ_EXAMPLES}/basin.aqm' -o '${_pkg}/out' --quiet --png > '${_pkg}.png.log' 2>&1 && grep -q 'file=${_pkg}/prefix/${CMAKE_INSTALL_BINDIR}/[.][.]/${CMAKE_INSTALL_LIBDIR}/aqmesh/aqmesh_render.so .*generating link map' '${_pkg}.png.log' && grep -q 'warning: no 3D picture: no X display' '${_pkg}.png.log' && ! grep -q 'file=.*${CMAKE_BINARY_DIR}/aqmesh_render.so' '${_pkg}.png.log'")
endif()
add_test(NAME cli_install_consumer COMMAND sh -c "rm -rf '${_pkg}' && '${CMAKE_COMMAND}' --install '${CMAKE_BINARY_DIR}' --prefix '${_pkg}/prefix' > '${_pkg}.log' && ! ls '${_pkg}/prefix/include/aqmesh' | grep -Eq '_(internal|priv)[.]h$' && test -e '${_pkg}/prefix/include/aqmesh/aq_quad.h' && test -e '${_pkg}/prefix/include/aqmesh/aqmesh.h' && '${CMAKE_COMMAND}' -S '${CMAKE_CURRENT_SOURCE_DIR}/consumer' -B '${_pkg}/build' -DCMAKE_PREFIX_PATH='${_pkg}/prefix' -DCMAKE_BUILD_TYPE=Release >> '${_pkg}.log' && '${CMAKE_COMMAND}' --build '${_pkg}/build' >> '${_pkg}.log' && '${_pkg}/build/consumer' '${AQ_EXAMPLES}/two_domains.aqm' | grep ' 0 triangles, coverage error'${_aq_inst_png}")
set_tests_properties(cli_install_consumer PROPERTIES TIMEOUT 300)
