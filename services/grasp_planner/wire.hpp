#pragma once
// The grasp planner's wire adapter: its request and reply (idl/Grasp.idl) <-> its domain
// types (grasp_planner.hpp). Library ece_grasp_wire, used by the service and its tests; a
// client (the task manager) speaks the wire messages. Conventions as common/convert.

#include "common/convert/convert.hpp"
#include "services/grasp_planner/grasp_planner.hpp"

#include <ece/msg/Grasp.h>

namespace ece::grasp {

ece::msg::SelectionMode toMsg(ece::grasp::SelectionMode mode);
Result<ece::grasp::SelectionMode> fromMsg(ece::msg::SelectionMode mode, const std::string& field = "mode");
ece::msg::StepAction toMsg(ece::grasp::StepAction action);
Result<ece::grasp::StepAction> fromMsg(ece::msg::StepAction action, const std::string& field = "action");
ece::msg::StrategyStep toMsg(const ece::grasp::StrategyStep& step);
Result<ece::grasp::StrategyStep> fromMsg(const ece::msg::StrategyStep& msg, const std::string& field = "step");

// request (RequestId) and header are left to the caller: the bus Client fills the id.
ece::msg::GraspRequest toMsg(const ece::grasp::GraspRequest& request);
// Checks what the wire can get wrong: empty object_type / end_effector, unknown mode,
// min_probability outside [0, 1] or NaN, non-finite alpha/beta. Whether the object type
// and end-effector are in the grasp model is the planner's check (validateRequest).
Result<ece::grasp::GraspRequest> fromMsg(const ece::msg::GraspRequest& msg);

// The wire carries steps, probability and hand yaw. fromMsg() rebuilds target_node and
// ec_node from the final GraspObject step; with a graph it also checks every node id and
// derives kind and surface_node the way the planner does. heavy and expected_objects are
// not on the wire and stay at their defaults.
ece::msg::GraspStrategy toMsg(const ece::grasp::GraspStrategy& strategy);
Result<ece::grasp::GraspStrategy> fromMsg(const ece::msg::GraspStrategy& msg, const ece::EceGraph* graph = nullptr,
                                          const std::string& field = "strategy");

// A plan reply: success, error, strategy, automaton and automaton_xml = ece::toXml(automaton).
// request and header are set by the bus Server. A failed result carries only its error.
ece::msg::GraspPlan toMsg(const ece::grasp::GraspPlanResult& result);
ece::msg::GraspPlan failedPlanMsg(const std::string& error);
// success == false needs a non-empty error; success == true needs a valid strategy and
// automaton (ece::validate) and, when automaton_xml is set, XML that parses.
// candidates / rejected are not on the wire.
Result<ece::grasp::GraspPlanResult> fromMsg(const ece::msg::GraspPlan& msg, const ece::EceGraph* graph = nullptr);

}  // namespace ece::grasp
