pgt_evaluation_tests(suite suite_test.cpp)
add_dependencies(suite_tests pgt)  # the suites under test run the real pgt binary
target_link_libraries(suite_tests PRIVATE nlohmann_json::nlohmann_json)
