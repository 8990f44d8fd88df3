// grasp_planner: ECE graph (ece/ece_graph) + GraspRequest (ece/grasp/request) ->
// GraspPlan (ece/grasp/reply). A thin shell around ece_grasp_planner: messages are
// converted and validated by wire.hpp, planned by GraspPlanner, never trusted. Requests
// with check_motion also ask the motion_planner process (ece/plan/request) for each
// candidate's approach and slide (motion_client.hpp).
//
//   ece_grasp_planner_fastdds [--config FILE] [--set key=value] [--pddl DIR] [--domain N]
//
// Config keys (all optional; relative paths are relative to the config file):
//   grasp_model: PATH          grasp-success model (default: the shipped config/grasp_model.yaml)
//   hardware: PATH             hardware parameters  (default: the shipped config/hardware.yaml)
//   arm: PATH                  a file whose arm: section replaces the hardware file's (the robot cell)
//   max_graph_nodes: N         larger graphs are rejected (validation and search grow with it)
//   max_graph_edges: N
//   world_frame: NAME          the planner's frame; a graph in another frame is rejected
//   max_pile_cardinality: N    a pile or object node with more objects is rejected
//   search_time_limit_s: S     budget of one request's search (then "search budget exhausted")
//   max_search_expansions: N
//   motion_reply_timeout_s: S  check_motion: wait per phase for the motion planner's reply
//   pddl_dir: DIR              same as --pddl
//   pddl_end_effector: NAME    end-effector whose probabilities the PDDL problems use
#include "common/bus/bus.hpp"
#include "common/core/format.hpp"
#include "common/convert/convert.hpp"
#include "common/core/paths.hpp"
#include "common/service/runner.hpp"
#include "graph_store.hpp"
#include "motion_client.hpp"
#include "services/grasp_planner/grasp_planner.hpp"
#include "services/grasp_planner/pddl_export.hpp"
#include "services/grasp_planner/wire.hpp"

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using ece::grasp::GraphStore;
using ece::grasp::MotionClient;
using ece::service::Context;

const std::vector<std::string> kKnownKeys = {"grasp_model",
                                             "hardware",
                                             "arm",
                                             "max_graph_nodes",
                                             "max_graph_edges",
                                             "world_frame",
                                             "max_pile_cardinality",
                                             "search_time_limit_s",
                                             "max_search_expansions",
                                             "motion_reply_timeout_s",
                                             "pddl_dir",
                                             "pddl_end_effector"};

struct Settings {
  std::string model_path;
  std::string hardware_path;
  std::string arm_path;
  int max_graph_nodes = 1000;
  int max_graph_edges = 100000;
  ece::grasp::GraphRules rules;
  ece::grasp::SearchLimits limits;
  double motion_reply_timeout_s = 0.0;  // 0: motion_check.time_limit_s + 5 s
  std::string pddl_dir;
  std::string pddl_end_effector = "rbo_hand2";
};

// A path from the config file is relative to that file, so a config travels with its YAMLs.
std::string resolvePath(const ece::service::Config& config, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute() || config.source() == "<defaults>") return path;
  return (fs::path(config.source()).parent_path() / path).string();
}

Settings readSettings(const ece::service::Config& config, const std::string& pddl_flag) {
  Settings s;
  const std::string dir = ece::dataPath("config/grasp_planner");
  s.model_path = config.has("grasp_model") ? resolvePath(config, config.get<std::string>("grasp_model", ""))
                                           : dir + "/grasp_model.yaml";
  s.hardware_path =
      config.has("hardware") ? resolvePath(config, config.get<std::string>("hardware", "")) : dir + "/hardware.yaml";
  if (config.has("arm")) s.arm_path = resolvePath(config, config.get<std::string>("arm", ""));
  s.max_graph_nodes = config.get<int>("max_graph_nodes", s.max_graph_nodes);
  s.max_graph_edges = config.get<int>("max_graph_edges", s.max_graph_edges);
  if (s.max_graph_nodes < 1) throw ece::Error(config.source() + ": max_graph_nodes: must be >= 1");
  if (s.max_graph_edges < 0) throw ece::Error(config.source() + ": max_graph_edges: must be >= 0");
  s.rules.world_frame = config.get<std::string>("world_frame", s.rules.world_frame);
  if (s.rules.world_frame.empty()) throw ece::Error(config.source() + ": world_frame: must not be empty");
  s.rules.max_pile_cardinality = config.get<int>("max_pile_cardinality", s.rules.max_pile_cardinality);
  if (s.rules.max_pile_cardinality < 1) throw ece::Error(config.source() + ": max_pile_cardinality: must be >= 1");
  s.limits.time_limit_s = config.get<double>("search_time_limit_s", s.limits.time_limit_s);
  if (!(s.limits.time_limit_s > 0.0)) throw ece::Error(config.source() + ": search_time_limit_s: must be > 0");
  s.limits.max_expansions = config.get<int>("max_search_expansions", static_cast<int>(s.limits.max_expansions));
  if (s.limits.max_expansions < 1) throw ece::Error(config.source() + ": max_search_expansions: must be >= 1");
  if (config.has("motion_reply_timeout_s")) {
    s.motion_reply_timeout_s = config.get<double>("motion_reply_timeout_s", 0.0);
    if (!(s.motion_reply_timeout_s > 0.0) || s.motion_reply_timeout_s > 3600.0) {
      throw ece::Error(config.source() + ": motion_reply_timeout_s: must be in (0, 3600]");
    }
  }
  s.pddl_dir = pddl_flag.empty() ? config.get<std::string>("pddl_dir", "") : pddl_flag;
  s.pddl_end_effector = config.get<std::string>("pddl_end_effector", s.pddl_end_effector);
  return s;
}

// --pddl: the problems of every received graph (pddl_export.hpp); failures are warnings.
void writePddl(Context& ctx, const Settings& s, const ece::grasp::GraspModel& model, const ece::EceGraph& graph,
               std::uint64_t graph_number) {
  const auto r = ece::grasp::writePddlForGraph(s.pddl_dir, graph, model, s.pddl_end_effector, graph_number);
  if (!r) {
    ctx.reportHealth(ece::service::HealthLevel::kWarn, "pddl", r.error());
    return;
  }
  for (const std::string& why : r->failed) ctx.reportHealth(ece::service::HealthLevel::kWarn, "pddl", why);
  for (const std::string& path : r->written) ctx.log().debug("wrote {}", path);
}

std::string checkSize(const ece::msg::EceGraph& msg, const Settings& s) {
  if (msg.nodes().size() > static_cast<std::size_t>(s.max_graph_nodes)) {
    return "nodes has " + std::to_string(msg.nodes().size()) +
           " entries, more than max_graph_nodes = " + std::to_string(s.max_graph_nodes);
  }
  if (msg.edges().size() > static_cast<std::size_t>(s.max_graph_edges)) {
    return "edges has " + std::to_string(msg.edges().size()) +
           " entries, more than max_graph_edges = " + std::to_string(s.max_graph_edges);
  }
  return {};
}

ece::msg::GraspPlan answer(Context& ctx, const ece::grasp::GraspPlanner& planner, MotionClient& motion,
                           const GraphStore& store, const ece::msg::GraspRequest& msg) {
  const std::string who = msg.request().client_id() + "#" + std::to_string(msg.request().sequence_number());
  auto request = ece::grasp::fromMsg(msg);
  if (!request) {
    ctx.reportError("input:" + std::string(ece::bus::topics::kGraspRequest.name), who + ": " + request.error());
    return ece::grasp::failedPlanMsg("invalid request: " + request.error());
  }
  const auto [graph, rejection] = store.get();
  if (!graph) {
    std::string why = "no ECE graph received yet on " + std::string(ece::bus::topics::kEceGraph.name);
    if (!rejection.empty()) why = "no valid ECE graph yet; the last one was rejected: " + rejection;
    ctx.log().warn("request {}: {}", who, why);
    return ece::grasp::failedPlanMsg(why);
  }
  // Shutdown ends a running search or motion check (reply "cancelled ...") instead of
  // waiting it out: the Server's destructor joins this thread.
  request->cancel = [&ctx] { return ctx.shutdownRequested(); };
  motion.startRequest();
  const ece::grasp::GraspPlanResult r = planner.plan(*graph, *request);
  for (const std::string& why : r.rejected) ctx.log().debug("request {}: dropped {}", who, why);
  if (!r.unanswered.empty()) {
    const std::string fallback = r.success ? "; fell back to " + r.strategy.describe() : "; " + r.error;
    ctx.reportHealth(ece::service::HealthLevel::kWarn, "motion_planner",
                     "request " + who + ": the motion planner did not answer for " + r.unanswered.front() + fallback);
  }
  if (!r.success) {
    ctx.log().warn("request {} ({}, {}): {}", who, request->object_type, request->end_effector, r.error);
  } else {
    ctx.log().info("request {} ({}, {}): {} p={:.3f}", who, request->object_type, request->end_effector,
                   r.strategy.describe(), r.strategy.probability);
    if (!r.strategy.arm_q.empty()) {
      std::string q;
      for (double v : r.strategy.arm_q) q += (q.empty() ? "" : ", ") + ece::formatNumber(v);
      std::string touch;  // a fallback's touch-down point (GraspPlanner::plan)
      if (r.strategy.approach_standoff_m == 0.0) touch += ", touch-down at the target's edge";
      if (r.strategy.lateral_offset_m != 0.0) {
        touch += ", touch-down " + ece::formatNumber(r.strategy.lateral_offset_m) + " m beside its centre";
      }
      ctx.log().debug("request {}: arm at the first pose [{}], {} waypoint(s) from home{}{}", who, q,
                      r.strategy.arm_path.size(),
                      r.strategy.arm_straight_clash.empty() ? "" : " (straight: " + r.strategy.arm_straight_clash + ")",
                      touch);
    }
  }
  ece::msg::GraspPlan plan = ece::grasp::toMsg(r);
  if (r.success && request->check_motion) plan.trajectories(motion.trajectories(r.strategy));
  return plan;
}

}  // namespace

int main(int argc, char** argv) {
  std::string pddl_flag;
  ece::service::ServiceInfo info;
  info.process = "grasp_planner";
  info.default_config = "";  // defaults: the shipped YAMLs in <prefix>/share/ece/config/grasp_planner
  info.known_keys = kKnownKeys;
  info.add_flags = [&pddl_flag](CLI::App& app) {
    app.add_option("--pddl", pddl_flag, "write the PDDL domain and problems of every received ECE graph into DIR")
        ->type_name("DIR");
  };
  return ece::service::run(info, argc, argv, [&pddl_flag](Context& ctx) {
    const Settings settings = readSettings(ctx.config(), pddl_flag);
    const ece::Result<ece::grasp::PlannerConfig> loaded =
        ece::grasp::loadPlannerConfig(settings.model_path, settings.hardware_path, settings.arm_path);
    if (!loaded) throw ece::Error(loaded.error());
    ece::grasp::GraspPlanner planner(*loaded);
    planner.setGraphRules(settings.rules);
    planner.setSearchLimits(settings.limits);
    const double reply_timeout_s = settings.motion_reply_timeout_s > 0.0
                                       ? settings.motion_reply_timeout_s
                                       : loaded->hardware.motion_check.time_limit_s + 5.0;
    MotionClient motion(ctx, loaded->hardware, std::chrono::milliseconds(std::lround(reply_timeout_s * 1000)));
    planner.setMotionChecker([&motion](const ece::EceGraph& g, const ece::grasp::GraspStrategy& s,
                                       const ece::grasp::GraspRequest& r) { return motion.check(g, s, r); });
    ctx.log().info("grasp model {}, hardware {}{}", settings.model_path, settings.hardware_path,
                   settings.pddl_dir.empty() ? "" : ", PDDL into " + settings.pddl_dir);

    const std::string graph_source = "input:" + std::string(ece::bus::topics::kEceGraph.name);
    GraphStore store;
    // Polled from this thread (not a vendor callback): validation and PDDL writing happen
    // here, and shutdown is noticed within one poll period.
    ece::bus::Subscriber<ece::msg::EceGraph> graphs(
        ctx.participant(), ece::bus::topics::kEceGraph, {},
        [&ctx, &graph_source](const std::string& err) { ctx.reportError(graph_source, err); });
    ece::bus::Server<ece::msg::GraspRequest, ece::msg::GraspPlan> server(
        ctx.participant(), ece::bus::topics::kGraspRequest, ece::bus::topics::kGraspReply,
        [&](const ece::msg::GraspRequest& req) { return answer(ctx, planner, motion, store, req); });

    std::uint64_t accepted = 0;
    while (!ctx.shutdownRequested()) {
      std::optional<ece::msg::EceGraph> msg = graphs.takeFor(std::chrono::milliseconds(100));
      if (!msg) continue;
      std::string why = checkSize(*msg, settings);
      ece::Result<ece::EceGraph> graph = ece::Result<ece::EceGraph>::fail(why.empty() ? "unset" : why);
      if (why.empty()) {
        graph = ece::convert::fromMsg(*msg);
        if (!graph) why = graph.error();
      }
      if (why.empty()) {  // the planner's own rules: world frame, orientation sets, cardinality
        if (ece::Status ok = planner.checkGraph(*graph); !ok) why = ok.error();
      }
      if (!why.empty()) {
        store.reject(why);
        ctx.reportError(graph_source, why + " (keeping the previous graph)");
        continue;
      }
      ++accepted;
      auto shared = std::make_shared<const ece::EceGraph>(std::move(*graph));
      ctx.log().info("ECE graph #{}: {} nodes, {} edges, frame {}", accepted, shared->nodes.size(),
                     shared->edges.size(), shared->frame_id);
      if (!settings.pddl_dir.empty()) writePddl(ctx, settings, loaded->model, *shared, accepted);
      store.accept(std::move(shared));
    }
    return 0;
  });
}
