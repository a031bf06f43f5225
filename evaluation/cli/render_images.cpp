#include "evaluation/cli/render_images.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "evaluation/report/panels.h"

namespace pgt::eval {
namespace fs = std::filesystem;

RenderImages to_render_images(const render::StereoFrame& f) {
  RenderImages im;
  const int w = f.width, h = f.height;
  im.left = cv::Mat(h, w, CV_8UC1, const_cast<std::uint8_t*>(f.left.data())).clone();
  im.right = cv::Mat(h, w, CV_8UC1, const_cast<std::uint8_t*>(f.right.data())).clone();
  im.depth = cv::Mat(h, w, CV_32FC1, const_cast<float*>(f.depth.data())).clone();
  const std::uint32_t largest = f.ids.empty() ? 0u : *std::max_element(f.ids.begin(), f.ids.end());
  if (largest > static_cast<std::uint32_t>(std::numeric_limits<std::int32_t>::max()))
    throw std::runtime_error("actor key " + std::to_string(largest) + " does not fit a 32-bit id image");
  const bool wide = largest > 0xFFFFu;
  im.ids_name = wide ? "ids.tiff" : "ids.png";
  // Every key is at most INT32_MAX, so the words read as int32 are the keys themselves.
  cv::Mat(h, w, CV_32SC1, const_cast<std::uint32_t*>(f.ids.data())).convertTo(im.ids, wide ? CV_32S : CV_16U);
  return im;
}

void write_render_images(const fs::path& out, const RenderImages& im) {
  const std::pair<std::string, const cv::Mat*> files[] = {
      {"left.png", &im.left}, {"right.png", &im.right}, {"depth.tiff", &im.depth}, {im.ids_name, &im.ids}};
  std::vector<std::pair<fs::path, fs::path>> written;  // (temporary, final)
  try {
    for (const auto& [name, image] : files) {
      const fs::path final_path = out / name;
      const fs::path tmp = out / (".tmp-" + name);
      written.emplace_back(tmp, final_path);
      write_image(tmp, *image);
    }
    for (const auto& [tmp, final_path] : written) fs::rename(tmp, final_path);
  } catch (...) {
    std::error_code ignored;
    for (const auto& [tmp, final_path] : written) fs::remove(tmp, ignored);
    throw;
  }
  fs::remove(out / (im.ids_name == "ids.png" ? "ids.tiff" : "ids.png"));
}

}  // namespace pgt::eval
