pgt_evaluation_tests(metrics footprint_truth_test.cpp metrics_test.cpp object_metrics_test.cpp rendered_frame_test.cpp
                     stereo_quality_test.cpp track_matching_test.cpp)
target_link_libraries(metrics_tests PRIVATE stereo_test_world)
