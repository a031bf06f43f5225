pgt_evaluation_tests(stats summary_test.cpp welch_test.cpp)
