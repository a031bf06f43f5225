pgt_gtest_binary(objects_tests
  SOURCES
    assignment_test.cpp
    box_fit_test.cpp
    object_config_test.cpp
    object_tracker_test.cpp
  LINK tracker_objects)

# Not run by ctest: `build/tests/tracker/objects/objects_benchmarks`.
add_executable(objects_benchmarks
  object_tracker_benchmark.cpp
)
target_link_libraries(objects_benchmarks PRIVATE tracker_objects benchmark::benchmark)
pgt_set_compiler_options(objects_benchmarks)
