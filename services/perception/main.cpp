// The perception process: point clouds (ece/points, or a ROS 2 driver's rt/points) or depth
// images (ece/depth, 16UC1 mm / 32FC1 m with pinhole intrinsics) -> ECE
// graph on ece/ece_graph (state QoS: late joiners get the latest). Detection runs on a
// worker thread on the newest cloud only, so a slow detection never blocks the DDS
// listener and stale clouds are skipped. Every rejected cloud is reported on ece/health
// with the reason; the last good graph stays published.
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/core/paths.hpp"
#include "common/service/runner.hpp"
#include "services/perception/depth_image.hpp"
#include "services/perception/detector.hpp"

#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

namespace {

// The newest input (a point cloud or a depth image), handed from the listener threads to
// the worker; an input not yet processed when a newer one arrives is skipped.
struct Input {
  std::string topic;
  std::optional<ece::msg::PointCloud> cloud;
  std::optional<ece::msg::DepthImage> depth;
};
struct Latest {
  std::mutex m;
  std::condition_variable cv;
  std::optional<Input> input;
  std::uint64_t dropped = 0;

  void put(Input in) {
    {
      std::lock_guard lock(m);
      if (input) ++dropped;
      input = std::move(in);
    }
    cv.notify_one();
  }
};

// Decodes either input to a cloud, or says why not.
ece::Result<ece::PointCloud> toCloud(Input&& in) {
  if (in.cloud) return ece::decodePointCloud2(ece::convert::toLayout(std::move(*in.cloud)));
  const auto d = ece::convert::fromMsg(*in.depth);
  if (!d) return ece::Result<ece::PointCloud>::fail(d.error());
  ece::perception::PinholeIntrinsics K;
  K.fx = d->fx, K.fy = d->fy, K.cx = d->cx, K.cy = d->cy;
  auto cloud = ece::perception::depthToCloud(d->depth_m.data(), d->width, d->height, K, {}, d->frame_id);
  cloud.stamp_ns = d->stamp_ns;
  return ece::Result<ece::PointCloud>::ok(std::move(cloud));
}

}  // namespace

int main(int argc, char** argv) {
  ece::service::ServiceInfo info;
  info.process = "perception";
  info.default_config = ece::dataPath("config/perception/perception.yaml");
  return ece::service::run(info, argc, argv, [](ece::service::Context& ctx) {
    ece::perception::DetectorConfig cfg;
    try {
      cfg = ece::perception::parseDetectorConfig(YAML::Dump(ctx.config().root()));
    } catch (const std::exception& e) {
      throw ece::Error(ctx.config().source() + ": " + e.what());
    }
    const ece::perception::Detector detector(cfg);
    auto& bus = ctx.participant();
    ece::bus::Publisher<ece::msg::EceGraph> graphs(bus, ece::bus::topics::kEceGraph);

    Latest latest;
    auto on_cloud = [&latest](const char* topic) {
      return [&latest, topic](ece::msg::PointCloud&& c) { latest.put({topic, std::move(c), std::nullopt}); };
    };
    // Samples that do not decode: the source names the topic, as for every other rejection.
    auto on_bad = [&ctx](const ece::bus::TopicSpec& topic) {
      return
          [&ctx, source = "input:" + std::string(topic.name)](const std::string& why) { ctx.reportError(source, why); };
    };
    ece::bus::Subscriber<ece::msg::PointCloud> points(bus, ece::bus::topics::kPoints, on_cloud("ece/points"),
                                                      on_bad(ece::bus::topics::kPoints));
    ece::bus::Subscriber<ece::msg::PointCloud> ros_points(bus, ece::bus::topics::kRosPoints, on_cloud("rt/points"),
                                                          on_bad(ece::bus::topics::kRosPoints));
    ece::bus::Subscriber<ece::msg::DepthImage> depth(
        bus, ece::bus::topics::kDepth,
        [&latest](ece::msg::DepthImage&& d) {
          latest.put({"ece/depth", std::nullopt, std::move(d)});
        },
        on_bad(ece::bus::topics::kDepth));

    std::uint64_t published = 0;
    while (!ctx.shutdownRequested()) {
      Input item;
      {
        std::unique_lock lock(latest.m);
        latest.cv.wait_for(lock, std::chrono::milliseconds(100), [&] { return latest.input.has_value(); });
        if (!latest.input) continue;
        item = std::move(*latest.input);
        latest.input.reset();
      }
      const std::string source = "input:" + item.topic;
      const auto stamp = item.cloud ? item.cloud->header().stamp() : item.depth->header().stamp();
      const auto decoded = toCloud(std::move(item));
      if (!decoded) {
        ctx.reportError(source, decoded.error());
        continue;
      }
      const auto result = detector.detect(*decoded);
      if (!result.ok()) {
        ctx.reportError(source, std::string(ece::perception::toString(result.error)) + ": " + result.reason);
        continue;
      }
      ece::msg::EceGraph msg = ece::convert::toMsg(*result.graph);
      msg.header().stamp(stamp);
      graphs.publish(msg);
      ++published;
      ctx.log().info("graph published nodes={} edges={} time_ms={:.1f} points={}", result.graph->nodes.size(),
                     result.graph->edges.size(), result.time_ms, result.input_points);
    }
    ctx.log().info("published {} graphs, skipped {} stale clouds", published, latest.dropped);
    return 0;
  });
}
