// The bad-input catalogue (exit 2, one line on stderr naming the file, key or line): one row per
// bad command line or input file, across every command, through pgt_main (the executable's code
// path). Each row asserts
//   - exit code 2;
//   - stderr is one error line: its FIRST line is "pgt CMD: error: MESSAGE" with a non-empty
//     MESSAGE, and everything after it is either nothing or exactly the command's usage text (a
//     UsageError prints its line and then the usage; nothing else may follow, no second error);
//   - every expected substring (the file, line and key where there is one) is on that first line;
//   - nothing is written: a fresh --out path does not exist afterwards, nothing in the case's
//     folder changed (so no .pgt-cache beside it either), nothing new appeared in the working
//     folder (a default out/); and, for every row that takes --out, the same command run again
//     against an existing folder holding sentinel.txt leaves that folder exactly as it was.
// Every case fails before any simulation runs (no SUMO loads), so the whole table takes seconds.
//
// Placeholders in the arguments: @OUT the --out folder; @TMP the case's scratch folder; @SCN a copy
// of scenarios/follow_leader with the row's scenario.yaml, inside @SCNS (a suite folder); @FL and
// @CROSS the real follow_leader and crossing (generated) scenarios; @AUX the row's --params file;
// @EMPTY an empty folder; @SUITE_A, @SUITE_B two synthetic suite outputs holding different
// scenarios, @SWEEP a synthetic sweep output, @BADJSON a folder whose summary.json is not JSON,
// @LOOP a symbolic link in a loop (two links naming each other); @SCN2 a second copy of @SCN with the
// same scenario.yaml (rows with twin set); @SUITE_TWIN a suite whose summary.json holds one scenario
// twice, @SWEEP_TWIN a sweep whose two scenario folders have one name.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "evaluation/cli/commands.h"
#include "tests/evaluation/compare/synthetic_outputs.h"
#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;
const fs::path kScenarios = fs::path(PGT_SOURCE_DIR) / "scenarios";

struct Case {
  const char* name;
  std::vector<std::string> args;
  std::vector<std::string> expect;  // substrings of the error line
  std::optional<std::string> yaml;  // scenario.yaml of @SCN
  std::string aux;                  // contents of @AUX (a --params file)
  const char* known_defect = nullptr;
  bool twin = false;                // @SCN2: a second copy of @SCN (scenarios/copy2), the same scenario.yaml
  std::string sumocfg;              // non-empty: @SCN's follow_leader.sumocfg instead of the real one
};

// gtest names a failing row by its name, not its bytes.
void PrintTo(const Case& c, std::ostream* os) { *os << c.name; }

// A scenario.yaml that loads; a row's text is appended from line 5 on.
const std::string kBase =
    "name: copy\n"
    "sumo: { config: follow_leader.sumocfg, ego: ego, seed: 1 }\n"
    "frames: 12\n"
    "dt: 0.05\n";
std::string Y(const std::string& more) { return kBase + more; }
// Line 2 replaced (the sumo block).
std::string S(const std::string& sumo_line) { return "name: copy\n" + sumo_line + "\nframes: 12\ndt: 0.05\n"; }
const std::string kCheck = Y("checks:\n");  // a check item on line 6
// Nine aliases a level from line `first`: 9^levels nodes (a billion-laughs file at 9 levels).
std::string laughs(int levels) {
  std::string t = "l0: &l0 [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n";
  for (int k = 1; k < levels; ++k) {
    const std::string prev = "l" + std::to_string(k - 1), name = "l" + std::to_string(k);
    t += name + ": &" + name + " [";
    for (int i = 0; i < 9; ++i) t += (i ? ", *" : "*") + prev;
    t += "]\n";
  }
  return t;
}
std::string nested_block(int levels) {
  std::string t;
  for (int i = 0; i < levels; ++i) t += std::string(2 * i, ' ') + "k" + std::to_string(i) + ":\n";
  return t + std::string(2 * levels, ' ') + "v: 1\n";
}
const std::string kSpace = "parameters:\n  tracker.particles_per_cell: { min: 10, max: 20, type: int }\nobjective:\n  - { metric: grid.velocity_rmse_mps }\n";

// A copy of follow_leader.sumocfg with `more` inside <configuration>, from line 3 on.
std::string cfg(const std::string& more) {
  return "<configuration>\n  <input><net-file value=\"follow_leader.net.xml\"/><route-files value=\"follow_leader.rou.xml\"/></input>\n" +
         more + "</configuration>\n";
}

// Rows leave their trailing fields out (no scenario copy, no --params file, no known defect).
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
// clang-format off
const std::vector<Case> kCases = {
  // --- run: unknown keys in every block, scenario.yaml ---------------------------------------
  {"run_yaml_unknown_tracker_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: tracker.particles_per_cel"}, Y("tracker: { particles_per_cel: 25 }\n")},
  {"run_yaml_unknown_stereo_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: stereo.nonsense"}, Y("stereo: { nonsense: 1 }\n")},
  {"run_yaml_unknown_reconstruction_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: reconstruction.nonsense"}, Y("reconstruction: { nonsense: 1 }\n")},
  {"run_yaml_unknown_evaluation_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: evaluation.nonsense"}, Y("evaluation: { nonsense: 1 }\n")},
  {"run_yaml_unknown_objects_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: objects.nonsense"}, Y("objects: { nonsense: 1 }\n")},
  {"run_yaml_objects_confirm_beyond_window", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: objects.confirm_hits", "confirm_window"}, Y("objects: { confirm_hits: 9 }\n")},
  {"run_set_disparities_as_wide_as_the_image", {"run", "@FL", "--set", "stereo.num_disparities=640", "--out", "@OUT"}, {"--set stereo.num_disparities: 640 must be below camera.width (640)"}},
  {"run_set_disparities_far_beyond_the_image", {"run", "@FL", "--set", "stereo.num_disparities=65536", "--out", "@OUT"}, {"stereo.num_disparities", "camera.width"}},
  {"run_set_camera_narrower_than_disparities", {"run", "@FL", "--set", "camera.width=16", "--out", "@OUT"}, {"camera.width: 16 must be above stereo.num_disparities (64)"}},
  {"run_set_objects_motion_unknown", {"run", "@FL", "--set", "objects.motion=kalman", "--out", "@OUT"}, {"--set objects.motion", "kalman"}},
  {"run_set_objects_gate_negative", {"run", "@FL", "--set", "objects.gate_chi2=-1", "--out", "@OUT"}, {"--set objects.gate_chi2"}},
  {"run_yaml_unknown_camera_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: camera.widht"}, Y("camera: { widht: 640 }\n")},
  {"run_yaml_unknown_odometry_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: odometry.speed_noise"}, Y("odometry: { speed_noise: 0.1 }\n")},
  {"run_yaml_unknown_sim_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: sim.nonsense"}, Y("sim: { nonsense: 1 }\n")},
  {"run_yaml_unknown_sumo_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:2: sumo.sed"}, S("sumo: { config: follow_leader.sumocfg, ego: ego, sed: 1 }")},
  {"run_yaml_unknown_top_level_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: nonsense"}, Y("nonsense: 1\n")},
  {"run_yaml_unknown_static_obstacle_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:6: static_obstacles.colour"}, Y("static_obstacles:\n  - { id: p, type: pole, x: 1, y: 2, colour: red }\n")},
  // --- run: wrong types, out of range, duplicates, malformed ---------------------------------
  {"run_yaml_tracker_not_a_map", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: tracker"}, Y("tracker: [1, 2]\n")},
  {"run_yaml_particles_not_a_number", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: tracker.particles_per_cell"}, Y("tracker: { particles_per_cell: fifty }\n")},
  {"run_yaml_camera_width_fractional", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: camera.width"}, Y("camera: { width: 640.5 }\n")},
  {"run_yaml_frames_not_a_number", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:3: frames"}, "name: copy\nsumo: { config: follow_leader.sumocfg, ego: ego }\nframes: many\n"},
  {"run_yaml_negative_tracker_seed", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: tracker.seed"}, Y("tracker: { seed: -1 }\n")},
  {"run_yaml_tracker_seed_overflow", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: tracker.seed"}, Y("tracker: { seed: 18446744073709551616 }\n")},
  {"run_yaml_negative_sumo_seed", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:2: sumo.seed"}, S("sumo: { config: follow_leader.sumocfg, ego: ego, seed: -1 }")},
  {"run_yaml_zero_particles", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: tracker.particles_per_cell"}, Y("tracker: { particles_per_cell: 0 }\n")},
  {"run_yaml_camera_too_big", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: camera.width"}, Y("camera: { width: 16384 }\n")},
  {"run_yaml_negative_dt", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: dt"}, "name: copy\nsumo: { config: follow_leader.sumocfg, ego: ego }\nframes: 12\n\ndt: -0.05\n"},
  {"run_yaml_zero_frames", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:3: frames"}, "name: copy\nsumo: { config: follow_leader.sumocfg, ego: ego }\nframes: 0\n"},
  {"run_yaml_duplicate_top_level_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: frames: given twice"}, Y("frames: 20\n")},
  {"run_yaml_duplicate_block_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: tracker.seed: given twice"}, Y("tracker: { seed: 1, seed: 2 }\n")},
  {"run_yaml_malformed_flow_map", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:"}, Y("tracker: { seed: 1\n")},
  {"run_yaml_malformed_indentation", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:"}, Y("tracker:\n  seed: 1\n bad: 2\n")},
  {"run_yaml_empty_file", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:1: empty scenario file"}, "# nothing here\n"},
  {"run_yaml_panel_frame_beyond_frames", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: panel_frames"}, Y("panel_frames: [3, 50]\n")},
  {"run_yaml_no_sumo_config", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:1: sumo.config"}, "name: copy\nframes: 12\n"},
  // --- run: a name goes into file names and must stay inside --out (io/text_tools.h: safe_file_name)
  {"run_yaml_name_absolute_path", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:1: name: '/tmp/victim': a name goes into file names", "e.g. '_tmp_victim'"}, "name: /tmp/victim\nsumo: { config: follow_leader.sumocfg, ego: ego }\n"},
  {"run_yaml_name_parent_folders", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:1: name: '../../x'"}, "name: ../../x\nsumo: { config: follow_leader.sumocfg, ego: ego }\n"},
  {"run_yaml_name_leading_dot", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:1: name: '.hidden'"}, "name: .hidden\nsumo: { config: follow_leader.sumocfg, ego: ego }\n"},
  {"run_yaml_name_dot_dot", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:1: name: '..'"}, "name: \"..\"\nsumo: { config: follow_leader.sumocfg, ego: ego }\n"},
  {"run_yaml_name_control_character", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:1: name: 'a\\tb'"}, "name: \"a\\tb\"\nsumo: { config: follow_leader.sumocfg, ego: ego }\n"},
  {"run_yaml_name_backslash", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:1: name: 'a\\b'"}, "name: a\\b\nsumo: { config: follow_leader.sumocfg, ego: ego }\n"},
  {"run_yaml_name_too_long", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:1: name: ", "at most 128 bytes"}, "name: " + std::string(300, 'n') + "\nsumo: { config: follow_leader.sumocfg, ego: ego }\n"},
  {"run_set_name_with_a_separator", {"run", "@FL", "--set", "name=../victim", "--out", "@OUT"}, {"--set name: '../victim': a name goes into file names"}},
  {"run_set_name_without_out", {"run", "@FL", "--set", "name=/tmp/victim"}, {"--set name: '/tmp/victim'"}},
  {"sweep_yaml_name_250_bytes", {"sweep", "@SCN", "--param", "tracker.seed=1,2", "--out", "@OUT"}, {"scenario.yaml:1: name: ", "at most 128 bytes"}, "name: " + std::string(250, 's') + "\nsumo: { config: follow_leader.sumocfg, ego: ego }\n"},
  {"tune_yaml_name_with_a_separator", {"tune", "@SCN", "--space", "@AUX", "--out", "@OUT"}, {"scenario.yaml:1: name: 'a/b'"}, "name: a/b\nsumo: { config: follow_leader.sumocfg, ego: ego }\n", kSpace},
  {"sweep_yaml_name_parent_folders", {"sweep", "@SCN", "--param", "tracker.seed=1,2", "--out", "@OUT"}, {"scenario.yaml:1: name: '../x'"}, "name: ../x\nsumo: { config: follow_leader.sumocfg, ego: ego }\n"},
  {"suite_yaml_name_absolute_path", {"suite", "@SCNS", "--out", "@OUT"}, {"scenario.yaml:1: name: '/x'"}, "name: /x\nsumo: { config: follow_leader.sumocfg, ego: ego }\n"},
  // --- SUMO writes nothing (sim/sumo_outputs.h): an option that makes SUMO write a file and stop is refused
  {"run_sumocfg_saves_its_configuration", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:2: sumo.config", "follow_leader.sumocfg:3: <save-configuration>: SUMO would write that file and stop"}, kBase, {}, nullptr, false,
   cfg("  <save-configuration value=\"/tmp/pgt_victim.sumocfg\"/>\n")},
  {"run_sumocfg_saves_by_synonym", {"run", "@SCN", "--out", "@OUT"}, {"follow_leader.sumocfg:4: <save-configuration>"}, kBase, {}, nullptr, false,
   cfg("  <output>\n  <C v=\"saved.sumocfg\"/></output>\n")},
  {"truth_sumocfg_saves_a_template", {"truth", "--sumocfg", "@SCN/follow_leader.sumocfg", "--out", "@OUT"}, {"follow_leader.sumocfg:3: <save-template>"}, kBase, {}, nullptr, false,
   cfg("  <save-template>/tmp/pgt_victim.xml</save-template>\n")},
  {"render_sumocfg_saves_a_schema", {"render", "--sumocfg", "@SCN/follow_leader.sumocfg", "--frame", "3", "--out", "@OUT"}, {"follow_leader.sumocfg:3: <save-schema>"}, kBase, {}, nullptr, false,
   cfg("  <save-schema value=\"/tmp/pgt_victim.xsd\"/>\n")},
  {"sweep_sumocfg_saves_its_configuration", {"sweep", "@SCN", "--param", "tracker.seed=1,2", "--out", "@OUT"}, {"follow_leader.sumocfg:3: <save-configuration>"}, kBase, {}, nullptr, false,
   cfg("  <save-config value=\"x.sumocfg\"/>\n")},
  // --- limits the key ranges cannot state (evaluation/scenario/input_limits.h, docs/limits.md)
  {"run_set_min_disparity_beyond_the_image", {"run", "@FL", "--set", "stereo.min_disparity_px=700", "--out", "@OUT"}, {"--set stereo.min_disparity_px: 700 + stereo.num_disparities 64 must be below camera.width (640)"}},
  {"run_yaml_min_disparity_with_disparities_too_wide", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: stereo.min_disparity_px: 600 + stereo.num_disparities 64"}, Y("stereo: { min_disparity_px: 600 }\n")},
  {"run_set_occlusion_bins_beyond_limit", {"run", "@FL", "--set", "tracker.occlusion_bin_deg=1e-9", "--out", "@OUT"}, {"--set tracker.occlusion_bin_deg: 1e-09 deg gives 3.6e+11 occlusion bins, beyond the limit of 1000000"}},
  {"run_set_occlusion_bins_just_beyond_limit", {"run", "@FL", "--set", "tracker.occlusion_bin_deg=0.0003", "--out", "@OUT"}, {"tracker.occlusion_bin_deg", "1.2e+06 occlusion bins"}},
  {"run_yaml_panel_frames_beyond_limit", {"run", "@SCN", "--out", "@OUT"}, {"panel_frames: 1001 panels are beyond the limit of 1000"}, "name: copy\nsumo: { config: follow_leader.sumocfg, ego: ego }\nframes: 2000\npanel_frames: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43, 44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63, 64, 65, 66, 67, 68, 69, 70, 71, 72, 73, 74, 75, 76, 77, 78, 79, 80, 81, 82, 83, 84, 85, 86, 87, 88, 89, 90, 91, 92, 93, 94, 95, 96, 97, 98, 99, 100, 101, 102, 103, 104, 105, 106, 107, 108, 109, 110, 111, 112, 113, 114, 115, 116, 117, 118, 119, 120, 121, 122, 123, 124, 125, 126, 127, 128, 129, 130, 131, 132, 133, 134, 135, 136, 137, 138, 139, 140, 141, 142, 143, 144, 145, 146, 147, 148, 149, 150, 151, 152, 153, 154, 155, 156, 157, 158, 159, 160, 161, 162, 163, 164, 165, 166, 167, 168, 169, 170, 171, 172, 173, 174, 175, 176, 177, 178, 179, 180, 181, 182, 183, 184, 185, 186, 187, 188, 189, 190, 191, 192, 193, 194, 195, 196, 197, 198, 199, 200, 201, 202, 203, 204, 205, 206, 207, 208, 209, 210, 211, 212, 213, 214, 215, 216, 217, 218, 219, 220, 221, 222, 223, 224, 225, 226, 227, 228, 229, 230, 231, 232, 233, 234, 235, 236, 237, 238, 239, 240, 241, 242, 243, 244, 245, 246, 247, 248, 249, 250, 251, 252, 253, 254, 255, 256, 257, 258, 259, 260, 261, 262, 263, 264, 265, 266, 267, 268, 269, 270, 271, 272, 273, 274, 275, 276, 277, 278, 279, 280, 281, 282, 283, 284, 285, 286, 287, 288, 289, 290, 291, 292, 293, 294, 295, 296, 297, 298, 299, 300, 301, 302, 303, 304, 305, 306, 307, 308, 309, 310, 311, 312, 313, 314, 315, 316, 317, 318, 319, 320, 321, 322, 323, 324, 325, 326, 327, 328, 329, 330, 331, 332, 333, 334, 335, 336, 337, 338, 339, 340, 341, 342, 343, 344, 345, 346, 347, 348, 349, 350, 351, 352, 353, 354, 355, 356, 357, 358, 359, 360, 361, 362, 363, 364, 365, 366, 367, 368, 369, 370, 371, 372, 373, 374, 375, 376, 377, 378, 379, 380, 381, 382, 383, 384, 385, 386, 387, 388, 389, 390, 391, 392, 393, 394, 395, 396, 397, 398, 399, 400, 401, 402, 403, 404, 405, 406, 407, 408, 409, 410, 411, 412, 413, 414, 415, 416, 417, 418, 419, 420, 421, 422, 423, 424, 425, 426, 427, 428, 429, 430, 431, 432, 433, 434, 435, 436, 437, 438, 439, 440, 441, 442, 443, 444, 445, 446, 447, 448, 449, 450, 451, 452, 453, 454, 455, 456, 457, 458, 459, 460, 461, 462, 463, 464, 465, 466, 467, 468, 469, 470, 471, 472, 473, 474, 475, 476, 477, 478, 479, 480, 481, 482, 483, 484, 485, 486, 487, 488, 489, 490, 491, 492, 493, 494, 495, 496, 497, 498, 499, 500, 501, 502, 503, 504, 505, 506, 507, 508, 509, 510, 511, 512, 513, 514, 515, 516, 517, 518, 519, 520, 521, 522, 523, 524, 525, 526, 527, 528, 529, 530, 531, 532, 533, 534, 535, 536, 537, 538, 539, 540, 541, 542, 543, 544, 545, 546, 547, 548, 549, 550, 551, 552, 553, 554, 555, 556, 557, 558, 559, 560, 561, 562, 563, 564, 565, 566, 567, 568, 569, 570, 571, 572, 573, 574, 575, 576, 577, 578, 579, 580, 581, 582, 583, 584, 585, 586, 587, 588, 589, 590, 591, 592, 593, 594, 595, 596, 597, 598, 599, 600, 601, 602, 603, 604, 605, 606, 607, 608, 609, 610, 611, 612, 613, 614, 615, 616, 617, 618, 619, 620, 621, 622, 623, 624, 625, 626, 627, 628, 629, 630, 631, 632, 633, 634, 635, 636, 637, 638, 639, 640, 641, 642, 643, 644, 645, 646, 647, 648, 649, 650, 651, 652, 653, 654, 655, 656, 657, 658, 659, 660, 661, 662, 663, 664, 665, 666, 667, 668, 669, 670, 671, 672, 673, 674, 675, 676, 677, 678, 679, 680, 681, 682, 683, 684, 685, 686, 687, 688, 689, 690, 691, 692, 693, 694, 695, 696, 697, 698, 699, 700, 701, 702, 703, 704, 705, 706, 707, 708, 709, 710, 711, 712, 713, 714, 715, 716, 717, 718, 719, 720, 721, 722, 723, 724, 725, 726, 727, 728, 729, 730, 731, 732, 733, 734, 735, 736, 737, 738, 739, 740, 741, 742, 743, 744, 745, 746, 747, 748, 749, 750, 751, 752, 753, 754, 755, 756, 757, 758, 759, 760, 761, 762, 763, 764, 765, 766, 767, 768, 769, 770, 771, 772, 773, 774, 775, 776, 777, 778, 779, 780, 781, 782, 783, 784, 785, 786, 787, 788, 789, 790, 791, 792, 793, 794, 795, 796, 797, 798, 799, 800, 801, 802, 803, 804, 805, 806, 807, 808, 809, 810, 811, 812, 813, 814, 815, 816, 817, 818, 819, 820, 821, 822, 823, 824, 825, 826, 827, 828, 829, 830, 831, 832, 833, 834, 835, 836, 837, 838, 839, 840, 841, 842, 843, 844, 845, 846, 847, 848, 849, 850, 851, 852, 853, 854, 855, 856, 857, 858, 859, 860, 861, 862, 863, 864, 865, 866, 867, 868, 869, 870, 871, 872, 873, 874, 875, 876, 877, 878, 879, 880, 881, 882, 883, 884, 885, 886, 887, 888, 889, 890, 891, 892, 893, 894, 895, 896, 897, 898, 899, 900, 901, 902, 903, 904, 905, 906, 907, 908, 909, 910, 911, 912, 913, 914, 915, 916, 917, 918, 919, 920, 921, 922, 923, 924, 925, 926, 927, 928, 929, 930, 931, 932, 933, 934, 935, 936, 937, 938, 939, 940, 941, 942, 943, 944, 945, 946, 947, 948, 949, 950, 951, 952, 953, 954, 955, 956, 957, 958, 959, 960, 961, 962, 963, 964, 965, 966, 967, 968, 969, 970, 971, 972, 973, 974, 975, 976, 977, 978, 979, 980, 981, 982, 983, 984, 985, 986, 987, 988, 989, 990, 991, 992, 993, 994, 995, 996, 997, 998, 999, 1000]\n"},
  {"tune_budget_beyond_runs_limit", {"tune", "@SCN", "--space", "@AUX", "--budget", "1000000", "--out", "@OUT"}, {"--budget 1000000: 1000001 trials", "beyond the limit of 1000000 runs"}, kBase, kSpace},
  {"tune_population_of_a_billion", {"tune", "@SCN", "--space", "@AUX", "--population", "1000000000", "--budget", "1000000000", "--out", "@OUT"}, {"--budget 1000000000", "beyond the limit of 1000000 runs"}, kBase, kSpace},
  {"tune_budget_beyond_runs_limit_over_seeds", {"tune", "@SCN", "--space", "@AUX", "--seeds", "1-100", "--budget", "10000", "--out", "@OUT"}, {"--budget 10000: 10001 trials", "x 100 runs each"}, kBase, kSpace},
  // --- outputs named inside SUMO's input files are staged (sim/sumo_staging.h); what it cannot check is refused
  {"run_sumocfg_additional_include_cycle", {"run", "@SCN", "--out", "@OUT"}, {"follow_leader.sumocfg:4: <include href>: includes", "which includes it again"}, kBase, {}, nullptr, false,
   cfg("  <input><additional-files value=\"follow_leader.sumocfg\"/></input>\n  <include href=\"follow_leader.sumocfg\"/>\n")},
  {"sweep_sumocfg_external_entity", {"sweep", "@SCN", "--param", "tracker.seed=1,2", "--out", "@OUT"}, {"follow_leader.sumocfg:3: <!ENTITY outputs SYSTEM \"outputs.xml\">: an external entity"}, kBase, {}, nullptr, false,
   "<?xml version=\"1.0\"?>\n<!DOCTYPE configuration [\n<!ENTITY outputs SYSTEM \"outputs.xml\">\n]>\n" + cfg("  &outputs;\n")},
  {"truth_sumocfg_external_dtd", {"truth", "--sumocfg", "@SCN/follow_leader.sumocfg", "--out", "@OUT"}, {"follow_leader.sumocfg:2: <!DOCTYPE", "an external DTD"}, kBase, {}, nullptr, false,
   "<?xml version=\"1.0\"?>\n<!DOCTYPE configuration SYSTEM \"defaults.dtd\">\n" + cfg("")},
  {"run_sumocfg_not_well_formed", {"run", "--sumocfg", "@SCN/follow_leader.sumocfg", "--ego", "ego", "--out", "@OUT"}, {"follow_leader.sumocfg:5: not well-formed XML (mismatched tag)"}, kBase, {}, nullptr, false,
   cfg("  <output>\n  <tripinfo-output value=\"t.xml\">\n")},
  // --- run: missing files ---------------------------------------------------------------------
  {"run_missing_scenario_yaml", {"run", "@TMP/nowhere", "--out", "@OUT"}, {"nowhere/scenario.yaml: no such file"}},
  {"run_missing_sumocfg_in_yaml", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:2: sumo.config", "missing.sumocfg"}, S("sumo: { config: missing.sumocfg, ego: ego }")},
  {"run_missing_sumocfg_flag", {"run", "--sumocfg", "@TMP/none.sumocfg", "--out", "@OUT"}, {"none.sumocfg: no such file"}},
  {"run_missing_params_file", {"run", "@FL", "--params", "@TMP/nope.yaml", "--out", "@OUT"}, {"nope.yaml: no such file"}},
  {"run_scenario_symlink_loop", {"run", "@LOOP", "--out", "@OUT"}, {"loop/scenario.yaml: a loop of symbolic links"}},
  {"run_sumocfg_symlink_loop", {"run", "--sumocfg", "@LOOP", "--out", "@OUT"}, {"loop: a loop of symbolic links"}},
  {"run_params_symlink_loop", {"run", "@FL", "--params", "@LOOP", "--out", "@OUT"}, {"loop: a loop of symbolic links"}},
  {"run_out_inside_symlink_loop", {"run", "@FL", "--out", "@LOOP/x"}, {"--out ", "loop/x: a loop of symbolic links"}},
  {"run_set_value_with_a_newline", {"run", "@FL", "--set", "tracker.particles_per_cell=5\n0", "--out", "@OUT"}, {"tracker.particles_per_cell", "5\\n0"}},
  {"run_params_yaml_error_quoting_a_control_character", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:1:", "unknown escape character", "\\x01"}, std::nullopt, "a: \"\\\x01\"\n"},
  {"run_params_map_as_a_key", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:1:", "bad conversion"}, std::nullopt, "? { a: 1 }\n: 2\n"},
  {"run_yaml_map_as_a_key", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5:", "bad conversion"}, Y("? ego: [[0, 5.5]]\n")},
  {"run_yaml_panel_frame_beyond_int", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5:", "panel_frames", "[0, 1e9]"}, Y("panel_frames: [40, 1e65]\n")},
  {"run_params_is_a_folder", {"run", "@FL", "--params", "@EMPTY", "--out", "@OUT"}, {"empty: a folder, not a file"}},
  // --- run: YAML structure bounded before the tree is walked (io/yaml_input.h) -----------------
  {"run_yaml_alias_cycle", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: an alias to a node that holds it (an alias cycle)"}, Y("x: &x [*x]\n")},
  {"run_yaml_alias_cycle_in_a_block", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:6: an alias to a node that holds it"}, Y("tracker: &t\n  seed: *t\n")},
  {"run_yaml_billion_laughs", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:", "more than 100000 nodes with aliases expanded"}, Y(laughs(9))},
  {"run_yaml_laughs_in_checks", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:", "nodes with aliases expanded"}, Y(laughs(7) + "checks: [*l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6, *l6]\n")},
  {"run_yaml_deep_flow_nesting", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: nested deeper than 64 levels"}, Y("tracker: " + std::string(1000, '[') + std::string(1000, ']') + "\n")},
  {"run_yaml_deep_block_nesting", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:69: nested deeper than 64 levels"}, Y(nested_block(100))},
  {"run_yaml_huge_file", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml: ", "bytes: larger than the 4194304 bytes a YAML input may hold"}, Y("# " + std::string(5 << 20, 'x') + "\n")},
  {"run_params_alias_cycle", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:1: an alias to a node that holds it"}, {}, "tracker: &t { seed: *t }\n"},
  {"run_params_billion_laughs", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:", "nodes with aliases expanded"}, {}, laughs(9)},
  {"run_params_deep_nesting", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:1: nested deeper than 64 levels"}, {}, "tracker: " + std::string(200, '{') + std::string(200, '}') + "\n"},
  {"run_params_huge_file", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml: ", "bytes: larger than"}, {}, "# " + std::string(5 << 20, 'x') + "\n"},
  {"suite_yaml_alias_cycle", {"suite", "@SCNS", "--out", "@OUT"}, {"scenario.yaml:5: an alias to a node that holds it"}, Y("x: &x [*x]\n")},
  {"truth_yaml_billion_laughs", {"truth", "@SCN", "--out", "@OUT"}, {"scenario.yaml:", "nodes with aliases expanded"}, Y(laughs(9))},
  {"tune_space_is_a_device", {"tune", "@FL", "--space", "/dev/zero", "--out", "@OUT"}, {"/dev/zero: not a regular file"}},
  {"tune_space_is_a_folder", {"tune", "@FL", "--space", "@EMPTY", "--out", "@OUT"}, {"empty: a folder, not a file"}},
  {"run_params_is_a_device", {"run", "@FL", "--params", "/dev/zero", "--out", "@OUT"}, {"/dev/zero: not a regular file"}},
  {"tune_space_alias_cycle", {"tune", "@FL", "--space", "@AUX", "--out", "@OUT"}, {"aux.yaml:5: an alias to a node that holds it"}, {}, kSpace + "x: &x [*x]\n"},
  {"tune_space_billion_laughs", {"tune", "@FL", "--space", "@AUX", "--out", "@OUT"}, {"aux.yaml:", "nodes with aliases expanded"}, {}, kSpace + laughs(9)},
  {"tune_space_deep_nesting", {"tune", "@FL", "--space", "@AUX", "--out", "@OUT"}, {"aux.yaml:5: nested deeper than 64 levels"}, {}, kSpace + "x: " + std::string(500, '[') + std::string(500, ']') + "\n"},
  {"tune_space_huge_file", {"tune", "@FL", "--space", "@AUX", "--out", "@OUT"}, {"aux.yaml: ", "bytes: larger than"}, {}, kSpace + "# " + std::string(5 << 20, 'x') + "\n"},
  // --- run: --params files --------------------------------------------------------------------
  {"run_params_unknown_key", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:2: tracker.particles_per_cel"}, {}, "tracker:\n  particles_per_cel: 3\n"},
  {"run_params_duplicate_key", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:3: tracker.seed: given twice"}, {}, "tracker.seed: 1\ntracker:\n  seed: 2\n"},
  {"run_params_malformed", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:"}, {}, "tracker: [1,\n"},
  {"run_params_list_value", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:1: tracker.seed: expected a scalar"}, {}, "tracker.seed: [1, 2]\n"},
  {"run_params_out_of_range", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:1: tracker.particles_per_cell"}, {}, "tracker.particles_per_cell: 0\n"},
  {"run_params_not_a_map", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:1: expected key: value"}, {}, "- a\n- b\n"},
  // --- run: checks ----------------------------------------------------------------------------
  {"run_check_unknown_metric", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:6: checks", "objects.leader.speed_mea_kmh"}, kCheck + "  - { metric: objects.leader.speed_mea_kmh, max: 1.0 }\n"},
  {"run_check_no_bound", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:6: checks", "needs min or max"}, kCheck + "  - { metric: particles.max }\n"},
  {"run_check_min_above_max", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:6: checks", "min > max"}, kCheck + "  - { metric: particles.max, min: 5, max: 1 }\n"},
  {"run_check_bad_over", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:6: checks.over", "sometimes"}, kCheck + "  - { metric: particles.max, max: 1, over: sometimes }\n"},
  {"run_check_empty_expect_fail", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:6: checks.expect_fail"}, kCheck + "  - { metric: particles.max, max: 1, expect_fail: \"\" }\n"},
  {"run_check_unknown_field", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:6: checks.bound"}, kCheck + "  - { metric: particles.max, bound: 1 }\n"},
  {"run_check_no_metric", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:6: checks.metric", "missing"}, kCheck + "  - { max: 1 }\n"},
  {"run_check_bound_not_a_number", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:6: checks.max"}, kCheck + "  - { metric: particles.max, max: lots }\n"},
  {"run_checks_not_a_list", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: checks"}, Y("checks: { metric: particles.max, max: 1 }\n")},
  // --- run: --set -----------------------------------------------------------------------------
  {"run_set_without_equals", {"run", "@FL", "--set", "tracker.seed", "--out", "@OUT"}, {"--set expects KEY=VALUE", "tracker.seed"}},
  {"run_set_empty_key", {"run", "@FL", "--set", "=5", "--out", "@OUT"}, {"--set expects KEY=VALUE"}},
  {"run_set_unknown_tracker_key", {"run", "@FL", "--set", "tracker.particles_per_cel=25", "--out", "@OUT"}, {"--set", "tracker.particles_per_cel"}},
  {"run_set_unknown_stereo_key", {"run", "@FL", "--set", "stereo.nonsense=1", "--out", "@OUT"}, {"--set", "stereo.nonsense"}},
  {"run_set_unknown_reconstruction_key", {"run", "@FL", "--set", "reconstruction.nonsense=1", "--out", "@OUT"}, {"--set", "reconstruction.nonsense"}},
  {"run_set_unknown_evaluation_key", {"run", "@FL", "--set", "evaluation.nonsense=1", "--out", "@OUT"}, {"--set", "evaluation.nonsense"}},
  {"run_set_unknown_camera_key", {"run", "@FL", "--set", "camera.nonsense=1", "--out", "@OUT"}, {"--set", "camera.nonsense"}},
  {"run_set_unknown_odometry_key", {"run", "@FL", "--set", "odometry.nonsense=1", "--out", "@OUT"}, {"--set", "odometry.nonsense"}},
  {"run_set_unknown_sumo_key", {"run", "@FL", "--set", "sumo.nonsense=1", "--out", "@OUT"}, {"--set", "sumo.nonsense"}},
  {"run_set_unknown_top_level_key", {"run", "@FL", "--set", "nonsense=1", "--out", "@OUT"}, {"--set", "nonsense"}},
  {"run_set_negative_tracker_seed", {"run", "@FL", "--set", "tracker.seed=-3", "--out", "@OUT"}, {"--set", "tracker.seed"}},
  {"run_set_tracker_seed_overflow", {"run", "@FL", "--set", "tracker.seed=18446744073709551616", "--out", "@OUT"}, {"--set", "tracker.seed"}},
  {"run_set_sumo_seed_letters", {"run", "@FL", "--set", "sumo.seed=abc", "--out", "@OUT"}, {"--set", "sumo.seed"}},
  {"run_set_zero_particles", {"run", "@FL", "--set", "tracker.particles_per_cell=0", "--out", "@OUT"}, {"--set", "tracker.particles_per_cell"}},
  {"run_set_grid_too_big", {"run", "@FL", "--set", "tracker.grid.rows=100000", "--set", "tracker.grid.cols=100000", "--out", "@OUT"}, {"tracker.grid"}},
  {"run_set_camera_too_big", {"run", "@FL", "--set", "camera.width=16384", "--out", "@OUT"}, {"--set", "camera.width"}},
  {"run_set_zero_frames", {"run", "@FL", "--set", "frames=0", "--out", "@OUT"}, {"--set", "frames"}},
  {"run_set_bad_sensor", {"run", "@FL", "--set", "sensor=laser", "--out", "@OUT"}, {"--set", "sensor"}},
  // --- work beyond a documented limit (docs/limits.md): the key, the limit and an estimate ----
  {"run_set_frames_a_billion", {"run", "@FL", "--set", "frames=1000000000", "--out", "@OUT"}, {"--set frames: 1000000000 frames is beyond the limit of 100000 (docs/limits.md): about", "years", "of sensor cache"}},
  {"run_yaml_frames_beyond_limit", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:3: frames: 100001 frames is beyond the limit of 100000"}, "name: copy\nsumo: { config: follow_leader.sumocfg, ego: ego }\nframes: 100001\n"},
  {"run_params_frames_beyond_limit", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:1: frames: 5000000 frames is beyond the limit"}, {}, "frames: 5000000\n"},
  {"run_frames_flag_beyond_limit", {"run", "@FL", "--frames", "200000", "--out", "@OUT"}, {"--frames: 200000 frames is beyond the limit of 100000"}},
  {"sweep_frames_flag_beyond_limit", {"sweep", "@FL", "--param", "tracker.seed=1,2", "--frames", "2000000000", "--out", "@OUT"}, {"--frames: 2000000000 frames is beyond the limit"}},
  {"tune_frames_flag_beyond_limit", {"tune", "@FL", "--space", "@AUX", "--frames", "100001", "--out", "@OUT"}, {"--frames: 100001 frames is beyond the limit"}, {}, kSpace},
  {"truth_sumocfg_frames_beyond_limit", {"truth", "--sumocfg", "@FL/follow_leader.sumocfg", "--set", "frames=300000", "--out", "@OUT"}, {"--set frames: 300000 frames is beyond the limit"}},
  {"run_set_camera_8192_square", {"run", "@FL", "--set", "camera.width=8192", "--set", "camera.height=8192", "--out", "@OUT"},
   {"--set camera.height: camera.width 8192 x camera.height 8192 = 67108864 pixels is beyond the limit of 4194304 (docs/limits.md): about", "a frame"}},
  {"render_set_camera_8192_square", {"render", "@FL", "--frame", "0", "--set", "camera.height=8192", "--set", "camera.width=8192", "--out", "@OUT"}, {"--set camera.height: camera.width 640 x camera.height 8192", "limit of 4194304"}},
  {"run_yaml_camera_tall", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: camera.height: camera.width 640 x camera.height 8000", "limit of 4194304"}, Y("camera: { height: 8000 }\n")},
  {"run_set_ransac_two_billion", {"run", "@FL", "--set", "stereo.road_ransac_iterations=2000000000", "--out", "@OUT"},
   {"--set stereo.road_ransac_iterations: 2000000000 x stereo.road_ransac_sample_points 2000", "beyond the limit of 1000000000 (docs/limits.md): about", "a frame"}},
  {"run_set_ransac_sample_points_huge", {"run", "@FL", "--set", "stereo.road_ransac_sample_points=2000000000", "--out", "@OUT"}, {"--set stereo.road_ransac_sample_points: stereo.road_ransac_iterations: 100 x", "limit of 1000000000"}},
  {"run_set_particles_beyond_limit", {"run", "@FL", "--set", "tracker.particles_per_cell=2000", "--out", "@OUT"}, {"--set tracker.particles_per_cell: 2000 x tracker.grid.rows 400 x tracker.grid.cols 128", "limit of 100000000", "of memory"}},
  {"sweep_param_particles_beyond_limit", {"sweep", "@FL", "--param", "tracker.particles_per_cell=50,5000", "--out", "@OUT"}, {"tracker.particles_per_cell", "limit of 100000000"}},
  // --- parameter combinations: both keys named ------------------------------------------------
  {"run_set_grid_rows_plus_cols", {"run", "@FL", "--set", "tracker.grid.rows=15000", "--set", "tracker.grid.cols=1000", "--out", "@OUT"}, {"--set tracker.grid.rows: 15000 + tracker.grid.cols 1000 must be below 16000"}},
  {"run_set_grid_cols_alone", {"run", "@FL", "--set", "tracker.grid.cols=15700", "--out", "@OUT"}, {"--set tracker.grid.cols: tracker.grid.rows: 400 + tracker.grid.cols 15700 must be below 16000"}},
  {"run_params_grid_rows_plus_cols", {"run", "@FL", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:3: tracker.grid.rows: 15999 + tracker.grid.cols 1 must be below 16000"}, {},
   "tracker:\n  grid:\n    rows: 15999\n    cols: 1\n"},
  {"run_set_camera_narrower_than_its_disparities", {"run", "@FL", "--set", "camera.width=32", "--out", "@OUT"}, {"camera.width: 32 must be above stereo.num_disparities (64)"}},
  // --- run: flags -----------------------------------------------------------------------------
  {"run_frames_zero", {"run", "@FL", "--frames", "0", "--out", "@OUT"}, {"--frames", "must be >= 1"}},
  {"run_frames_letters", {"run", "@FL", "--frames", "abc", "--out", "@OUT"}, {"--frames"}},
  {"run_seed_negative", {"run", "@FL", "--seed", "-1", "--out", "@OUT"}, {"--seed"}},
  {"run_seed_overflow", {"run", "@FL", "--seed", "18446744073709551616", "--out", "@OUT"}, {"--seed"}},
  {"run_unknown_flag", {"run", "@FL", "--bogus", "--out", "@OUT"}, {"unknown option '--bogus'"}},
  {"run_out_missing_value", {"run", "@FL", "--out"}, {"--out needs a value"}},
  {"run_set_missing_value", {"run", "@FL", "--out", "@OUT", "--set"}, {"--set needs a value"}},
  {"run_cache_with_no_cache", {"run", "@FL", "--cache", "@TMP/cache", "--no-cache", "--out", "@OUT"}, {"--cache DIR and --no-cache exclude each other"}},
  {"run_two_scenarios", {"run", "@FL", "@CROSS", "--out", "@OUT"}, {"unexpected argument"}},
  {"run_no_scenario", {"run", "--out", "@OUT"}, {"give either SCENARIO_DIR or --sumocfg FILE"}},
  {"run_scenario_and_sumocfg", {"run", "@FL", "--sumocfg", "@FL/follow_leader.sumocfg", "--out", "@OUT"}, {"give either SCENARIO_DIR or --sumocfg FILE"}},
  {"run_ego_without_sumocfg", {"run", "@FL", "--ego", "ego", "--out", "@OUT"}, {"--ego goes with --sumocfg"}},
  // --- run: param.* (generated scenarios) -----------------------------------------------------
  {"run_param_unknown_name", {"run", "@CROSS", "--set", "param.nonsense=1", "--out", "@OUT"}, {"--set", "param.nonsense", "has no parameter"}},
  {"run_param_out_of_range", {"run", "@CROSS", "--set", "param.distance_m=500", "--out", "@OUT"}, {"--set", "param.distance_m", "outside"}},
  {"run_param_not_a_number", {"run", "@CROSS", "--set", "param.speed_kmh=fast", "--out", "@OUT"}, {"--set", "param.speed_kmh"}},
  {"run_param_without_generator", {"run", "@FL", "--set", "param.speed_kmh=30", "--out", "@OUT"}, {"--set", "param.speed_kmh", "no parameters"}},
  {"run_params_file_param_out_of_range", {"run", "@CROSS", "--params", "@AUX", "--out", "@OUT"}, {"aux.yaml:1: param.distance_m"}, {}, "param.distance_m: 0\n"},
  {"run_yaml_parameters_without_generator", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: parameters"}, Y("parameters: { speed_kmh: 30 }\n")},
  {"run_yaml_parameters_unknown_name", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:3: parameters.speedd_kmh"}, "name: copy\nsumo: { generator: straight_path }\nparameters: { speedd_kmh: 40 }\n"},
  {"run_yaml_parameters_out_of_range", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:3: parameters.distance_m"}, "name: copy\nsumo: { generator: straight_path }\nparameters: { distance_m: 1000 }\n"},
  {"run_yaml_unknown_generator", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:2: sumo.generator"}, "name: copy\nsumo: { generator: nonesuch }\n"},
  {"run_yaml_config_and_generator", {"run", "@SCN", "--out", "@OUT"}, {"scenario.yaml:2: sumo", "not both"}, S("sumo: { config: follow_leader.sumocfg, generator: straight_path }")},
  // --- suite ----------------------------------------------------------------------------------
  {"suite_seeds_backwards", {"suite", "@SCNS", "--seeds", "3-1", "--out", "@OUT"}, {"--seeds", "backwards"}, kBase},
  {"suite_seeds_repeated", {"suite", "@SCNS", "--seeds", "1,2,1", "--out", "@OUT"}, {"--seeds", "given twice"}, kBase},
  {"suite_seeds_letters", {"suite", "@SCNS", "--seeds", "a-b", "--out", "@OUT"}, {"--seeds"}, kBase},
  {"suite_seeds_empty", {"suite", "@SCNS", "--seeds", "", "--out", "@OUT"}, {"--seeds", "empty"}, kBase},
  {"suite_seeds_overflow", {"suite", "@SCNS", "--seeds", "18446744073709551616", "--out", "@OUT"}, {"--seeds"}, kBase},
  {"suite_jobs_zero", {"suite", "@SCNS", "-j", "0", "--out", "@OUT"}, {"-j", "must be >= 1"}, kBase},
  {"suite_seed_with_seeds", {"suite", "@SCNS", "--seed", "1", "--seeds", "1-2", "--out", "@OUT"}, {"--seed or --seeds, not both"}, kBase},
  {"suite_cache_with_no_cache", {"suite", "@SCNS", "--cache", "@TMP/cache", "--no-cache", "--out", "@OUT"}, {"--cache DIR and --no-cache exclude each other"}, kBase},
  {"suite_sumocfg_not_taken", {"suite", "--sumocfg", "@FL/follow_leader.sumocfg", "--out", "@OUT"}, {"--sumocfg is not taken here"}},
  {"suite_unknown_flag", {"suite", "@SCNS", "--bogus", "--out", "@OUT"}, {"unknown option '--bogus'"}, kBase},
  {"suite_not_a_folder", {"suite", "@TMP/nowhere", "--out", "@OUT"}, {"nowhere: not a folder of scenarios"}},
  {"suite_no_scenarios", {"suite", "@EMPTY", "--out", "@OUT"}, {"empty: no scenario.yaml"}},
  {"suite_bad_scenario_yaml", {"suite", "@SCNS", "--out", "@OUT"}, {"scenario.yaml:5: tracker.nonsense"}, Y("tracker: { nonsense: 1 }\n")},
  {"suite_bad_check_metric", {"suite", "@SCNS", "--out", "@OUT"}, {"scenario.yaml:6: checks", "speed_mea_kmh"}, kCheck + "  - { metric: objects.leader.speed_mea_kmh, max: 1.0 }\n"},
  {"suite_set_unknown_key", {"suite", "@SCNS", "--set", "tracker.nonsense=1", "--out", "@OUT"}, {"--set", "tracker.nonsense"}, kBase},
  {"suite_frames_zero", {"suite", "@SCNS", "--frames", "0", "--out", "@OUT"}, {"--frames"}, kBase},
  {"suite_missing_params_file", {"suite", "@SCNS", "--params", "@TMP/nope.yaml", "--out", "@OUT"}, {"nope.yaml: no such file"}, kBase},
  {"suite_two_scenarios_one_name", {"suite", "@SCNS", "--out", "@OUT"}, {"copy2", "have one name 'copy'"}, kBase, {}, nullptr, true},
  {"suite_seeds_two_scenarios_one_name", {"suite", "@SCNS", "--seeds", "1-3", "--out", "@OUT"}, {"have one name 'copy'"}, kBase, {}, nullptr, true},
  // --- sweep ----------------------------------------------------------------------------------
  {"sweep_param_without_equals", {"sweep", "@FL", "--param", "tracker.particles_per_cell", "--out", "@OUT"}, {"--param expects KEY=V1,V2"}},
  {"sweep_param_empty_list", {"sweep", "@FL", "--param", "tracker.particles_per_cell=", "--out", "@OUT"}, {"--param tracker.particles_per_cell", "empty list"}},
  {"sweep_param_repeated_value", {"sweep", "@FL", "--param", "tracker.particles_per_cell=5,5", "--out", "@OUT"}, {"--param tracker.particles_per_cell", "'5' given twice"}},
  {"sweep_param_empty_value", {"sweep", "@FL", "--param", "tracker.particles_per_cell=5,,6", "--out", "@OUT"}, {"--param tracker.particles_per_cell", "empty value"}},
  {"sweep_param_unknown_key", {"sweep", "@FL", "--param", "tracker.nonsense=1,2", "--out", "@OUT"}, {"tracker.nonsense"}},
  {"sweep_param_out_of_range", {"sweep", "@FL", "--param", "tracker.particles_per_cell=0,5", "--out", "@OUT"}, {"--param tracker.particles_per_cell", "got 0"}},
  {"sweep_param_key_twice", {"sweep", "@FL", "--param", "tracker.seed=1,2", "--param", "tracker.seed=3", "--out", "@OUT"}, {"--param tracker.seed", "given twice"}},
  {"sweep_param_generated_out_of_range", {"sweep", "@CROSS", "--param", "param.distance_m=10,500", "--out", "@OUT"}, {"--param param.distance_m", "500 is outside"}},
  {"sweep_no_out", {"sweep", "@FL", "--param", "tracker.seed=1,2"}, {"--out DIR is required"}},
  {"sweep_no_scenario", {"sweep", "--param", "tracker.seed=1,2", "--out", "@OUT"}, {"give at least one SCENARIO_DIR"}},
  {"sweep_seeds_backwards", {"sweep", "@FL", "--seeds", "5-2", "--out", "@OUT"}, {"--seeds", "backwards"}},
  {"sweep_seeds_twice", {"sweep", "@FL", "--seeds", "1-2", "--seeds", "3", "--out", "@OUT"}, {"--seeds given twice"}},
  {"sweep_jobs_zero", {"sweep", "@FL", "--param", "tracker.seed=1,2", "-j", "0", "--out", "@OUT"}, {"-j", "must be >= 1"}},
  {"sweep_cache_with_no_cache", {"sweep", "@FL", "--param", "tracker.seed=1,2", "--cache", "@TMP/cache", "--no-cache", "--out", "@OUT"}, {"--cache DIR and --no-cache exclude each other"}},
  {"sweep_unknown_flag", {"sweep", "@FL", "--bogus", "--out", "@OUT"}, {"unknown option '--bogus'"}},
  {"sweep_param_missing_value", {"sweep", "@FL", "--out", "@OUT", "--param"}, {"--param needs a value"}},
  {"sweep_merge_not_a_sweep", {"sweep", "--merge", "@EMPTY"}, {"empty: no sweep.json"}},
  {"sweep_merge_with_out", {"sweep", "--merge", "@EMPTY", "--out", "@OUT"}, {"--merge DIR takes no other arguments"}},
  {"sweep_point_without_plan", {"sweep", "--point", "0", "--out", "@OUT"}, {"--point and --count go with --plan"}},
  {"sweep_plan_missing_file", {"sweep", "--plan", "@TMP/none.json", "--point", "0", "--out", "@OUT"}, {"none.json", "plan"}},
  {"sweep_plan_not_a_plan", {"sweep", "--plan", "@AUX", "--point", "0", "--out", "@OUT"}, {"aux.yaml", "not a", "plan"}, {}, "{\"x\": 1}\n"},
  // Numbers where whole numbers belong are refused without a cast (fuzz_sweep_plan, UBSan).
  {"sweep_plan_float_format", {"sweep", "--plan", "@AUX", "--point", "0", "--out", "@OUT"}, {"aux.yaml", "not a pgt sweep plan"}, {}, "{\"pgt_sweep_plan\": 1.88889e37}\n"},
  {"sweep_plan_float_seed", {"sweep", "--plan", "@AUX", "--point", "0", "--out", "@OUT"}, {"aux.yaml", "seeds: expected a whole number"}, {},
   "{\"pgt_sweep_plan\": 1, \"id\": \"x\", \"out\": \"o\", \"scenarios\": [], \"parameters\": [], \"seeds\": [8.9e111], \"frames\": null, \"sets\": []}\n"},
  {"sweep_plan_point_with_jobs", {"sweep", "--plan", "@AUX", "--point", "0", "-j", "2"}, {"-j goes with a whole sweep"}, {}, "{}\n"},
  {"sweep_plan_without_point", {"sweep", "--plan", "@AUX"}, {"--plan FILE alone needs --point I or --count"}, {}, "{}\n"},
  {"sweep_bad_scenario_yaml", {"sweep", "@SCN", "--param", "tracker.seed=1,2", "--out", "@OUT"}, {"scenario.yaml:5: tracker.nonsense"}, Y("tracker: { nonsense: 1 }\n")},
  {"sweep_set_unknown_key", {"sweep", "@FL", "--param", "tracker.seed=1,2", "--set", "tracker.nonsense=1", "--out", "@OUT"}, {"--set", "tracker.nonsense"}},
  // Two scenarios with one name (rows, points and compares go by name): refused wherever several are taken.
  {"sweep_two_scenarios_one_name", {"sweep", "@SCN", "@SCN2", "--param", "tracker.seed=1,2", "--out", "@OUT"}, {"copy2", "have one name 'copy'"}, kBase, {}, nullptr, true},
  {"sweep_copy_named_like_follow_leader", {"sweep", "@FL", "@SCN", "--param", "tracker.seed=1,2", "--out", "@OUT"}, {"scenarios/copy", "have one name 'follow_leader'"},
   "name: follow_leader\nsumo: { config: follow_leader.sumocfg, ego: ego, seed: 1 }\nframes: 12\n"},
  {"sweep_same_scenario_twice", {"sweep", "@FL", "@FL", "--param", "tracker.seed=1,2", "--out", "@OUT"}, {"follow_leader given twice"}},
  // --- truth ----------------------------------------------------------------------------------
  {"truth_no_out", {"truth", "@FL"}, {"--out DIR is required"}},
  {"truth_bad_scenario_yaml", {"truth", "@SCN", "--out", "@OUT"}, {"scenario.yaml:5: odometry.nonsense"}, Y("odometry: { nonsense: 1 }\n")},
  {"truth_set_unknown_key", {"truth", "@FL", "--set", "odometry.nonsense=1", "--out", "@OUT"}, {"--set", "odometry.nonsense"}},
  {"truth_frames_zero", {"truth", "@FL", "--frames", "0", "--out", "@OUT"}, {"--frames"}},
  {"truth_seed_overflow", {"truth", "@FL", "--seed", "18446744073709551616", "--out", "@OUT"}, {"--seed"}},
  {"truth_missing_sumocfg", {"truth", "--sumocfg", "@TMP/none.sumocfg", "--out", "@OUT"}, {"none.sumocfg: no such file"}},
  {"truth_param_unknown_name", {"truth", "@CROSS", "--set", "param.nonsense=1", "--out", "@OUT"}, {"--set", "param.nonsense"}},
  // --- render ---------------------------------------------------------------------------------
  {"render_no_frame", {"render", "@FL", "--out", "@OUT"}, {"--frame N is required"}},
  {"render_negative_frame", {"render", "@FL", "--frame", "-1", "--out", "@OUT"}, {"--frame", "must be >= 0"}},
  {"render_frame_beyond_frames", {"render", "@FL", "--frame", "100000", "--out", "@OUT"}, {"--frame 100000 is beyond the scenario's 320 frames"}},
  {"render_frame_beyond_frames_flag", {"render", "@FL", "--frame", "5", "--frames", "3", "--out", "@OUT"}, {"--frame 5 is beyond the scenario's 3 frames"}},
  {"render_no_out", {"render", "@FL", "--frame", "0"}, {"--out DIR is required"}},
  {"render_bad_scenario_yaml", {"render", "@SCN", "--frame", "0", "--out", "@OUT"}, {"scenario.yaml:5: camera.widht"}, Y("camera: { widht: 640 }\n")},
  {"render_camera_too_big", {"render", "@FL", "--frame", "0", "--set", "camera.width=16384", "--out", "@OUT"}, {"--set", "camera.width"}},
  {"render_param_out_of_range", {"render", "@CROSS", "--frame", "0", "--set", "param.distance_m=500", "--out", "@OUT"}, {"--set", "param.distance_m"}},
  // --- compare --------------------------------------------------------------------------------
  {"compare_base_missing", {"compare", "@TMP/nowhere", "@SUITE_A", "--out", "@OUT"}, {"nowhere: no such folder"}},
  {"compare_new_missing", {"compare", "@SUITE_A", "@TMP/nowhere", "--out", "@OUT"}, {"nowhere: no such folder"}},
  {"compare_one_folder", {"compare", "@SUITE_A", "--out", "@OUT"}, {"expected BASE and NEW, got 1"}},
  {"compare_three_folders", {"compare", "@SUITE_A", "@SUITE_A", "@SUITE_B", "--out", "@OUT"}, {"expected BASE and NEW, got 3"}},
  {"compare_different_scenarios", {"compare", "@SUITE_A", "@SUITE_B", "--out", "@OUT"}, {"different scenarios, none in common", "only in BASE", "only in NEW"}},
  {"compare_suite_with_sweep", {"compare", "@SUITE_A", "@SWEEP", "--out", "@OUT"}, {"compare like with like"}},
  {"compare_not_an_output", {"compare", "@EMPTY", "@SUITE_A", "--out", "@OUT"}, {"summary.json: missing"}},
  {"compare_bad_summary_json", {"compare", "@BADJSON", "@SUITE_A", "--out", "@OUT"}, {"summary.json: not valid JSON"}},
  {"compare_unknown_flag", {"compare", "@SUITE_A", "@SUITE_A", "--bogus", "--out", "@OUT"}, {"unknown flag '--bogus'"}},
  {"compare_out_missing_value", {"compare", "@SUITE_A", "@SUITE_A", "--out"}, {"--out needs a folder"}},
  {"compare_default_out_mismatch", {"compare", "@SUITE_A", "@SUITE_B"}, {"different scenarios"}},
  {"compare_suite_scenario_twice", {"compare", "@SUITE_TWIN", "@SUITE_A", "--out", "@OUT"}, {"suite_twin: scenario 'alpha' appears twice"}},
  {"compare_new_scenario_twice", {"compare", "@SUITE_A", "@SUITE_TWIN", "--out", "@OUT"}, {"suite_twin: scenario 'alpha' appears twice"}},
  {"compare_sweep_two_scenarios_one_name", {"compare", "@SWEEP_TWIN", "@SWEEP_TWIN", "--out", "@OUT"}, {"sweep.json: scenarios /data/a/alpha and /data/b/alpha have one name 'alpha'"}},
  // --- tune: a space whose range overflows names the bound ------------------------------------
  {"tune_space_int_max_beyond_uint64", {"tune", "@FL", "--space", "@AUX", "--out", "@OUT"}, {"aux.yaml:2: tracker.particles_per_cell.max", "[-2^53, 2^53]", "18446744073709551615"}, {},
   "parameters:\n  tracker.particles_per_cell: { min: 10, max: 18446744073709551615, type: int }\nobjective:\n  - { metric: grid.velocity_rmse_mps }\n"},
  {"tune_space_int_max_1e300", {"tune", "@FL", "--space", "@AUX", "--out", "@OUT"}, {"aux.yaml:2: tracker.particles_per_cell.max", "1e300"}, {},
   "parameters:\n  tracker.particles_per_cell: { min: 10, max: 1e300, type: int }\nobjective:\n  - { metric: grid.velocity_rmse_mps }\n"},
  {"tune_space_int_min_below_int64", {"tune", "@FL", "--space", "@AUX", "--out", "@OUT"}, {"aux.yaml:3: tracker.seed.min", "-9223372036854775809"}, {},
   "parameters:\n  tracker.seed:\n    { min: -9223372036854775809, max: 5, type: int }\nobjective:\n  - { metric: grid.velocity_rmse_mps }\n"},
  {"tune_space_int_log_max_2pow60", {"tune", "@FL", "--space", "@AUX", "--out", "@OUT"}, {"aux.yaml:2: tracker.particles_per_cell.max"}, {},
   "parameters:\n  tracker.particles_per_cell: { min: 1, max: 1152921504606846976, type: int, scale: log }\nobjective:\n  - { metric: grid.velocity_rmse_mps }\n"},
  {"tune_space_real_range_overflows", {"tune", "@FL", "--space", "@AUX", "--out", "@OUT"}, {"aux.yaml:2: tracker.likelihood_floor.max", "overflows"}, {},
   "parameters:\n  tracker.likelihood_floor: { min: -1.7e308, max: 1.7e308 }\nobjective:\n  - { metric: grid.velocity_rmse_mps }\n"},
  {"tune_two_scenarios_one_name", {"tune", "@SCN", "@SCN2", "--space", "@AUX", "--out", "@OUT"}, {"have one name 'copy'"}, kBase,
   "parameters:\n  tracker.particles_per_cell: { min: 10, max: 20, type: int }\nobjective:\n  - { metric: grid.velocity_rmse_mps }\n", nullptr, true},
  {"tune_same_scenario_twice", {"tune", "@FL", "@FL", "--space", "@AUX", "--out", "@OUT"}, {"follow_leader given twice"}, {},
   "parameters:\n  tracker.particles_per_cell: { min: 10, max: 20, type: int }\nobjective:\n  - { metric: grid.velocity_rmse_mps }\n"},
  // --- cache ----------------------------------------------------------------------------------
  {"cache_unknown_action", {"cache", "purge"}, {"unknown action 'purge' (size, list, trim, clear)"}},
  {"cache_max_size_not_a_size", {"cache", "trim", "--max-size", "lots"}, {"--max-size: 'lots' is not a size"}},
  {"cache_max_size_negative", {"cache", "trim", "--max-size", "-1G"}, {"--max-size: '-1G' is not a size"}},
  {"cache_max_size_without_trim", {"cache", "list", "--max-size", "1G"}, {"--max-size goes with trim"}},
  {"cache_dir_is_a_file", {"cache", "clear", "--cache", "@AUX"}, {"aux.yaml: not a folder"}, {}, "x: 1\n"},
  {"cache_two_actions", {"cache", "list", "clear"}, {"unexpected argument 'clear'"}},
  // --- params ---------------------------------------------------------------------------------
  {"params_unknown_prefix", {"params", "trakcer."}, {"no key starts with 'trakcer.'"}},
  {"params_two_prefixes", {"params", "tracker.", "camera."}, {"unexpected argument 'camera.'"}},
  {"params_unknown_flag", {"params", "--bogus"}, {"unknown option '--bogus'"}},
};
// clang-format on
#pragma GCC diagnostic pop

const std::map<std::string, const char*> kUsage = {
    {"run", kRunUsage},         {"suite", kSuiteUsage},   {"sweep", kSweepUsage},   {"truth", kTruthUsage},
    {"render", kRenderUsage},   {"compare", kCompareUsage}, {"params", kParamsUsage}, {"tune", kTuneUsage},
    {"cache", kCacheUsage}};

// Every file under dir (relative path -> contents; folders as "/"), to see that nothing changed.
// Every file (its bytes), folder and symbolic link (its target, never followed: @LOOP) below dir.
std::map<std::string, std::string> snapshot(const fs::path& dir, bool recursive = true) {
  std::map<std::string, std::string> files;
  if (!fs::exists(dir)) return files;
  std::vector<fs::path> folders = {dir};
  while (!folders.empty()) {
    const fs::path folder = folders.back();
    folders.pop_back();
    for (const auto& e : fs::directory_iterator(folder)) {
      const std::string rel = e.path().lexically_relative(dir).string();  // fs::relative would follow links
      if (!recursive) files[rel] = "";
      else if (e.is_symlink()) files[rel] = "-> " + fs::read_symlink(e.path()).string();
      else if (e.is_directory()) files[rel] = "/", folders.push_back(e.path());
      else files[rel] = testing::read_text(e.path());
    }
  }
  return files;
}

std::string replace_all(std::string s, const std::string& from, const std::string& to) {
  for (auto pos = s.find(from); pos != std::string::npos; pos = s.find(from, pos + to.size())) s.replace(pos, from.size(), to);
  return s;
}

class BadInputCatalogue : public ::testing::TestWithParam<Case> {};

TEST_P(BadInputCatalogue, ExitsTwoWithOneLineAndWritesNothing) {
  const Case& c = GetParam();
  if (c.known_defect) GTEST_SKIP() << "known defect: " << c.known_defect;
  const fs::path tmp = testing::scratch_dir("bad_input", c.name);
  fs::create_directories(tmp / "empty");
  const fs::path scn = tmp / "scenarios" / "copy";
  if (c.yaml) {
    fs::create_directories(scn);
    for (const auto& entry : fs::directory_iterator(kScenarios / "follow_leader"))
      if (entry.path().extension() == ".xml" || entry.path().extension() == ".sumocfg")
        fs::copy_file(entry.path(), scn / entry.path().filename());
    std::ofstream(scn / "scenario.yaml") << *c.yaml;
    if (!c.sumocfg.empty()) std::ofstream(scn / "follow_leader.sumocfg") << c.sumocfg;
    if (c.twin) fs::copy(scn, tmp / "scenarios" / "copy2", fs::copy_options::recursive);
  }
  if (!c.aux.empty()) std::ofstream(tmp / "aux.yaml") << c.aux;
  bool uses_out = false;
  for (const auto& a : c.args) uses_out |= a.find("@OUT") != std::string::npos;
  auto uses = [&](const std::string& token) {
    for (const auto& a : c.args)
      if (a.find(token) != std::string::npos) return true;
    return false;
  };
  using testing::SyntheticScenario;
  if (uses("@SUITE_A")) testing::write_suite(tmp / "suite_a", {1, 2}, {SyntheticScenario{"alpha", {{"grid.dynamic_fpr", {0.1, 0.2}}}, {}}});
  if (uses("@SUITE_B")) testing::write_suite(tmp / "suite_b", {1, 2}, {SyntheticScenario{"beta", {{"grid.dynamic_fpr", {0.1, 0.2}}}, {}}});
  if (uses("@SWEEP")) testing::write_sweep(tmp / "sweep", "abc123", {testing::SyntheticPoint{"alpha", {}, 1, {{"grid.dynamic_fpr", 0.1}}, {}}});
  if (uses("@SUITE_TWIN")) {
    testing::write_suite(tmp / "suite_twin", {1, 2}, {SyntheticScenario{"alpha", {{"grid.dynamic_fpr", {0.1, 0.2}}}, {}},
                                                      SyntheticScenario{"alpha", {{"grid.dynamic_fpr", {0.3, 0.4}}}, {}}});
  }
  if (uses("@SWEEP_TWIN")) {  // two folders, one name: their points would pool into one row
    testing::write_sweep(tmp / "sweep_twin", "abc123",
                         {testing::SyntheticPoint{"alpha", {}, 1, {{"grid.dynamic_fpr", 0.1}}, {}},
                          testing::SyntheticPoint{"alpha", {}, 1, {{"grid.dynamic_fpr", 0.3}}, {}}});
    testing::json plan;
    std::ifstream(tmp / "sweep_twin" / "sweep.json") >> plan;
    plan["scenarios"] = {"/data/a/alpha", "/data/b/alpha"};
    testing::write_json(tmp / "sweep_twin" / "sweep.json", plan);
  }
  if (uses("@LOOP")) {  // two symbolic links naming each other
    fs::create_directories(tmp);
    fs::create_symlink("loop_b", tmp / "loop");
    fs::create_symlink("loop", tmp / "loop_b");
  }
  if (uses("@BADJSON")) {
    fs::create_directories(tmp / "badjson");
    std::ofstream(tmp / "badjson" / "summary.json") << "{ not json";
  }

  const std::string command = c.args.at(0);
  const std::string prefix = "pgt " + command + ": error: ";
  auto check_once = [&](const fs::path& out, const char* what) {
    std::vector<std::string> args;
    for (std::string a : c.args) {
      for (const auto& [token, value] :
           std::vector<std::pair<std::string, std::string>>{{"@OUT", out.string()},
                                                            {"@SCNS", (tmp / "scenarios").string()},
                                                            {"@SCN2", (tmp / "scenarios" / "copy2").string()},
                                                            {"@SCN", scn.string()},
                                                            {"@FL", (kScenarios / "follow_leader").string()},
                                                            {"@CROSS", (kScenarios / "crossing").string()},
                                                            {"@AUX", (tmp / "aux.yaml").string()},
                                                            {"@EMPTY", (tmp / "empty").string()},
                                                            {"@SUITE_A", (tmp / "suite_a").string()},
                                                            {"@SUITE_B", (tmp / "suite_b").string()},
                                                            {"@SWEEP_TWIN", (tmp / "sweep_twin").string()},
                                                            {"@SWEEP", (tmp / "sweep").string()},
                                                            {"@SUITE_TWIN", (tmp / "suite_twin").string()},
                                                            {"@BADJSON", (tmp / "badjson").string()},
                                                            {"@LOOP", (tmp / "loop").string()},
                                                            {"@TMP", tmp.string()}})
        a = replace_all(a, token, value);
      args.push_back(a);
    }
    const auto before = snapshot(tmp);
    const auto cwd_before = snapshot(fs::current_path(), false);
    const auto start = std::chrono::steady_clock::now();
    ::testing::internal::CaptureStdout();
    ::testing::internal::CaptureStderr();
    const int code = pgt_main(args);
    const std::string err = ::testing::internal::GetCapturedStderr();
    ::testing::internal::GetCapturedStdout();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    SCOPED_TRACE(std::string(what) + "; stderr:\n" + err);
    EXPECT_EQ(code, 2);
    EXPECT_LT(seconds, 10.0) << "bad input is refused before the simulation runs";
    // One error line, then nothing or exactly the command's usage.
    const auto nl = err.find('\n');
    ASSERT_NE(nl, std::string::npos) << "no complete error line";
    const std::string first = err.substr(0, nl), rest = err.substr(nl + 1);
    EXPECT_EQ(first.rfind(prefix, 0), 0u) << first;
    EXPECT_GT(first.size(), prefix.size()) << "an empty message";
    EXPECT_TRUE(rest.empty() || rest == kUsage.at(command)) << "more than one error line:\n" << rest;
    for (const auto& piece : c.expect) EXPECT_NE(first.find(piece), std::string::npos) << "missing '" << piece << "' in: " << first;
    EXPECT_EQ(snapshot(tmp), before) << "a file was written, changed or removed under " << tmp;
    EXPECT_EQ(snapshot(fs::current_path(), false), cwd_before) << "something new in the working folder";
  };

  const fs::path fresh = tmp / "out" / "fresh";
  check_once(fresh, "fresh --out");
  EXPECT_FALSE(fs::exists(fresh)) << "a folder was created before the input was known good";
  EXPECT_FALSE(fs::exists(tmp / "out")) << "a parent folder was created before the input was known good";
  if (uses_out) {
    // The same command against an existing output folder: nothing in it changes.
    const fs::path existing = tmp / "existing";
    fs::create_directories(existing);
    std::ofstream(existing / "sentinel.txt") << "the user's file\n";
    const auto before = snapshot(existing);
    check_once(existing, "existing --out holding sentinel.txt");
    EXPECT_EQ(snapshot(existing), before) << "the existing output folder changed";
  }
}

INSTANTIATE_TEST_SUITE_P(BadInput, BadInputCatalogue, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& row) { return std::string(row.param.name); });

// --- compare: a broken NEW is a regression (exit 1), named in compare.md -----------------------
// Each row starts from two copies of one output (BASE = NEW) and breaks NEW: failed runs, a checked
// metric missing, null or not a number, a scenario gone. The comparison must exit 1 and compare.md
// and compare.json must name what broke. Rows with exit 0 are the controls: what is not broken.
using testing::json;

json read_json_file(const fs::path& file) {
  json j;
  std::ifstream(file) >> j;
  return j;
}
void edit_json(const fs::path& file, const std::function<void(json&)>& edit) {
  json j = read_json_file(file);
  edit(j);
  testing::write_json(file, j);
}

enum class Layout { suite, one_seed, sweep };

struct BrokenNew {
  const char* name;
  Layout layout;
  std::function<void(const fs::path& new_dir)> edit_new;
  std::vector<std::string> expect;  // substrings of compare.md
  int exit_code = 1;
  std::function<void(const fs::path& base_dir)> base_edit = nullptr;
};
void PrintTo(const BrokenNew& c, std::ostream* os) { *os << c.name; }

// Two scenarios, three seeds; alpha's checks name grid.dynamic_fpr and objects.leader.speed_mae_kmh.
std::vector<testing::SyntheticScenario> two_scenarios() {
  return {{"alpha", {{"grid.dynamic_fpr", {0.1, 0.11, 0.12}}, {"objects.leader.speed_mae_kmh", {1.5, 1.6, 1.4}}},
           {"grid.dynamic_fpr", "objects.leader.speed_mae_kmh"}},
          {"beta", {{"grid.dynamic_tpr", {0.8, 0.81, 0.82}}}, {"grid.dynamic_tpr"}}};
}

// Every run of every scenario of a multi-seed summary.json: an error and no metrics.
void fail_runs(json& j, const std::string& only = "", std::size_t first = 0, std::size_t last = 99) {
  for (auto& sc : j["scenarios"]) {
    if (!only.empty() && sc["name"] != only) continue;
    sc["status"] = "error";
    for (std::size_t k = first; k < sc["runs"].size() && k <= last; ++k) {
      auto& run = sc["runs"][k];
      run["status"] = "error";
      run["error"] = "pgt run died (signal 11)";
      run["exit_code"] = -11;
      run["metrics"] = json::object();
      for (auto& [key, m] : sc["metrics"].items()) m["values"][k] = nullptr;
    }
  }
}
// One metric's values in every run of a scenario (multi-seed): set to `value`, or removed.
void set_metric(json& j, const std::string& scenario, const std::string& metric, const std::optional<json>& value,
                int only_seed = -1) {
  for (auto& sc : j["scenarios"]) {
    if (sc["name"] != scenario) continue;
    for (std::size_t k = 0; k < sc["runs"].size(); ++k) {
      if (only_seed >= 0 && static_cast<int>(k) != only_seed) continue;
      if (value) sc["runs"][k]["metrics"][metric] = *value, sc["metrics"][metric]["values"][k] = *value;
      else sc["runs"][k]["metrics"].erase(metric), sc["metrics"][metric]["values"][k] = nullptr;
    }
    if (!value && only_seed < 0) sc["metrics"].erase(metric);
  }
}

// clang-format off
const std::vector<BrokenNew> kBrokenNew = {
  // Failed runs in NEW.
  {"every_run_failed", Layout::suite, [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { fail_runs(j); }); },
   {"2 broken in NEW", "**alpha**: 3 of 3 run(s) failed in NEW", "**beta**: 3 of 3 run(s) failed in NEW", "signal 11"}},
  {"one_scenario_failed", Layout::suite, [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { fail_runs(j, "beta"); }); },
   {"1 broken in NEW", "**beta**: 3 of 3 run(s) failed in NEW"}},
  {"one_seed_of_three_failed", Layout::suite, [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { fail_runs(j, "alpha", 2, 2); }); },
   {"**alpha**: 1 of 3 run(s) failed in NEW", "seed 3: error: pgt run died"}},
  {"one_seed_suite_scenario_error", Layout::one_seed, [](const fs::path& d) {
     edit_json(d / "summary.json", [](json& j) { j["scenarios"][0]["status"] = "error"; j["scenarios"][0]["error"] = "no sumo"; });
     fs::remove(d / "alpha" / "metrics.json"); },
   {"**alpha**: 1 of 1 run(s) failed in NEW", "error: no sumo"}},
  {"sweep_point_unfinished", Layout::sweep, [](const fs::path& d) { fs::remove(d / "points" / "1" / "point.json"); },
   {"point 1: not finished"}},
  {"sweep_point_crashed", Layout::sweep, [](const fs::path& d) { testing::write_json(d / "points" / "0" / "point.json", {{"sweep", "abc123"}, {"index", 0}, {"exit_code", 134}}); },
   {"point 0: exit code 134"}},
  // Checked metrics without a number in NEW.
  {"checked_metric_null", Layout::suite, [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { set_metric(j, "alpha", "grid.dynamic_fpr", json(nullptr)); }); },
   {"**alpha** grid.dynamic\\_fpr: checked metric has no number in NEW"}},
  {"checked_metric_a_string", Layout::suite, [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { set_metric(j, "alpha", "grid.dynamic_fpr", json("0.1")); }); },
   {"**alpha** grid.dynamic\\_fpr: checked metric has no number in NEW"}},
  {"checked_metric_missing", Layout::suite, [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { set_metric(j, "alpha", "objects.leader.speed_mae_kmh", std::nullopt); }); },
   {"**alpha** objects.leader.speed\\_mae\\_kmh: checked metric has no number in NEW"}},
  {"checked_metric_null_on_one_seed", Layout::suite, [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { set_metric(j, "beta", "grid.dynamic_tpr", json(nullptr), 1); }); },
   {"**beta** grid.dynamic\\_tpr: checked metric missing, null or not a number in 1 of 3 finished run(s) of NEW"}},
  {"one_seed_checked_metric_a_string", Layout::one_seed, [](const fs::path& d) {
     edit_json(d / "alpha" / "metrics.json", [](json& j) { j["grid"]["dynamic_fpr"] = "n/a"; }); },
   {"**alpha** grid.dynamic\\_fpr: checked metric has no number in NEW"}},
  {"sweep_checked_metric_null", Layout::sweep, [](const fs::path& d) {
     edit_json(d / "points" / "0" / "metrics.json", [](json& j) { j["grid"]["dynamic_fpr"] = nullptr; }); },
   {"grid.dynamic\\_fpr: checked metric missing, null or not a number in 1 of 2 finished run(s) of NEW"}},
  // Scenarios gone from NEW.
  {"scenario_missing", Layout::suite, [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { j["scenarios"].erase(1); }); },
   {"**beta**: scenario of BASE missing in NEW"}},
  {"no_scenario_at_all", Layout::suite, [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { j["scenarios"] = json::array(); }); },
   {"**alpha**: scenario of BASE missing in NEW", "**beta**: scenario of BASE missing in NEW"}},
  {"sweep_scenario_missing", Layout::sweep, [](const fs::path& d) { edit_json(d / "sweep.json", [](json& j) { j["points"].erase(2); }); },
   {"beta \\[tracker.seed=1\\]**: scenario of BASE missing in NEW"}},
  // Controls: not broken.
  {"control_same", Layout::suite, [](const fs::path&) {}, {"0 regressed (0 checked)"}, 0},
  {"control_scenario_only_in_new", Layout::suite, [](const fs::path& d) {
     edit_json(d / "summary.json", [](json& j) { json extra = j["scenarios"][1]; extra["name"] = "gamma"; j["scenarios"].push_back(extra); }); },
   {"Only in NEW (not compared): gamma"}, 0},
  {"control_same_share_missing_as_base", Layout::suite, [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { set_metric(j, "beta", "grid.dynamic_tpr", json(nullptr), 1); }); },
   {"0 regressed (0 checked)"}, 0,
   [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { set_metric(j, "beta", "grid.dynamic_tpr", json(nullptr), 0); }); }},
  {"control_unchecked_metric_null", Layout::suite, [](const fs::path& d) { edit_json(d / "summary.json", [](json& j) { set_metric(j, "alpha", "grid.nees_mean", json(nullptr)); }); },
   {"0 regressed (0 checked)"}, 0},
};
// clang-format on

class BrokenNewCatalogue : public ::testing::TestWithParam<BrokenNew> {};

TEST_P(BrokenNewCatalogue, IsARegressionNamedInCompareMd) {
  const BrokenNew& c = GetParam();
  const fs::path tmp = testing::scratch_dir("broken_new", c.name);
  auto write = [&](const fs::path& dir) {
    switch (c.layout) {
      case Layout::suite: {
        auto scenarios = two_scenarios();
        scenarios[0].metrics["grid.nees_mean"] = {2.1, 2.2, 2.0};
        testing::write_suite(dir, {1, 2, 3}, scenarios);
        break;
      }
      case Layout::one_seed: testing::write_one_seed_suite(dir, 1, two_scenarios()); break;
      case Layout::sweep: {
        const std::vector<std::pair<std::string, std::string>> p = {{"tracker.seed", "1"}};
        testing::write_sweep(dir, "abc123",
                             {{"alpha", p, 1, {{"grid.dynamic_fpr", 0.1}}, {"grid.dynamic_fpr"}},
                              {"alpha", p, 2, {{"grid.dynamic_fpr", 0.12}}, {"grid.dynamic_fpr"}},
                              {"beta", p, 1, {{"grid.dynamic_tpr", 0.8}}, {"grid.dynamic_tpr"}}});
        break;
      }
    }
  };
  write(tmp / "base");
  write(tmp / "new");
  if (c.base_edit) c.base_edit(tmp / "base");
  c.edit_new(tmp / "new");
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = pgt_main({"compare", (tmp / "base").string(), (tmp / "new").string(), "--out", (tmp / "cmp").string()});
  const std::string out = ::testing::internal::GetCapturedStdout(), err = ::testing::internal::GetCapturedStderr();
  const std::string md = testing::read_text(tmp / "cmp" / "compare.md");
  SCOPED_TRACE("stdout:\n" + out + "stderr:\n" + err + "compare.md:\n" + md);
  EXPECT_EQ(code, c.exit_code);
  EXPECT_TRUE(err.empty());
  for (const auto& piece : c.expect) EXPECT_NE(md.find(piece), std::string::npos) << "missing '" << piece << "'";
  const json j = read_json_file(tmp / "cmp" / "compare.json");
  EXPECT_EQ(j["exit_code"], c.exit_code);
  EXPECT_EQ(j["broken"].empty(), c.exit_code == 0);
  EXPECT_EQ(out.find("broken in NEW") != std::string::npos, c.exit_code == 1) << "the summary line says so";
}

INSTANTIATE_TEST_SUITE_P(BrokenNew, BrokenNewCatalogue, ::testing::ValuesIn(kBrokenNew),
                         [](const ::testing::TestParamInfo<BrokenNew>& row) { return std::string(row.param.name); });

}  // namespace
}  // namespace pgt::eval
