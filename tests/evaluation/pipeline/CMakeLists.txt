pgt_evaluation_tests(pipeline scenery_render_test.cpp)

# Not run by ctest: `build/tests/evaluation/pipeline/pipeline_benchmarks`.
add_executable(pipeline_benchmarks scenery_benchmark.cpp)
target_link_libraries(pipeline_benchmarks PRIVATE eval_pipeline benchmark::benchmark)
target_include_directories(pipeline_benchmarks PRIVATE ${PROJECT_SOURCE_DIR})
pgt_set_compiler_options(pipeline_benchmarks)
