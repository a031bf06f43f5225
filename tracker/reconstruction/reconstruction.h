#pragma once
// Object reconstruction (paper section VIII): augmented points -> polar grid -> labelling
// by vicinity and motion (Fig. 7) -> oriented cuboids with motion-based orientation
// (eq. 20-21) or, failing that, envelope-based orientation.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "tracker/reconstruction/augmented_point.h"
#include "tracker/reconstruction/orientation_histogram.h"
#include "tracker/reconstruction/polar_grid.h"
#include "tracker/reconstruction/reconstruction_config.h"

namespace pgt::recon {

enum class OrientationSource : std::uint8_t { kMotion = 0, kGeometry };

struct Cuboid {
  Eigen::Vector2f centre_xz = Eigen::Vector2f::Zero();  // bird's-eye centre, m
  float bottom_y = 0.0f, top_y = 0.0f;                  // height range of the points, m
  float length_m = 0.0f;  // along orientation_deg
  float width_m = 0.0f;   // perpendicular to it
  std::array<Eigen::Vector2f, 4> corners_xz{};  // counter-clockwise in (x, z)

  float speed_mps = 0.0f;  // eq. 21 magnitude when has_motion, else 0
  bool has_motion = false;
  float orientation_deg = 0.0f;  // the one used: motion in [0, 360) or geometry in [0, 180)
  OrientationSource source = OrientationSource::kGeometry;

  // Both estimates, for comparing them as in Fig. 16.
  bool motion_orientation_valid = false;
  float motion_orientation_deg = 0.0f;    // eq. 20 centre of weight of P_max, [0, 360)
  float geometry_orientation_deg = 0.0f;  // envelope long axis, [0, 180), always computed

  // What the motion analysis saw within the obstacle's unoriented 3-D bounds.
  int point_count = 0;        // points of the obstacle's cells
  int cell_count = 0;         // polar cells grouped into it
  int points_in_bounds = 0;   // all points inside its axis-aligned bounds
  float motion_votes = 0.0f;  // moving points among them (histogram total)
  float motion_peak_weight = 0.0f;  // eq. 20 weight of P_max
  std::vector<HistogramPeak> motion_peaks;  // every peak of the obstacle histogram, heaviest first (Fig. 9c)
  Eigen::Vector3f bounds_min = Eigen::Vector3f::Zero();  // the unoriented bounds (x, y, z)
  Eigen::Vector3f bounds_max = Eigen::Vector3f::Zero();
};

struct ReconstructionResult {
  PolarGrid polar_grid;          // occupied polar cells with their motion descriptors
  std::vector<int> cell_object;  // per polar_grid.cells: index into objects, -1 if not an object
  std::vector<int> point_object; // per augmented point: index into objects, -1 if none
  std::vector<Cuboid> objects;
};

// Orientation of one obstacle from the motion vectors within its unoriented bounds
// (section VIII.B): the largest peak of their circular histogram (eq. 20-21), valid when it
// is clear (min_motion_peak_points, min_motion_peak_fraction, min_moving_point_fraction)
// and faster than static_speed_mps.
struct MotionOrientation {
  bool valid = false;
  HistogramPeak peak;                // P_max
  std::vector<HistogramPeak> peaks;  // all peaks, heaviest first
  float votes = 0.0f;
  int points_in_bounds = 0;
};
MotionOrientation motion_orientation(const OrientationHistogram& histogram, int points_in_bounds,
                                     const ReconstructionConfig& config);

// The whole stage. config must pass validate().
ReconstructionResult reconstruct(const std::vector<AugmentedPoint>& points, const ReconstructionConfig& config);

}  // namespace pgt::recon
