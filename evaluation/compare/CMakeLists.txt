# pgt compare: two suite or sweep outputs metric by metric across seeds (Welch's t), the one table
# of each metric's better direction, and compare.json / compare.md / compare.html.
add_library(eval_compare STATIC
  compare.cpp
  compare_report.cpp
  metric_directions.cpp
)
target_include_directories(eval_compare PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_compare PUBLIC eval_io eval_stats PRIVATE eval_metrics_reader nlohmann_json::nlohmann_json)
pgt_set_compiler_options(eval_compare)
