#pragma once
// The paper's Fig. 10 panel for one frame: top, the left camera image with the reconstructed
// cuboids drawn as projected 3-D boxes; bottom, three bird's-eye grid panels side by side (far
// range at the top, x to the right): the raw measurement, the occupancy probability and the
// speed labels (black static, red incoming, blue outgoing, yellow lateral). The object layer's
// reported tracks are drawn on the occupancy panel (box, id and speed, a velocity arrow of 0.5 s)
// and named on the camera image.
#include <filesystem>
#include <vector>

#include <opencv2/core.hpp>

#include "tracker/grid/cell_estimates.h"
#include "tracker/grid/measurement.h"
#include "tracker/objects/object_tracker.h"
#include "tracker/reconstruction/reconstruction.h"
#include "tracker/stereo/stereo_config.h"

namespace pgt::eval {

// Everything one panel shows, by value (the image: a cv::Mat header sharing its pixels) or by
// reference. An empty image, or a grid without cells (no occupied or occupancy array), draws an
// empty, labelled area instead.
struct PanelInputs {
  cv::Mat left;                               // CV_8UC1 (or CV_8UC3 BGR) left camera image
  const grid::MeasurementGrid& measurement;   // raw obstacle cells and in_view
  const grid::CellEstimates& estimates;       // occupancy and speed labels
  const std::vector<recon::Cuboid>& cuboids;  // ego frame
  const std::vector<objects::Track>& tracks;  // ego frame; the reported ones are drawn
  stereo::StereoCamera camera;                // projects ego-frame points into `left`
  int frame = 0;
  double time_s = 0;
};

// Where make_panel puts things, in panel pixels. A grid cell (row, col) covers
// x = rect.x + col * cell_px .. + cell_px, y = rect.y + (rows - 1 - row) * cell_px .. + cell_px
// of each grid rect (row 0, nearest, at the bottom).
struct PanelLayout {
  cv::Size size;                 // whole panel, even width and height (H.264 friendly)
  cv::Rect image;                // the camera image
  cv::Rect measurement, occupancy, labels;  // the three grid panels
  double cell_px = 1;            // pixels per grid cell, both axes (keeps the grid's aspect)
  int grid_rows = 0, grid_cols = 0;
};

// The layout for these inputs: the grid panels share the camera image's width (at least
// 1 px per cell); the grid comes from the estimates, else the measurement, else the default.
PanelLayout panel_layout(const PanelInputs& inputs);

// Pixel centre of grid cell (row, col) inside `rect` of `layout`.
cv::Point cell_centre(const PanelLayout& layout, const cv::Rect& rect, int row, int col);

// BGR colour of a speed label (Fig. 10): free light grey, static black, incoming red,
// outgoing blue, lateral yellow.
cv::Scalar label_colour(grid::SpeedLabel label);

// The panel image, CV_8UC3 BGR of panel_layout(inputs).size. Deterministic. Throws
// std::invalid_argument when the image or the grids have a type or size that does not fit.
cv::Mat make_panel(const PanelInputs& inputs);

// Writes an image (format from the file's extension: .png, .tiff, ...) through a temporary file
// and a rename; encoded in memory first, so a full disk is one clear error (std::runtime_error
// naming the file), never a library's message on stderr and a truncated file.
void write_image(const std::filesystem::path& file, const cv::Mat& image);

}  // namespace pgt::eval
