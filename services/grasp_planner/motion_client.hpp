#pragma once
// check_motion over the bus: the approach and slide phases of a strategy
// (motion_feasibility.hpp) go to the motion_planner process (ece/plan/request) as plans for
// the translating hand. Which planners exist is the motion planner's business: an unknown
// planner name comes back in its reply, and the reason is passed on. Without a motion
// planner on the bus only the geometric checks apply, and Health says so. Used from the
// server's one worker thread only.
#include "common/bus/bus.hpp"
#include "common/service/runner.hpp"
#include "services/grasp_planner/grasp_planner.hpp"

#include <map>
#include <string>
#include <vector>

namespace ece::grasp {

class MotionClient {
 public:
  MotionClient(service::Context& ctx, const HardwareConfig& hw);

  // Forgets the trajectories of the previous grasp request.
  void startRequest();
  // "" when the strategy's phases are feasible (or no motion planner answers), else why not.
  std::string check(const EceGraph& graph, const GraspStrategy& strategy, const GraspRequest& request);
  // The approach and slide plans of a strategy that check() accepted (empty if none).
  std::vector<ece::msg::Policy> trajectories(const GraspStrategy& strategy) const;

 private:
  service::Context& ctx_;
  HardwareConfig hw_;
  bus::Client<ece::msg::PlanRequest, ece::msg::PlanResult> client_;
  std::map<std::string, std::vector<ece::msg::Policy>> trajectories_;
  bool warned_ = false;
};

}  // namespace ece::grasp
