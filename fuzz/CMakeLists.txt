# libFuzzer targets (fuzz/README.md): cmake -DAQ_FUZZ=ON with clang.
foreach(_t fuzz_model fuzz_pipeline2d)
  add_executable(${_t} ${_t}.c)
  target_compile_options(${_t} PRIVATE ${AQ_WARN})
  target_link_libraries(${_t} PRIVATE aq_src2d)
  target_link_options(${_t} PRIVATE -fsanitize=fuzzer)
endforeach()
