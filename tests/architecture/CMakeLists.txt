# The rooms' includes read from the sources (no library of the project linked: it reads files).
add_executable(architecture_tests includes_test.cpp)
target_link_libraries(architecture_tests PRIVATE GTest::gtest_main)
target_compile_definitions(architecture_tests PRIVATE ${PGT_TEST_DEFINITIONS})
pgt_set_compiler_options(architecture_tests)
gtest_discover_tests(architecture_tests DISCOVERY_TIMEOUT 60)
