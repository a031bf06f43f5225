add_executable(params_tests
  parameter_table_test.cpp
  registry_test.cpp
)
target_link_libraries(params_tests PRIVATE params GTest::gtest_main)
target_compile_definitions(params_tests PRIVATE ${PGT_TEST_DEFINITIONS})
pgt_set_compiler_options(params_tests)
gtest_discover_tests(params_tests)
