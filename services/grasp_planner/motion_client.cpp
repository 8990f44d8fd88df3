#include "motion_client.hpp"

#include "common/convert/planning.hpp"
#include "services/grasp_planner/motion_feasibility.hpp"

namespace ece::grasp {

namespace {
using Clock = std::chrono::steady_clock;
}  // namespace

MotionClient::MotionClient(service::Context& ctx, const HardwareConfig& hw, std::chrono::milliseconds reply_timeout)
    : ctx_(ctx),
      hw_(hw),
      reply_timeout_(reply_timeout),
      client_(ctx.participant(), bus::topics::kPlanRequest, bus::topics::kPlanReply, "grasp_planner") {}

void MotionClient::startRequest() {
  trajectories_.clear();
  warned_ = false;
  unresponsive_.clear();
}

MotionVerdict MotionClient::check(const EceGraph& graph, const GraspStrategy& strategy, const GraspRequest& request) {
  MotionQueries q;
  try {
    q = motionQueries(graph, strategy, request, hw_);
  } catch (const std::exception& e) {
    return MotionVerdict::infeasible(std::string("motion model: ") + e.what());
  }
  if (!q.infeasible.empty()) return MotionVerdict::infeasible(q.infeasible);
  if (!unresponsive_.empty()) {
    // One timeout per grasp request: waiting again for each candidate is what made a
    // request with a busy motion planner take 21 s.
    return MotionVerdict::noAnswer("not asked: the motion planner did not answer for " + unresponsive_);
  }
  const auto waited_from = Clock::now();
  const auto waited = [&](MotionVerdict v) {
    v.waited_s = std::chrono::duration<double>(Clock::now() - waited_from).count();
    return v;
  };
  const auto wait = std::chrono::milliseconds(static_cast<long>(hw_.motion_check.server_wait_s * 1000));
  if (!client_.waitForServer(wait, request.cancel)) {
    if (request.cancel && request.cancel()) return waited(MotionVerdict::noAnswer("cancelled"));
    if (!warned_) {
      ctx_.reportHealth(service::HealthLevel::kWarn, "motion_check",
                        "no motion_planner answers on " + std::string(bus::topics::kPlanRequest.name) +
                            ": check_motion applied the geometric checks only");
      warned_ = true;
    }
    return waited(MotionVerdict::feasible());
  }
  std::vector<ece::msg::Policy> policies;
  MotionVerdict verdict = MotionVerdict::feasible();
  for (const MotionPhase& phase : q.phases) {
    std::string error;
    const auto reply = client_.call(convert::toMsg(phase.request), reply_timeout_, &error, request.cancel);
    if (!reply) {
      unresponsive_ = strategy.describe();
      return waited(MotionVerdict::noAnswer(phase.name + ": " + error));
    }
    if (!reply->success()) return waited(MotionVerdict::infeasible(phase.name + ": " + reply->error()));
    if (phase.name == kArmApproachPhase) {
      Result<policy::Policy> plan =
          convert::fromMsg(reply->policy(), hw_.arm.robot->model, phase.request.environment);
      if (!plan) return waited(MotionVerdict::infeasible(phase.name + ": the motion planner's plan: " + plan.error()));
      // A chain (rrt_connect's and every conformant planner's): its nodes' means, in order.
      for (int n = plan->root(); n >= 0;) {
        const Eigen::VectorXd& m = plan->nodes()[static_cast<std::size_t>(n)].mean;
        verdict.arm_path.emplace_back(m.data(), m.data() + m.size());
        const std::vector<int> next = plan->outgoing(n);
        n = next.empty() ? -1 : plan->edges()[static_cast<std::size_t>(next.front())].to;  // fromMsg refuses cycles
      }
    }
    policies.push_back(reply->policy());
  }
  trajectories_[strategy.describe()] = std::move(policies);
  return waited(std::move(verdict));
}

std::vector<ece::msg::Policy> MotionClient::trajectories(const GraspStrategy& strategy) const {
  const auto it = trajectories_.find(strategy.describe());
  return it == trajectories_.end() ? std::vector<ece::msg::Policy>{} : it->second;
}

}  // namespace ece::grasp
