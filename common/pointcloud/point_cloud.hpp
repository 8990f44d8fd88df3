#pragma once
// Vendor-neutral XYZ point cloud and the sensor_msgs/PointCloud2 byte layout.
//
//   PointCloud2Layout msg = ...;              // copy the wire message's fields verbatim
//   Result<PointCloud> r = decodePointCloud2(msg);  // validates everything, never throws
//   if (!r.ok()) report(r.error);             // error names the offending field
//   const PointCloud& cloud = *r.cloud;
//
// No DDS or ROS headers: the bus layer copies the message fields into PointCloud2Layout.
// Units: metres, frame given by frame_id; invalid points are NaN (never dropped in an
// organized cloud so that pixel (u, v) stays at index v * width + u).

#include "common/core/result.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ece {

struct PointCloud {
  std::uint32_t width = 0;   // points per row (organized) or the point count (height == 1)
  std::uint32_t height = 0;  // rows; 1 for an unorganized cloud
  std::string frame_id;
  std::int64_t stamp_ns = 0;
  std::vector<Eigen::Vector3f> points;  // row-major, size width * height; NaN = invalid

  bool organized() const { return height > 1; }
  std::size_t size() const { return points.size(); }
  // Points with all three coordinates finite.
  std::size_t countFinite() const;
  const Eigen::Vector3f& at(std::uint32_t u, std::uint32_t v) const { return points[std::size_t(v) * width + u]; }
};

// sensor_msgs/PointField datatype codes (the values used on the wire).
enum class PointFieldType : std::uint8_t {
  kInt8 = 1,
  kUInt8 = 2,
  kInt16 = 3,
  kUInt16 = 4,
  kInt32 = 5,
  kUInt32 = 6,
  kFloat32 = 7,
  kFloat64 = 8
};
// Size in bytes of a datatype code, 0 for a code outside 1..8.
std::uint32_t pointFieldSize(std::uint8_t datatype);

struct PointField {
  std::string name;
  std::uint32_t offset = 0;
  std::uint8_t datatype = 0;  // PointFieldType code, 1..8
  std::uint32_t count = 1;
};

// Mirrors sensor_msgs/msg/PointCloud2 (Header split into frame_id + stamp_ns).
struct PointCloud2Layout {
  std::string frame_id;
  std::int64_t stamp_ns = 0;
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::vector<PointField> fields;
  bool is_bigendian = false;
  std::uint32_t point_step = 0;
  std::uint32_t row_step = 0;
  std::vector<std::uint8_t> data;
  bool is_dense = false;
};

struct DecodeLimits {
  std::uint64_t max_points = 50'000'000;  // refuse anything larger (memory / latency guard)
  bool reject_all_invalid = true;         // a cloud without a single finite point is an error
};

// Validates the layout (height/width, x/y/z fields present, float32/float64, count >= 1,
// offsets inside point_step, no overlapping xyz, row_step == width * point_step,
// data.size() == height * row_step, size limit) and converts to PointCloud.
// is_bigendian is honoured (bytes swapped when it differs from the host).
// The error names the field, e.g. "row_step = 10 ...".
Result<PointCloud> decodePointCloud2(const PointCloud2Layout& msg, const DecodeLimits& limits = {});

// The inverse: float32 x, y, z at offsets 0, 4, 8, point_step 16 (PCL's padded XYZ
// layout, which ROS tools display), little-endian host order, is_dense when no NaN.
PointCloud2Layout encodePointCloud2(const PointCloud& cloud);

}  // namespace ece
