#pragma once
// Planner parameters and their one description. Names follow thesis Table 3.1 where the
// thesis has them; the rest are implementation choices. paramFields() drives the scene
// YAML reader, the wire encoding of PlanRequest.parameters, validation with bounds and the
// parameter table of services/motion_planner/README.md (a unit test compares them), so a
// new parameter is added in params.cpp and nowhere else.
#include "common/core/result.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace ece::planning {

// The goal metric. kJoint: joint-space distance to q_goal (2-DOF scenes). kTool: distance of
// the tool position to the tool position at q_goal [m] -- for redundant arms contact fixes
// the tool but not the null space, so a joint-space region would be unreachable by design.
enum class GoalSpace { kJoint, kTool };

struct PlannerParams {
  // --- Table 3.1 ---
  int particles = 20;         // N
  double delta_step = 0.05;   // simulation step (joint-space length)
  double epsilon_goal = 0.1;  // every particle within this distance of the goal
  GoalSpace goal_space = GoalSpace::kJoint;
  double gamma = 0.3;  // weight of d_Sigma in the NN metric; CERRT/CET: P(contact action)
  // CEET: how the NN weight changes while planning (thesis Sec. 3.3.3, Fig. 3.10): kConstant
  // uses gamma; the others are the thesis' CEET^beta_init, CEET^beta, CEET^k_s, CEET^r_s.
  enum class GammaSchedule { kConstant, kBetaInit, kBeta, kStuckCount, kSphereRadius };
  GammaSchedule gamma_schedule = GammaSchedule::kConstant;
  double beta_init = 0.1;
  double alpha = 0.1;            // rate of beta increase
  Eigen::VectorXd sigma_init;    // per joint
  Eigen::VectorXd sigma_motion;  // per joint
  // --- implementation parameters (meaning in params.cpp) ---
  double contact_tolerance = 0.01;
  double goal_bias = 0.1;
  bool slides = true;  // ConCERRT/ConCET: guarded slides among the contact actions
  // How a guarded action's motion noise grows along its travel t (ActionSimulator::
  // simulateParticle): true ("distance", the default): variance t sigma^2, thesis Sec. 3.1;
  // false ("line"): one draw for the commanded |dq|, spread along the straight line, variance
  // t^2 sigma^2 / |dq| (under-noised when it stops at contact early; what the contingent
  // scenes were tuned with). Both give |dq| sigma^2 at t = |dq|; connects and slides always
  // use the line.
  bool noise_per_distance = true;
  double range = 1.0;
  double epsilon_ec = 0.05;
  double epsilon_position = 0.0;
  double epsilon_angle = 0.2;
  double singularity_threshold = 1e-4;
  double orientation_weight = 0.0;
  double min_sphere_radius = 0.05;
  double robot_radius = 0.0;
  int sphere_samples = 24;
  int max_steer_steps = 200;
  // CEET restarts (extension, not in Alg. 2): an attempt that has gone restart_iterations x
  // Luby(k) iterations without reaching a sphere further along its sequence starts over on
  // a new sequence. Counted in iterations, so a seed gives the same plan on any machine.
  // Why Luby and why from the last progress: bench/RESULTS.md. 0: off.
  int restart_iterations = 1000;
  // Acceptance test (extension): a candidate plan is replayed with fresh start samples and
  // motion noise before it is returned, one run at a time, under Wald's sequential
  // probability ratio test of H0: p = acceptance_target against H1: p = acceptance_good with
  // both error rates acceptance_error (Planner::acceptCandidate). A plan whose success rate
  // is acceptance_target or below is returned with probability <= acceptance_error however
  // many candidates the search offers before it. acceptance_runs caps the replays; a test
  // still undecided there rejects. acceptance_runs = 0: off.
  int acceptance_runs = 600;
  double acceptance_target = 0.95;
  double acceptance_good = 0.98;
  double acceptance_error = 0.05;
  // Conservative belief (extension): actions are also simulated for sentinel particles, the
  // particles' deviation from the mean scaled by this factor; N = 20 samples under-represent
  // the tails (bench/RESULTS.md). <= 1: off.
  double belief_inflation = 1.5;
  // Guarded actions travel at most |dq| + overshoot * max(1, belief_inflation) *
  // sqrt(tr Sigma + |dq| |sigma_motion|^2) + 2 delta_step.
  double guard_overshoot = 3.0;
  // Threads propagating a belief's particles and replaying a candidate in the acceptance
  // test (1 or 2). The plan does not depend on it.
  int threads = 2;

  bool goalInToolSpace() const { return goal_space == GoalSpace::kTool; }
  // The same parameters for one thread (the executor, and the second thread's own simulator).
  PlannerParams serial() const {
    PlannerParams p = *this;
    p.threads = 1;
    return p;
  }
};

// One parameter: its name (the YAML key and the wire parameter name), where the thesis has
// it, what it means, its type and bounds, and how to read and write it.
struct ParamField {
  enum class Kind { kReal, kInteger, kChoice, kJointVector };
  std::string name;
  std::string symbol;  // thesis Table 3.1 symbol, "" for implementation parameters
  std::string meaning;
  Kind kind = Kind::kReal;
  double min = 0, max = 0;           // inclusive; kReal/kInteger/kJointVector entries
  bool min_exclusive = false;        // (min, max] instead of [min, max]
  std::vector<std::string> choices;  // kChoice: names, the wire value is the index
  // A dedicated PlanRequest field carries it ("particles", "goal_tolerance"), not the
  // parameters list.
  std::string wire_field;
  // Scalar kinds: the value as a number (kChoice: the index). kJointVector: unused.
  double (*get)(const PlannerParams&) = nullptr;
  void (*set)(PlannerParams&, double) = nullptr;
  // kJointVector: the vector member.
  Eigen::VectorXd PlannerParams::*vector = nullptr;

  // "" when v may be stored, else what is wrong: "must be in [0, 1]", "must be an integer".
  std::string problem(double v) const;
  // "[0, 1]", "> 0", ">= 0.0001", "joint or tool" (docs and errors).
  std::string bounds() const;
  // The value as the docs and YAML write it: "0.05", "1000", "tool".
  std::string format(double v) const;
};

const std::vector<ParamField>& paramFields();
const ParamField* findParamField(const std::string& name);
// "particles, delta_step, ..." for error messages.
std::string paramNames();

// Every field within its bounds, sigma_init / sigma_motion with one finite value >= 0 per
// joint. The error names the parameter: "gamma = 2 must be in [0, 1]".
Status validate(const PlannerParams& params, int dof);

}  // namespace ece::planning
