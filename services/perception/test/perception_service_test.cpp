// The real perception process (built for one vendor) fed by a client of the other vendor:
// bad clouds are reported on ece/health with the reason and the process keeps serving; a
// good cloud of the simulated bin becomes an ECE graph on ece/ece_graph.
#include "common/bus/bus.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/render/depth_camera.hpp"
#include "common/render/scene.hpp"
#include "tests/support/child_process.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <thread>

using namespace std::chrono_literals;
namespace bus = ece::bus;

namespace {

class PerceptionService : public ::testing::Test {
 protected:
  void SetUp() override {
    static int next_offset = 0;  // a domain of its own per test: no leftovers from the previous one
    const std::string domain = std::to_string(ECE_DOMAIN_BASE + next_offset++);
    setenv("ECE_DOMAIN_ID", domain.c_str(), 1);
    service_ = std::make_unique<ece::test::ChildProcess>(
        // The bin's good, as a cell configures it: the pile's cardinality needs its size.
        ECE_SERVICE_BIN, std::vector<std::string>{"--set", "objects.object_type=tennis_ball_60g"},
        std::vector<std::string>{"ECE_DOMAIN_ID=" + domain},
        std::string(ECE_BINARY_DIR) + "/perception_service_test_" + domain + ".log");
    bus::ParticipantOptions o;
    o.name = "perception-test";
    participant_ = bus::createParticipant(o);
    camera_ = std::make_unique<bus::Publisher<ece::msg::PointCloud>>(*participant_, bus::topics::kPoints);
    health_ = std::make_unique<bus::Subscriber<ece::msg::Health>>(*participant_, bus::topics::kHealth);
    graphs_ = std::make_unique<bus::Subscriber<ece::msg::EceGraph>>(*participant_, bus::topics::kEceGraph);
    ASSERT_TRUE(camera_->waitForSubscribers(1, 15s)) << "perception did not subscribe to ece/points";
  }

  // Publishes (best effort, so repeated) until perception reports an error on health that
  // contains `needle`; returns "source: message" or "". Health is rate-limited per source, so
  // the reason may come inside a summary ("N more reports ...; first: <reason>").
  std::string healthAfter(const ece::msg::PointCloud& cloud, const std::string& needle) {
    for (int i = 0; i < 30; ++i) {
      camera_->publish(cloud);
      const auto until = std::chrono::steady_clock::now() + 500ms;
      while (auto h = health_->takeFor(
                 std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now()))) {
        if (h->level() == ece::msg::HEALTH_ERROR && h->message().find(needle) != std::string::npos) {
          return h->source() + ": " + h->message();
        }
        if (std::chrono::steady_clock::now() >= until) break;
      }
    }
    return "";
  }

  static ece::msg::PointCloud binCloud() {
    return ece::convert::toMsg(ece::encodePointCloud2(ece::render::renderCloud(ece::render::defaultBinScene())));
  }

  std::unique_ptr<ece::test::ChildProcess> service_;
  std::shared_ptr<bus::Participant> participant_;
  std::unique_ptr<bus::Publisher<ece::msg::PointCloud>> camera_;
  std::unique_ptr<bus::Subscriber<ece::msg::Health>> health_;
  std::unique_ptr<bus::Subscriber<ece::msg::EceGraph>> graphs_;
};

TEST_F(PerceptionService, BadCloudsAreReportedAndTheServiceKeepsServing) {
  const auto good = binCloud();

  auto empty = good;
  empty.width(0);
  empty.height(0);
  empty.row_step(0);
  empty.data().clear();
  EXPECT_NE(healthAfter(empty, "").find("input:ece/points: "), std::string::npos);

  auto bad_row = good;
  bad_row.row_step(bad_row.row_step() + 4);
  EXPECT_FALSE(healthAfter(bad_row, "row_step").empty());

  auto nan = good;
  for (std::size_t k = 0; k + 4 <= nan.data().size(); k += 4) {
    const float v = NAN;
    std::memcpy(nan.data().data() + k, &v, 4);
  }
  EXPECT_FALSE(healthAfter(nan, "NaN").empty());

  auto huge = good;
  huge.width(50000000);
  huge.height(1);
  huge.row_step(huge.width() * huge.point_step());
  EXPECT_FALSE(healthAfter(huge, "800000000").empty());

  auto frame = good;
  frame.header().frame_id("no_such_frame");
  EXPECT_FALSE(healthAfter(frame, "no_such_frame").empty());

  // Still serving: the good cloud becomes a graph with the pile in it.
  std::optional<ece::msg::EceGraph> graph;
  for (int i = 0; i < 20 && !graph; ++i) {
    camera_->publish(good);
    graph = graphs_->takeFor(500ms);
  }
  ASSERT_TRUE(graph) << "no ECE graph after a good cloud";
  EXPECT_EQ(graph->header().frame_id(), "world");
  int piles = 0, walls = 0;
  for (const auto& n : graph->nodes()) {
    piles += n.kind() == ece::msg::EC_PILE;
    walls += n.kind() == ece::msg::EC_WALL;
  }
  EXPECT_EQ(piles, 1);
  EXPECT_EQ(walls, 4);
  EXPECT_FALSE(graph->edges().empty());
  EXPECT_TRUE(service_->running());

  service_->signal(SIGTERM);
  ASSERT_TRUE(service_->waitExit(5s));
  EXPECT_EQ(service_->exitCode(), std::optional<int>(0));
}

TEST_F(PerceptionService, AFloodOfUndecodableSamplesIsRateLimitedOnHealth) {
  // 2000 samples that are not CDR at about 1 kHz, straight to the vendor writer.
  auto raw = participant_->createWriter(std::string(bus::topics::kPoints.name), std::string(bus::topics::kPoints.type),
                                        bus::qosFor(bus::topics::kPoints.qos));
  ASSERT_TRUE(bus::waitUntil([&] { return raw->matchedReaders() > 0; }, 10s));
  const std::vector<std::uint8_t> garbage = {0, 1, 0, 0, 0xff, 0xff, 0xff, 0x7f, 1, 2, 3};
  for (int i = 0; i < 2000; ++i) {
    raw->write(garbage.data(), garbage.size());
    std::this_thread::sleep_for(500us);
  }
  // Collect what reaches ece/health during and up to 2 s after the flood.
  int reports = 0, summaries = 0;
  long summarized = 0;
  std::vector<std::string> sources;
  while (auto h = health_->takeFor(2s)) {
    ++reports;
    sources.push_back(h->source());
    const std::string& m = h->message();
    if (m.find("(rate-limited)") != std::string::npos) {
      ++summaries;
      summarized += std::stol(m.substr(0, m.find(' ')));
    }
  }
  for (const auto& s : sources) EXPECT_EQ(s, "input:ece/points");  // README: input:<topic>
  // Best effort drops some samples (about 1 in 5 here), the rest arrive: hundreds of rejections become a
  // burst of 5 per second plus one summary per second.
  EXPECT_GE(summaries, 1);
  EXPECT_GT(summarized, 200);
  EXPECT_LE(reports, 30) << "health is not rate-limited";
  EXPECT_TRUE(service_->running());
}

TEST_F(PerceptionService, DepthImagesBecomeGraphsAndBadOnesAreNamed) {
  bus::Publisher<ece::msg::DepthImage> depth_pub(*participant_, bus::topics::kDepth);
  ASSERT_TRUE(depth_pub.waitForSubscribers(1, 15s));
  const auto scene = ece::render::defaultBinScene();
  const auto img = ece::render::renderDepth(scene.camera, scene, scene.noise);
  ece::msg::DepthImage msg;
  msg.header().frame_id(scene.camera.frame_id);
  msg.width(img.width);
  msg.height(img.height);
  msg.encoding("32FC1");
  msg.step(img.width * 4);
  const auto* bytes = reinterpret_cast<const std::uint8_t*>(img.depth_m.data());
  msg.data().assign(bytes, bytes + img.depth_m.size() * 4);
  msg.fx(scene.camera.intrinsics.fx);
  msg.fy(scene.camera.intrinsics.fy);
  msg.cx(scene.camera.intrinsics.cx);
  msg.cy(scene.camera.intrinsics.cy);

  auto bad = msg;
  bad.encoding("rgb8");
  std::string err;
  for (int i = 0; i < 20 && err.empty(); ++i) {
    depth_pub.publish(bad);
    if (auto h = health_->takeFor(500ms)) err = h->source() + ": " + h->message();
  }
  EXPECT_NE(err.find("input:ece/depth"), std::string::npos) << err;
  EXPECT_NE(err.find("encoding"), std::string::npos) << err;

  std::optional<ece::msg::EceGraph> graph;
  for (int i = 0; i < 20 && !graph; ++i) {
    depth_pub.publish(msg);
    graph = graphs_->takeFor(500ms);
  }
  ASSERT_TRUE(graph) << "no ECE graph from a depth image";
  int piles = 0;
  for (const auto& n : graph->nodes()) piles += n.kind() == ece::msg::EC_PILE;
  EXPECT_EQ(piles, 1);
}

}  // namespace
