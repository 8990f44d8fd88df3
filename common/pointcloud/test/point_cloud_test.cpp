#include "common/pointcloud/point_cloud.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace ece {
namespace {

PointCloud makeGrid(std::uint32_t w, std::uint32_t h) {
  PointCloud c;
  c.width = w;
  c.height = h;
  c.frame_id = "camera";
  c.stamp_ns = 42;
  for (std::uint32_t v = 0; v < h; ++v)
    for (std::uint32_t u = 0; u < w; ++u) c.points.emplace_back(0.01f * u, 0.02f * v, 1.0f + 0.001f * (u + v));
  return c;
}

bool contains(const std::string& s, const std::string& sub) { return s.find(sub) != std::string::npos; }

TEST(PointCloud2, RoundTripOrganized) {
  PointCloud c = makeGrid(4, 3);
  c.points[5] = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
  const PointCloud2Layout m = encodePointCloud2(c);
  EXPECT_EQ(m.point_step, 16u);
  EXPECT_EQ(m.row_step, 64u);
  EXPECT_FALSE(m.is_dense);
  const auto r = decodePointCloud2(m);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->width, 4u);
  EXPECT_EQ(r->height, 3u);
  EXPECT_TRUE(r->organized());
  EXPECT_EQ(r->frame_id, "camera");
  EXPECT_EQ(r->stamp_ns, 42);
  EXPECT_EQ(r->countFinite(), 11u);
  EXPECT_FALSE(r->points[5].allFinite());
  EXPECT_EQ(r->at(3, 2), c.at(3, 2));
}

// A ROS 2 XYZRGB layout from a depth camera driver: float64 coordinates in a different
// order, big-endian, extra fields.
TEST(PointCloud2, DecodesFloat64BigEndianWithExtraFields) {
  PointCloud2Layout m;
  m.height = 1;
  m.width = 2;
  m.point_step = 32;
  m.row_step = 64;
  m.is_bigendian = true;
  m.fields = {{"rgb", 0, 7, 1}, {"z", 8, 8, 1}, {"x", 16, 8, 1}, {"y", 24, 8, 1}};
  m.data.assign(64, 0);
  auto putBE = [&](std::size_t at, double v) {
    std::uint8_t b[8];
    std::memcpy(b, &v, 8);
    for (int i = 0; i < 8; ++i) m.data[at + i] = b[7 - i];  // host is little-endian
  };
  putBE(8, 3.0);
  putBE(16, 1.0);
  putBE(24, 2.0);
  putBE(32 + 8, 6.0);
  putBE(32 + 16, 4.0);
  putBE(32 + 24, 5.0);
  const auto r = decodePointCloud2(m);
  ASSERT_TRUE(r) << r.error();
  EXPECT_FALSE(r->organized());
  EXPECT_EQ(r->points[0], Eigen::Vector3f(1, 2, 3));
  EXPECT_EQ(r->points[1], Eigen::Vector3f(4, 5, 6));
}

TEST(PointCloud2, EmptyCloudIsAnError) {
  PointCloud2Layout m = encodePointCloud2(makeGrid(2, 2));
  m.width = 0;
  m.row_step = 0;
  m.data.clear();
  const auto r = decodePointCloud2(m);
  EXPECT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "empty cloud")) << r.error();
}

TEST(PointCloud2, AllNaNIsAnError) {
  PointCloud c = makeGrid(3, 2);
  for (auto& p : c.points) p.setConstant(std::numeric_limits<float>::quiet_NaN());
  const auto r = decodePointCloud2(encodePointCloud2(c));
  EXPECT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "all 6 points are NaN")) << r.error();
  DecodeLimits lenient;
  lenient.reject_all_invalid = false;
  EXPECT_TRUE(static_cast<bool>(decodePointCloud2(encodePointCloud2(c), lenient)));
}

TEST(PointCloud2, InfIsTreatedAsInvalid) {
  PointCloud c = makeGrid(2, 1);
  c.points[0].x() = std::numeric_limits<float>::infinity();
  const auto r = decodePointCloud2(encodePointCloud2(c));
  ASSERT_TRUE(r) << r.error();
  EXPECT_TRUE(std::isnan(r->points[0].y()));
  EXPECT_EQ(r->countFinite(), 1u);
}

TEST(PointCloud2, MissingFieldIsNamed) {
  PointCloud2Layout m = encodePointCloud2(makeGrid(2, 2));
  m.fields.erase(m.fields.begin() + 1);  // drop y
  const auto r = decodePointCloud2(m);
  EXPECT_FALSE(r);
  EXPECT_EQ(r.error(), "fields has no 'y' field");
}

TEST(PointCloud2, FieldBeyondPointStep) {
  PointCloud2Layout m = encodePointCloud2(makeGrid(2, 2));
  m.fields[2].offset = 14;  // z would end at byte 18 > 16
  const auto r = decodePointCloud2(m);
  EXPECT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "fields[2] ('z') ends at byte 18, beyond point_step = 16")) << r.error();
}

TEST(PointCloud2, WrongPointStep) {
  PointCloud2Layout m = encodePointCloud2(makeGrid(2, 2));
  m.point_step = 8;  // smaller than the xyz fields; row_step/data now disagree as well
  const auto r = decodePointCloud2(m);
  EXPECT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "beyond point_step = 8")) << r.error();
  m.point_step = 0;
  EXPECT_EQ(decodePointCloud2(m).error(), "point_step = 0");
}

TEST(PointCloud2, OverlappingFields) {
  PointCloud2Layout m = encodePointCloud2(makeGrid(2, 2));
  m.fields[1].offset = 2;
  const auto r = decodePointCloud2(m);
  EXPECT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "overlap")) << r.error();
}

TEST(PointCloud2, NonFloatCoordinates) {
  PointCloud2Layout m = encodePointCloud2(makeGrid(2, 2));
  m.fields[0].datatype = 5;  // INT32
  const auto r = decodePointCloud2(m);
  EXPECT_FALSE(r);
  EXPECT_TRUE(contains(r.error(), "field 'x' has datatype 5")) << r.error();
  m.fields[0].datatype = 9;
  EXPECT_TRUE(contains(decodePointCloud2(m).error(), "fields[0] ('x').datatype = 9")) << decodePointCloud2(m).error();
}

TEST(PointCloud2, RowStepMismatch) {
  PointCloud2Layout m = encodePointCloud2(makeGrid(4, 2));
  m.row_step = 60;
  const auto r = decodePointCloud2(m);
  EXPECT_FALSE(r);
  EXPECT_EQ(r.error(), "row_step = 60 but width * point_step = 64");
}

TEST(PointCloud2, DataSizeMismatch) {
  PointCloud2Layout m = encodePointCloud2(makeGrid(4, 2));
  m.data.pop_back();
  const auto r = decodePointCloud2(m);
  EXPECT_FALSE(r);
  EXPECT_EQ(r.error(), "data has 127 bytes but height * row_step = 128");
}

// 50 M points: the header alone is rejected before any allocation proportional to it.
TEST(PointCloud2, TooManyPoints) {
  PointCloud2Layout m;
  m.width = 10'000;
  m.height = 5'001;
  m.point_step = 16;
  m.row_step = 160'000;
  m.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}};
  const auto r = decodePointCloud2(m);
  EXPECT_FALSE(r);
  EXPECT_EQ(r.error(), "width * height = 50010000 points exceeds the limit of 50000000");
  DecodeLimits small;
  small.max_points = 3;
  EXPECT_FALSE(static_cast<bool>(decodePointCloud2(encodePointCloud2(makeGrid(2, 2)), small)));
}

TEST(PointCloud2, DuplicateField) {
  PointCloud2Layout m = encodePointCloud2(makeGrid(2, 2));
  m.fields.push_back({"x", 12, 7, 1});
  EXPECT_TRUE(contains(decodePointCloud2(m).error(), "appears twice")) << decodePointCloud2(m).error();
}

}  // namespace
}  // namespace ece
