# pgt suite: every scenario at each seed as child runs, checks judged over the seeds, summary.json,
# junit.xml and the suite's report.html.
add_library(eval_suite STATIC
  suite.cpp
  suite_report.cpp
)
target_include_directories(eval_suite PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_suite PUBLIC eval_metrics eval_stats eval_io eval_pipeline PRIVATE eval_metrics_reader nlohmann_json::nlohmann_json)
pgt_set_compiler_options(eval_suite)
