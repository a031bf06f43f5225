find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the sensor cache keys
# The scenario file, the stage chain (sim -> render -> stereo -> tracker -> reconstruction -> object
# tracks), the conversions between the stages' plain data, and the sensor cache that records and
# replays the stages before the tracker (capped by cache_store). Inside, includes point one way:
# work_limits, scenario_families -> scenario (with camera_faults, parameters) -> scenario_generator,
# sumocfg_defaults, input_digest (sha256), world_conversion -> pipeline -> sensor_cache (sha256);
# cache_store stands alone. May use params, sim, render, the tracker's stages, eval_io; nothing of
# the evaluation above it (metrics, report, run, ...).
find_package(ZLIB REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PGT_OSMESA_INFO QUIET osmesa)
find_program(PGT_SUMO_BINARY sumo)
if(PGT_SUMO_BINARY)
  execute_process(COMMAND ${PGT_SUMO_BINARY} --version OUTPUT_VARIABLE pgt_sumo_version ERROR_QUIET)
  string(REGEX MATCH "Version [^ \n]+" pgt_sumo_version "${pgt_sumo_version}")
endif()

# The build part of the sensor cache's key (sensor_cache.h: stage_build), recomputed at every build:
# the stages' sources, the compiler and its flags (they move floating-point results), the versions
# of the libraries that compute the images and the simulation.
set(pgt_stage_build_header ${CMAKE_CURRENT_BINARY_DIR}/generated/evaluation/pipeline/stage_build.h)
string(TOUPPER "${CMAKE_BUILD_TYPE}" pgt_build_type)
set(pgt_stage_build_info
    "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} | ${CMAKE_BUILD_TYPE} | ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${pgt_build_type}} | OpenCV ${OpenCV_VERSION} | SUMO ${pgt_sumo_version} | OSMesa ${PGT_OSMESA_INFO_VERSION}")
add_custom_target(eval_pipeline_stage_build
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DFOLDERS=sim,render,tracker/stereo,evaluation/pipeline
          -DFILES=tracker/grid/grid_geometry.h,tracker/grid/measurement.h,cmake/CompilerOptions.cmake,scenarios/CMakeLists.txt
          "-DINFO=${pgt_stage_build_info}" -DVERSION=${PROJECT_VERSION} -DOUT=${pgt_stage_build_header}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/stage_build_hash.cmake
  BYPRODUCTS ${pgt_stage_build_header}
  COMMENT "sensor cache: hash of the pre-tracker stages' code"
  VERBATIM)
# The whole bench's code, for sweep and tune resumes (input_digest.h: bench_build).
set(pgt_bench_build_header ${CMAKE_CURRENT_BINARY_DIR}/generated/evaluation/pipeline/bench_build.h)
add_custom_target(eval_pipeline_bench_build
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DFOLDERS=sim,render,tracker,evaluation,cmake
          -DFILES=CMakeLists.txt,scenarios/CMakeLists.txt "-DINFO=${pgt_stage_build_info}" -DVERSION=${PROJECT_VERSION}
          -DNAME=PGT_BENCH_BUILD -DOUT=${pgt_bench_build_header} -P ${CMAKE_CURRENT_SOURCE_DIR}/stage_build_hash.cmake
  BYPRODUCTS ${pgt_bench_build_header}
  COMMENT "sweep and tune resumes: hash of the bench's code"
  VERBATIM)

add_library(eval_pipeline STATIC
  cache_store.cpp
  camera_faults.cpp
  input_digest.cpp
  parameters.cpp
  pipeline.cpp
  scenario.cpp
  scenario_families.cpp
  scenario_generator.cpp
  sensor_cache.cpp
  sha256.cpp
  sumocfg_defaults.cpp
  work_limits.cpp
  input_limits.cpp
  world_conversion.cpp
)
add_dependencies(eval_pipeline eval_pipeline_stage_build eval_pipeline_bench_build)
target_include_directories(eval_pipeline PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(eval_pipeline PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(eval_pipeline
  PUBLIC sim render tracker_grid tracker_stereo tracker_reconstruction tracker_objects eval_io opencv_core
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json opencv_imgcodecs ZLIB::ZLIB Threads::Threads OpenSSL::Crypto)
pgt_set_compiler_options(eval_pipeline)
