# From pipeline frames to the bench's numbers: ground-truth cells, association, per-object series,
# grid metrics and the scenario's checks, into a plain RunRecord.
add_library(eval_metrics STATIC
  footprint_truth.cpp
  metrics.cpp
  object_metrics.cpp
  stereo_quality.cpp
  track_matching.cpp
)
target_include_directories(eval_metrics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_metrics PUBLIC eval_pipeline)
pgt_set_compiler_options(eval_metrics)
