#pragma once
// ece::msg::PointCloud (PointCloud2 layout) <-> the plain layout that common/pointcloud
// decodes and validates. The layout carries the bytes unchanged: validation of point_step,
// row_step, fields etc. is decodePointCloud2's job, so a bad cloud is reported by it with
// the field named.
#include "common/pointcloud/point_cloud.hpp"

#include <ece/msg/Common.h>

namespace ece::convert {

// Moves the (possibly large) data buffer out of `msg`.
ece::PointCloud2Layout toLayout(ece::msg::PointCloud&& msg);
ece::msg::PointCloud toMsg(const ece::PointCloud2Layout& layout);

}  // namespace ece::convert
