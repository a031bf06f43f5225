# What a user reads of one run: metrics.json, frames.csv, plots, the Fig. 10 panels, report.html, video.
add_library(eval_report STATIC
  metrics_json.cpp
  panels.cpp
  report.cpp
)
target_include_directories(eval_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_report PUBLIC eval_metrics eval_io nlohmann_json::nlohmann_json opencv_core opencv_imgproc opencv_imgcodecs)
pgt_set_compiler_options(eval_report)

# metrics.json read back (metrics_reader.h), for suite, sweep, compare and tune: nlohmann-json and
# eval_io only, so reading results does not link the stages that produce them.
add_library(eval_metrics_reader STATIC
  metrics_reader.cpp
)
target_include_directories(eval_metrics_reader PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_metrics_reader PUBLIC eval_io PRIVATE nlohmann_json::nlohmann_json)
pgt_set_compiler_options(eval_metrics_reader)
