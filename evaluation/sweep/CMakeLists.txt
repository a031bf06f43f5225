# Parameter sweeps: plan, run points as child processes (locally or as a Slurm job array), merge.
add_library(eval_sweep STATIC
  sweep.cpp
  sweep_report.cpp
)
target_include_directories(eval_sweep PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_sweep PUBLIC eval_report eval_metrics eval_sensor_cache eval_io eval_stats PRIVATE eval_metrics_reader nlohmann_json::nlohmann_json)
pgt_set_compiler_options(eval_sweep)
