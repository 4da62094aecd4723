cmake_minimum_required(VERSION 3.18)
project(aqmesh VERSION 0.1.0 LANGUAGES C CXX)
include(GNUInstallDirs) # the install folders, also compiled into io/ (the picture module)

# ---------------------------------------------------------------------------
# Options
#   AQ_WERROR      warnings are errors (CI turns it on)
#   AQ_WITH_VTK    ON / OFF / AUTO: VTK XML writer and reader (io/)
#   AQ_WITH_TETGEN ON / OFF / AUTO: TetGen volume check (extrude/)
#   AQ_WITH_GDAL   ON / OFF / AUTO: raster surfaces through GDAL (layers/)
#   AQ_SANITIZE    build everything with -fsanitize=address,undefined
#   AQ_FUZZ        also the libFuzzer targets of fuzz/ (clang; implies AQ_SANITIZE)
# With a dependency off, its C entry points stay and return AQ_ERR_UNAVAILABLE.
# ---------------------------------------------------------------------------
option(AQ_WERROR "Treat warnings as errors" OFF)
option(AQ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(AQ_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang)" OFF)
set(AQ_WITH_VTK AUTO CACHE STRING "Use VTK (ON/OFF/AUTO)")
set(AQ_WITH_TETGEN AUTO CACHE STRING "Use TetGen (ON/OFF/AUTO)")
set(AQ_WITH_GDAL AUTO CACHE STRING "Use GDAL (ON/OFF/AUTO)")

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(AQ_WARN -Wall -Wextra -Wshadow -Wno-unused-parameter)
if(AQ_WERROR)
  list(APPEND AQ_WARN -Werror)
endif()
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")
# Sanitizers apply to every target; the fuzzers add libFuzzer's coverage
# instrumentation (fuzzer-no-link) to the libraries they exercise.
if(AQ_SANITIZE OR AQ_FUZZ)
  set(_aq_san -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  if(AQ_FUZZ)
    if(NOT CMAKE_C_COMPILER_ID MATCHES "Clang")
      message(FATAL_ERROR "AQ_FUZZ needs clang: cmake -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++")
    endif()
    list(APPEND _aq_san -fsanitize=fuzzer-no-link)
  endif()
  add_compile_options(${_aq_san})
  add_link_options(-fsanitize=address,undefined)
endif()

# Helper: one library target per module, sources found in its folder.
function(aq_module name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.c)
  foreach(extra ${ARGN})
    if(EXISTS ${extra})
      list(APPEND srcs ${extra})
    endif()
  endforeach()
  add_library(${name} STATIC ${srcs})
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/${dir}>
    $<INSTALL_INTERFACE:include/aqmesh>)
  target_compile_options(${name} PRIVATE ${AQ_WARN})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
endfunction()

# --- optional dependencies --------------------------------------------------
function(aq_find var pkg)
  if(${var} STREQUAL "OFF")
    set(${var}_FOUND FALSE PARENT_SCOPE)
    return()
  endif()
  if(${var} STREQUAL "ON")
    find_package(${pkg} ${ARGN} REQUIRED)
  else()
    find_package(${pkg} ${ARGN} QUIET)
  endif()
  set(${var}_FOUND ${${pkg}_FOUND} PARENT_SCOPE)
endfunction()

aq_find(AQ_WITH_VTK VTK COMPONENTS CommonCore CommonDataModel CommonMisc IOCore IOXML)
aq_find(AQ_WITH_GDAL GDAL)
set(AQ_WITH_TETGEN_FOUND FALSE)
if(NOT AQ_WITH_TETGEN STREQUAL "OFF")
  find_path(TETGEN_INCLUDE_DIR tetgen.h)
  find_library(TETGEN_LIBRARY NAMES tet tetgen)
  if(TETGEN_INCLUDE_DIR AND TETGEN_LIBRARY)
    set(AQ_WITH_TETGEN_FOUND TRUE)
  elseif(AQ_WITH_TETGEN STREQUAL "ON")
    message(FATAL_ERROR "TetGen requested but not found (Debian: libtet1.5-dev)")
  endif()
endif()
message(STATUS "aqmesh: VTK=${AQ_WITH_VTK_FOUND} TetGen=${AQ_WITH_TETGEN_FOUND} GDAL=${AQ_WITH_GDAL_FOUND}")

# --- modules ------------------------------------------------------------------
# The predicates must never be compiled with fast-math or FP contraction:
# their error bounds assume every operation is rounded once.
# (clang has no -fexcess-precision; it never keeps excess precision on SSE)
set(_aq_pred_opts -ffp-contract=off -fno-fast-math)
if(CMAKE_C_COMPILER_ID STREQUAL "GNU")
  list(APPEND _aq_pred_opts -fexcess-precision=standard)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src2d/core/aq_predicates.c
  PROPERTIES COMPILE_OPTIONS "${_aq_pred_opts}")

# src2d/: one folder per stage, from the core up (each uses only those
# before it): core (status, types, predicates, B-splines), model (the
# reader), boundary (geometry analysis, discretisation, feature size,
# parity), tri (Delaunay), quad (the all-quad conversion), check (the mesh
# validator and the coverage oracle), river (banks, split nodes, the 1D
# network and its oracle), pipeline (the model's frame, the canonical domain
# order, the 2D pipeline).
set(AQ_SRC2D_STAGES core model boundary tri quad check river pipeline)
set(src2d_srcs)
set(src2d_dirs)
foreach(stage ${AQ_SRC2D_STAGES})
  file(GLOB stage_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src2d/${stage}/*.c)
  list(APPEND src2d_srcs ${stage_srcs})
  list(APPEND src2d_dirs ${CMAKE_CURRENT_SOURCE_DIR}/src2d/${stage})
endforeach()
add_library(aq_src2d STATIC ${src2d_srcs})
foreach(dir ${src2d_dirs})
  target_include_directories(aq_src2d PUBLIC $<BUILD_INTERFACE:${dir}>)
endforeach()
target_include_directories(aq_src2d PUBLIC $<INSTALL_INTERFACE:include/aqmesh>)
# The predicates' inline filters (aq_predicates.h) are used throughout the
# 2D stages: no FP contraction anywhere in them, whatever the compiler.
target_compile_options(aq_src2d PRIVATE ${AQ_WARN} -ffp-contract=off -fno-fast-math)
target_compile_definitions(aq_src2d PRIVATE _POSIX_C_SOURCE=200809L)
# threads: the final checks side by side (aq_pipeline2d), the parallel
# extrusion (aq_extrude_threads)
find_package(Threads REQUIRED)
target_link_libraries(aq_src2d PUBLIC m Threads::Threads)

aq_module(aq_layers layers)
target_link_libraries(aq_layers PUBLIC aq_src2d)
if(AQ_WITH_GDAL_FOUND)
  # GDAL is opened with dlopen() on first use (layers/aq_gdal.h): its
  # headers here, its library by soname at run time, so that the ~90
  # libraries it pulls in load only in runs that read rasters, a crs or
  # GIS data
  get_target_property(_aq_gdal_inc GDAL::GDAL INTERFACE_INCLUDE_DIRECTORIES)
  get_target_property(_aq_gdal_lib GDAL::GDAL IMPORTED_LOCATION)
  if(NOT _aq_gdal_lib)
    set(_aq_gdal_lib ${GDAL_LIBRARY})
  endif()
  file(REAL_PATH "${_aq_gdal_lib}" _aq_gdal_real)
  set(AQ_GDAL_LIBRARY "${_aq_gdal_real}")
  execute_process(COMMAND ${CMAKE_OBJDUMP} -p "${_aq_gdal_real}" OUTPUT_VARIABLE _aq_od ERROR_QUIET)
  if(_aq_od MATCHES "SONAME +([^ \n]+)")
    set(AQ_GDAL_LIBRARY "${CMAKE_MATCH_1}")
  endif()
  message(STATUS "aqmesh: GDAL opened at run time as ${AQ_GDAL_LIBRARY}")
  target_compile_definitions(aq_layers PRIVATE AQ_HAVE_GDAL=1 AQ_GDAL_LIBRARY="${AQ_GDAL_LIBRARY}")
  target_include_directories(aq_layers PUBLIC ${_aq_gdal_inc})
  target_link_libraries(aq_layers PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)
endif()

if(AQ_WITH_TETGEN_FOUND)
  aq_module(aq_extrude extrude ${CMAKE_CURRENT_SOURCE_DIR}/extrude/aq_tetgen_adapter.cpp)
  target_compile_definitions(aq_extrude PRIVATE AQ_HAVE_TETGEN=1)
  target_include_directories(aq_extrude PRIVATE ${TETGEN_INCLUDE_DIR})
  target_link_libraries(aq_extrude PRIVATE ${TETGEN_LIBRARY})
else()
  aq_module(aq_extrude extrude)
endif()
target_link_libraries(aq_extrude PUBLIC aq_layers aq_src2d Threads::Threads)

# io/: every file aqmesh writes or reads (.vtu 2D and 3D, SVG, JSON, atomic
# files), above the meshes it writes: it uses extrude/ and layers/, which
# use no io/ header.  The VTK adapter is C++ inside, C outside.
if(AQ_WITH_VTK_FOUND)
  aq_module(aq_io io ${CMAKE_CURRENT_SOURCE_DIR}/io/aq_vtk_adapter.cpp)
  target_compile_definitions(aq_io PRIVATE AQ_HAVE_VTK=1)
  # Targets, not ${VTK_LIBRARIES}: that variable stays inside aq_find().
  target_link_libraries(aq_io PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::CommonMisc
    VTK::IOCore VTK::IOXML)
else()
  aq_module(aq_io io)
endif()
target_link_libraries(aq_io PUBLIC aq_extrude aq_layers aq_src2d)
# GDAL in io/: the crs of the outputs (aq_crs.h) and the import of GIS
# vector data (aq_import.h), through GDAL's plain C API
if(AQ_WITH_GDAL_FOUND)
  target_compile_definitions(aq_io PRIVATE AQ_HAVE_GDAL=1)
endif()

# The 3D picture (io/aq_render.h): VTK's rendering modules, off-screen,
# through GLX on Debian's VTK (hence X11: the adapter opens the display
# itself so that a missing one is a status, not an abort).  They and the
# libraries they pull in (GL, GLEW, X11, FreeType, MPI, ...: ~50 of them,
# ~20 ms of dynamic loading before main) are linked only by the shared
# module aqmesh_render.so (io/aq_render_adapter.cpp), which
# io/aq_render_module.c opens with dlopen() when a picture is asked for;
# the library and the program link none of them.  Without them
# io/aq_render_stub.c reports AQ_ERR_UNAVAILABLE.
set(AQ_VTK_RENDER_COMPONENTS CommonTransforms FiltersCore FiltersExtraction FiltersGeneral FiltersGeometry
  RenderingCore RenderingOpenGL2 RenderingFreeType RenderingAnnotation InteractionStyle IOImage)
set(AQ_WITH_VTK_RENDER_FOUND FALSE)
if(AQ_WITH_VTK_FOUND)
  find_package(VTK QUIET COMPONENTS ${AQ_VTK_RENDER_COMPONENTS})
  find_package(X11 QUIET)
  if(VTK_FOUND AND X11_FOUND)
    set(AQ_WITH_VTK_RENDER_FOUND TRUE)
    add_library(aqmesh_render MODULE ${CMAKE_CURRENT_SOURCE_DIR}/io/aq_render_adapter.cpp
      ${CMAKE_CURRENT_SOURCE_DIR}/src2d/core/aq_status.c) # its own aq_diag_set: it links no aqmesh library
    # aqmesh_render.so in the build folder's top (where aq_render_module.c
    # looks), only its entry point exported
    set_target_properties(aqmesh_render PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}
      C_VISIBILITY_PRESET hidden CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
    target_include_directories(aqmesh_render PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/io
      ${CMAKE_CURRENT_SOURCE_DIR}/extrude ${CMAKE_CURRENT_SOURCE_DIR}/layers ${src2d_dirs})
    target_compile_options(aqmesh_render PRIVATE ${AQ_WARN})
    target_compile_definitions(aqmesh_render PRIVATE _POSIX_C_SOURCE=200809L)
    list(TRANSFORM AQ_VTK_RENDER_COMPONENTS PREPEND VTK:: OUTPUT_VARIABLE _aq_vtk_render_targets)
    target_link_libraries(aqmesh_render PRIVATE ${_aq_vtk_render_targets} X11::X11)
    if(NOT AQ_SANITIZE AND NOT AQ_FUZZ)
      # every symbol resolved by its own libraries, none expected from the
      # program (the sanitizers' runtime is the program's: not there)
      target_link_options(aqmesh_render PRIVATE -Wl,--no-undefined)
    endif()
    # the object factories (OpenGL2 render window, FreeType text) register
    # themselves only through VTK's autoinit
    vtk_module_autoinit(TARGETS aqmesh_render MODULES ${_aq_vtk_render_targets})
    # where aq_render_module.c looks for it (aq_render_priv.h): beside an
    # installed program, in this build folder, in the install location
    file(RELATIVE_PATH _aq_render_from_bin ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR}/aqmesh)
    target_compile_definitions(aq_io PRIVATE AQ_HAVE_VTK_RENDER=1
      AQ_RENDER_MODULE_FROM_BIN="${_aq_render_from_bin}/$<TARGET_FILE_NAME:aqmesh_render>"
      AQ_RENDER_MODULE_BUILD="$<TARGET_FILE:aqmesh_render>"
      AQ_RENDER_MODULE_INSTALL="${CMAKE_INSTALL_FULL_LIBDIR}/aqmesh/$<TARGET_FILE_NAME:aqmesh_render>")
    target_link_libraries(aq_io PRIVATE ${CMAKE_DL_LIBS})
    # whatever links aq_io (the program, the tests) gets the module built
    add_dependencies(aq_io aqmesh_render)
  endif()
endif()
message(STATUS "aqmesh: VTK rendering (mesh3d.png) = ${AQ_WITH_VTK_RENDER_FOUND}")

# --- the public library ---------------------------------------------------------
# aqmesh::aqmesh is everything a program needs: include/aqmesh.h and the
# four module libraries behind it.
add_library(aqmesh_lib INTERFACE)
set_target_properties(aqmesh_lib PROPERTIES EXPORT_NAME aqmesh)
add_library(aqmesh::aqmesh ALIAS aqmesh_lib)
target_include_directories(aqmesh_lib INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include/aqmesh>)
target_link_libraries(aqmesh_lib INTERFACE aq_io aq_extrude aq_layers aq_src2d)

# --- the program --------------------------------------------------------------
file(GLOB cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.c)
add_executable(aqmesh ${cli_srcs})
target_compile_options(aqmesh PRIVATE ${AQ_WARN})
target_compile_definitions(aqmesh PRIVATE _POSIX_C_SOURCE=200809L
  AQ_EXAMPLES_DIR="${CMAKE_CURRENT_SOURCE_DIR}/examples")
target_link_libraries(aqmesh PRIVATE aq_io aq_extrude aq_layers aq_src2d Threads::Threads)

# --- install: the program, the libraries, the public headers, a CMake package ---
# (private headers, *_internal.h and *_priv.h, stay in the source tree)
include(CMakePackageConfigHelpers)
install(TARGETS aqmesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(AQ_WITH_VTK_RENDER_FOUND)
  # the picture module: loaded at run time, never linked (not exported)
  install(TARGETS aqmesh_render LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/aqmesh)
endif()
install(TARGETS aqmesh_lib aq_io aq_extrude aq_layers aq_src2d EXPORT aqmeshTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
file(GLOB_RECURSE aq_public_headers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/include/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/src2d/*.h ${CMAKE_CURRENT_SOURCE_DIR}/layers/*.h
  ${CMAKE_CURRENT_SOURCE_DIR}/extrude/*.h ${CMAKE_CURRENT_SOURCE_DIR}/io/*.h)
list(FILTER aq_public_headers EXCLUDE REGEX "_(internal|priv)\\.h$")
install(FILES ${aq_public_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/aqmesh)
install(EXPORT aqmeshTargets NAMESPACE aqmesh:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aqmesh)
set(AQ_CONFIG_VTK ${AQ_WITH_VTK_FOUND})
set(AQ_CONFIG_GDAL ${AQ_WITH_GDAL_FOUND})
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/aqmeshConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/aqmeshConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aqmesh)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/aqmeshConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/aqmeshConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/aqmeshConfigVersion.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/aqmesh)

# --- benchmarks (bench/run.sh prints the tables) -------------------------------
add_subdirectory(bench)

# --- fuzzers (fuzz/README.md) ---------------------------------------------------
if(AQ_FUZZ)
  add_subdirectory(fuzz)
endif()

# --- tests ----------------------------------------------------------------------
include(CTest)
if(BUILD_TESTING)
  add_subdirectory(tests)
endif()
