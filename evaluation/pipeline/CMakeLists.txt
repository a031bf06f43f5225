# The scenario file, the stage chain (sim -> render -> stereo -> tracker -> reconstruction) and the
# conversions between the stages' plain data.
add_library(eval_pipeline STATIC
  parameters.cpp
  pipeline.cpp
  scenario.cpp
  world_conversion.cpp
)
target_include_directories(eval_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_pipeline
  PUBLIC sim render tracker_grid tracker_stereo tracker_reconstruction opencv_core
  PRIVATE yaml-cpp)
pgt_set_compiler_options(eval_pipeline)
