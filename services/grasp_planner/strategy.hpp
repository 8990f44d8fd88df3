#pragma once
// What the grasp planner is asked (GraspRequest) and what it answers: the symbolic
// strategy of MoveHand / ConnectPile / GraspObject steps (Sec. 6.2.2) and the plan result
// with its hybrid automaton. The wire types of Grasp.idl carry the same names.

#include "common/core/result.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"
#include "services/grasp_planner/grasp_model.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ece::grasp {

enum class SelectionMode {
  kBest,    // highest probability (within the model's probability_tolerance), then fewest steps (Sec. 6.2.2)
  kRandom,  // uniformly among strategies at or above min_probability
  kSample,  // at random, proportional to probability, among those at or above min_probability
};
const char* toString(SelectionMode mode);
std::optional<SelectionMode> selectionModeFromString(const std::string& name);

struct GraspRequest {
  std::string object_type = "tennis_ball_60g";
  std::string end_effector = "rbo_hand2";
  SelectionMode mode = SelectionMode::kBest;
  double min_probability = 0.0;
  std::string start_node;     // node id the hand starts at; "" = free space
  bool check_motion = false;  // geometric filter + motion checker (if one is set)
  double alpha_deg = 0.0;     // hand vs wall normal / corner bisector, Sec. 6.1.2
  double beta_deg = 0.0;      // fingers vs direction of motion, Sec. 6.1.2
  std::uint64_t seed = 0;     // for Random / Sample
  // Polled during the search and the motion checks; true ends the plan with "cancelled"
  // (a service shutting down). Not on the wire.
  std::function<bool()> cancel;
};

// Checks the request against the model: fails with e.g. "object_type \"banana\" is not in the grasp model".
Status validateRequest(const GraspModel& model, const GraspRequest& request);

// GraspModel::probability for one request's object, end-effector and hand orientation: how
// the planner and the PDDL export score a situation. The request must pass validateRequest.
class RequestProbability {
 public:
  RequestProbability(const GraspModel& model, const GraspRequest& request);
  double operator()(GraspEc ec, int cardinality, double corner_angle_deg = 180.0) const;

 private:
  const GraspModel& model_;
  const EndEffector& ee_;
  const ObjectType& type_;
  double alpha_deg_, beta_deg_;
};

enum class StepAction { kMoveHand, kConnectPile, kGraspObject };
const char* toString(StepAction action);

// MoveHand: from -> to ("" from = free space). ConnectPile: from = pile, to = wall/corner.
// GraspObject: from = target pile/object, to = the ECE used (the pile itself when alone).
struct StrategyStep {
  StepAction action = StepAction::kMoveHand;
  std::string from_node;
  std::string to_node;
};

enum class StrategyKind {
  kPileAlone,  // granular EC alone
  kWall,       // granular + wall (pile-centred strategy with alpha/beta relative to the wall)
  kCorner,     // granular + corner (slide along the bisector)
  kSurface,    // surface grasp of a single object
  kEdge,       // edge grasp of a single flat object
};
const char* toString(StrategyKind kind);
// The granular strategies slide the hand palm up along the support (Fig. 6.4's ramp);
// surface and edge grasps come down palm down onto a single object.
inline bool palmUp(StrategyKind kind) { return kind != StrategyKind::kSurface && kind != StrategyKind::kEdge; }

struct GraspStrategy {
  StrategyKind kind = StrategyKind::kPileAlone;
  std::string target_node;   // the pile / object grasped
  std::string ec_node;       // the ECE used for the grasp (== target for PileAlone)
  std::string surface_node;  // the support surface the hand slides on
  std::vector<StrategyStep> steps;
  double probability = 0.0;
  int hand_yaw_deg = 0;           // chosen hand yaw from the ECE's R set
  bool heavy = false;             // heavy strategy parameters in use
  double expected_objects = 1.0;  // 1 + multi-object rate (Sec. 6.1.4)
  // With an arm (hardware arm:): its configuration at the strategy's first hand pose, where
  // the automaton's joint move takes it (GraspPlanner::armCheck); empty otherwise.
  std::vector<double> arm_q;
  // Why the straight joint move from the home to arm_q is not clear, when the arm check let
  // the motion planner find the way (requests with check_motion); "" when it is clear.
  std::string arm_straight_clash;
  // The arm's approach as the motion planner planned it (check_motion with an arm): the
  // joint configurations between the home and arm_q, shortened and checked by the arm
  // check; the automaton passes them in order. Empty: the straight joint move.
  std::vector<std::vector<double>> arm_path;
  // Where the hand touches down in front of the target, as in strategy.approach_standoff_m;
  // < 0: that value. The arm check sets 0 (at the target region's edge) for a palm-up grasp
  // whose hand does not fit in front of a large pile at the standoff.
  double approach_standoff_m = -1.0;
  // How far the touch-down point lies beside the target's centre, along up x slide direction
  // (palm-up grasps). The arm check sets it for a wall or pile grasp whose hand does not fit
  // in front of the centre (a pile by a side wall), within the target region's width.
  double lateral_offset_m = 0.0;

  int stepCount() const { return static_cast<int>(steps.size()); }
  bool usesConnectPile() const;
  // "MoveHand(free,surface) MoveHand(surface,pile) GraspObject(pile,pile)"
  std::string describe() const;
};

// Not a Result: a failed plan still reports what was considered (candidates, rejected).
struct GraspPlanResult {
  bool success = false;
  std::string error;  // why no plan; "" on success
  GraspStrategy strategy;
  HybridAutomaton automaton;
  std::vector<GraspStrategy> candidates;  // feasible, best first (GraspPlanner::enumerate's order)
  std::vector<std::string> rejected;      // "<strategy>: <reason>" for filtered candidates
  // "<strategy>: <reason>" for candidates the motion checker got no answer for (not
  // chosen: their motion is unknown, not infeasible).
  std::vector<std::string> unanswered;
};

}  // namespace ece::grasp
