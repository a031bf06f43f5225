cmake_minimum_required(VERSION 3.20)
project(particle_grid_bench VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Rebuilds of the same sources (several build folders, several work trees) come from ccache when
# it is installed; nothing requires it.
find_program(PGT_CCACHE ccache)
if(PGT_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${PGT_CCACHE})
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(CompilerOptions)

# The tracker core needs Eigen (and GoogleTest for its tests) only; everything else is the bench.
option(PGT_GRID_ONLY "Build only tracker_grid, its tests and benchmarks (Eigen + GoogleTest)" OFF)
option(PGT_BUILD_TESTS "Build the tests and benchmarks" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

add_subdirectory(params)  # declared parameters: depends on nothing of the project
add_subdirectory(tracker)
if(NOT PGT_GRID_ONLY)
  find_package(nlohmann_json 3 REQUIRED)  # the evaluation's JSON (and its tests')
  # While the bench is being assembled, a stage folder joins the build once it has a CMakeLists.txt.
  foreach(stage IN ITEMS sim render scenarios evaluation)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
      add_subdirectory(${stage})
    endif()
  endforeach()
endif()

if(PGT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
