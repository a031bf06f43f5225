# The scripts/ helpers, run on small inputs with known answers.
add_test(NAME TrackSweepSummary
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/track_sweep_summary_test.sh ${PROJECT_SOURCE_DIR}/scripts/track_sweep_summary.py
                 ${PROJECT_BINARY_DIR}/test_tmp/track_sweep_summary)
