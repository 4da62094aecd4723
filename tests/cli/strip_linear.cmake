# The cost stays linear (issue 20 item 4): bench/strip.sh meshes a strip two
# spacings wide with 2*10^4 and 2*10^5 boundary points and fails when the
# larger takes more than 15 times as long (a search per point in the river
# width step and colliding hash slots in the coverage check made it 100+).
# A timing, so it is no "quick" test.
add_test(NAME cli_strip_cost_stays_linear
  COMMAND bash ${PROJECT_SOURCE_DIR}/bench/strip.sh $<TARGET_FILE:aqmesh>)
set_tests_properties(cli_strip_cost_stays_linear PROPERTIES LABELS sweep)
