#pragma once
// The files of `pgt render`: one rendered frame as left.png, right.png (8-bit grey), depth.tiff
// (32-bit float metres, inf where sky) and the id image. The id image is ids.png (16-bit) when
// every key of the frame fits 16 bits, else ids.tiff (32-bit signed integers): a large OSM city's
// buildings and POIs can take keys above 65535 (docs/scenery.md).
#include <filesystem>
#include <string>

#include <opencv2/core.hpp>

#include "render/stereo_renderer.h"

namespace pgt::eval {

struct RenderImages {
  cv::Mat left, right, depth, ids;
  std::string ids_name;  // "ids.png" or "ids.tiff"
};

RenderImages to_render_images(const render::StereoFrame& frame);

// Writes the four files under hidden temporary names, then renames them all, and removes the id
// image of the other format left by an earlier render into the same folder: a failure leaves no
// file that looks complete, and the folder never holds two id images of different frames.
void write_render_images(const std::filesystem::path& out, const RenderImages& images);

}  // namespace pgt::eval
