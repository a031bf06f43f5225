# The SUMO adapter: the only target that includes libsumo. Its public headers are plain data.
find_package(SUMO REQUIRED CONFIG PATHS /usr/share/sumo/cmake)
find_package(EXPAT REQUIRED)  # the `height` attributes of the additional files (scenery.cpp), output options (sumo_outputs.cpp)

add_library(sim STATIC
  ego_choice.cpp
  geometry.cpp
  odometry.cpp
  scenery.cpp
  simulation.cpp
  sumo_outputs.cpp
  sumo_staging.cpp
  vehicle_pitch.cpp
)
target_include_directories(sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sim PUBLIC params Eigen3::Eigen PRIVATE SUMO::libsumocpp EXPAT::EXPAT)
pgt_set_compiler_options(sim)
