# Tests of tracker/: each folder mirrors its source folder.
add_subdirectory(grid)
if(NOT PGT_GRID_ONLY)
  add_subdirectory(stereo)
  add_subdirectory(reconstruction)
  add_subdirectory(objects)
endif()
