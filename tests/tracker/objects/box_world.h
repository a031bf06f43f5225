#pragma once
// An analytical bird's-eye world for the object layer's tests: a box (a car's footprint) seen from
// the camera at the origin. Its visible sides (outward normal towards the camera) are sampled
// every `step_m`, and only the points inside the sensor's wedge and range are kept: exactly what a
// perfect sensor returns of it.
#include <array>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "tracker/objects/box_fit.h"
#include "tracker/objects/object_config.h"

namespace pgt::objects::test {

struct BoxWorld {
  Eigen::Vector2d centre;
  double heading_rad = 0;  // of the length axis
  double length_m = 4.5, width_m = 1.8;

  std::array<Eigen::Vector2d, 4> corners() const {
    const Eigen::Vector2d f(std::cos(heading_rad), std::sin(heading_rad)), s(-f.y(), f.x());
    const Eigen::Vector2d a = 0.5 * length_m * f, b = 0.5 * width_m * s;
    return {centre + a + b, centre - a + b, centre - a - b, centre + a - b};  // counter-clockwise
  }

  std::vector<Eigen::Vector2d> visible_points(const SensorView& view, double step_m = 0.05) const {
    std::vector<Eigen::Vector2d> out;
    const auto c = corners();
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector2d p = c[static_cast<std::size_t>(k)], q = c[static_cast<std::size_t>((k + 1) % 4)];
      const Eigen::Vector2d edge = q - p, outward(edge.y(), -edge.x());  // counter-clockwise: outward is right of the edge
      if (outward.dot(-0.5 * (p + q)) <= 0) continue;  // faces away from the camera
      const int n = static_cast<int>(std::ceil(edge.norm() / step_m));
      for (int i = 0; i <= n; ++i) {
        const Eigen::Vector2d x = p + edge * (static_cast<double>(i) / n);
        if (x.y() <= 0.1 || x.norm() > view.max_range_m) continue;
        const double t = x.x() / x.y();
        if (t < view.tan_left || t > view.tan_right) continue;
        out.push_back(x);
      }
    }
    return out;
  }
};

}  // namespace pgt::objects::test
