# Declared parameters: one key's declaration, the table of one configuration struct, the one
# text-to-value parser, the registry from prefix to table. The C++ standard library only: every
# stage (tracker/, evaluation/) declares its keys here and nothing here knows a stage. ParameterError
# (parameter_error.h) is the one result of every validate() in the project, sim and render included.
add_library(params STATIC
  parameter_table.cpp
)
target_include_directories(params PUBLIC ${PROJECT_SOURCE_DIR})
pgt_set_compiler_options(params)
