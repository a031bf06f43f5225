# One scenario end to end with every output (pgt run, and each run of a suite).
add_library(eval_run STATIC
  run.cpp
)
target_include_directories(eval_run PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_run PUBLIC eval_report eval_metrics eval_sensor_cache opencv_imgcodecs)
pgt_set_compiler_options(eval_run)
