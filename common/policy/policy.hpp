#pragma once
// Policy: a DAG of belief nodes joined by action edges. Conformant planners (CERRT, CET,
// CEET) produce a chain; contingent planners produce branches: all edges leaving a node
// carry the same action and differ in the contact state observed after it.
//
//   Policy p;  int a = p.addNode(node_a);  int b = p.addNode(node_b);
//   p.addEdge({a, b, action, observed_contact, 1.0});
//   ValidationResult r = validatePolicy(p, simulator, 100, seed);   // Monte-Carlo replay
#include "common/belief/belief.hpp"
#include "common/robot/collision.hpp"

#include <Eigen/Core>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ece::policy {

enum class ActionType { kConnect, kGuardedMove, kSlide, kGuardedSlide };
const char* toString(ActionType t);
bool actionTypeFromString(const std::string& s, ActionType* out);

// An open-loop command: move every particle by the joint displacement `dq` (commanded
// relative to the source node's mean; q_target = mean + dq is what the planner aimed at).
struct Action {
  ActionType type = ActionType::kConnect;
  Eigen::VectorXd dq;
  Eigen::VectorXd q_target;
};

struct PolicyNode {
  std::vector<Eigen::VectorXd> particles;
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
  double sqrt_trace = 0.0;
  robot::ContactState contact;
  bool is_goal = false;
  static PolicyNode fromBelief(const belief::Belief& b, bool is_goal = false);
};

struct PolicyEdge {
  int from = -1;
  int to = -1;
  Action action;
  robot::ContactState observation;  // contact state expected (observed) after the action
  double probability = 1.0;         // fraction of particles that end in `observation`
};

class Policy {
 public:
  int addNode(PolicyNode n);
  void addEdge(PolicyEdge e);  // throws std::invalid_argument on unknown node ids
  const std::vector<PolicyNode>& nodes() const { return nodes_; }
  const std::vector<PolicyEdge>& edges() const { return edges_; }
  std::vector<int> outgoing(int node) const;
  int root() const { return nodes_.empty() ? -1 : 0; }
  bool empty() const { return nodes_.empty(); }
  bool isChain() const;
  // Joint-space length of the nominal (mean) path along the first branch.
  double pathLength() const;

 private:
  std::vector<PolicyNode> nodes_;
  std::vector<PolicyEdge> edges_;
};

// What the Monte-Carlo executor needs from a world model (the motion planner's action
// simulator, later a contingency executor's physics).
class PolicySimulator {
 public:
  virtual ~PolicySimulator() = default;
  virtual Eigen::VectorXd sampleStart(belief::Rng& rng) = 0;
  struct Outcome {
    bool ok = false;  // motion executed without an invalid configuration
    Eigen::VectorXd q;
    robot::ContactState contact;  // observed after the action
    std::string failure;
  };
  virtual Outcome execute(const Action& action, const PolicyNode& from, const Eigen::VectorXd& q, belief::Rng& rng) = 0;
  virtual bool reachedGoal(const Eigen::VectorXd& q) = 0;
};

struct ValidationResult {
  int runs = 0;
  int successes = 0;
  double success_rate() const { return runs ? static_cast<double>(successes) / runs : 0.0; }
  std::map<std::string, int> failures;  // reason -> count
  // Failed runs per policy edge (index into Policy::edges()): the edge whose action failed
  // or whose observation did not match; "goal not reached" counts on the last edge run.
  std::vector<int> edge_failures;
  // Pools another batch of replays of the same policy into this one.
  void add(const ValidationResult& other);
};

// Replays the policy `runs` times from fresh start samples with fresh motion noise. At a
// node the (shared) action of its outgoing edges is executed and the edge whose
// observation equals the observed contact state is followed; no match is a failure.
// A run succeeds when it ends in a leaf and the simulator says the goal is reached.
ValidationResult validatePolicy(const Policy& policy, PolicySimulator& sim, int runs, std::uint64_t seed);

}  // namespace ece::policy
