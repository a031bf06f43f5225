# render: stereo images, depth and actor ids with OpenGL 4.5. The only target that sees GL
# headers; the OSMesa dependency is private and confined to gl_context_osmesa.cpp.
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_library(render STATIC
  gl_context_osmesa.cpp
  scene_mesh.cpp
  shaders.cpp
  static_culling.cpp
  sensor_faults.cpp
  stereo_renderer.cpp
)
target_include_directories(render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(render PUBLIC params Eigen3::Eigen PRIVATE PkgConfig::OSMESA)
pgt_set_compiler_options(render)
