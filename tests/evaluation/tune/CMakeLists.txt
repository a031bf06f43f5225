find_package(Pagmo REQUIRED)  # search_test holds the replay against pagmo's own uninterrupted evolve
pgt_evaluation_tests(tune space_test.cpp search_test.cpp tune_test.cpp)
target_link_libraries(tune_tests PRIVATE eval_cli Pagmo::pagmo)
add_dependencies(tune_tests pgt)  # tune_test runs its trials with the pgt binary

# A whole tuning on a real single-node Slurm (skipped without slurm-wlm/munge, or when not root).
add_test(NAME TuneSlurm
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_tune_test.sh $<TARGET_FILE:pgt> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test_tmp/slurm_tune)
set_tests_properties(TuneSlurm PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
