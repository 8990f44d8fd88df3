#include "services/grasp_planner/wire.hpp"

#include <cmath>

namespace ece::grasp {

using convert::fromMsg;
using convert::toMsg;

namespace {

template <class T>
Result<T> fail(std::string why) {
  return Result<T>::fail(std::move(why));
}

std::string indexed(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }

}  // namespace

ece::msg::SelectionMode toMsg(ece::grasp::SelectionMode mode) {
  switch (mode) {
    case ece::grasp::SelectionMode::kBest: return ece::msg::SELECT_BEST;
    case ece::grasp::SelectionMode::kRandom: return ece::msg::SELECT_RANDOM;
    case ece::grasp::SelectionMode::kSample: return ece::msg::SELECT_SAMPLE;
  }
  return ece::msg::SELECT_BEST;
}

Result<ece::grasp::SelectionMode> fromMsg(ece::msg::SelectionMode mode, const std::string& field) {
  using R = Result<ece::grasp::SelectionMode>;
  switch (mode) {
    case ece::msg::SELECT_BEST: return R::ok(ece::grasp::SelectionMode::kBest);
    case ece::msg::SELECT_RANDOM: return R::ok(ece::grasp::SelectionMode::kRandom);
    case ece::msg::SELECT_SAMPLE: return R::ok(ece::grasp::SelectionMode::kSample);
  }
  return fail<ece::grasp::SelectionMode>(field + " = " + std::to_string(static_cast<std::uint32_t>(mode)) +
                                         " is not a known SelectionMode (0..2)");
}

ece::msg::StepAction toMsg(ece::grasp::StepAction action) {
  switch (action) {
    case ece::grasp::StepAction::kMoveHand: return ece::msg::STEP_MOVE_HAND;
    case ece::grasp::StepAction::kConnectPile: return ece::msg::STEP_CONNECT_PILE;
    case ece::grasp::StepAction::kGraspObject: return ece::msg::STEP_GRASP_OBJECT;
  }
  return ece::msg::STEP_MOVE_HAND;
}

Result<ece::grasp::StepAction> fromMsg(ece::msg::StepAction action, const std::string& field) {
  using R = Result<ece::grasp::StepAction>;
  switch (action) {
    case ece::msg::STEP_MOVE_HAND: return R::ok(ece::grasp::StepAction::kMoveHand);
    case ece::msg::STEP_CONNECT_PILE: return R::ok(ece::grasp::StepAction::kConnectPile);
    case ece::msg::STEP_GRASP_OBJECT: return R::ok(ece::grasp::StepAction::kGraspObject);
  }
  return fail<ece::grasp::StepAction>(field + " = " + std::to_string(static_cast<std::uint32_t>(action)) +
                                      " is not a known StepAction (0..2)");
}

ece::msg::StrategyStep toMsg(const ece::grasp::StrategyStep& step) {
  ece::msg::StrategyStep m;
  m.action(toMsg(step.action));
  m.from_node(step.from_node);
  m.to_node(step.to_node);
  return m;
}

Result<ece::grasp::StrategyStep> fromMsg(const ece::msg::StrategyStep& msg, const std::string& field) {
  auto action = fromMsg(msg.action(), field + ".action");
  if (!action) return fail<ece::grasp::StrategyStep>(action.error());
  ece::grasp::StrategyStep s{*action, msg.from_node(), msg.to_node()};
  // MoveHand may start in free space (""); every other endpoint names a node.
  if (s.to_node.empty()) return fail<ece::grasp::StrategyStep>(field + ".to_node is empty");
  if (s.action != ece::grasp::StepAction::kMoveHand && s.from_node.empty()) {
    return fail<ece::grasp::StrategyStep>(field + ".from_node is empty for " + ece::grasp::toString(s.action));
  }
  return Result<ece::grasp::StrategyStep>::ok(std::move(s));
}

ece::msg::GraspRequest toMsg(const ece::grasp::GraspRequest& r) {
  ece::msg::GraspRequest m;
  m.object_type(r.object_type);
  m.end_effector(r.end_effector);
  m.mode(toMsg(r.mode));
  m.min_probability(r.min_probability);
  m.check_motion(r.check_motion);
  m.start_node(r.start_node);
  m.alpha_deg(r.alpha_deg);
  m.beta_deg(r.beta_deg);
  m.seed(r.seed);
  return m;
}

Result<ece::grasp::GraspRequest> fromMsg(const ece::msg::GraspRequest& msg) {
  using R = Result<ece::grasp::GraspRequest>;
  ece::grasp::GraspRequest r;
  if (msg.object_type().empty()) return R::fail("object_type is empty");
  if (msg.end_effector().empty()) return R::fail("end_effector is empty");
  r.object_type = msg.object_type();
  r.end_effector = msg.end_effector();
  auto mode = fromMsg(msg.mode(), "mode");
  if (!mode) return R::fail(mode.error());
  r.mode = *mode;
  if (!(msg.min_probability() >= 0.0 && msg.min_probability() <= 1.0)) {  // also catches NaN
    return R::fail("min_probability = " + std::to_string(msg.min_probability()) + " is not in [0, 1]");
  }
  r.min_probability = msg.min_probability();
  if (!std::isfinite(msg.alpha_deg())) return R::fail("alpha_deg is not finite");
  if (!std::isfinite(msg.beta_deg())) return R::fail("beta_deg is not finite");
  r.alpha_deg = msg.alpha_deg();
  r.beta_deg = msg.beta_deg();
  r.check_motion = msg.check_motion();
  r.start_node = msg.start_node();
  r.seed = msg.seed();
  return R::ok(std::move(r));
}

ece::msg::GraspStrategy toMsg(const ece::grasp::GraspStrategy& s) {
  ece::msg::GraspStrategy m;
  for (const ece::grasp::StrategyStep& step : s.steps) m.steps().push_back(toMsg(step));
  m.probability(s.probability);
  m.hand_yaw_deg(s.hand_yaw_deg);
  return m;
}

Result<ece::grasp::GraspStrategy> fromMsg(const ece::msg::GraspStrategy& msg, const ece::EceGraph* graph,
                                          const std::string& field) {
  using R = Result<ece::grasp::GraspStrategy>;
  using ece::grasp::StepAction;
  using ece::grasp::StrategyKind;
  ece::grasp::GraspStrategy s;
  if (msg.steps().empty()) return R::fail(field + ".steps is empty");
  for (std::size_t i = 0; i < msg.steps().size(); ++i) {
    auto step = fromMsg(msg.steps()[i], indexed(field + ".steps", i));
    if (!step) return R::fail(step.error());
    const bool last = i + 1 == msg.steps().size();
    if ((step->action == StepAction::kGraspObject) != last) {
      return R::fail(indexed(field + ".steps", i) + ".action: a strategy ends with its only GraspObject");
    }
    if (graph) {
      for (const auto& [name, id] : {std::pair{"from_node", &step->from_node}, std::pair{"to_node", &step->to_node}}) {
        if (!id->empty() && !graph->find(*id)) {
          return R::fail(indexed(field + ".steps", i) + "." + name + " \"" + *id + "\" is not a node of the graph");
        }
      }
    }
    s.steps.push_back(std::move(*step));
  }
  if (!(msg.probability() >= 0.0 && msg.probability() <= 1.0)) {
    return R::fail(field + ".probability = " + std::to_string(msg.probability()) + " is not in [0, 1]");
  }
  s.probability = msg.probability();
  if (msg.hand_yaw_deg() < 0 || msg.hand_yaw_deg() >= 360) {
    return R::fail(field + ".hand_yaw_deg = " + std::to_string(msg.hand_yaw_deg()) + " is not in [0, 360)");
  }
  s.hand_yaw_deg = msg.hand_yaw_deg();
  s.target_node = s.steps.back().from_node;
  s.ec_node = s.steps.back().to_node;
  if (graph) {
    // Derived as GraspPlanner::enumerate() records them.
    const ece::EceNode& ec = graph->nodes[*graph->find(s.ec_node)];
    switch (ec.kind) {
      case ece::EcKind::kWall: s.kind = StrategyKind::kWall; break;
      case ece::EcKind::kCorner: s.kind = StrategyKind::kCorner; break;
      case ece::EcKind::kSurface: s.kind = StrategyKind::kSurface; break;
      case ece::EcKind::kEdge: s.kind = StrategyKind::kEdge; break;
      case ece::EcKind::kPile:
      case ece::EcKind::kObject: s.kind = StrategyKind::kPileAlone; break;
    }
    for (const ece::grasp::StrategyStep& step : s.steps) {
      const auto idx = graph->find(step.to_node);
      if (step.action == StepAction::kMoveHand && idx && graph->nodes[*idx].kind == ece::EcKind::kSurface) {
        s.surface_node = step.to_node;
      }
    }
    if (s.surface_node.empty()) {  // started on the surface: any surface connected to the target
      const std::size_t target = *graph->find(s.target_node);
      for (std::size_t i = 0; i < graph->nodes.size(); ++i) {
        if (graph->nodes[i].kind == ece::EcKind::kSurface && (graph->hasEdge(i, target) || graph->hasEdge(target, i))) {
          s.surface_node = graph->nodes[i].id;
          break;
        }
      }
    }
  }
  return R::ok(std::move(s));
}

ece::msg::GraspPlan toMsg(const ece::grasp::GraspPlanResult& result) {
  if (!result.success) return failedPlanMsg(result.error.empty() ? "grasp planning failed" : result.error);
  ece::msg::GraspPlan m;
  m.success(true);
  m.strategy(toMsg(result.strategy));
  m.automaton(toMsg(result.automaton));
  m.automaton_xml(ece::toXml(result.automaton));
  return m;
}

ece::msg::GraspPlan failedPlanMsg(const std::string& error) {
  ece::msg::GraspPlan m;
  m.success(false);
  m.error(error);
  return m;
}

Result<ece::grasp::GraspPlanResult> fromMsg(const ece::msg::GraspPlan& msg, const ece::EceGraph* graph) {
  using R = Result<ece::grasp::GraspPlanResult>;
  ece::grasp::GraspPlanResult r;
  r.success = msg.success();
  r.error = msg.error();
  if (!r.success) {
    if (r.error.empty()) return R::fail("error is empty although success is false");
    return R::ok(std::move(r));
  }
  if (!r.error.empty()) return R::fail("error is set although success is true: " + r.error);
  auto strategy = fromMsg(msg.strategy(), graph, "strategy");
  if (!strategy) return R::fail(strategy.error());
  r.strategy = std::move(*strategy);
  auto ha = fromMsg(msg.automaton());
  if (!ha) return R::fail("automaton." + ha.error());
  r.automaton = std::move(*ha);
  if (!msg.automaton_xml().empty()) {
    const auto parsed = ece::fromXml(msg.automaton_xml());
    if (!parsed) return R::fail("automaton_xml: " + parsed.error());
  }
  return R::ok(std::move(r));
}

}  // namespace ece::grasp
