# The pgt command line: a thin main dispatching to one function per subcommand.
add_library(eval_cli STATIC
  arguments.cpp
  cmd_cache.cpp
  cmd_compare.cpp
  cmd_params.cpp
  cmd_render.cpp
  cmd_run.cpp
  cmd_suite.cpp
  cmd_sweep.cpp
  cmd_truth.cpp
  cmd_tune.cpp
  main.cpp
  render_images.cpp
)
target_include_directories(eval_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_cli PUBLIC eval_compare eval_tune eval_run eval_suite eval_sweep eval_report eval_sensor_cache eval_io opencv_imgcodecs)
pgt_set_compiler_options(eval_cli)

add_executable(pgt pgt.cpp)
target_link_libraries(pgt PRIVATE eval_cli)
# Scripts find the driver at the top of the build tree.
set_target_properties(pgt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
pgt_set_compiler_options(pgt)
add_dependencies(pgt scenario_nets)
