# Text, files and external processes: quoting, atomic writes, running gnuplot/ffmpeg/Slurm tools.
add_library(eval_io STATIC
  process.cpp
  text_tools.cpp
)
target_include_directories(eval_io PUBLIC ${PROJECT_SOURCE_DIR})
pgt_set_compiler_options(eval_io)
