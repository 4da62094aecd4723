# cmake --install puts the library, its public headers and a CMake package
# in a folder; a program outside the tree (tests/consumer) finds it with
# find_package(aqmesh), builds, and meshes an example all-quad.
set(_pkg ${CMAKE_CURRENT_BINARY_DIR}/install_test)
add_test(NAME cli_install_consumer COMMAND sh -c "rm -rf '${_pkg}' && '${CMAKE_COMMAND}' --install '${CMAKE_BINARY_DIR}' --prefix '${_pkg}/prefix' > '${_pkg}.log' && ! ls '${_pkg}/prefix/include/aqmesh' | grep -Eq '_(internal|priv)[.]h$' && test -e '${_pkg}/prefix/include/aqmesh/aq_quad.h' && test -e '${_pkg}/prefix/include/aqmesh/aqmesh.h' && '${CMAKE_COMMAND}' -S '${CMAKE_CURRENT_SOURCE_DIR}/consumer' -B '${_pkg}/build' -DCMAKE_PREFIX_PATH='${_pkg}/prefix' -DCMAKE_BUILD_TYPE=Release >> '${_pkg}.log' && '${CMAKE_COMMAND}' --build '${_pkg}/build' >> '${_pkg}.log' && '${_pkg}/build/consumer' '${AQ_EXAMPLES}/two_domains.aqm' | grep ' 0 triangles, coverage error'")
set_tests_properties(cli_install_consumer PROPERTIES TIMEOUT 300)
