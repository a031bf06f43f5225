find_package(OpenCV REQUIRED COMPONENTS core calib3d imgcodecs)

add_executable(render_tests
  scene_mesh_test.cpp
  static_culling_test.cpp
  sensor_faults_test.cpp
  stereo_renderer_test.cpp
)
target_link_libraries(render_tests PRIVATE render ${OpenCV_LIBS} GTest::gtest_main)
target_include_directories(render_tests PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(render_tests PRIVATE ${PGT_TEST_DEFINITIONS})
pgt_set_compiler_options(render_tests)
gtest_discover_tests(render_tests)

# Not run by ctest: `build/tests/render/render_benchmarks`.
add_executable(render_benchmarks
  stereo_renderer_benchmark.cpp
)
target_link_libraries(render_benchmarks PRIVATE render benchmark::benchmark)
pgt_set_compiler_options(render_benchmarks)
