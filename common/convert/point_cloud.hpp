#pragma once
// ece::msg::PointCloud (PointCloud2 layout) <-> the plain layout that common/pointcloud
// decodes and validates. The layout carries the bytes unchanged: validation of point_step,
// row_step, fields etc. is decodePointCloud2's job, so a bad cloud is reported by it with
// the field named.
#include "common/pointcloud/point_cloud.hpp"

#include "common/convert/convert.hpp"

#include <ece/msg/Common.h>

#include <vector>

namespace ece::convert {

// A depth image in metres (NaN = no return), row-major, with its pinhole intrinsics [px].
struct DepthMetres {
  std::string frame_id;
  std::int64_t stamp_ns = 0;
  int width = 0, height = 0;
  std::vector<float> depth_m;
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// Checks the layout ("16UC1" millimetres or "32FC1" metres, step, data size, finite
// positive focal lengths) and converts to metres; 0 and non-finite depths become NaN.
Result<DepthMetres> fromMsg(const ece::msg::DepthImage& msg);

// Moves the (possibly large) data buffer out of `msg`.
ece::PointCloud2Layout toLayout(ece::msg::PointCloud&& msg);
ece::msg::PointCloud toMsg(const ece::PointCloud2Layout& layout);

}  // namespace ece::convert
