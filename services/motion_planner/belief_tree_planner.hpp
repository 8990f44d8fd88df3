#pragma once
// The belief tree shared by the belief-space planners CERRT, CET and CEET_b/e (thesis Alg. 2
// and 5): nodes are particle beliefs joined by simulated actions. The base holds the tree and
// what every belief planner does with it -- the start belief, SIMULATE from a node, one Alg. 5
// expansion, GOAL_CONNECT, the acceptance test of a candidate plan and policy extraction; the
// planners add their sampling and search loop. The mean-only baselines (rrt_connect,
// ompl_rrt_connect) implement the Planner interface directly.
#include "services/motion_planner/nearest_neighbors.hpp"
#include "services/motion_planner/planner.hpp"

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace ece::motion_planner {

class BeliefTreePlanner : public Planner {
 public:
  const policy::Policy& policy() const override { return policy_; }
  PlannerStats stats() const override;
  const std::string& failure() const override { return failure_; }
  long valuesPerNode() const override { return static_cast<long>(problem_.model->dof()) * params_.particles; }
  bool plansFromBelief() const override { return true; }
  // Builds the collision checker, the action simulator and the goal region, then clear().
  void setup() override;
  void clear() override;

 protected:
  BeliefTreePlanner(PlanningProblem problem, std::uint64_t seed);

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
    // above it) unreliable, or no action can start from it (an invalid sentinel start).
    // Nearest-neighbour queries skip pruned nodes.
    bool pruned = false;
  };
  // The root: samples the start belief N(q_start, sigma_init) once per tree (a no-op while
  // the tree has its root); false with failure() set when the sample is invalid.
  bool ensureStart();
  int addNode(belief::Belief b, int parent, policy::Action a, std::vector<Eigen::VectorXd> sentinels = {});
  Eigen::Vector3d toolPosition(const Eigen::VectorXd& q) const;
  Eigen::VectorXd sampleUniform();
  // GOAL_CONNECT: simulate goalAction() from node `from`; on success append the goal node and
  // build the policy. The nominal mean path is checked first (cheap reject).
  bool goalConnect(int from);
  // The action GOAL_CONNECT tries from `from`: a CONNECT to q_goal; false when there is none.
  virtual bool goalAction(int from, policy::Action* a);
  void buildPolicy(int goal_node);
  // Acceptance test of the policy just built (see PlannerParams::acceptance_runs).
  bool acceptCandidate(bool goal_node_appended);
  // One Alg. 5 expansion toward q_rand (SELECT_ACTION with gamma, SIMULATE). Returns the new
  // node id or -1. Shared by CERRT, CET and CEET_e's random exploration.
  int expandToward(const Eigen::VectorXd& q_rand);
  // Nearest unpruned node by gamma * d_Sigma + (1 - gamma) * distance, the distance between
  // the mean and q in joint space (Alg. 5) or between the mean's tool position and p (Alg. 3).
  int nearestByConfiguration(const Eigen::VectorXd& q) const;
  int nearestByToolPosition(const Eigen::Vector3d& p) const;
  // SIMULATE from tree node `node` (its model variance; the root is the given start).
  ActionSimulator::BeliefResult simulateFrom(int node, const policy::Action& a);
  // What a failed plan's message adds: "; 3 candidate plans failed the acceptance test (the
  // last rejected after 12 replays, 9 successes)" when any did, and, when many expansions
  // failed with the particles on the same surfaces but different sensing links, "; N % of
  // the failed expansions ... make them one contact_state patch ...".
  std::string failureHints() const;
  // Joint-space length from q along the unit direction dir to the joint-limit box.
  double distanceToLimits(const Eigen::VectorXd& q, const Eigen::VectorXd& dir) const;

  PlanningProblem problem_;
  const PlannerParams& params_;
  belief::Rng rng_;
  std::unique_ptr<robot::CollisionChecker> checker_;
  std::unique_ptr<ActionSimulator> sim_;
  int tool_ = -1;
  GoalRegion goal_;
  std::vector<TreeNode> tree_;
  policy::Policy policy_;
  long iterations_ = 0;
  std::string failure_;
  int rejected_plans_ = 0;
  long acceptance_replays_ = 0;
  // The acceptance test's replay worlds, one per thread, built at the first candidate (their
  // collision checkers are as dear as the planner's own).
  std::vector<std::unique_ptr<ProblemSimulator>> worlds_;
  // The NN weight in use: params_.gamma, or CEET's schedule (PlannerParams::gamma_schedule).
  double gamma_ = 0.0;
  int restarts_ = 0;
  std::vector<int> policy_path_;    // tree node of each policy node of the policy just built
  std::string last_rejection_;      // SequentialAcceptance::summary of the last rejected candidate
  long failed_expansions_ = 0;      // simulateFrom outcomes that were not valid
  long same_surface_failures_ = 0;  // of those, particles on the same surfaces with other links
  std::set<int> same_surface_links_;

 private:
  // nearestLinear over the unpruned nodes with cost gamma * d_Sigma + (1 - gamma) * distance(node).
  template <class Distance>
  int nearestNode(const Distance& distance) const {
    return nearestLinear(tree_.size(),
                         [&](std::size_t i) {
                           const TreeNode& n = tree_[i];
                           if (n.pruned) return std::numeric_limits<double>::infinity();
                           return gamma_ * n.belief.sqrtTrace() + (1.0 - gamma_) * distance(n);
                         })
        .index;
  }
};

}  // namespace ece::motion_planner
