# A program outside the aqmesh tree, built against the INSTALLED package:
# the test cli_install_consumer installs aqmesh into a folder and builds
# this with find_package(aqmesh).
cmake_minimum_required(VERSION 3.18)
project(aqmesh_consumer LANGUAGES C CXX)
find_package(aqmesh 0.1 REQUIRED)
add_executable(consumer consumer.c)
target_link_libraries(consumer PRIVATE aqmesh::aqmesh)
