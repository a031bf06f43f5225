pgt_evaluation_tests(cli bad_input_catalogue_test.cpp ego_auto_test.cpp hostile_paths_test.cpp params_command_test.cpp render_command_test.cpp render_images_test.cpp
                     outputs_doc_test.cpp run_command_test.cpp sensor_replay_test.cpp sumo_faults_test.cpp
                     sumo_input_outputs_test.cpp truth_command_test.cpp)
target_link_libraries(cli_tests PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(cli_tests pgt)

# Every scenario end to end at seeds 1-3 (about 7 minutes here): fails on an unexpected check failure.
add_test(NAME pgt_suite
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/suite_smoke.sh $<TARGET_FILE:pgt> ${PROJECT_SOURCE_DIR}/scenarios
                 ${PROJECT_BINARY_DIR}/suite)
set_tests_properties(pgt_suite PROPERTIES TIMEOUT 1500)
