// grasp_planner: ECE graph (ece/ece_graph) + GraspRequest (ece/grasp/request) ->
// GraspPlan (ece/grasp/reply). A thin shell around ece_grasp_planner: messages are
// converted and validated by ece_convert, planned by GraspPlanner, never trusted. Requests
// with check_motion also ask the motion_planner process (ece/plan/request) for each
// candidate's approach and slide (motion_feasibility.hpp).
//
//   ece_grasp_planner_fastdds [--config FILE] [--set key=value] [--pddl DIR] [--domain N]
//
// Config keys (all optional; relative paths are relative to the config file):
//   grasp_model: PATH          grasp-success model (default: the shipped config/grasp_model.yaml)
//   hardware: PATH             hardware parameters  (default: the shipped config/hardware.yaml)
//   max_graph_nodes: N         larger graphs are rejected (validation and search grow with it)
//   max_graph_edges: N
//   pddl_dir: DIR              same as --pddl
//   pddl_end_effector: NAME    end-effector whose probabilities the PDDL problems use
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "common/convert/grasp.hpp"
#include "common/convert/planning.hpp"
#include "common/service/runner.hpp"
#include "services/grasp_planner/grasp_planner.hpp"
#include "services/grasp_planner/motion_feasibility.hpp"
#include "services/grasp_planner/pddl_export.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using ece::service::ConfigError;
using ece::service::Context;

const std::vector<std::string> kKnownKeys = {"grasp_model",     "hardware", "max_graph_nodes", "max_graph_edges",
                                             "pddl_dir",        "pddl_end_effector"};

struct Settings {
  std::string model_path;
  std::string hardware_path;
  int max_graph_nodes = 1000;
  int max_graph_edges = 100000;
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
  const std::string dir = ECE_GRASP_PLANNER_CONFIG_DIR;
  s.model_path = config.has("grasp_model") ? resolvePath(config, config.get<std::string>("grasp_model", ""))
                                           : dir + "/grasp_model.yaml";
  s.hardware_path = config.has("hardware") ? resolvePath(config, config.get<std::string>("hardware", ""))
                                           : dir + "/hardware.yaml";
  s.max_graph_nodes = config.get<int>("max_graph_nodes", s.max_graph_nodes);
  s.max_graph_edges = config.get<int>("max_graph_edges", s.max_graph_edges);
  if (s.max_graph_nodes < 1) throw ConfigError(config.source() + ": max_graph_nodes: must be >= 1");
  if (s.max_graph_edges < 0) throw ConfigError(config.source() + ": max_graph_edges: must be >= 0");
  s.pddl_dir = pddl_flag.empty() ? config.get<std::string>("pddl_dir", "") : pddl_flag;
  s.pddl_end_effector = config.get<std::string>("pddl_end_effector", s.pddl_end_effector);
  return s;
}

// The graph the planner works on: the latest valid one, plus why the latest received one
// was rejected (so a request made before any valid graph arrived can say so).
class GraphStore {
 public:
  void accept(std::shared_ptr<const ece::EceGraph> g) {
    std::lock_guard lock(mutex_);
    graph_ = std::move(g);
    last_rejection_.clear();
  }
  void reject(const std::string& why) {
    std::lock_guard lock(mutex_);
    last_rejection_ = why;
  }
  std::pair<std::shared_ptr<const ece::EceGraph>, std::string> get() const {
    std::lock_guard lock(mutex_);
    return {graph_, last_rejection_};
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const ece::EceGraph> graph_;
  std::string last_rejection_;
};

// --pddl: the domain once per graph (it is fixed) and one problem per object type in the
// graph that the model knows, named problem_<graph#>_<type>.pddl.
void writePddl(Context& ctx, const Settings& s, const ece::grasp::GraspModel& model, const ece::EceGraph& graph,
               std::uint64_t graph_number) {
  std::set<std::string> types;
  for (const ece::EceNode& n : graph.nodes) {
    if ((n.kind == ece::EcKind::Pile || n.kind == ece::EcKind::Object) && !n.object_type.empty()) {
      types.insert(n.object_type);
    }
  }
  std::error_code ec;
  fs::create_directories(s.pddl_dir, ec);
  if (ec) {
    ctx.reportHealth(ece::service::HealthLevel::Warn, "pddl", "cannot create " + s.pddl_dir + ": " + ec.message());
    return;
  }
  for (const std::string& type : types) {
    ece::grasp::GraspRequest req;
    req.object_type = type;
    req.end_effector = s.pddl_end_effector;
    const std::string problem =
        (fs::path(s.pddl_dir) / ("problem_" + std::to_string(graph_number) + "_" + ece::grasp::pddlName(type) + ".pddl"))
            .string();
    const ece::Status written =
        ece::grasp::writePddlFiles((fs::path(s.pddl_dir) / "domain.pddl").string(), problem, graph, model, req);
    if (!written) {
      ctx.reportHealth(ece::service::HealthLevel::Warn, "pddl", "object_type \"" + type + "\": " + written.error());
    } else {
      ctx.log().debug("wrote {}", problem);
    }
  }
}

std::string checkSize(const ece::msg::EceGraph& msg, const Settings& s) {
  if (msg.nodes().size() > static_cast<std::size_t>(s.max_graph_nodes)) {
    return "nodes has " + std::to_string(msg.nodes().size()) + " entries, more than max_graph_nodes = " +
           std::to_string(s.max_graph_nodes);
  }
  if (msg.edges().size() > static_cast<std::size_t>(s.max_graph_edges)) {
    return "edges has " + std::to_string(msg.edges().size()) + " entries, more than max_graph_edges = " +
           std::to_string(s.max_graph_edges);
  }
  return {};
}

// check_motion: the approach and slide phases of a strategy go to the motion_planner process
// (ece/plan/request) as plans for the translating hand (motion_feasibility.hpp). Without a
// motion planner on the bus only the geometric checks apply, and Health says so. Used from
// the server's one worker thread only.
class MotionFeasibility {
 public:
  MotionFeasibility(Context& ctx, const ece::grasp::HardwareConfig& hw)
      : ctx_(ctx),
        hw_(hw),
        client_(ctx.participant(), ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply, "grasp_planner") {}

  void startRequest() {
    trajectories_.clear();
    warned_ = false;
  }
  std::string check(const ece::EceGraph& graph, const ece::grasp::GraspStrategy& strategy,
                    const ece::grasp::GraspRequest& request) {
    ece::grasp::MotionQueries q;
    try {
      q = ece::grasp::motionQueries(graph, strategy, request, hw_);
    } catch (const std::exception& e) {
      return std::string("motion model: ") + e.what();
    }
    if (!q.infeasible.empty()) return q.infeasible;
    const auto wait = std::chrono::milliseconds(static_cast<long>(hw_.motion_check.server_wait_s * 1000));
    if (!client_.waitForServer(wait)) {
      if (!warned_) {
        ctx_.reportHealth(ece::service::HealthLevel::Warn, "motion_check",
                          "no motion_planner answers on " + std::string(ece::bus::topics::kPlanRequest.name) +
                              ": check_motion applied the geometric checks only");
        warned_ = true;
      }
      return {};
    }
    std::vector<ece::msg::Policy> policies;
    for (const ece::grasp::MotionPhase& phase : q.phases) {
      const auto timeout = std::chrono::milliseconds(static_cast<long>((phase.request.time_limit_s + 5.0) * 1000));
      std::string error;
      const auto reply = client_.call(ece::convert::toMsg(phase.request), timeout, &error);
      if (!reply) return phase.name + ": the motion planner did not answer: " + error;
      if (!reply->success()) return phase.name + ": " + reply->error();
      policies.push_back(reply->policy());
    }
    trajectories_[strategy.describe()] = std::move(policies);
    return {};
  }
  // The approach and slide plans of a strategy that check() accepted (empty if none).
  std::vector<ece::msg::Policy> trajectories(const ece::grasp::GraspStrategy& strategy) const {
    const auto it = trajectories_.find(strategy.describe());
    return it == trajectories_.end() ? std::vector<ece::msg::Policy>{} : it->second;
  }

 private:
  Context& ctx_;
  ece::grasp::HardwareConfig hw_;
  ece::bus::Client<ece::msg::PlanRequest, ece::msg::PlanResult> client_;
  std::map<std::string, std::vector<ece::msg::Policy>> trajectories_;
  bool warned_ = false;
};

ece::msg::GraspPlan answer(Context& ctx, const ece::grasp::GraspPlanner& planner, MotionFeasibility& motion,
                           const GraphStore& store, const ece::msg::GraspRequest& msg) {
  const std::string who = msg.request().client_id() + "#" + std::to_string(msg.request().sequence_number());
  auto request = ece::convert::fromMsg(msg);
  if (!request) {
    ctx.reportError("input:" + std::string(ece::bus::topics::kGraspRequest.name), who + ": " + request.error);
    return ece::convert::failedPlanMsg("invalid request: " + request.error);
  }
  const auto [graph, rejection] = store.get();
  if (!graph) {
    std::string why = "no ECE graph received yet on " + std::string(ece::bus::topics::kEceGraph.name);
    if (!rejection.empty()) why = "no valid ECE graph yet; the last one was rejected: " + rejection;
    ctx.log().warn("request {}: {}", who, why);
    return ece::convert::failedPlanMsg(why);
  }
  motion.startRequest();
  const ece::grasp::GraspPlanResult r = planner.plan(*graph, *request);
  for (const std::string& why : r.rejected) ctx.log().debug("request {}: dropped {}", who, why);
  if (!r.success) {
    ctx.log().warn("request {} ({}, {}): {}", who, request->object_type, request->end_effector, r.error);
  } else {
    ctx.log().info("request {} ({}, {}): {} p={:.3f}", who, request->object_type, request->end_effector,
                   r.strategy.describe(), r.strategy.probability);
  }
  ece::msg::GraspPlan plan = ece::convert::toMsg(r);
  if (r.success && request->check_motion) plan.trajectories(motion.trajectories(r.strategy));
  return plan;
}

}  // namespace

int main(int argc, char** argv) {
  std::string pddl_flag;
  ece::service::ServiceInfo info;
  info.process = "grasp_planner";
  info.default_config = "";  // defaults: the shipped YAMLs in ECE_GRASP_PLANNER_CONFIG_DIR
  info.known_keys = kKnownKeys;
  info.add_flags = [&pddl_flag](CLI::App& app) {
    app.add_option("--pddl", pddl_flag, "write the PDDL domain and problems of every received ECE graph into DIR")
        ->type_name("DIR");
  };
  return ece::service::run(info, argc, argv, [&pddl_flag](Context& ctx) {
    const Settings settings = readSettings(ctx.config(), pddl_flag);
    const ece::Result<ece::grasp::PlannerConfig> loaded =
        ece::grasp::loadPlannerConfig(settings.model_path, settings.hardware_path);
    if (!loaded) throw ConfigError(loaded.error());
    const auto planners = ece::motion_planner::plannerNames();
    if (std::find(planners.begin(), planners.end(), loaded->hardware.motion_check.planner) == planners.end()) {
      std::string known;
      for (const std::string& n : planners) known += (known.empty() ? "" : ", ") + n;
      throw ConfigError(settings.hardware_path + ": motion_check.planner: '" + loaded->hardware.motion_check.planner +
                        "' is not a motion planner (known: " + known + ")");
    }
    ece::grasp::GraspPlanner planner(*loaded);
    MotionFeasibility motion(ctx, loaded->hardware);
    planner.setMotionChecker([&motion](const ece::EceGraph& g, const ece::grasp::GraspStrategy& s,
                                       const ece::grasp::GraspRequest& r) { return motion.check(g, s, r); });
    ctx.log().info("grasp model {}, hardware {}{}", settings.model_path, settings.hardware_path,
                   settings.pddl_dir.empty() ? "" : ", PDDL into " + settings.pddl_dir);

    const std::string graph_source = "input:" + std::string(ece::bus::topics::kEceGraph.name);
    GraphStore store;
    // Polled from this thread (not a vendor callback): validation and PDDL writing happen
    // here, and shutdown is noticed within one poll period.
    ece::bus::Subscriber<ece::msg::EceGraph> graphs(ctx.participant(), ece::bus::topics::kEceGraph, {},
                                                    [&ctx, &graph_source](const std::string& err) {
                                                      ctx.reportError(graph_source, err);
                                                    });
    ece::bus::Server<ece::msg::GraspRequest, ece::msg::GraspPlan> server(
        ctx.participant(), ece::bus::topics::kGraspRequest, ece::bus::topics::kGraspReply,
        [&](const ece::msg::GraspRequest& req) { return answer(ctx, planner, motion, store, req); });

    std::uint64_t accepted = 0;
    while (!ctx.shutdownRequested()) {
      std::optional<ece::msg::EceGraph> msg = graphs.takeFor(std::chrono::milliseconds(100));
      if (!msg) continue;
      std::string why = checkSize(*msg, settings);
      ece::convert::Result<ece::EceGraph> graph;
      if (why.empty()) {
        graph = ece::convert::fromMsg(*msg);
        why = graph.error;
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
