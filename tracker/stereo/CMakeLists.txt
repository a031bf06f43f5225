# Stereo front end (paper section VI, reference [16]): SGBM disparity, ego-frame points, road
# fit, elevation map and the raw obstacle grid with the camera's field of view. OpenCV here only.
find_package(OpenCV REQUIRED COMPONENTS core imgproc calib3d)

add_library(tracker_stereo STATIC
  stereo_config.cpp
  disparity.cpp
  points.cpp
  road.cpp
  elevation_map.cpp
  front_end.cpp
)
target_include_directories(tracker_stereo PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(tracker_stereo SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(tracker_stereo PUBLIC tracker_grid opencv_core PRIVATE opencv_imgproc opencv_calib3d)
pgt_set_compiler_options(tracker_stereo)
