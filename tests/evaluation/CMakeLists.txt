add_executable(evaluation_tests
  metrics_test.cpp
  panels_test.cpp
  render_command_test.cpp
  report_test.cpp
  run_command_test.cpp
  scenario_test.cpp
  sweep_test.cpp
  truth_command_test.cpp
)
target_link_libraries(evaluation_tests PRIVATE evaluation GTest::gtest_main)
target_compile_definitions(evaluation_tests PRIVATE ${PGT_TEST_DEFINITIONS})
pgt_set_compiler_options(evaluation_tests)
add_dependencies(evaluation_tests scenario_nets pgt)  # sweep_test runs its points with the pgt binary
gtest_discover_tests(evaluation_tests DISCOVERY_TIMEOUT 60)

# Every scenario end to end (about 4 minutes here): the suite must run and write its outputs.
add_test(NAME pgt_suite
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/suite_smoke.sh $<TARGET_FILE:pgt> ${PROJECT_SOURCE_DIR}/scenarios
                 ${PROJECT_BINARY_DIR}/suite)
set_tests_properties(pgt_suite PROPERTIES TIMEOUT 1500)

# A sweep as a real Slurm job array on a private single-node cluster (skipped without slurm-wlm/munge).
add_test(NAME SweepSlurmArray
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh $<TARGET_FILE:pgt> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test_tmp/slurm_sweep)
set_tests_properties(SweepSlurmArray PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
