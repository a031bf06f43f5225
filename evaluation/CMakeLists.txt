find_package(yaml-cpp REQUIRED)

# The bench's driver: scenario files, subcommands. The pgt executable is main.cpp alone.
add_library(evaluation STATIC
  scenario.cpp
  cmd_truth.cpp
)
target_include_directories(evaluation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(evaluation PUBLIC sim PRIVATE yaml-cpp)
pgt_set_compiler_options(evaluation)

add_executable(pgt main.cpp)
target_link_libraries(pgt PRIVATE evaluation)
# Scripts find the driver at the top of the build tree.
set_target_properties(pgt PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
pgt_set_compiler_options(pgt)
add_dependencies(pgt scenario_nets)
