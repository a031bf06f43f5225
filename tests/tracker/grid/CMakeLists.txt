pgt_gtest_binary(grid_tests
  SOURCES
    cell_estimates_test.cpp
    ego_motion_test.cpp
    measurement_model_test.cpp
    particle_grid_test.cpp
    random_test.cpp
    resample_test.cpp
    tracker_config_test.cpp
  LINK tracker_grid)

# Google Benchmark: run by hand or by scripts/bench.sh, never by ctest (timings are not tests).
add_executable(tracker_benchmarks tracker_benchmarks.cpp)
target_link_libraries(tracker_benchmarks PRIVATE tracker_grid benchmark::benchmark)
pgt_set_compiler_options(tracker_benchmarks)
