#pragma once
// Concrete planners, one file each. Construct through makePlanner(name, ...) in registry.hpp.
#include "services/motion_planner/belief_tree_planner.hpp"
#include "services/motion_planner/planner.hpp"
#include "services/motion_planner/registry.hpp"
#include "services/motion_planner/wavefront.hpp"

#include <limits>

namespace ece::motion_planner {

// Term i (1-based) of the Luby restart sequence 1, 1, 2, 1, 1, 2, 4, 1, 1, 2, ...
long lubyTerm(long i);

// CERRT and CET (Alg. 5, cerrt.cpp). restrict_to_spheres: CET (samples inside the wavefront
// sphere sequence), otherwise CERRT (samples the whole configuration space).
class CerrtPlanner : public BeliefTreePlanner {
 public:
  CerrtPlanner(const PlanningProblem& problem, std::uint64_t seed, bool restrict_to_spheres);
  std::string name() const override { return restrict_ ? "cet" : "cerrt"; }
  // CET: also the wavefront sphere sequence.
  void setup() override;
  bool solve(const Termination& termination) override;
  const SphereSequence& spheres() const { return spheres_; }

 private:
  Eigen::VectorXd sample();
  bool restrict_;
  SphereSequence spheres_;
};

// CEET (Alg. 2-4, ceet.cpp). escape_by_backtracking: CEET_b, otherwise CEET_e (random exploration).
class CeetPlanner : public BeliefTreePlanner {
 public:
  CeetPlanner(const PlanningProblem& problem, std::uint64_t seed, bool escape_by_backtracking);
  std::string name() const override { return backtrack_ ? "ceet_b" : "ceet_e"; }
  // Also the wavefront sphere sequence.
  void setup() override;
  bool solve(const Termination& termination) override;
  void clear() override;
  const SphereSequence& spheres() const { return spheres_; }
  // Counters exposed for tests and benchmarks.
  int backtracks() const { return backtracks_; }
  int randomPhases() const { return random_phases_; }
  // The furthest sphere of the current sequence reached (CEET_b: drops after a rejected plan).
  int reachedSphere() const { return reached_; }

 private:
  struct Steered {
    policy::Action action;
    bool moved = false;
  };
  Steered steer(const belief::Belief& near, const Eigen::Vector3d& p_sample, const Eigen::Quaterniond& R_sample);
  int expandGuided(int s, int s_next, double beta);
  bool goalAction(int from, policy::Action* a) override;
  // After the acceptance test pruned a subtree (CEET_b only): the furthest sphere up to s that
  // an unpruned node's mean tool frame lies in. Otherwise s would stay where only pruned nodes
  // were, and no node could count as progress until the escape rule fired.
  int resyncSphere(int s) const;
  enum class Attempt { kSolved, kFailed, kOutOfPatience };
  // One CEET search (Alg. 2) on the current sphere sequence. Gives up after `patience`
  // iterations without reaching a sphere further along it (< 0: never).
  Attempt search(const Termination& termination, long patience);
  // The NN weight for the next iteration under PlannerParams::gamma_schedule.
  double scheduledGamma(double beta, int k_s, int s_next) const;

  bool backtrack_;
  SphereSequence spheres_;
  int backtracks_ = 0, random_phases_ = 0, reached_ = 0;
  Eigen::Matrix<bool, 3, 1> task_axes_;
};

// ConCERRT and ConCET (thesis Ch. 4, Alg. 6-7, concerrt.cpp): contingent planning with
// contact sensing. A forest of belief trees, one per open contingency; every action's
// outcome is partitioned by what the problem's sensor model observes, each partition a
// child belief with probability |partition| / |parent|; a tree is solved when one of its
// beliefs connects to the goal region or to a belief already connected to it (Mahalanobis
// test), and the path's other partitions become new open contingencies. Anytime: the best
// policy and its P(pi) are kept; solve() returns true once a policy reaches the goal with
// any probability, at P(pi) = 1 or when time runs out. restrict_to_spheres: ConCET (samples
// in the wavefront sphere sequence, as CET), otherwise ConCERRT.
class ConcerrtPlanner : public Planner {
 public:
  ConcerrtPlanner(PlanningProblem problem, std::uint64_t seed, bool restrict_to_spheres);
  std::string name() const override { return restrict_ ? "concet" : "concerrt"; }
  void setup() override;
  bool solve(const Termination& termination) override;
  void clear() override;
  const policy::Policy& policy() const override { return policy_; }
  PlannerStats stats() const override;
  const std::string& failure() const override { return failure_; }
  long valuesPerNode() const override { return static_cast<long>(problem_.model->dof()) * params_.particles; }
  bool plansFromBelief() const override { return true; }
  double successProbability() const { return p_success_; }
  int openContingencies() const;

 private:
  struct Node {
    belief::Belief belief;                      // contact(): the first particle's (representative)
    std::vector<robot::ContactState> contacts;  // per particle
    policy::Observation observation;            // what the sensors report, shared by the particles
    int tree = -1, parent = -1;
    policy::Action action;      // from the parent
    double probability = 1.0;   // |partition| / |parent's particles|
    std::vector<int> siblings;  // the partitions of the same action, this one included
    double family_sigma = 0.0;  // d_Sigma(b) + sum of the siblings' d_Sigma
    bool is_goal = false, connected = false;
    double reach = 0.0;         // probability of reaching it from the start (in the policy)
    Eigen::MatrixXd precision;  // (Sigma + tol^2 I)^-1, for connected beliefs
    // In the policy: the action taken here and the children it leads to.
    policy::Action out_action;
    std::vector<int> out_children;
  };
  struct Tree {
    int root = -1;
    std::vector<int> nodes;
    bool solved = false;
  };
  int addNode(Node n);
  Eigen::VectorXd sample();
  Eigen::Vector3d toolPosition(const Eigen::VectorXd& q) const;
  int nearest(const Tree& t, const Eigen::VectorXd& q) const;
  void expand(int tree, const Termination& termination);
  // Simulates `a` from node `from` and partitions the outcome; false when a particle fails.
  bool simulatePartitioned(int from, const policy::Action& a, std::vector<Node>* partitions);
  // GOAL_CONNECT of node x (Alg. 7 line 9); on success x's policy edges are set.
  bool goalConnect(int x);
  bool connectToGoalRegion(int x);
  bool connectTo(int x, int target, const std::vector<char>& forbidden);
  double mahalanobisMax(const std::vector<Eigen::VectorXd>& particles, const Eigen::VectorXd& shift,
                        const Node& target) const;
  // Policy UPDATE, B_open UPDATE and B_connected UPDATE (Alg. 6 lines 8-10) for tree t solved at x.
  void solved(int t, int x);
  void rebuildPolicy();
  void reconnectOpen();
  double edgeProbability(int from, int to) const;
  // Policy nodes from which `node` can be reached (targets that would close a cycle).
  std::vector<char> ancestors(int node) const;
  void report(const Termination& termination, bool improved);
  // The open tree to expand next (see concerrt.cpp).
  int chooseTree();

  PlanningProblem problem_;
  const PlannerParams& params_;
  bool restrict_;
  belief::Rng rng_;
  std::unique_ptr<robot::CollisionChecker> checker_;
  std::unique_ptr<ActionSimulator> sim_;
  int tool_ = -1;
  GoalRegion goal_;
  SphereSequence spheres_;
  std::vector<Node> nodes_;
  std::vector<Tree> trees_;
  std::vector<int> connected_;             // B_connected without the goal region itself
  std::vector<std::vector<int>> parents_;  // per node, its parents in the policy (rebuildPolicy)
  policy::Policy policy_;
  double p_success_ = 0.0;
  long iterations_ = 0;
  double last_report_s_ = 0.0;
  std::string failure_;
};

// Uncertainty-unaware baseline (rrt_connect.cpp): RRT-Connect (Kuffner & LaValle 2000) on the
// mean configuration; edges are CONNECT actions checked every delta_step.
class RrtConnectPlanner : public Planner {
 public:
  RrtConnectPlanner(PlanningProblem problem, std::uint64_t seed);
  std::string name() const override { return "rrt_connect"; }
  void setup() override;
  bool solve(const Termination& termination) override;
  void clear() override;
  const policy::Policy& policy() const override { return policy_; }
  PlannerStats stats() const override;
  const std::string& failure() const override { return failure_; }
  long valuesPerNode() const override { return problem_.model->dof(); }
  bool plansFromBelief() const override { return false; }

 private:
  struct Tree {
    std::vector<Eigen::VectorXd> q;
    std::vector<int> parent;
  };
  enum class Extend { kTrapped, kAdvanced, kReached };
  Extend extend(Tree& t, const Eigen::VectorXd& target);
  bool motionValid(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

  PlanningProblem problem_;
  const PlannerParams& params_;
  belief::Rng rng_;
  std::unique_ptr<robot::CollisionChecker> checker_;
  Tree ta_, tb_;
  long nodes_ = 0;  // of both trees, at the end of solve()
  long iterations_ = 0;
  policy::Policy policy_;
  std::string failure_;
};

// OMPL's RRTConnect with the same collision checker (validity of the mean configuration),
// ompl_rrt_connect.cpp.
class OmplRrtConnectPlanner : public Planner {
 public:
  OmplRrtConnectPlanner(PlanningProblem problem, std::uint64_t seed);
  std::string name() const override { return "ompl_rrt_connect"; }
  void setup() override;
  bool solve(const Termination& termination) override;
  void clear() override;
  const policy::Policy& policy() const override { return policy_; }
  PlannerStats stats() const override;
  const std::string& failure() const override { return failure_; }
  long valuesPerNode() const override { return problem_.model->dof(); }
  bool plansFromBelief() const override { return false; }

 private:
  PlanningProblem problem_;
  belief::Rng rng_;
  std::unique_ptr<robot::CollisionChecker> checker_;
  long nodes_ = 0;  // OMPL's planner data vertices
  policy::Policy policy_;
  std::string failure_;
};

// Policy for a mean-only waypoint path: single-particle nodes joined by CONNECT edges.
policy::Policy waypointPolicy(const std::vector<Eigen::VectorXd>& path, robot::CollisionChecker& checker);

}  // namespace ece::motion_planner
