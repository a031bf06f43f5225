find_package(yaml-cpp REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)

# The bench's driver: scenario files, the pipeline, metrics, reports and the subcommands.
# The pgt executable is main.cpp alone.
add_library(evaluation STATIC
  arguments.cpp
  cmd_render.cpp
  cmd_run.cpp
  cmd_sweep.cpp
  cmd_suite.cpp
  cmd_truth.cpp
  json_writer.cpp
  metrics.cpp
  panels.cpp
  pipeline.cpp
  report.cpp
  run.cpp
  scenario.cpp
  text_tools.cpp
  sweep.cpp
  world_conversion.cpp
)
target_include_directories(evaluation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evaluation
  PUBLIC sim render tracker_grid tracker_stereo tracker_reconstruction opencv_core opencv_imgproc opencv_imgcodecs
  PRIVATE yaml-cpp)
pgt_set_compiler_options(evaluation)

add_executable(pgt main.cpp)
target_link_libraries(pgt PRIVATE evaluation)
# Scripts find the driver at the top of the build tree.
set_target_properties(pgt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
pgt_set_compiler_options(pgt)
add_dependencies(pgt scenario_nets)
