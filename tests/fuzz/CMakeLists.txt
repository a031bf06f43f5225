# libFuzzer targets (clang only; -DPGT_FUZZ=ON, which also instruments every bench target for
# coverage): see tests/fuzz/README.md and scripts/fuzz.sh. Each target's seed corpus is
# tests/fuzz/corpus/<target>/.
set(PGT_FUZZ_TARGETS fuzz_scenario_yaml fuzz_settings fuzz_sweep_plan fuzz_scene_mesh fuzz_tracker)
foreach(target IN LISTS PGT_FUZZ_TARGETS)
  add_executable(${target} ${target}.cpp)
  pgt_set_compiler_options(${target})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE ${PGT_TEST_DEFINITIONS})
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
target_link_libraries(fuzz_scenario_yaml PRIVATE eval_pipeline)
target_link_libraries(fuzz_settings PRIVATE eval_cli)
target_link_libraries(fuzz_sweep_plan PRIVATE eval_sweep)
target_link_libraries(fuzz_scene_mesh PRIVATE render)
target_link_libraries(fuzz_tracker PRIVATE tracker_grid)

# A short run of each target over its corpus, as CTest tests (label fuzz): scripts/fuzz.sh.
foreach(target IN LISTS PGT_FUZZ_TARGETS)
  add_test(NAME ${target}_short
           COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/fuzz.sh --build ${PROJECT_BINARY_DIR} --seconds ${PGT_FUZZ_SECONDS}
                   --work ${PROJECT_BINARY_DIR}/fuzz_work ${target})
  set_tests_properties(${target}_short PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
