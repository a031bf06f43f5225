pgt_evaluation_tests(compare compare_command_test.cpp compare_test.cpp metric_directions_test.cpp)
# compare_command_test runs the command function (eval_cli); the tests write their synthetic outputs
# with nlohmann-json.
target_link_libraries(compare_tests PRIVATE eval_cli nlohmann_json::nlohmann_json)
