find_package(OpenCV REQUIRED COMPONENTS core calib3d imgcodecs)

pgt_gtest_binary(render_tests
  SOURCES
    scene_mesh_test.cpp
    static_culling_test.cpp
    sensor_faults_test.cpp
    stereo_renderer_test.cpp
  LINK render ${OpenCV_LIBS})
target_include_directories(render_tests PRIVATE ${OpenCV_INCLUDE_DIRS})

# Not run by ctest: `build/tests/render/render_benchmarks`.
add_executable(render_benchmarks
  stereo_renderer_benchmark.cpp
)
target_link_libraries(render_benchmarks PRIVATE render benchmark::benchmark)
pgt_set_compiler_options(render_benchmarks)
