# The scenario: scenario.yaml and the registry of every key (scenario.h), the camera faults and the
# settings of the run (camera_faults.h, parameters.h), the bounds on the work a file may ask for
# (work_limits.h, input_limits.h), the scenario families' parameters (scenario_families.h) and the
# worlds they lay out (scenario_generator.h: GeneratedInputs, the one way a command makes one), and
# the defaults read from a SUMO configuration (sumocfg_defaults.h). Inside, includes point one way:
# work_limits, scenario_families, camera_faults, parameters -> scenario -> input_limits,
# scenario_generator, sumocfg_defaults. May use params, sim, render, the tracker's stage configs,
# eval_io; nothing of the evaluation above it (the pipeline, the sensor cache, metrics, ...).
add_library(eval_scenario STATIC
  camera_faults.cpp
  input_limits.cpp
  parameters.cpp
  scenario.cpp
  scenario_families.cpp
  scenario_generator.cpp
  sumocfg_defaults.cpp
  work_limits.cpp
)
target_include_directories(eval_scenario PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(eval_scenario
  PUBLIC sim render tracker_grid tracker_stereo tracker_reconstruction tracker_objects eval_io opencv_core
  PRIVATE yaml-cpp)
pgt_set_compiler_options(eval_scenario)
