# The docs that are generated from the bench's own outputs, against what they were made from.
add_test(NAME ResultsDocMatchesTheScenarios
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/results_doc_test.py ${PROJECT_SOURCE_DIR})
