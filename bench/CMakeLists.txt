# Every bench/bench_*.c is one benchmark program (not a test: it prints
# figures).  bench/run.sh builds them in Release and prints the tables.
file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.c)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_compile_options(${name} PRIVATE ${AQ_WARN})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(${name} PRIVATE aq_extrude aq_layers aq_io aq_src2d)
endforeach()
