#pragma once
// Depth images (OpenCV): 16-bit PNG in millimetres or 32-bit float in metres, with pinhole
// intrinsics, to an organized ece::PointCloud in the camera's optical frame.

#include "common/pointcloud/point_cloud.hpp"

#include <string>

namespace ece::perception {

struct PinholeIntrinsics {
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
};

struct DepthFilter {
  double min_m = 0.1, max_m = 4.0;  // outside: invalid
  int median_kernel = 0;            // 0 = off, else 3 or 5 (cv::medianBlur on the depth)
};

// Reads a 16UC1 (mm) PNG or a 32FC1 (m) image (TIFF/EXR/...); 0 and non-finite = invalid.
// Throws std::runtime_error naming the file and the problem (missing, a directory, wrong
// type, unreadable).
ece::PointCloud loadDepthImage(const std::string& path, const PinholeIntrinsics& K, const DepthFilter& filter = {},
                               const std::string& frame_id = "camera_depth_optical_frame");

// Same from memory: `depth_m` row-major metres (NaN/0 invalid).
ece::PointCloud depthToCloud(const float* depth_m, int width, int height, const PinholeIntrinsics& K,
                             const DepthFilter& filter = {},
                             const std::string& frame_id = "camera_depth_optical_frame");

// Writes a 16-bit millimetre PNG (0 = invalid), the format loadDepthImage reads.
void saveDepthPng(const std::string& path, const float* depth_m, int width, int height);

}  // namespace ece::perception
