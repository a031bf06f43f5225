# Text, files and external processes: quoting, atomic writes, running gnuplot/ffmpeg/Slurm tools;
# the HTML page skeleton every report shares (html_page.h); bounded YAML input (yaml_input.h).
add_library(eval_io STATIC
  html_page.cpp
  process.cpp
  text_tools.cpp
  yaml_input.cpp
)
target_include_directories(eval_io PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_io PUBLIC yaml-cpp)
pgt_set_compiler_options(eval_io)
