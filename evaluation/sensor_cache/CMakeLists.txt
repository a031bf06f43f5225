find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # SHA-256 of the sensor cache keys
# Content digests and the sensor cache: SHA-256 (sha256.h), the digest of a run's inputs and of the
# bench's code that sweep and tune resumes compare (input_digest.h), and the sensor cache that
# records and replays the stages before the tracker (sensor_cache.h), capped by cache_store (which
# stands alone). Inside: sha256 -> input_digest -> sensor_cache. May use eval_pipeline and what it
# uses; nothing of the evaluation above it (metrics, report, run, ...).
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
set(pgt_stage_build_header ${CMAKE_CURRENT_BINARY_DIR}/generated/evaluation/sensor_cache/stage_build.h)
string(TOUPPER "${CMAKE_BUILD_TYPE}" pgt_build_type)
set(pgt_stage_build_info
    "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} | ${CMAKE_BUILD_TYPE} | ${CMAKE_CXX_FLAGS} ${CMAKE_CXX_FLAGS_${pgt_build_type}} | OpenCV ${OpenCV_VERSION} | SUMO ${pgt_sumo_version} | OSMesa ${PGT_OSMESA_INFO_VERSION}")
add_custom_target(eval_sensor_cache_stage_build
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DFOLDERS=sim,render,tracker/stereo,evaluation/scenario,evaluation/pipeline,evaluation/sensor_cache
          -DFILES=tracker/grid/grid_geometry.h,tracker/grid/measurement.h,cmake/CompilerOptions.cmake,scenarios/CMakeLists.txt
          "-DINFO=${pgt_stage_build_info}" -DVERSION=${PROJECT_VERSION} -DOUT=${pgt_stage_build_header}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/stage_build_hash.cmake
  BYPRODUCTS ${pgt_stage_build_header}
  COMMENT "sensor cache: hash of the pre-tracker stages' code"
  VERBATIM)
# The whole bench's code, for sweep and tune resumes (input_digest.h: bench_build).
set(pgt_bench_build_header ${CMAKE_CURRENT_BINARY_DIR}/generated/evaluation/sensor_cache/bench_build.h)
add_custom_target(eval_sensor_cache_bench_build
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DFOLDERS=sim,render,tracker,evaluation,cmake
          -DFILES=CMakeLists.txt,scenarios/CMakeLists.txt "-DINFO=${pgt_stage_build_info}" -DVERSION=${PROJECT_VERSION}
          -DNAME=PGT_BENCH_BUILD -DOUT=${pgt_bench_build_header} -P ${CMAKE_CURRENT_SOURCE_DIR}/stage_build_hash.cmake
  BYPRODUCTS ${pgt_bench_build_header}
  COMMENT "sweep and tune resumes: hash of the bench's code"
  VERBATIM)

add_library(eval_sensor_cache STATIC
  cache_store.cpp
  input_digest.cpp
  sensor_cache.cpp
  sha256.cpp
)
add_dependencies(eval_sensor_cache eval_sensor_cache_stage_build eval_sensor_cache_bench_build)
target_include_directories(eval_sensor_cache PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(eval_sensor_cache PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(eval_sensor_cache
  PUBLIC eval_pipeline
  PRIVATE nlohmann_json::nlohmann_json opencv_imgcodecs ZLIB::ZLIB Threads::Threads OpenSSL::Crypto)
pgt_set_compiler_options(eval_sensor_cache)
