# A run's outputs appear together or not at all (cli/aq_outdir.h): runs
# stopped by SIGTERM, SIGINT and SIGKILL while they write, folders where
# files should go, a folder with foreign files, a full disk (root only).
set(_of ${CMAKE_CURRENT_LIST_DIR}/output_folder.sh)
foreach(_case term int kill dirfile foreign full)
  add_test(NAME cli_output_folder_${_case}
    COMMAND bash ${_of} $<TARGET_FILE:aqmesh> ${CMAKE_SOURCE_DIR}/bench/grid_model.py
            ${CMAKE_CURRENT_BINARY_DIR}/cli_out/output_folder_${_case} ${_case})
  set_tests_properties(cli_output_folder_${_case} PROPERTIES LABELS quick SKIP_RETURN_CODE 77)
endforeach()
