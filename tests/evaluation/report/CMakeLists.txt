pgt_evaluation_tests(report panels_test.cpp report_test.cpp)
