# The particle grid tracker (paper sections III-VII). Eigen and params/ only: no OpenCV, SUMO or GL here.
add_library(tracker_grid STATIC
  cell_estimates.cpp
  measurement_model.cpp
  particle_grid.cpp
  random.cpp
  tracker_config.cpp
)
target_include_directories(tracker_grid PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(tracker_grid PUBLIC params Eigen3::Eigen)
pgt_set_compiler_options(tracker_grid)
# A seeded run gives the same particles on every machine: no fused multiply-add contraction, which
# would round differently where the CPU (or -march) has FMA and differ between the SIMD paths.
target_compile_options(tracker_grid PRIVATE -ffp-contract=off)
