#pragma once
// SUMO runs for its state, never for its outputs: every SUMO option that writes a file (an
// `*-output`, a log, a saved state, a device's file) that a configuration or the bench's extra
// options set is overridden on SUMO's command line (which SUMO reads after the configuration), so a
// .sumocfg naming `<summary-output value="/abs/file"/>` writes nothing anywhere. Plain XML reading
// (expat), no libsumo: simulation.cpp appends what this returns to SUMO's arguments.
#include <filesystem>
#include <string>
#include <vector>

namespace pgt::sim {

// How one writing option is made harmless.
enum class SumoSilence {
  kDevNull,    // the file becomes /dev/null (SUMO's own "nul" device)
  kScratch,    // a prefix of many files (vtk-output writes <value>_<step>.vtp): into the run's scratch folder
  kEmpty,      // a list or prefix that names what to write (save-state.times, output-prefix): emptied
  kNoPeriod,   // a period that makes SUMO write (save-state.period): -1
  kBench,      // the bench gives it itself (error-log): stripped from extra options only
  kRefuse,     // SUMO would write it and stop (save-configuration): the configuration is refused
};

struct SumoWritingOption {
  const char* name;                    // SUMO's option name
  std::vector<const char*> synonyms;   // SUMO 1.15's synonyms (one letter: the short option "-l")
  SumoSilence silence;
  // Overridden whatever the configuration says: a device that vehicles' or types' params switch on
  // writes to a default file (ssm_<id>.xml in the working folder) unless the option names one.
  bool always = false;
};

// Every option of SUMO 1.15 that writes a file (from `sumo --save-template`; the test checks that
// every FILE-typed option there is either in this table or a known input).
const std::vector<SumoWritingOption>& sumo_writing_options();

// The options that write files (or make SUMO write), set in `sumocfg` (by name or synonym, with a
// value attribute `value`/`v` or text, as SUMO's configuration reader takes them; sections do not
// matter) or in `extra` (`--name V`, `--name=V`, `-l V`). Returns `extra` without them, followed by
// one override per option set: `--tripinfo-output /dev/null`, `--vtk-output SCRATCH/vtk`,
// `--save-state.times ""`. Throws std::runtime_error "FILE:LINE: <save-configuration>: ..." for an
// option that cannot be overridden, or "FILE:LINE: not well-formed XML (...)".
std::vector<std::string> silenced_sumo_options(const std::filesystem::path& sumocfg,
                                               const std::vector<std::string>& extra,
                                               const std::filesystem::path& scratch);

// Whether `sumocfg` (read as for silenced_sumo_options) or `extra` (`--name V`, `--name=V`) sets any
// option of `names` (SUMO's names as written, no synonyms): the bench's own defaults for SUMO
// (simulation.cpp: the lane-change duration) give way to the configuration's. Throws as
// silenced_sumo_options does for a file it cannot read or parse.
bool sumo_option_set(const std::filesystem::path& sumocfg, const std::vector<std::string>& extra,
                     const std::vector<std::string>& names);

// The configuration's part of silenced_sumo_options and the scan of its input files for outputs
// (sim/sumo_staging.h: malformed XML, external entities, include cycles), to refuse a configuration
// before anything starts: throws what they throw, returns nothing.
void check_sumo_outputs(const std::filesystem::path& sumocfg);

}  // namespace pgt::sim
