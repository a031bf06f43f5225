#pragma once
// Outputs named inside the files SUMO reads. An additional file's detectors and meandata
// (`<e1Detector file="/abs/x">`, `<edgeData file=>`, `<calibrator output=>`, `<timedEvent dest=>`,
// ...), an actuated traffic light's `<param key="file">` and a vehicle's or type's
// `<param key="device.ssm.file">` make SUMO write files that no command-line option can silence
// (sim/sumo_outputs.h covers the options). Before each load, every net, route, additional and state
// file SUMO will read (the configuration's or the bench's extra options', and each file they
// `<include href>`, at any depth) is read with expat; one that names an output, or includes one
// that does, is copied into the load's scratch folder with every output pointing at /dev/null and
// every relative input path (`href`, `file` of a rerouter or speed sign, `edgesFile`, `imgFile`)
// made absolute, and SUMO gets the list with the copies on its command line. Files without outputs
// are read where they are; a configuration without any loads exactly as before. docs/sumo-faults.md.
#include <filesystem>
#include <string>
#include <vector>

namespace pgt::sim {

// One output that a SUMO input file names: where and what, for tests and messages.
struct NamedOutput {
  std::filesystem::path file;
  long line = 0;
  std::string element;    // "e1Detector", "param key=\"device.ssm.file\""
  std::string attribute;  // "file", "output", "dest", "value"
  std::string value;
};

// The outputs that `file` names itself (not through its includes); "NUL", "nul" and "/dev/null"
// write nothing and are not listed. Throws std::runtime_error "FILE:LINE: ..." on malformed XML or
// an external entity or DTD (SUMO's reader would read another file through it unseen).
std::vector<NamedOutput> outputs_named_in(const std::filesystem::path& file);

// `extra` (SUMO options the bench adds) with the net, route, additional and state file lists
// replaced where staging was needed: the effective list of each (the extra options' when they set
// it, else the configuration's), with staged copies written under `staging` (created when
// needed), appended as `--additional-files A,B`; the option's other forms in `extra` are dropped.
// Returns `extra` unchanged when no file SUMO reads names an output. Throws std::runtime_error
// "FILE:LINE: ..." for what outputs_named_in throws and for an include cycle or one deeper than 64.
std::vector<std::string> staged_sumo_inputs(const std::filesystem::path& sumocfg,
                                            const std::vector<std::string>& extra,
                                            const std::filesystem::path& staging);

// Every output named in the files a configuration makes SUMO read (with `extra` options), in the
// order met; throws what staged_sumo_inputs throws. Writes nothing: to refuse a broken
// configuration when the scenario is read.
std::vector<NamedOutput> outputs_in_sumo_inputs(const std::filesystem::path& sumocfg,
                                                const std::vector<std::string>& extra = {});

}  // namespace pgt::sim
