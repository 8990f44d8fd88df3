#pragma once
// Planner framework shared by every planner (OMPL style): a planner is constructed on a
// PlanningProblem and a seed, then setup(), solve(termination), policy(), clear().
// Shared pieces: the termination condition, joint-space sampler, linear nearest-neighbour
// search, the belief tree, GOAL_CONNECT and policy extraction.
#include "common/belief/belief.hpp"
#include "common/policy/policy.hpp"
#include "common/robot/collision.hpp"
#include "services/motion_planner/actions.hpp"
#include "common/planning/request.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ece::motion_planner {

// The validated request (common/planning) and the statistics every planner reports.
using planning::PlannerStats;
using planning::PlanningProblem;

class Termination {
 public:
  // `stop`, when set, is polled with the clock: a service ends a running plan on shutdown
  // instead of holding the process until the time limit.
  explicit Termination(double seconds, long max_iterations = -1, std::function<bool()> stop = {});
  bool operator()(long iteration) const;
  double elapsed() const;
  bool stopped() const { return stop_ && stop_(); }

 private:
  std::chrono::steady_clock::time_point start_, deadline_;
  long max_iterations_;
  std::function<bool()> stop_;
};

class Planner {
 public:
  Planner(PlanningProblem problem, std::uint64_t seed);
  virtual ~Planner();
  virtual std::string name() const = 0;
  // Builds the collision checker and simulator (and, for CET/CEET, the wavefront spheres).
  // Throws std::invalid_argument for an unknown tool link. An invalid start belief is a
  // solve() failure, reported by failure().
  virtual void setup();
  virtual bool solve(const Termination& termination) = 0;
  virtual void clear();
  const policy::Policy& policy() const { return policy_; }
  PlannerStats stats() const;
  const std::string& failure() const { return failure_; }

 protected:
  struct TreeNode {
    belief::Belief belief;
    int parent = -1;
    policy::Action action;  // action from parent
    Eigen::Vector3d p_tool = Eigen::Vector3d::Zero();
    // End configurations of the action's sentinel particles (PlannerParams::belief_inflation).
    std::vector<Eigen::VectorXd> sentinels;
    // Per-joint variance the belief has at least by the motion model: sigma_init^2 at the
    // root, + |dq| sigma_motion^2 for every CONNECT and every SLIDE that keeps its contacts;
    // a contact event (a guarded action or a slide ending in another contact state) restarts
    // it from the sample variance (the event localizes in directions the model does not track).
    Eigen::VectorXd model_var;
    // Removed from the search: the acceptance test found the edge into this node (or one
    // above it) unreliable. Nearest-neighbour queries skip pruned nodes.
    bool pruned = false;
  };
  int addNode(belief::Belief b, int parent, policy::Action a, std::vector<Eigen::VectorXd> sentinels = {});
  Eigen::Vector3d toolPosition(const Eigen::VectorXd& q) const;
  Eigen::VectorXd sampleUniform();
  bool inGoal(const belief::Belief& b) const;
  bool inGoal(const Eigen::VectorXd& q) const;
  // inGoal for the node's particles and its sentinels (GOAL_CONNECT with margin).
  bool nodeInGoal(const TreeNode& n) const;
  // Largest goal-metric distance of any particle from the belief's mean (spread).
  double goalSpread(const belief::Belief& b) const;
  // GOAL_CONNECT: simulate a CONNECT from node `from` to q_goal; on success append the goal
  // node and build the policy. The nominal mean path is checked first (cheap reject).
  bool goalConnect(int from);
  void buildPolicy(int goal_node);
  // Acceptance test of the policy just built (see PlannerParams::acceptance_runs).
  bool acceptCandidate(bool goal_node_appended);
  // One Alg. 5 expansion toward q_rand (SELECT_ACTION with gamma, SIMULATE). Returns the new
  // node id or -1. Shared by CERRT, CET and CEET_e's random exploration.
  int expandToward(const Eigen::VectorXd& q_rand);
  int nearestByConfiguration(const Eigen::VectorXd& q) const;
  // SIMULATE from tree node `node` (its model variance; the root is the given start).
  ActionSimulator::BeliefResult simulateFrom(int node, const policy::Action& a);
  // Joint-space length from q along the unit direction dir to the joint-limit box.
  double distanceToLimits(const Eigen::VectorXd& q, const Eigen::VectorXd& dir) const;

  PlanningProblem problem_;
  const PlannerParams& params_;
  belief::Rng rng_;
  std::unique_ptr<robot::CollisionChecker> checker_;
  std::unique_ptr<ActionSimulator> sim_;
  int tool_ = -1;
  std::vector<TreeNode> tree_;
  policy::Policy policy_;
  long iterations_ = 0;
  std::string failure_;
  int rejected_plans_ = 0;
  int restarts_ = 0;
  std::vector<int> policy_path_;  // tree node of each policy node of the policy just built
};

// The executor's world model: single particles through the planner's action simulator,
// starts from N(q_start, sigma_init), goal test with the problem's goal metric.
class ProblemSimulator : public policy::PolicySimulator {
 public:
  explicit ProblemSimulator(const PlanningProblem& problem);
  Eigen::VectorXd sampleStart(belief::Rng& rng) override;
  Outcome execute(const policy::Action& a, const policy::PolicyNode& from, const Eigen::VectorXd& q, belief::Rng& rng) override;
  bool reachedGoal(const Eigen::VectorXd& q) override;

 private:
  const PlanningProblem& problem_;
  robot::CollisionChecker checker_;
  ActionSimulator sim_;
  int tool_;
};

}  // namespace ece::motion_planner
