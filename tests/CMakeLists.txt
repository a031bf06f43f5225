find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
include(GoogleTest)

# Tests find scenario files through this definition, never through relative paths.
set(PGT_TEST_DEFINITIONS PGT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" PGT_BINARY_DIR="${PROJECT_BINARY_DIR}")

add_subdirectory(tracker)
if(NOT PGT_GRID_ONLY)
  add_subdirectory(data)
  foreach(stage IN ITEMS sim render evaluation)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${stage}/CMakeLists.txt)
      add_subdirectory(${stage})
    endif()
  endforeach()
endif()
if(PGT_FUZZ)
  add_subdirectory(fuzz)
endif()
