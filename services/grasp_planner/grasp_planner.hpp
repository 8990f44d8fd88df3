#pragma once
// ECE grasp planner (thesis Alg. 8, Sec. 6.2.2, 7.2.3): ECE graph -> grasp strategy ->
// hybrid automaton. Domain library, no DDS. A service main is a thin shell around:
//
//   auto cfg = ece::grasp::loadPlannerConfig("config/grasp_model.yaml", "config/hardware.yaml");
//   if (!cfg.config) { report(cfg.error); }
//   ece::grasp::GraspPlanner planner(*cfg.config);
//   planner.setMotionChecker(...);                  // optional: asks the motion planner
//   ece::grasp::GraspRequest req;                   // object_type, end_effector, mode, ...
//   ece::grasp::GraspPlanResult r = planner.plan(graph, req);
//   if (!r.success) { reply_failure(r.error); }     // r.error names the problem
//   else { reply(r.strategy, r.automaton); }        // ece::toXml(r.automaton) for Soma
//
// plan() never throws for bad input: an empty graph, no graspable node, edges to missing
// nodes, NaN frames, an unknown object type or end-effector all come back as
// success = false with a message. exportPddlDomain()/exportPddlProblem() write the same
// problem in PDDL 2.1 for external planners.

#include "common/ece_graph/ece_graph.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"
#include "services/grasp_planner/grasp_model.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ece::grasp {

// ---------------------------------------------------------------------------------------
// Hardware / application configuration (config/hardware.yaml), Sec. 6.1.3 and 7.2.3.
struct StrategyParams {
  double hand_speed_m_s = 0.1;         // |v_hand|, Sec. 6.1.3
  double heavy_hand_speed_m_s = 0.25;  // Sec. 6.1.4, heavy objects
  double grasp_force_n = 17.0;         // F_grasp, Sec. 6.1.3
  double heavy_grasp_force_n = 25.0;   // Sec. 6.1.4, heavy objects
  double slide_distance_m = 0.30;      // Sec. 6.1.3
  double finger_slope_deg = 15.0;      // theta, Sec. 6.1.3
  double finger_slope_bin_deg = 30.0;  // theta in a bin, Sec. 6.2.3
  double contact_force_n = 5.0;        // guarded descent stops on this support reaction
  double slide_press_force_n = 3.0;    // normal force kept while sliding
  double approach_height_m = 0.10;     // pre-approach height above the support surface
  double approach_standoff_m = 0.05;   // horizontal gap between hand and pile at touch-down
  double descent_overshoot_m = 0.05;   // guarded move target below the surface
  double wall_overshoot_m = 0.02;      // slide target beyond a wall, so F_grasp can fire
  double edge_overhang_m = 0.03;       // how far a flat object is pushed over an edge
  double connect_pile_retreat_m = 0.10;
  double hand_close_time_s = 2.0;
  double wrist_pitch_deg = 15.0;       // wrist roll of wall/corner grasps (Sec. 7.2.4, 7.3.3)
  double lift_height_m = 0.15;
  double rotation_speed_rad_s = 0.5;
  double convergence_epsilon = 0.005;  // pose convergence (NORM_TRANSFORM) threshold
};

struct SafetyLimits {
  std::vector<double> max_joint_speed_rad_s = {3, 3, 3, 3, 3, 3, 4};  // Soma defaults
  double max_force_l1_n = 35.0;
  double max_torque_l1_nm = 2.0;
};

// Controller class names written into the XML (what the executing manager instantiates).
struct ControllerTypes {
  std::string joint_move = "InterpolatedJointController";
  std::string cartesian_move = "InterpolatedHTransformController";
  std::string guarded_move = "InterpolatedHTransformController";
  std::string slide = "ForceHTransformController";
  std::string hand = "RBOHandController";
  std::string hold = "InterpolatedJointController";
  std::string control_set = "NakamuraControlSet";
};

// Motion feasibility (requests with check_motion, Sec. 7.2.3's "motion feasibility" of the
// Soma GUI). Not in the thesis: our model of the question. The hand is a box translating in
// x, y, z with the strategy's orientation held fixed; the graph's support surfaces and walls
// are slabs it must not penetrate (piles and objects are not obstacles: the hand pushes into
// granular piles and cages single objects by design).
struct MotionCheckParams {
  double hand_length_m = 0.16;         // box along the fingers (hand x)
  double hand_width_m = 0.10;          // across the palm (hand y)
  double hand_thickness_m = 0.05;      // along the palm normal (hand z)
  double wall_height_m = 0.30;         // perception gives a wall's foot, not its height
  double slab_thickness_m = 0.05;      // depth of the surface / wall slabs
  double approach_clearance_m = 0.02;  // approach goal: this far above the touch-down point
  double contact_gap_m = 0.002;        // slide: hand this far above the surface (< contact_tolerance_m)
  double contact_tolerance_m = 0.01;   // the motion planner's contact distance
  double slide_step_m = 0.005;         // resolution of the straight-slide sweep
  std::string planner = "rrt_connect"; // any motion_planner planner; belief planners use the sigmas
  double time_limit_s = 2.0;           // per phase
  int particles = 1;
  double sigma_init_m = 0.0;
  double sigma_motion_m = 0.0;
  double server_wait_s = 0.5;          // how long the process looks for a motion_planner
};

struct HardwareConfig {
  StrategyParams strategy;
  MotionCheckParams motion_check;
  SafetyLimits safety;
  ControllerTypes controllers;
  std::vector<double> home_joint_config_rad;  // empty: no joint move to a home pose first
  double wall_clearance_m = 0.05;             // epsilon of the geometric feasibility filter
  std::string operational_frame = "EE";
  std::string force_frame = "world";          // frame of force goals in jump conditions
};

struct PlannerConfig {
  GraspModel model;
  HardwareConfig hardware;
};

struct PlannerConfigLoad {
  std::optional<PlannerConfig> config;
  std::string error;
};
PlannerConfigLoad loadPlannerConfig(const std::string& model_yaml_path, const std::string& hardware_yaml_path);
struct HardwareConfigLoad {
  std::optional<HardwareConfig> config;
  std::string error;
};
HardwareConfigLoad parseHardwareConfig(const std::string& yaml_text, const std::string& source_name = "<string>");
std::string validate(const HardwareConfig& hw);

// ---------------------------------------------------------------------------------------
// Request and result.
enum class SelectionMode {
  Best,    // highest probability, then fewest steps (Sec. 6.2.2)
  Random,  // uniformly among strategies at or above min_probability
  Sample,  // at random, proportional to probability, among those at or above min_probability
};
const char* toString(SelectionMode mode);
std::optional<SelectionMode> selectionModeFromString(const std::string& name);

struct GraspRequest {
  std::string object_type = "tennis_ball_60g";
  std::string end_effector = "rbo_hand2";
  SelectionMode mode = SelectionMode::Best;
  double min_probability = 0.0;
  std::string start_node;           // node id the hand starts at; "" = free space
  bool check_motion = false;        // geometric filter + motion checker (if one is set)
  double alpha_deg = 0.0;           // hand vs wall normal / corner bisector, Sec. 6.1.2
  double beta_deg = 0.0;            // fingers vs direction of motion, Sec. 6.1.2
  std::uint64_t seed = 0;           // for Random / Sample
};

enum class StepAction { MoveHand, ConnectPile, GraspObject };
const char* toString(StepAction action);

// MoveHand: from -> to ("" from = free space). ConnectPile: from = pile, to = wall/corner.
// GraspObject: from = target pile/object, to = the ECE used (the pile itself when alone).
struct StrategyStep {
  StepAction action = StepAction::MoveHand;
  std::string from_node;
  std::string to_node;
};

enum class StrategyKind {
  PileAlone,  // granular EC alone
  Wall,       // granular + wall (pile-centred strategy with alpha/beta relative to the wall)
  Corner,     // granular + corner (slide along the bisector)
  Surface,    // surface grasp of a single object
  Edge,       // edge grasp of a single flat object
};
const char* toString(StrategyKind kind);

struct GraspStrategy {
  StrategyKind kind = StrategyKind::PileAlone;
  std::string target_node;  // the pile / object grasped
  std::string ec_node;      // the ECE used for the grasp (== target for PileAlone)
  std::string surface_node; // the support surface the hand slides on
  std::vector<StrategyStep> steps;
  double probability = 0.0;
  int hand_yaw_deg = 0;     // chosen hand yaw from the ECE's R set
  bool heavy = false;       // heavy strategy parameters in use
  double expected_objects = 1.0;  // 1 + multi-object rate (Sec. 6.1.4)

  int stepCount() const { return static_cast<int>(steps.size()); }
  bool usesConnectPile() const;
  // "MoveHand(free,surface) MoveHand(surface,pile) GraspObject(pile,pile)"
  std::string describe() const;
};

struct GraspPlanResult {
  bool success = false;
  std::string error;                      // why no plan; "" on success
  GraspStrategy strategy;
  HybridAutomaton automaton;
  std::vector<GraspStrategy> candidates;  // feasible, best first (probability, then steps)
  std::vector<std::string> rejected;      // "<strategy>: <reason>" for filtered candidates
};

// Returns "" when the strategy's motion is feasible, else the reason (e.g. the motion
// planner's answer). Called only for requests with check_motion.
using MotionChecker = std::function<std::string(const EceGraph&, const GraspStrategy&, const GraspRequest&)>;

class GraspPlanner {
 public:
  explicit GraspPlanner(PlannerConfig config);

  const PlannerConfig& config() const { return config_; }
  void setMotionChecker(MotionChecker checker) { motion_checker_ = std::move(checker); }

  // The whole pipeline: validate, search, filter, select, convert to a hybrid automaton.
  GraspPlanResult plan(const EceGraph& graph, const GraspRequest& request) const;

  // Every grasp strategy the symbolic search reaches (best path per (ECE, target)),
  // sorted best first. Empty with *error set on bad input.
  std::vector<GraspStrategy> enumerate(const EceGraph& graph, const GraspRequest& request, std::string* error) const;

  // Sec. 7.2.3 geometric filter: "" if kept, else why not (e.g. a surface grasp of an
  // object within wall_clearance_m of a wall it does not use).
  std::string geometricCheck(const EceGraph& graph, const GraspStrategy& strategy) const;

  // CONVERT(pi) of Alg. 8.
  HybridAutomaton toHybridAutomaton(const EceGraph& graph, const GraspStrategy& strategy,
                                    const GraspRequest& request) const;

 private:
  PlannerConfig config_;
  MotionChecker motion_checker_;
};

// Checks the request against the model: "" or e.g. "object_type \"banana\" is not in the grasp model".
std::string validateRequest(const GraspModel& model, const GraspRequest& request);

// ---------------------------------------------------------------------------------------
// PDDL 2.1 export (Sec. 6.2.2): the domain is fixed, the problem is the graph plus the
// model's probabilities for this request. Node ids are sanitised into PDDL names.
std::string exportPddlDomain();
// Empty string with *error set on bad input.
std::string exportPddlProblem(const EceGraph& graph, const GraspModel& model, const GraspRequest& request,
                              std::string* error = nullptr);
std::string pddlName(const std::string& node_id);
// What a `--pddl` flag does: writes both files; "" on success, else the reason.
std::string writePddlFiles(const std::string& domain_path, const std::string& problem_path, const EceGraph& graph,
                           const GraspModel& model, const GraspRequest& request);

// ---------------------------------------------------------------------------------------
// The bin-picking ECE graph of Fig. 6.14 (Ocado use case, Sec. 6.2.3): the bin bottom S,
// four walls W, four corners C and one pile P of `pile_cardinality` objects beside wall
// W0, with the bin tilted so the pile stays there. Edges from buildEdges().
EceGraph makeBinPickingGraph(int pile_cardinality = 10, const std::string& object_type = "tennis_ball_60g",
                             const HandParams& hand = HandParams{});

}  // namespace ece::grasp
