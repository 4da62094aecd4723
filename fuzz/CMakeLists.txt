# libFuzzer targets (fuzz/README.md).  With AQ_FUZZ=ON (clang) they are
# built as fuzzers; tests/CMakeLists.txt builds them in every build with
# replay_main.c instead, to run the corpus once as a quick test.
foreach(_t fuzz_model fuzz_pipeline2d)
  add_executable(${_t} ${_t}.c)
  target_compile_options(${_t} PRIVATE ${AQ_WARN})
  target_link_libraries(${_t} PRIVATE aq_src2d)
  target_link_options(${_t} PRIVATE -fsanitize=fuzzer)
endforeach()
