add_executable(sim_tests
  ego_choice_test.cpp
  geometry_test.cpp
  odometry_test.cpp
  scenery_test.cpp
  vehicle_pitch_test.cpp
  simulation_test.cpp
  sumo_outputs_test.cpp
  sumo_staging_test.cpp
)
target_link_libraries(sim_tests PRIVATE sim GTest::gtest_main)
target_compile_definitions(sim_tests PRIVATE ${PGT_TEST_DEFINITIONS})
pgt_set_compiler_options(sim_tests)
# The simulation tests run the scenarios' nets.
add_dependencies(sim_tests scenario_nets test_data)
gtest_discover_tests(sim_tests)
