pgt_gtest_binary(reconstruction_tests
  SOURCES
    augmented_point_test.cpp
    envelope_test.cpp
    labelling_test.cpp
    orientation_histogram_test.cpp
    polar_grid_test.cpp
    reconstruction_config_test.cpp
    reconstruction_test.cpp
  LINK tracker_reconstruction)

# Not run by ctest: `build/tests/tracker/reconstruction/reconstruction_benchmarks`.
add_executable(reconstruction_benchmarks
  reconstruction_benchmark.cpp
)
target_link_libraries(reconstruction_benchmarks PRIVATE tracker_reconstruction benchmark::benchmark)
pgt_set_compiler_options(reconstruction_benchmarks)
