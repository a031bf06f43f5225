// pgt run: one scenario through the whole pipeline, with its report and checks.
#include <unistd.h>

#include <iostream>

#include "evaluation/cli/arguments.h"
#include "evaluation/cli/commands.h"
#include "evaluation/io/text_tools.h"
#include "evaluation/run/run.h"

namespace pgt::eval {

const char* const kRunUsage =
    "usage: pgt run (SCENARIO_DIR | --sumocfg FILE [--ego ID]) [--out DIR] [--frames N] [--seed S]\n"
    "               [--params FILE]... [--set KEY=VALUE]... [--no-report] [--cache DIR | --no-cache]\n"
    "Runs SUMO -> render -> stereo (or ideal) -> tracker -> reconstruction -> evaluation and writes\n"
    "metrics.json, frames.csv, plots, panels, panels.mp4 and report.html into DIR (default\n"
    "out/<scenario>). Exit 0: every check passed; 1: a check failed; 2: bad input or a fault.\n"
    "--set takes tracker.*, stereo.*, reconstruction.*, objects.*, evaluation.*, camera.*, odometry.*, sensor,\n"
    "frames, dt, sumo.seed, param.* (e.g. --set tracker.particles_per_cell=25 --set sensor=ideal);\n"
    "--params FILE a YAML file of such keys, applied before --set (`pgt params` lists every key).\n"
    "Sensor replay: what comes before the tracker is recorded once per key (SUMO files, world seed,\n"
    "camera, odometry, stereo, grid geometry, build) in --cache DIR (default $PGT_CACHE_DIR, else\n"
    "<parent of DIR>/.pgt-cache) and replayed when the key matches; --no-cache runs it live, writing\n"
    "no cache. --seed moves the world and the tracker; --set tracker.seed=T the tracker alone.\n"
    "--sumocfg without --ego: --ego auto, the vehicle with the most moving actors ahead in its camera's\n"
    "view over a SUMO pre-pass without rendering; with --frames N, of the vehicles departing within\n"
    "sumo.ego_search_s (300 s), each over its own first N frames; without --frames: up to the\n"
    "configuration's end time (or until the ego leaves). An ego that sees no actor gets a warning\n"
    "(stderr, metrics.json warnings).\n";

int run_command(const std::vector<std::string>& args) {
  const CommandLine line = parse_command_line(args, {}, false);
  if (line.help) {
    std::cout << kRunUsage;
    return 0;
  }
  const Scenario scenario = line.scenario();
  RunOptions options;
  options.out = line.out.empty() ? std::filesystem::path("out") / safe_file_name(scenario.name) : std::filesystem::path(line.out);
  options.frames = line.frames;
  options.seed = line.seed;
  options.sets = line.overrides();
  if (::isatty(STDERR_FILENO) != 0)  // one line rewritten in place, ended once the frames are done
    options.progress = [](const std::string& text) {
      if (text.empty()) std::cerr << "\n";
      else std::cerr << "\r" << text << "   " << std::flush;
    };
  options.report = !line.no_report;
  options.cache = !line.no_cache;
  if (line.cache_dir) options.cache_dir = std::filesystem::path(*line.cache_dir);
  options.note = [](const std::string& text) { std::cerr << "pgt run: " << text << "\n"; };
  const RunRecord record = run_scenario(scenario, options);
  std::cout << summary_table(record) << "outputs: " << (options.out / (options.report ? "report.html" : "metrics.json")).string()
            << "\n";
  return all_checks_pass(record) ? 0 : 1;
}

}  // namespace pgt::eval
