pgt_evaluation_tests(io process_test.cpp json_numbers_test.cpp safe_file_name_test.cpp yaml_input_test.cpp)
