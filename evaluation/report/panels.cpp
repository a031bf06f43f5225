#include "evaluation/report/panels.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "evaluation/io/text_tools.h"
#include "tracker/stereo/camera_model.h"

namespace pgt::eval {
namespace {

// Layout constants, pixels.
constexpr int kMargin = 12;
constexpr int kHeader = 28;      // frame / time line above the image
constexpr int kTitle = 20;       // grid panel titles
constexpr int kGap = 10;         // between panels
constexpr int kLegendWidth = 150;
constexpr double kNearClipM = 0.2;        // box edges are clipped in front of the camera
constexpr double kStaticSpeedMps = 0.5;   // slower is static, as the truth's rule (docs/outputs.md: moving)
constexpr double kRangeTickM = 10.0;      // distance lines on the grid panels

const cv::Scalar kBackground(255, 255, 255);
const cv::Scalar kText(30, 30, 30);
const cv::Scalar kMeasObstacle(255, 255, 255), kMeasFree(0, 0, 0), kMeasHidden(95, 95, 95);
const cv::Scalar kFreeHidden(185, 185, 185);
const cv::Scalar kEgoMarker(0, 170, 0);

bool has_measurement(const PanelInputs& in) { return !in.measurement.occupied.empty(); }
bool has_estimates(const PanelInputs& in) { return !in.estimates.occupancy.empty(); }

grid::GridGeometry panel_grid(const PanelInputs& in) {
  if (has_estimates(in)) return in.estimates.geometry;
  if (has_measurement(in)) return in.measurement.geometry;
  return grid::GridGeometry{};
}

cv::Size image_size(const PanelInputs& in) {
  if (!in.left.empty()) return in.left.size();
  return {in.camera.width, in.camera.height};
}

void check_inputs(const PanelInputs& in) {
  if (!in.left.empty() && in.left.type() != CV_8UC1 && in.left.type() != CV_8UC3)
    throw std::invalid_argument("make_panel: the left image must be CV_8UC1 or CV_8UC3");
  const grid::GridGeometry g = panel_grid(in);
  const auto n = static_cast<std::size_t>(g.cell_count());
  if (has_measurement(in)) {
    const auto& m = in.measurement;
    if (m.geometry.rows != g.rows || m.geometry.cols != g.cols)
      throw std::invalid_argument("make_panel: the measurement and estimate grids differ in size");
    if (m.occupied.size() != n || (!m.in_view.empty() && m.in_view.size() != n))
      throw std::invalid_argument("make_panel: measurement grid arrays do not match its geometry");
  }
  if (has_estimates(in) && (in.estimates.occupancy.size() != n || in.estimates.label.size() != n))
    throw std::invalid_argument("make_panel: cell estimate arrays do not match their geometry");
}

void put_text(cv::Mat& img, const std::string& text, cv::Point origin, double scale, const cv::Scalar& colour,
              int thickness = 1) {
  cv::putText(img, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

// The grid drawn one pixel per cell, far rows at the top, then scaled into `rect` of `canvas`.
template <typename CellColour>
void draw_grid(cv::Mat& canvas, const cv::Rect& rect, const grid::GridGeometry& g, CellColour colour) {
  cv::Mat cells(g.rows, g.cols, CV_8UC3);
  for (int row = 0; row < g.rows; ++row) {
    auto* out = cells.ptr<cv::Vec3b>(g.rows - 1 - row);
    for (int col = 0; col < g.cols; ++col) {
      const cv::Scalar c = colour(row * g.cols + col);
      out[col] = cv::Vec3b(static_cast<uchar>(c[0]), static_cast<uchar>(c[1]), static_cast<uchar>(c[2]));
    }
  }
  cv::Mat roi = canvas(rect);
  cv::resize(cells, roi, rect.size(), 0, 0, cv::INTER_NEAREST);
}

// Panel pixel of ego point (x, z) in grid panel `rect`.
cv::Point2d grid_pixel(const cv::Rect& rect, const grid::GridGeometry& g, double x_m, double z_m) {
  const double sx = static_cast<double>(rect.width) / g.cols, sz = static_cast<double>(rect.height) / g.rows;
  return {rect.x + (x_m - g.x_min_m) / g.cell_size_m * sx, rect.y + rect.height - (z_m - g.z_min_m) / g.cell_size_m * sz};
}

// Range lines every 10 m and the ego's position (x = 0 at the near edge).
void draw_grid_overlay(cv::Mat& canvas, const cv::Rect& rect, const grid::GridGeometry& g) {
  cv::Mat roi = canvas(rect);
  for (double z = std::ceil(g.z_min_m / kRangeTickM) * kRangeTickM; z < g.z_max_m(); z += kRangeTickM) {
    if (z <= g.z_min_m) continue;
    const int y = cvRound(grid_pixel(rect, g, 0, z).y) - rect.y;
    for (int x = 0; x < rect.width; x += 6) cv::line(roi, {x, y}, {std::min(x + 2, rect.width - 1), y}, {0, 140, 255});
    char label[16];
    std::snprintf(label, sizeof label, "%.0fm", z);
    put_text(roi, label, {2, y - 3}, 0.32, {0, 140, 255});
  }
  if (g.x_min_m < 0 && g.x_max_m() > 0) {
    const int x = cvRound(grid_pixel(rect, g, 0, g.z_min_m).x) - rect.x;
    const int y = rect.height - 1;
    const std::vector<cv::Point> marker = {{x, y - 8}, {x - 5, y}, {x + 5, y}};
    cv::fillConvexPoly(roi, marker, kEgoMarker, cv::LINE_AA);
  }
}

void draw_frame_rect(cv::Mat& canvas, const cv::Rect& rect) {
  cv::rectangle(canvas, {rect.x - 1, rect.y - 1, rect.width + 2, rect.height + 2}, {120, 120, 120}, 1);
}

void draw_missing(cv::Mat& canvas, const cv::Rect& rect, const std::string& what) {
  canvas(rect).setTo(cv::Scalar(235, 235, 235));
  put_text(canvas, "no " + what, {rect.x + 6, rect.y + rect.height / 2}, 0.4, kText);
}

// Motion class of a reconstructed cuboid with the grid's own rule (particle_grid.cpp).
grid::SpeedLabel cuboid_label(const recon::Cuboid& c) {
  if (!c.has_motion || c.speed_mps < kStaticSpeedMps) return grid::SpeedLabel::kStatic;
  const double a = c.orientation_deg * M_PI / 180.0;  // atan2(vz, vx)
  const double vx = std::cos(a), vz = std::sin(a);
  if (std::abs(vx) > std::abs(vz)) return grid::SpeedLabel::kLateral;
  return vz < 0 ? grid::SpeedLabel::kIncoming : grid::SpeedLabel::kOutgoing;
}

// Dark colours get a white halo, light ones a black halo, so every box reads on the image.
cv::Scalar halo_of(const cv::Scalar& c) {
  const double luminance = 0.114 * c[0] + 0.587 * c[1] + 0.299 * c[2];
  return luminance > 100 ? cv::Scalar(0, 0, 0) : cv::Scalar(255, 255, 255);
}

// The cuboids as 3-D boxes in the left image: 8 corners (footprint at bottom_y and top_y),
// 12 edges clipped at the near plane, projected with the rectified pinhole model.
void draw_cuboids_on_image(cv::Mat& image, const std::vector<recon::Cuboid>& cuboids, const stereo::StereoCamera& camera) {
  const Eigen::Isometry3f camera_from_ego = stereo::ego_from_left_camera(camera).inverse();
  const double f = camera.focal_px, cx = camera.principal_u(), cy = camera.principal_v();
  auto project = [&](const Eigen::Vector3f& p) {
    return cv::Point2d(cx + f * p.x() / p.z(), cy + f * p.y() / p.z());
  };
  for (const recon::Cuboid& c : cuboids) {
    std::array<Eigen::Vector3f, 8> corners;
    for (int k = 0; k < 4; ++k) {
      corners[k] = camera_from_ego * Eigen::Vector3f(c.corners_xz[k].x(), c.bottom_y, c.corners_xz[k].y());
      corners[k + 4] = camera_from_ego * Eigen::Vector3f(c.corners_xz[k].x(), c.top_y, c.corners_xz[k].y());
    }
    const cv::Scalar colour = label_colour(cuboid_label(c));
    const cv::Scalar halo = halo_of(colour);
    std::vector<std::pair<cv::Point, cv::Point>> edges;
    std::optional<cv::Point2d> label_at;
    for (int k = 0; k < 4; ++k) {
      const int n = (k + 1) % 4;
      for (const auto& [a, b] : {std::pair{k, n}, std::pair{k + 4, n + 4}, std::pair{k, k + 4}}) {
        Eigen::Vector3f p = corners[a], q = corners[b];
        if (p.z() < kNearClipM && q.z() < kNearClipM) continue;
        // Clip the edge where it crosses the near plane.
        if (p.z() < kNearClipM) p = q + (p - q) * ((q.z() - kNearClipM) / (q.z() - p.z()));
        if (q.z() < kNearClipM) q = p + (q - p) * ((p.z() - kNearClipM) / (p.z() - q.z()));
        const cv::Point2d pp = project(p), qp = project(q);
        // Far outside the image the points would overflow int: skip such edges.
        if (std::abs(pp.x) > 1e5 || std::abs(pp.y) > 1e5 || std::abs(qp.x) > 1e5 || std::abs(qp.y) > 1e5) continue;
        edges.emplace_back(cv::Point(cvRound(pp.x), cvRound(pp.y)), cv::Point(cvRound(qp.x), cvRound(qp.y)));
        for (const int idx : {a, b}) {
          if (idx < 4 || corners[idx].z() < kNearClipM) continue;
          const cv::Point2d top = project(corners[idx]);
          if (!label_at || top.y < label_at->y || (top.y == label_at->y && top.x < label_at->x)) label_at = top;
        }
      }
    }
    for (const auto& [p, q] : edges) cv::line(image, p, q, halo, 3, cv::LINE_AA);
    for (const auto& [p, q] : edges) cv::line(image, p, q, colour, 1, cv::LINE_AA);
    if (c.has_motion && label_at) {
      char text[24];
      std::snprintf(text, sizeof text, "%.0f km/h", c.speed_mps * 3.6);
      const cv::Point at(cvRound(label_at->x), cvRound(label_at->y) - 4);
      put_text(image, text, at, 0.4, halo, 3);
      put_text(image, text, at, 0.4, colour, 1);
    }
  }
}

void draw_cuboid_footprints(cv::Mat& canvas, const cv::Rect& rect, const grid::GridGeometry& g,
                            const std::vector<recon::Cuboid>& cuboids) {
  cv::Mat roi = canvas(rect);
  for (const recon::Cuboid& c : cuboids) {
    std::vector<cv::Point> polygon;
    for (const auto& corner : c.corners_xz) {
      const cv::Point2d p = grid_pixel(rect, g, corner.x(), corner.y());
      if (std::abs(p.x) > 1e5 || std::abs(p.y) > 1e5) break;
      polygon.emplace_back(cvRound(p.x) - rect.x, cvRound(p.y) - rect.y);
    }
    if (polygon.size() != 4) continue;
    const cv::Scalar colour = label_colour(cuboid_label(c));
    cv::polylines(roi, polygon, true, halo_of(colour), 3, cv::LINE_AA);
    cv::polylines(roi, polygon, true, colour, 1, cv::LINE_AA);
  }
}

const cv::Scalar kTrackColour(189, 103, 148);  // BGR purple, as the track's line in speed_<id>.png

std::string track_text(const objects::Track& t) {
  char text[48];
  std::snprintf(text, sizeof text, "#%d %.0f km/h", t.id, t.speed_mps() * 3.6);
  return text;
}

// Reported tracks on a bird's-eye panel: box, velocity arrow over 0.5 s, id and speed.
void draw_track_boxes(cv::Mat& canvas, const cv::Rect& rect, const grid::GridGeometry& g,
                      const std::vector<objects::Track>& tracks) {
  cv::Mat roi = canvas(rect);
  auto pixel = [&](const Eigen::Vector2d& p) {
    const cv::Point2d q = grid_pixel(rect, g, p.x(), p.y());
    return cv::Point(cvRound(std::clamp(q.x, -1e4, 1e4)) - rect.x, cvRound(std::clamp(q.y, -1e4, 1e4)) - rect.y);
  };
  for (const objects::Track& t : tracks) {
    if (!t.reported()) continue;
    std::vector<cv::Point> polygon;
    for (const Eigen::Vector2d& c : t.corners()) polygon.push_back(pixel(c));
    const int thickness = t.status == objects::TrackStatus::kCoasting ? 1 : 2;
    cv::polylines(roi, polygon, true, kTrackColour, thickness, cv::LINE_AA);
    const cv::Point from = pixel(t.position()), to = pixel(t.position() + 0.5 * t.velocity());
    if (from != to) cv::arrowedLine(roi, from, to, kTrackColour, 1, cv::LINE_AA, 0, 0.2);
    put_text(roi, track_text(t), from + cv::Point(4, -4), 0.35, kTrackColour);
  }
}

// Reported tracks named on the camera image, at their box centre on the road.
void draw_track_names(cv::Mat& image, const std::vector<objects::Track>& tracks, const stereo::StereoCamera& camera) {
  const Eigen::Isometry3f camera_from_ego = stereo::ego_from_left_camera(camera).inverse();
  for (const objects::Track& t : tracks) {
    if (!t.reported()) continue;
    const Eigen::Vector3f p = camera_from_ego * Eigen::Vector3f(static_cast<float>(t.position().x()), 0.0f,
                                                                static_cast<float>(t.position().y()));
    if (p.z() < 1.0f) continue;
    const double u = camera.principal_u() + camera.focal_px * p.x() / p.z();
    const double v = camera.principal_v() + camera.focal_px * p.y() / p.z();
    if (u < 0 || v < 0 || u >= image.cols || v >= image.rows) continue;
    put_text(image, track_text(t), {cvRound(u), cvRound(v)}, 0.4, kTrackColour);
  }
}

void swatch(cv::Mat& canvas, cv::Point at, const cv::Scalar& colour, const std::string& text) {
  cv::rectangle(canvas, {at.x, at.y - 9, 12, 12}, colour, cv::FILLED);
  cv::rectangle(canvas, {at.x, at.y - 9, 12, 12}, {120, 120, 120}, 1);
  put_text(canvas, text, {at.x + 18, at.y + 1}, 0.4, kText);
}

void draw_legend(cv::Mat& canvas, cv::Point at) {
  int y = at.y;
  put_text(canvas, "speed labels", {at.x, y}, 0.42, kText);
  y += 20;
  swatch(canvas, {at.x, y}, label_colour(grid::SpeedLabel::kStatic), "static");
  swatch(canvas, {at.x, y += 18}, label_colour(grid::SpeedLabel::kIncoming), "incoming");
  swatch(canvas, {at.x, y += 18}, label_colour(grid::SpeedLabel::kOutgoing), "outgoing");
  swatch(canvas, {at.x, y += 18}, label_colour(grid::SpeedLabel::kLateral), "lateral");
  swatch(canvas, {at.x, y += 18}, label_colour(grid::SpeedLabel::kFree), "free");
  swatch(canvas, {at.x, y += 18}, kFreeHidden, "free, not in view");
  put_text(canvas, "boxes: cuboid motion", {at.x, y += 20}, 0.36, kText);
  put_text(canvas, "purple: object tracks", {at.x, y += 16}, 0.36, kTrackColour);
  y += 30;
  put_text(canvas, "measurement", {at.x, y}, 0.42, kText);
  y += 20;
  swatch(canvas, {at.x, y}, kMeasObstacle, "obstacle cell");
  swatch(canvas, {at.x, y += 18}, kMeasFree, "free, in view");
  swatch(canvas, {at.x, y += 18}, kMeasHidden, "not in view");
  y += 30;
  put_text(canvas, "occupancy", {at.x, y}, 0.42, kText);
  y += 10;
  const int bar_w = 110;
  for (int i = 0; i < bar_w; ++i) {
    const double v = 255.0 * i / (bar_w - 1);
    cv::line(canvas, {at.x + i, y}, {at.x + i, y + 10}, cv::Scalar(v, v, v));
  }
  cv::rectangle(canvas, {at.x - 1, y - 1, bar_w + 2, 12}, {120, 120, 120}, 1);
  put_text(canvas, "0", {at.x, y + 24}, 0.36, kText);
  put_text(canvas, "1", {at.x + bar_w - 8, y + 24}, 0.36, kText);
  y += 44;
  cv::fillConvexPoly(canvas, std::vector<cv::Point>{{at.x + 6, y - 9}, {at.x + 1, y + 1}, {at.x + 11, y + 1}}, kEgoMarker,
                     cv::LINE_AA);
  put_text(canvas, "ego (x = 0)", {at.x + 18, y + 1}, 0.4, kText);
  put_text(canvas, "dashed: range (m)", {at.x, y += 20}, 0.36, {0, 140, 255});
}

}  // namespace

cv::Scalar label_colour(grid::SpeedLabel label) {
  switch (label) {
    case grid::SpeedLabel::kStatic: return {0, 0, 0};
    case grid::SpeedLabel::kIncoming: return {0, 0, 255};
    case grid::SpeedLabel::kOutgoing: return {255, 0, 0};
    case grid::SpeedLabel::kLateral: return {0, 255, 255};
    case grid::SpeedLabel::kFree: break;
  }
  return {225, 225, 225};
}

PanelLayout panel_layout(const PanelInputs& inputs) {
  const grid::GridGeometry g = panel_grid(inputs);
  const cv::Size image = image_size(inputs);
  PanelLayout l;
  l.grid_rows = g.rows;
  l.grid_cols = g.cols;
  // Grid panels as tall as the camera image (1.2 px per 0.1 m cell at 480 rows), square cells.
  l.cell_px = std::max(1.0, static_cast<double>(image.height) / g.rows);
  const int gw = std::max(1, static_cast<int>(std::lround(g.cols * l.cell_px)));
  const int gh = std::max(1, static_cast<int>(std::lround(g.rows * l.cell_px)));
  const int bottom_width = 3 * gw + 3 * kGap + kLegendWidth;
  const int content_width = std::max(image.width, bottom_width);
  int width = content_width + 2 * kMargin;
  l.image = {kMargin + (content_width - image.width) / 2, kMargin + kHeader, image.width, image.height};
  const int grid_top = l.image.y + image.height + kGap + kTitle;
  const int grid_left = kMargin + (content_width - bottom_width) / 2;
  l.measurement = {grid_left, grid_top, gw, gh};
  l.occupancy = {grid_left + gw + kGap, grid_top, gw, gh};
  l.labels = {grid_left + 2 * (gw + kGap), grid_top, gw, gh};
  int height = grid_top + std::max(gh, 330) + kMargin;  // the legend needs ~330 px
  l.size = {width + width % 2, height + height % 2};
  return l;
}

cv::Point cell_centre(const PanelLayout& layout, const cv::Rect& rect, int row, int col) {
  const double sx = static_cast<double>(rect.width) / layout.grid_cols;
  const double sz = static_cast<double>(rect.height) / layout.grid_rows;
  return {rect.x + static_cast<int>((col + 0.5) * sx), rect.y + static_cast<int>((layout.grid_rows - 1 - row + 0.5) * sz)};
}

cv::Mat make_panel(const PanelInputs& in) {
  check_inputs(in);
  const PanelLayout l = panel_layout(in);
  const grid::GridGeometry g = panel_grid(in);
  cv::Mat canvas(l.size, CV_8UC3, kBackground);

  char header[96];
  std::snprintf(header, sizeof header, "frame %d   t = %.2f s", in.frame, in.time_s);
  put_text(canvas, header, {l.image.x, kMargin + kHeader - 9}, 0.55, kText, 1);

  // Top: the camera image with the cuboids.
  if (!in.left.empty()) {
    cv::Mat roi = canvas(l.image);
    if (in.left.type() == CV_8UC1) cv::cvtColor(in.left, roi, cv::COLOR_GRAY2BGR);
    else in.left.copyTo(roi);
    draw_cuboids_on_image(roi, in.cuboids, in.camera);
    draw_track_names(roi, in.tracks, in.camera);
  } else {
    draw_missing(canvas, l.image, "camera image");
  }
  draw_frame_rect(canvas, l.image);

  // Bottom: measurement, occupancy, speed labels.
  const grid::MeasurementGrid& m = in.measurement;
  const bool measured = has_measurement(in);
  auto hidden = [&](int i) { return measured && !m.in_view.empty() && m.in_view[static_cast<std::size_t>(i)] == 0; };
  if (measured) {
    draw_grid(canvas, l.measurement, g, [&](int i) {
      if (m.occupied[static_cast<std::size_t>(i)]) return kMeasObstacle;
      return hidden(i) ? kMeasHidden : kMeasFree;
    });
  } else {
    draw_missing(canvas, l.measurement, "measurement");
  }
  if (has_estimates(in)) {
    const grid::CellEstimates& e = in.estimates;
    draw_grid(canvas, l.occupancy, g, [&](int i) {
      const double v = 255.0 * std::clamp(static_cast<double>(e.occupancy[static_cast<std::size_t>(i)]), 0.0, 1.0);
      return cv::Scalar(v, v, v);
    });
    draw_grid(canvas, l.labels, g, [&](int i) {
      const grid::SpeedLabel label = e.label[static_cast<std::size_t>(i)];
      if (label == grid::SpeedLabel::kFree && hidden(i)) return kFreeHidden;
      return label_colour(label);
    });
    draw_cuboid_footprints(canvas, l.labels, g, in.cuboids);
    draw_track_boxes(canvas, l.occupancy, g, in.tracks);
  } else {
    draw_missing(canvas, l.occupancy, "estimates");
    draw_missing(canvas, l.labels, "estimates");
  }
  const std::pair<const cv::Rect*, const char*> titled[] = {
      {&l.measurement, "measurement"}, {&l.occupancy, "occupancy"}, {&l.labels, "speed labels"}};
  for (const auto& [rect, title] : titled) {
    put_text(canvas, title, {rect->x, rect->y - 6}, 0.42, kText);
    draw_grid_overlay(canvas, *rect, g);
    draw_frame_rect(canvas, *rect);
  }
  draw_legend(canvas, {l.labels.x + l.labels.width + kGap + 4, l.labels.y + 4});
  return canvas;
}

void write_image(const std::filesystem::path& file, const cv::Mat& image) {
  std::vector<unsigned char> bytes;
  bool ok = false;
  try {
    ok = cv::imencode(file.extension().string(), image, bytes);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(file.string() + ": cannot encode the image as " + file.extension().string());
  write_text_file(file, std::string(bytes.begin(), bytes.end()));
}

}  // namespace pgt::eval
