add_executable(objects_tests
  assignment_test.cpp
  box_fit_test.cpp
  object_config_test.cpp
  object_tracker_test.cpp
)
target_link_libraries(objects_tests PRIVATE tracker_objects GTest::gtest_main)
target_compile_definitions(objects_tests PRIVATE ${PGT_TEST_DEFINITIONS})
pgt_set_compiler_options(objects_tests)
gtest_discover_tests(objects_tests)

# Not run by ctest: `build/tests/tracker/objects/objects_benchmarks`.
add_executable(objects_benchmarks
  object_tracker_benchmark.cpp
)
target_link_libraries(objects_benchmarks PRIVATE tracker_objects benchmark::benchmark)
pgt_set_compiler_options(objects_benchmarks)
