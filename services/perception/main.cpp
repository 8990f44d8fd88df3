// The perception process: point clouds (ece/points, or a ROS 2 driver's rt/points) -> ECE
// graph on ece/ece_graph (state QoS: late joiners get the latest). Detection runs on a
// worker thread on the newest cloud only, so a slow detection never blocks the DDS
// listener and stale clouds are skipped. Every rejected cloud is reported on ece/health
// with the reason; the last good graph stays published.
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/service/runner.hpp"
#include "services/perception/detector.hpp"

#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

namespace {

// The newest input, handed from the listener threads to the worker.
struct Latest {
  std::mutex m;
  std::condition_variable cv;
  std::optional<std::pair<std::string, ece::msg::PointCloud>> cloud;  // (topic, cloud)
  std::uint64_t dropped = 0;
};

}  // namespace

int main(int argc, char** argv) {
  ece::service::ServiceInfo info;
  info.process = "perception";
  info.default_config = ECE_PERCEPTION_CONFIG_DIR "/perception.yaml";
  return ece::service::run(info, argc, argv, [](ece::service::Context& ctx) {
    ece::perception::DetectorConfig cfg;
    try {
      cfg = ece::perception::parseDetectorConfig(YAML::Dump(ctx.config().root()));
    } catch (const std::exception& e) {
      throw ece::service::ConfigError(ctx.config().source() + ": " + e.what());
    }
    const ece::perception::Detector detector(cfg);
    auto& bus = ctx.participant();
    ece::bus::Publisher<ece::msg::EceGraph> graphs(bus, ece::bus::topics::kEceGraph);

    Latest latest;
    auto on_cloud = [&latest](const char* topic) {
      return [&latest, topic](ece::msg::PointCloud&& c) {
        {
          std::lock_guard lock(latest.m);
          if (latest.cloud) ++latest.dropped;
          latest.cloud.emplace(topic, std::move(c));
        }
        latest.cv.notify_one();
      };
    };
    auto on_bad = [&ctx](const std::string& why) { ctx.reportError("input", why); };
    ece::bus::Subscriber<ece::msg::PointCloud> points(bus, ece::bus::topics::kPoints, on_cloud("ece/points"), on_bad);
    ece::bus::Subscriber<ece::msg::PointCloud> ros_points(bus, ece::bus::topics::kRosPoints, on_cloud("rt/points"), on_bad);

    std::uint64_t published = 0;
    while (!ctx.shutdownRequested()) {
      std::pair<std::string, ece::msg::PointCloud> item;
      {
        std::unique_lock lock(latest.m);
        latest.cv.wait_for(lock, std::chrono::milliseconds(100), [&] { return latest.cloud.has_value(); });
        if (!latest.cloud) continue;
        item = std::move(*latest.cloud);
        latest.cloud.reset();
      }
      const std::string source = "input:" + item.first;
      const auto stamp = item.second.header().stamp();
      const auto decoded = ece::decodePointCloud2(ece::convert::toLayout(std::move(item.second)));
      if (!decoded.ok()) {
        ctx.reportError(source, decoded.error);
        continue;
      }
      const auto result = detector.detect(*decoded.cloud);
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
