// motion_planner: PlanRequest (ece/plan/request) -> PlanResult (ece/plan/reply). A thin
// shell around ece_motion_planner: requests are converted and validated by
// ece_convert_planning, planned by planMotion, never trusted.
//
//   ece_motion_planner_fastdds [--config FILE] [--set key=value] [--scenes-dir DIR] [--domain N]
//
// Config keys (all optional; see config/motion_planner.yaml and README.md):
//   scenes_dir: DIR         scenes a request may name (default: <prefix>/share/ece/scenes;
//                           relative to the config file)
//   max_time_limit_s: S     any finite positive request time limit above S is clamped to S
//                           (NaN, inf, <= 0 are rejected)
//   max_particles: N        requests with more particles are rejected
//   max_urdf_bytes: N       request URDFs longer than N bytes are rejected before parsing
//   max_joints: N           robots with more <joint> (max_links: <link>) elements are rejected
//   max_links: N            before the model is built
//   max_belief_values: N    requests with particles x dof > N are rejected before planning
//   max_policy_nodes: N     plans with more nodes are answered with an error, not serialized
//   max_reply_bytes: N      plans whose reply would be larger are answered with an error
//   max_tree_values: N      a search whose tree holds more (nodes x particles x dof) stops
// Every limit's error names it and its value; README.md states what they bound the
// process's memory to.
#include "common/bus/bus.hpp"
#include "common/convert/planning.hpp"
#include "common/core/paths.hpp"
#include "common/service/runner.hpp"
#include "services/motion_planner/motion_planner.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <string>

namespace {

namespace fs = std::filesystem;
namespace mp = ece::motion_planner;
using ece::service::Context;

const std::vector<std::string> kKnownKeys = {
    "scenes_dir", "max_time_limit_s",  "max_particles",    "max_urdf_bytes",  "max_joints",
    "max_links",  "max_belief_values", "max_policy_nodes", "max_reply_bytes", "max_tree_values"};

struct Settings {
  std::string scenes_dir;  // "" = no scenes: only explicit (robot_urdf + surfaces) requests
  double max_time_limit_s = 60.0;
  int max_particles = 1000;
  ece::planning::RequestLimits limits;  // defaults: common/planning/request.hpp
};

// A positive integer limit; `cap` keeps products of limits (particles x dof, bytes) in range.
template <class T>
T readLimit(const ece::service::Config& config, const std::string& key, T fallback, long cap) {
  const long v = config.get<long>(key, static_cast<long>(fallback));
  if (v < 1 || v > cap) {
    throw ece::Error(config.source() + ": " + key + ": must be in [1, " + std::to_string(cap) + "]");
  }
  return static_cast<T>(v);
}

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
  ece::planning::RequestLimits& l = s.limits;
  l.max_urdf_bytes = readLimit(config, "max_urdf_bytes", l.max_urdf_bytes, 1L << 30);
  l.max_joints = readLimit(config, "max_joints", l.max_joints, 100000);
  l.max_links = readLimit(config, "max_links", l.max_links, 100000);
  l.max_belief_values = readLimit(config, "max_belief_values", l.max_belief_values, 1L << 30);
  l.max_policy_nodes = readLimit(config, "max_policy_nodes", l.max_policy_nodes, 1000000);
  l.max_reply_bytes = readLimit(config, "max_reply_bytes", l.max_reply_bytes, 1L << 30);
  l.max_tree_values = readLimit(config, "max_tree_values", l.max_tree_values, 1L << 36);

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

ece::msg::PlanResult answer(Context& ctx, const Settings& s, ece::bus::Publisher<ece::msg::PlanProgress>& progress,
                            const ece::msg::PlanRequest& msg) {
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
  auto converted = ece::convert::fromMsg(msg, s.scenes_dir, s.limits);
  if (!converted) return reject(converted.error());
  mp::PlanRequest request = std::move(*converted);
  {  // What each robot's collision geometry loaded as (meshes, dropped elements): once per robot.
    static std::mutex mutex;
    static std::set<std::string> seen;
    const std::lock_guard<std::mutex> lock(mutex);
    if (seen.size() < 1000 && seen.insert(request.robot->loadSummary()).second)
      ctx.log().info("request {}: robot {}", who, request.robot->loadSummary());
  }
  // fromMsg has rejected NaN and inf; any finite limit above the maximum (1e308 too) is
  // clamped, <= 0 is left to planMotion to reject.
  if (request.time_limit_s > s.max_time_limit_s) {
    ctx.log().info("request {}: time_limit {} s clamped to max_time_limit_s = {} s", who, request.time_limit_s,
                   s.max_time_limit_s);
    request.time_limit_s = s.max_time_limit_s;
  }
  // Shutdown ends a running plan (reply "no solution: cancelled") instead of waiting it out.
  request.cancel = [&ctx] { return ctx.shutdownRequested(); };
  request.max_tree_values = s.limits.max_tree_values;
  // Contingent planners report each better policy (anytime): a client may start executing it.
  // Every message carries the best policy so far: on a keep-last-1 topic a periodic report
  // replaces an improvement the reader has not taken yet (seen under load), so the latest
  // sample must be enough.
  std::optional<ece::msg::Policy> best;
  request.progress = [&](const ece::planning::PlanProgress& p) {
    ece::msg::PlanProgress m;
    m.request(msg.request());
    m.header().stamp(ece::bus::timeNow());
    m.planner(request.planner);
    m.elapsed(p.elapsed_s);
    m.iterations(static_cast<std::uint64_t>(std::max(0L, p.iterations)));
    m.open_contingencies(static_cast<std::uint32_t>(std::max(0, p.open_contingencies)));
    m.success_probability(p.success_probability);
    if (p.policy && p.policy->nodes().size() <= static_cast<std::size_t>(s.limits.max_policy_nodes)) {
      m.improved(true);
      best = ece::convert::toMsg(*p.policy, *request.robot, request.environment, request.planner);
      ctx.log().info("request {}: P(pi) = {:.3f} after {:.2f} s ({} iterations, {} open contingencies)", who,
                     p.success_probability, p.elapsed_s, p.iterations, p.open_contingencies);
    }
    if (best) m.policy(*best);
    progress.publish(m);
  };

  const mp::PlanResult result = mp::planMotion(request);
  // Before serializing: a reply is built, written and kept by the DDS history in full.
  if (result.solved()) {
    std::string too_large;
    const std::size_t nodes = result.policy.nodes().size();
    const std::size_t bytes = ece::convert::estimatePlanResultBytes(result, request, *request.robot);
    if (nodes > static_cast<std::size_t>(s.limits.max_policy_nodes)) {
      too_large = "policy has " + std::to_string(nodes) +
                  " nodes, more than max_policy_nodes = " + std::to_string(s.limits.max_policy_nodes);
    } else if (bytes > s.limits.max_reply_bytes) {
      too_large = "reply would be " + std::to_string(bytes) + " bytes (" + std::to_string(nodes) +
                  " policy nodes), more than max_reply_bytes = " + std::to_string(s.limits.max_reply_bytes);
    }
    if (!too_large.empty()) {
      ctx.reportError(source, who + ": plan too large: " + too_large);
      ece::msg::PlanResult reply = ece::convert::failedPlanResultMsg("plan too large: " + too_large);
      reply.planning_time(result.time_s);
      reply.collision_checks(result.stats.collision_checks);
      reply.tree_nodes(static_cast<std::uint32_t>(std::min<long>(result.stats.nodes, UINT32_MAX)));
      return reply;
    }
  }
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
    const ece::planning::RequestLimits& l = settings.limits;
    ctx.log().info(
        "scenes {}, max_time_limit_s {}, max_particles {}, max_urdf_bytes {}, max_joints {}, max_links {}, "
        "max_belief_values {}, max_policy_nodes {}, max_reply_bytes {}, max_tree_values {}, planners {}",
        settings.scenes_dir.empty() ? "<none>" : settings.scenes_dir, settings.max_time_limit_s, settings.max_particles,
        l.max_urdf_bytes, l.max_joints, l.max_links, l.max_belief_values, l.max_policy_nodes, l.max_reply_bytes,
        l.max_tree_values, planners);
    const std::string source = "input:" + std::string(ece::bus::topics::kPlanRequest.name);
    // One request at a time on the Server's own thread; requests that do not decode get
    // no reply (no request id to answer) but are reported.
    ece::bus::Publisher<ece::msg::PlanProgress> progress(ctx.participant(), ece::bus::topics::kPlanProgress);
    ece::bus::Server<ece::msg::PlanRequest, ece::msg::PlanResult> server(
        ctx.participant(), ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply,
        [&ctx, &settings, &progress](const ece::msg::PlanRequest& req) { return answer(ctx, settings, progress, req); },
        [&ctx, &source](const std::string& err) { ctx.reportError(source, err); });
    ctx.waitForShutdown();
    return 0;
  });
}
