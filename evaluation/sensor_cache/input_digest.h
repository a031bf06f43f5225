#pragma once
// What a finished result was computed from, so that a resume or a replay trusts contents, not
// names: the bench's build and the bytes of every file a run reads. A sweep point or tune trial
// done on other inputs is not finished (it runs again); a sensor recording is keyed by the same
// files (sensor_cache.h).
#include <filesystem>
#include <string>
#include <vector>

#include "evaluation/scenario/scenario.h"

namespace pgt::eval {

// The bench's code: a SHA-256 of every source of sim/, render/, tracker/ and evaluation/, the
// CMake files, the compiler, its flags and the library versions, computed at build time.
std::string bench_build();

// The files SUMO reads for a .sumocfg: itself, its net, route, additional and weight files, and
// every file those include (`<include href="...">`, relative to the including file), each once,
// in the order met.
std::vector<std::filesystem::path> sumo_input_files(const std::filesystem::path& sumocfg);

// A SHA-256 over bench_build(), the scenario's scenario.yaml (when it has one) and every SUMO input
// file of its .sumocfg (none for a generated scenario: its generator's code is in the build, its
// parameters in the settings). Throws std::runtime_error naming a file that cannot be read.
std::string scenario_input_digest(const Scenario& scenario);

}  // namespace pgt::eval
