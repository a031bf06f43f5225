# The analytic stereo world (ray-cast textured road and boxes) shared by tests and benchmarks.
add_library(stereo_test_world STATIC
  analytic_world.cpp
)
target_include_directories(stereo_test_world PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(stereo_test_world PUBLIC tracker_stereo Eigen3::Eigen)
pgt_set_compiler_options(stereo_test_world)

pgt_gtest_binary(stereo_tests
  SOURCES
    stereo_config_test.cpp
    disparity_test.cpp
    points_test.cpp
    road_test.cpp
    elevation_map_test.cpp
    front_end_test.cpp
  LINK tracker_stereo stereo_test_world)

# Timing of each step at 640x480, 64 disparities; run by hand, not by ctest.
add_executable(stereo_benchmarks
  stereo_benchmark.cpp
)
target_link_libraries(stereo_benchmarks PRIVATE tracker_stereo stereo_test_world benchmark::benchmark)
pgt_set_compiler_options(stereo_benchmarks)

