pgt_evaluation_tests(io process_test.cpp)
