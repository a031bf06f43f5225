# The stage chain (sim -> render -> stereo -> tracker -> reconstruction -> object tracks: Pipeline,
# whose FrameOutput holds each stage's result by reference) and the conversions between the stages'
# plain data (world_conversion.h). Inside: world_conversion -> pipeline. May use eval_scenario and
# what it uses (params, sim, render, the tracker's stages, eval_io); nothing of the evaluation
# above it (the sensor cache, metrics, report, run, ...).
add_library(eval_pipeline STATIC
  pipeline.cpp
  world_conversion.cpp
)
target_include_directories(eval_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_pipeline PUBLIC eval_scenario)
pgt_set_compiler_options(eval_pipeline)
