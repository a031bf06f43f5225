# Object reconstruction (paper section VIII): polar grid, motion-aware labelling, oriented
# cuboids. Eigen only.
add_library(tracker_reconstruction STATIC
  augmented_point.cpp
  envelope.cpp
  labelling.cpp
  orientation_histogram.cpp
  polar_grid.cpp
  reconstruction.cpp
  reconstruction_config.cpp
)
target_include_directories(tracker_reconstruction PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tracker_reconstruction PUBLIC tracker_grid Eigen3::Eigen)
pgt_set_compiler_options(tracker_reconstruction)
