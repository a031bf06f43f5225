// evaluation/cli/render_images.h: pgt render's files from one frame; the id image's format
// follows the largest key.
#include "evaluation/cli/render_images.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "tests/evaluation/test_files.h"

namespace pgt::eval {
namespace {

namespace fs = std::filesystem;

render::StereoFrame frame_with_ids(std::vector<std::uint32_t> ids) {
  render::StereoFrame f;
  f.width = static_cast<int>(ids.size());
  f.height = 1;
  f.left.assign(ids.size(), 10);
  f.right.assign(ids.size(), 20);
  f.depth.assign(ids.size(), 5.0f);
  f.ids = std::move(ids);
  return f;
}

TEST(RenderImages, SixteenBitPngWhileEveryKeyFits) {
  const RenderImages im = to_render_images(frame_with_ids({0, 7, 65535}));
  EXPECT_EQ(im.ids_name, "ids.png");
  ASSERT_EQ(im.ids.type(), CV_16UC1);
  EXPECT_EQ(im.ids.at<std::uint16_t>(0, 2), 65535);
}

// A key above 65535 (a large OSM city's buildings) used to refuse the frame; it is now a 32-bit
// TIFF that reads back exactly, and a stale ids.png of an earlier render is removed.
TEST(RenderImages, ThirtyTwoBitTiffForLargerKeysAndNoStaleIdImage) {
  const fs::path out = testing::scratch_dir("render_images", "wide");
  fs::create_directories(out);
  std::ofstream(out / "ids.png") << "an earlier render's";
  const RenderImages im = to_render_images(frame_with_ids({0, 65536, 2000000}));
  EXPECT_EQ(im.ids_name, "ids.tiff");
  write_render_images(out, im);
  EXPECT_FALSE(fs::exists(out / "ids.png"));
  const cv::Mat ids = cv::imread((out / "ids.tiff").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(ids.type(), CV_32SC1);
  EXPECT_EQ(ids.at<std::int32_t>(0, 0), 0);
  EXPECT_EQ(ids.at<std::int32_t>(0, 1), 65536);
  EXPECT_EQ(ids.at<std::int32_t>(0, 2), 2000000);
  for (const char* name : {"left.png", "right.png", "depth.tiff"}) EXPECT_TRUE(fs::exists(out / name)) << name;
  // Back to small keys: ids.png again, and the TIFF goes.
  write_render_images(out, to_render_images(frame_with_ids({1, 2, 3})));
  EXPECT_TRUE(fs::exists(out / "ids.png"));
  EXPECT_FALSE(fs::exists(out / "ids.tiff"));
  for (const auto& entry : fs::directory_iterator(out))
    EXPECT_NE(entry.path().filename().string().rfind(".tmp-", 0), 0u) << entry.path();
}

}  // namespace
}  // namespace pgt::eval
