// pgt truth: runs only the simulation stage and writes its ground truth, so a user can
// check a new scenario before running the tracker on it.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "evaluation/cli/arguments.h"
#include "evaluation/cli/commands.h"
#include "evaluation/io/text_tools.h"
#include "evaluation/scenario/sumocfg_defaults.h"
#include "evaluation/scenario/scenario_generator.h"
#include "evaluation/report/report.h"
#include "evaluation/scenario/scenario.h"
#include "sim/simulation.h"

namespace pgt::eval {
const char* const kTruthUsage =
    "usage: pgt truth (SCENARIO_DIR | --sumocfg FILE [--ego ID]) [--frames N] [--seed S]\n"
    "                 [--params FILE]... [--set KEY=VALUE]... --out DIR\n"
    "Writes DIR/truth.csv (one row per frame and actor near the ego, ego frame: x right, z forward,\n"
    "origin below the left camera; heading_deg = atan2(dir_z, dir_x) in [0, 360)) and\n"
    "DIR/odometry.csv (true and noisy ego speed and yaw rate) and DIR/scenery.csv (the buildings\n"
    "and POIs drawn from the configuration's additional files, docs/scenery.md: the key that\n"
    "`pgt render`'s ids.png holds for each, its SUMO id and type, height, and outline in world metres).\n";

namespace {

double degrees_0_360(double radians) {
  double d = std::fmod(radians * 180.0 / M_PI, 360.0);
  if (d < 0) d += 360.0;
  return d;
}

// One row per drawn polygon and POI, in key order as the id image uses them.
std::string scenery_csv(const sim::Scenery& scenery) {
  std::ostringstream csv;
  csv.setf(std::ios::fixed);
  csv.precision(3);
  csv << "key,kind,id,type,height_m,radius_m,world_x,world_y,outline\n";
  for (const sim::SceneryPolygon& p : scenery.polygons) {
    Eigen::Vector2d centre = Eigen::Vector2d::Zero();
    std::ostringstream outline;
    outline.setf(std::ios::fixed);
    outline.precision(3);
    for (std::size_t k = 0; k < p.outline.size(); ++k) {
      centre += p.outline[k];
      outline << (k ? " " : "") << p.outline[k].x() << ' ' << p.outline[k].y();
    }
    if (!p.outline.empty()) centre /= static_cast<double>(p.outline.size());
    csv << p.key << ",polygon," << csv_field(p.id) << ',' << csv_field(p.type) << ',' << p.height_m << ",," << centre.x()
        << ',' << centre.y() << ',' << outline.str() << '\n';
  }
  for (const sim::SceneryPole& p : scenery.poles) {
    csv << p.key << ",poi," << csv_field(p.id) << ',' << csv_field(p.type) << ',' << p.height_m << ',' << p.radius_m
        << ',' << p.position.x() << ',' << p.position.y() << ",\n";
  }
  return csv.str();
}

}  // namespace

int truth_command(const std::vector<std::string>& args) {
  for (const auto& a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << kTruthUsage;
      return 0;
    }
  }
  const CommandLine o = parse_command_line(args, {}, true);
  Scenario scenario = o.scenario();
  for (const auto& setting : o.overrides()) apply_override(scenario, setting);
  if (o.frames) scenario.frames = *o.frames, scenario.frames_set = true;
  if (o.seed) scenario.sumo_seed = *o.seed;
  resolve_sumocfg_defaults(scenario, scenario.sumo_seed,
                           [](const std::string& text) { std::cerr << "pgt truth: " << text << "\n"; });
  GeneratedInputs generated(scenario);  // a generated scenario's SUMO inputs, while this runs
  scenario = generated.write(scenario);

  // Simulate everything first: an error on any frame leaves no output behind.
  std::ostringstream truth, odometry;
  std::string scenery;
  truth.setf(std::ios::fixed);
  truth.precision(6);
  odometry.setf(std::ios::fixed);
  odometry.precision(6);
  truth << "frame,time,id,type,x,z,heading_deg,speed_mps,vx,vz,length,width,height,key,subtype,world_x,world_y\n";
  odometry << "frame,time,true_speed_mps,true_yaw_rate_rps,odometry_speed_mps,odometry_yaw_rate_rps,"
              "ego_x,ego_y,ego_heading_deg\n";
  {
    sim::Simulation simulation(simulation_config(scenario));
    scenery = scenery_csv(simulation.scenery());
    for (int i = 0; i < scenario.frames; ++i) {
      const sim::Frame f = simulation.next();
      odometry << f.index << ',' << f.time_s << ',' << f.ego.speed_mps << ',' << f.ego.yaw_rate_rps << ','
               << f.odometry.speed_mps << ',' << f.odometry.yaw_rate_rps << ',' << f.ego.rig.x << ','
               << f.ego.rig.y << ',' << degrees_0_360(f.ego.rig.heading_rad) << '\n';
      for (const auto& a : f.actors) {
        truth << f.index << ',' << f.time_s << ',' << a.id << ',' << sim::to_string(a.type) << ','
              << a.centre_ego.x() << ',' << a.centre_ego.y() << ',' << degrees_0_360(a.heading_ego_rad) << ','
              << a.speed_mps << ',' << a.velocity_ego.x() << ',' << a.velocity_ego.y() << ',' << a.length_m << ','
              << a.width_m << ',' << a.height_m << ',' << a.key << ',' << a.subtype << ',' << a.centre_world.x()
              << ',' << a.centre_world.y() << '\n';
      }
    }
  }
  const std::filesystem::path out(o.out);
  std::filesystem::create_directories(out);
  write_text_file(out / "truth.csv", truth.str());
  write_text_file(out / "odometry.csv", odometry.str());
  write_text_file(out / "scenery.csv", scenery);
  return 0;
}

}  // namespace pgt::eval
