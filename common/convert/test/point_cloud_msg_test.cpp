#include "common/convert/point_cloud.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

TEST(PointCloudMsg, CloudSurvivesMessageRoundTrip) {
  ece::PointCloud cloud;
  cloud.width = 3;
  cloud.height = 2;
  cloud.frame_id = "camera_depth_optical_frame";
  cloud.stamp_ns = -1500000000;  // before the epoch: nanosec must stay in range
  for (int i = 0; i < 6; ++i) cloud.points.emplace_back(0.1f * i, -0.2f * i, i == 4 ? NAN : 1.0f + i);
  const auto msg = ece::convert::toMsg(ece::encodePointCloud2(cloud));
  EXPECT_EQ(msg.header().stamp().sec(), -2);
  EXPECT_EQ(msg.header().stamp().nanosec(), 500000000u);
  EXPECT_EQ(msg.row_step(), msg.width() * msg.point_step());
  auto copy = msg;
  const auto decoded = ece::decodePointCloud2(ece::convert::toLayout(std::move(copy)));
  ASSERT_TRUE(decoded) << decoded.error();
  EXPECT_EQ(decoded->stamp_ns, cloud.stamp_ns);
  EXPECT_EQ(decoded->frame_id, cloud.frame_id);
  ASSERT_EQ(decoded->points.size(), 6u);
  EXPECT_TRUE(std::isnan(decoded->points[4].z()));
  EXPECT_FLOAT_EQ(decoded->points[5].x(), 0.5f);
}

TEST(PointCloudMsg, InconsistentSizesAreReportedByTheDecoder) {
  ece::PointCloud cloud;
  cloud.width = 2;
  cloud.height = 1;
  cloud.points = {{0, 0, 1}, {0, 0, 1}};
  auto msg = ece::convert::toMsg(ece::encodePointCloud2(cloud));
  msg.row_step(msg.row_step() + 4);  // row_step != width * point_step
  const auto decoded = ece::decodePointCloud2(ece::convert::toLayout(std::move(msg)));
  ASSERT_FALSE(decoded);
  EXPECT_NE(decoded.error().find("row_step"), std::string::npos) << decoded.error();
}

TEST(DepthImageMsg, MillimetresAndMetresDecodeAndBadLayoutsAreNamed) {
  ece::msg::DepthImage m;
  m.encoding("16UC1");
  m.width(2);
  m.height(1);
  m.step(4);
  m.data({0xe8, 0x03, 0x00, 0x00});  // 1000 mm, 0 (no return)
  m.fx(500);
  m.fy(500);
  m.cx(1);
  m.cy(0.5);
  auto d = ece::convert::fromMsg(m);
  ASSERT_TRUE(d) << d.error();
  EXPECT_FLOAT_EQ(d->depth_m[0], 1.0f);
  EXPECT_TRUE(std::isnan(d->depth_m[1]));
  auto f = m;
  f.encoding("32FC1");
  f.step(8);
  const float z[2] = {0.75f, NAN};
  f.data().assign(reinterpret_cast<const std::uint8_t*>(z), reinterpret_cast<const std::uint8_t*>(z) + 8);
  auto df = ece::convert::fromMsg(f);
  ASSERT_TRUE(df) << df.error();
  EXPECT_FLOAT_EQ(df->depth_m[0], 0.75f);
  auto bad = m;
  bad.encoding("rgb8");
  EXPECT_NE(ece::convert::fromMsg(bad).error().find("encoding"), std::string::npos);
  bad = m;
  bad.step(3);
  EXPECT_NE(ece::convert::fromMsg(bad).error().find("step"), std::string::npos);
  bad = m;
  bad.data().pop_back();
  EXPECT_NE(ece::convert::fromMsg(bad).error().find("data"), std::string::npos);
  bad = m;
  bad.fx(NAN);
  EXPECT_NE(ece::convert::fromMsg(bad).error().find("fx"), std::string::npos);
}

}  // namespace
