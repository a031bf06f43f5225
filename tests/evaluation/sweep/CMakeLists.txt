pgt_evaluation_tests(sweep sweep_test.cpp)
target_link_libraries(sweep_tests PRIVATE eval_cli)
add_dependencies(sweep_tests pgt)  # sweep_test runs its points with the pgt binary

# A sweep as a real Slurm job array on a private single-node cluster (skipped without slurm-wlm/munge).
add_test(NAME SweepSlurmArray
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_sweep_test.sh $<TARGET_FILE:pgt> ${PROJECT_SOURCE_DIR}
                 ${PROJECT_BINARY_DIR}/test_tmp/slurm_sweep)
set_tests_properties(SweepSlurmArray PROPERTIES TIMEOUT 600 SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
