#pragma once
// check_motion over the bus: the approach and slide phases of a strategy
// (motion_feasibility.hpp) go to the motion_planner process (ece/plan/request) as plans for
// the translating hand. Which planners exist is the motion planner's business: an unknown
// planner name comes back in its reply, and the reason is passed on. Without a motion
// planner on the bus only the geometric checks apply, and Health says so. A motion planner
// that is on the bus but does not reply in time (busy, just killed) is kNoAnswer, not
// infeasible; it is not asked again during the same grasp request. Every wait polls the
// request's cancel hook, so a shutdown does not wait out a timeout. Used from the server's
// one worker thread only.
#include "common/bus/bus.hpp"
#include "common/service/runner.hpp"
#include "services/grasp_planner/grasp_planner.hpp"

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace ece::grasp {

class MotionClient {
 public:
  // reply_timeout: how long one phase waits for the motion planner's reply.
  MotionClient(service::Context& ctx, const HardwareConfig& hw, std::chrono::milliseconds reply_timeout);

  // Forgets the trajectories and the unresponsive motion planner of the previous grasp request.
  void startRequest();
  // kFeasible when the strategy's phases are feasible (or no motion planner is on the bus),
  // kInfeasible with the reason, kNoAnswer when the motion planner did not reply.
  MotionVerdict check(const EceGraph& graph, const GraspStrategy& strategy, const GraspRequest& request);
  // The approach and slide plans of a strategy that check() accepted (empty if none).
  std::vector<ece::msg::Policy> trajectories(const GraspStrategy& strategy) const;

 private:
  service::Context& ctx_;
  HardwareConfig hw_;
  std::chrono::milliseconds reply_timeout_;
  bus::Client<ece::msg::PlanRequest, ece::msg::PlanResult> client_;
  std::map<std::string, std::vector<ece::msg::Policy>> trajectories_;
  bool warned_ = false;
  std::string unresponsive_;  // this request: the candidate the motion planner did not answer for
};

}  // namespace ece::grasp
