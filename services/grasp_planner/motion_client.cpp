#include "motion_client.hpp"

#include "common/convert/planning.hpp"
#include "services/grasp_planner/motion_feasibility.hpp"

#include <chrono>

namespace ece::grasp {

MotionClient::MotionClient(service::Context& ctx, const HardwareConfig& hw)
    : ctx_(ctx),
      hw_(hw),
      client_(ctx.participant(), bus::topics::kPlanRequest, bus::topics::kPlanReply, "grasp_planner") {}

void MotionClient::startRequest() {
  trajectories_.clear();
  warned_ = false;
}

std::string MotionClient::check(const EceGraph& graph, const GraspStrategy& strategy, const GraspRequest& request) {
  MotionQueries q;
  try {
    q = motionQueries(graph, strategy, request, hw_);
  } catch (const std::exception& e) {
    return std::string("motion model: ") + e.what();
  }
  if (!q.infeasible.empty()) return q.infeasible;
  const auto wait = std::chrono::milliseconds(static_cast<long>(hw_.motion_check.server_wait_s * 1000));
  if (!client_.waitForServer(wait)) {
    if (!warned_) {
      ctx_.reportHealth(service::HealthLevel::kWarn, "motion_check",
                        "no motion_planner answers on " + std::string(bus::topics::kPlanRequest.name) +
                            ": check_motion applied the geometric checks only");
      warned_ = true;
    }
    return {};
  }
  std::vector<ece::msg::Policy> policies;
  for (const MotionPhase& phase : q.phases) {
    const auto timeout = std::chrono::milliseconds(static_cast<long>((phase.request.time_limit_s + 5.0) * 1000));
    std::string error;
    const auto reply = client_.call(convert::toMsg(phase.request), timeout, &error);
    if (!reply) return phase.name + ": the motion planner did not answer: " + error;
    if (!reply->success()) return phase.name + ": " + reply->error();
    policies.push_back(reply->policy());
  }
  trajectories_[strategy.describe()] = std::move(policies);
  return {};
}

std::vector<ece::msg::Policy> MotionClient::trajectories(const GraspStrategy& strategy) const {
  const auto it = trajectories_.find(strategy.describe());
  return it == trajectories_.end() ? std::vector<ece::msg::Policy>{} : it->second;
}

}  // namespace ece::grasp
