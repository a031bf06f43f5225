# Statistics over seeds: sample summaries with 95 % intervals, the Student-t distribution and
# Welch's test (the suite's summary.json and pgt compare). Plain numbers in and out; no I/O.
add_library(eval_stats STATIC
  summary.cpp
  welch.cpp
)
target_include_directories(eval_stats PUBLIC ${PROJECT_SOURCE_DIR})
pgt_set_compiler_options(eval_stats)
