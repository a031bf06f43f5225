pgt_gtest_binary(params_tests
  SOURCES
    parameter_table_test.cpp
    registry_test.cpp
  LINK params)
