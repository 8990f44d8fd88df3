// motion_planner: PlanRequest (ece/plan/request) -> PlanResult (ece/plan/reply). A thin
// shell around ece_motion_planner: requests are converted and validated by
// ece_convert_planning, planned by planMotion, never trusted.
//
//   ece_motion_planner_fastdds [--config FILE] [--set key=value] [--scenes-dir DIR] [--domain N]
//
// Config keys (all optional; see config/motion_planner.yaml and README.md):
//   scenes_dir: DIR         scenes a request may name (default: <prefix>/share/ece/scenes;
//                           relative to the config file)
//   max_time_limit_s: S     longer request time limits are clamped to S
//   max_particles: N        requests with more particles are rejected
#include "common/bus/bus.hpp"
#include "common/convert/planning.hpp"
#include "common/core/paths.hpp"
#include "common/service/runner.hpp"
#include "services/motion_planner/motion_planner.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <filesystem>
#include <memory>
#include <string>

namespace {

namespace fs = std::filesystem;
namespace mp = ece::motion_planner;
using ece::service::Context;

const std::vector<std::string> kKnownKeys = {"scenes_dir", "max_time_limit_s", "max_particles"};

struct Settings {
  std::string scenes_dir;  // "" = no scenes: only explicit (robot_urdf + surfaces) requests
  double max_time_limit_s = 60.0;
  int max_particles = 1000;
};

// A path from the config file is relative to that file, so a config travels with its scenes.
std::string resolvePath(const ece::service::Config& config, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute() || config.source() == "<defaults>") return path;
  return (fs::path(config.source()).parent_path() / path).string();
}

Settings readSettings(Context& ctx, const std::string& scenes_flag) {
  const ece::service::Config& config = ctx.config();
  Settings s;
  s.max_time_limit_s = config.get<double>("max_time_limit_s", s.max_time_limit_s);
  // planMotion's deadline is a clock duration; fromMsg accepts up to 1e6 s.
  if (!(s.max_time_limit_s > 0 && s.max_time_limit_s <= 1e6)) {
    throw ece::Error(config.source() + ": max_time_limit_s: must be in (0, 1e6]");
  }
  s.max_particles = config.get<int>("max_particles", s.max_particles);
  if (s.max_particles < 1) throw ece::Error(config.source() + ": max_particles: must be >= 1");

  std::error_code ec;
  if (!scenes_flag.empty() || config.has("scenes_dir")) {
    s.scenes_dir = scenes_flag.empty() ? resolvePath(config, config.get<std::string>("scenes_dir", "")) : scenes_flag;
    if (!fs::is_directory(s.scenes_dir, ec)) {
      throw ece::Error((scenes_flag.empty() ? config.source() + ": scenes_dir: " : std::string("--scenes-dir: ")) +
                       s.scenes_dir + " is not a directory");
    }
  } else {
    // The installed scenes may be missing (a partial install): still serve explicit requests.
    s.scenes_dir = ece::dataPath("scenes");
    if (!fs::is_directory(s.scenes_dir, ec)) {
      ctx.reportHealth(ece::service::HealthLevel::kWarn, "config",
                       "default scenes directory " + s.scenes_dir + " is missing; requests naming a scene will fail");
      s.scenes_dir.clear();
    }
  }
  return s;
}

ece::msg::PlanResult answer(Context& ctx, const Settings& s, const ece::msg::PlanRequest& msg) {
  const std::string who = msg.request().client_id() + "#" + std::to_string(msg.request().sequence_number());
  const std::string source = "input:" + std::string(ece::bus::topics::kPlanRequest.name);
  auto reject = [&](const std::string& why) {
    ctx.reportError(source, who + ": " + why);
    return ece::convert::failedPlanResultMsg("invalid request: " + why);
  };
  // Before conversion: the particle count sizes every belief the planner allocates.
  if (msg.particles() > static_cast<std::uint32_t>(s.max_particles)) {
    return reject("particles = " + std::to_string(msg.particles()) +
                  " exceeds max_particles = " + std::to_string(s.max_particles));
  }
  auto converted = ece::convert::fromMsg(msg, s.scenes_dir);
  if (!converted) return reject(converted.error());
  mp::PlanRequest request = std::move(*converted);
  if (request.time_limit_s > s.max_time_limit_s) {
    ctx.log().info("request {}: time_limit {} s clamped to max_time_limit_s = {} s", who, request.time_limit_s,
                   s.max_time_limit_s);
    request.time_limit_s = s.max_time_limit_s;
  }
  // Shutdown ends a running plan (reply "no solution: cancelled") instead of waiting it out.
  request.cancel = [&ctx] { return ctx.shutdownRequested(); };

  const mp::PlanResult result = mp::planMotion(request);
  ece::msg::PlanResult reply = ece::convert::toMsg(result, request, *request.robot);
  switch (result.status) {
    case mp::PlanResult::Status::kSolved:
      reply.policy().header().stamp(ece::bus::timeNow());
      ctx.log().info("request {} ({}{}{}): solved in {:.3f} s, {} policy nodes, {} tree nodes, {} collision checks",
                     who, request.planner, msg.scene().empty() ? "" : ", scene ", msg.scene(), result.time_s,
                     result.policy.nodes().size(), result.stats.nodes, result.stats.collision_checks);
      break;
    case mp::PlanResult::Status::kBadRequest: ctx.reportError(source, who + ": " + result.error); break;
    case mp::PlanResult::Status::kNotSolved: ctx.log().warn("request {}: {}", who, reply.error()); break;
  }
  return reply;
}

}  // namespace

int main(int argc, char** argv) {
  std::string scenes_flag;
  ece::service::ServiceInfo info;
  info.process = "motion_planner";
  info.default_config = ece::dataPath("config/motion_planner/motion_planner.yaml");
  info.known_keys = kKnownKeys;
  info.add_flags = [&scenes_flag](CLI::App& app) {
    app.add_option("--scenes-dir", scenes_flag, "scenes a request may name (overrides scenes_dir)")->type_name("DIR");
  };
  return ece::service::run(info, argc, argv, [&scenes_flag](Context& ctx) {
    const Settings settings = readSettings(ctx, scenes_flag);
    std::string planners;
    for (const std::string& p : mp::plannerNames()) planners += (planners.empty() ? "" : ", ") + p;
    ctx.log().info("scenes {}, max_time_limit_s {}, max_particles {}, planners {}",
                   settings.scenes_dir.empty() ? "<none>" : settings.scenes_dir, settings.max_time_limit_s,
                   settings.max_particles, planners);
    const std::string source = "input:" + std::string(ece::bus::topics::kPlanRequest.name);
    // One request at a time on the Server's own thread; requests that do not decode get
    // no reply (no request id to answer) but are reported.
    ece::bus::Server<ece::msg::PlanRequest, ece::msg::PlanResult> server(
        ctx.participant(), ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply,
        [&ctx, &settings](const ece::msg::PlanRequest& req) { return answer(ctx, settings, req); },
        [&ctx, &source](const std::string& err) { ctx.reportError(source, err); });
    ctx.waitForShutdown();
    return 0;
  });
}
