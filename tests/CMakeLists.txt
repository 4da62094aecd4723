# Every tests/unit/test_*.c is one test program, linked against all modules.
# Shared test helpers (random model generator, ...) live in tests/unit/support/.
file(GLOB support_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/support/*.c)
add_library(aq_testsupport STATIC ${support_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/unit/support/aq_test.h)
set_target_properties(aq_testsupport PROPERTIES LINKER_LANGUAGE C)
target_include_directories(aq_testsupport PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/unit/support)
target_compile_options(aq_testsupport PRIVATE ${AQ_WARN})
target_compile_definitions(aq_testsupport PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(aq_testsupport PUBLIC aq_io aq_extrude aq_layers aq_src2d)

file(GLOB unit_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/test_*.c)
foreach(src ${unit_tests})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${AQ_WARN})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
    AQ_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
    AQ_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  target_link_libraries(${name} PRIVATE aq_testsupport)
  if(name STREQUAL "test_metamorphic")
    # the long sweep: four shards, so that ctest -j2 keeps both cores busy
    foreach(shard 0 1 2 3)
      add_test(NAME ${name}_${shard} COMMAND ${name} ${shard} 4)
      set_tests_properties(${name}_${shard} PROPERTIES LABELS sweep)
    endforeach()
  elseif(name STREQUAL "test_river_sweep")
    # perturbed width-river models in quad and tri mode (about a minute)
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS sweep)
  elseif(name STREQUAL "test_quad" OR name STREQUAL "test_quad_wells")
    # the default run (test_quad: 12 polar models; test_quad_wells: seven
    # well positions, eight clusters) is quick; --sweep is the wide one
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS quick)
    foreach(shard 0 1 2 3)
      add_test(NAME ${name}_sweep_${shard} COMMAND ${name} --sweep --shard ${shard} 4)
      set_tests_properties(${name}_sweep_${shard} PROPERTIES LABELS sweep)
    endforeach()
    if(name STREQUAL "test_quad_wells")
      # the same models with the feature size off: the quad stage's safety
      # net alone must keep every quad convex (quad mode only)
      foreach(shard 0 1)
        add_test(NAME ${name}_nofs_${shard} COMMAND ${name} --sweep --no-feature-size --shard ${shard} 2)
        set_tests_properties(${name}_nofs_${shard} PROPERTIES LABELS sweep)
      endforeach()
    endif()
  else()
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS quick)
  endif()
endforeach()

# aq_python_with(OUT "import a, b" ENVVAR): the first Python that runs the
# import: $ENV{ENVVAR}, the configured Python3, then Debian's /usr/bin/python3
# (where python3-vtk9 and python3-gmsh install); OUT is empty when none does.
find_package(Python3 COMPONENTS Interpreter)
function(aq_python_with out imports envvar)
  set(found "")
  foreach(py $ENV{${envvar}} ${Python3_EXECUTABLE} /usr/bin/python3)
    if(NOT found AND EXISTS "${py}")
      execute_process(COMMAND ${py} -c "${imports}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(found ${py})
      endif()
    endif()
  endforeach()
  set(${out} "${found}" PARENT_SCOPE)
endfunction()

# CLI tests: each tests/cli/*.cmake registers its own add_test() calls,
# with $<TARGET_FILE:aqmesh> as the program.
set(AQ_CLI_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(AQ_EXAMPLES ${PROJECT_SOURCE_DIR}/examples)
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cmake)
foreach(f ${cli_tests})
  include(${f})
endforeach()

# Tools for the CLI tests (not tests themselves).
add_executable(aq_randmodel_dump ${CMAKE_CURRENT_SOURCE_DIR}/tools/aq_randmodel_dump.c)
target_compile_options(aq_randmodel_dump PRIVATE ${AQ_WARN})
target_link_libraries(aq_randmodel_dump PRIVATE aq_testsupport)

# The libraries above src2d/ depend one way (cli -> io -> extrude -> layers
# -> src2d) and have no file cycles: tests/tools/layering.py reads the
# #include lines and function calls (run it with --edges for the graph).
find_package(Python3 COMPONENTS Interpreter)
add_test(NAME layering COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/tools/layering.py
  ${PROJECT_SOURCE_DIR})
set_tests_properties(layering PROPERTIES LABELS quick)

# The fuzz targets (fuzz/) replayed once on their committed corpus, which
# holds every reproducer the fuzzers found: a plain main instead of
# libFuzzer, so every build runs them (the sanitizer build finds the bugs).
if(NOT AQ_FUZZ)
  foreach(_t model pipeline2d)
    add_executable(replay_${_t} ${PROJECT_SOURCE_DIR}/fuzz/fuzz_${_t}.c ${PROJECT_SOURCE_DIR}/fuzz/replay_main.c)
    target_compile_options(replay_${_t} PRIVATE ${AQ_WARN})
    target_link_libraries(replay_${_t} PRIVATE aq_src2d)
    add_test(NAME fuzz_replay_${_t} COMMAND replay_${_t} ${PROJECT_SOURCE_DIR}/fuzz/corpus/${_t})
  endforeach()
endif()

# Every test without a label is "quick"; "sweep" marks the wide random
# sweeps.  A test's switches are command-line arguments (test_river --svg
# DIR, test_metamorphic --polar N).
get_property(aq_all_tests DIRECTORY PROPERTY TESTS)
foreach(t ${aq_all_tests})
  get_test_property(${t} LABELS aq_labels)
  if(NOT aq_labels)
    set_tests_properties(${t} PROPERTIES LABELS quick)
  endif()
endforeach()
