pgt_gtest_binary(sim_tests
  SOURCES
    ego_choice_test.cpp
    geometry_test.cpp
    odometry_test.cpp
    scenery_test.cpp
    vehicle_pitch_test.cpp
    simulation_test.cpp
    sumo_outputs_test.cpp
    sumo_staging_test.cpp
  LINK sim)
# The simulation tests run the scenarios' nets.
add_dependencies(sim_tests scenario_nets test_data)
