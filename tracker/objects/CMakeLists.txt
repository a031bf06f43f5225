# The object layer (beyond the paper; docs/tracks.md): tracks of obstacles above the grid, from the
# reconstruction's clusters. Eigen only.
add_library(tracker_objects STATIC
  assignment.cpp
  box_fit.cpp
  clusters.cpp
  object_config.cpp
  object_tracker.cpp
)
target_include_directories(tracker_objects PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tracker_objects PUBLIC tracker_reconstruction tracker_grid Eigen3::Eigen)
pgt_set_compiler_options(tracker_objects)
