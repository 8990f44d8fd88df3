#pragma once
// Policy: a DAG of belief nodes joined by action edges. Conformant planners (CERRT, CET,
// CEET) produce a chain; contingent planners produce branches: all edges leaving a node
// carry the same action and differ in the contact state observed after it.
//
//   Policy p;  int a = p.addNode(node_a);  int b = p.addNode(node_b);
//   p.addEdge({a, b, action, observed_contact, 1.0});
//   ValidationResult r = validatePolicy(p, simulator, 100, seed);   // Monte-Carlo replay
//   double P = successProbability(p);                                // P(pi), thesis Sec. 4.3.2
//
// Which child an observation selects is the policy's sensor model's rule (observation.hpp).
#include "common/belief/belief.hpp"
#include "common/policy/observation.hpp"
#include "common/robot/collision.hpp"
#include "common/robot/named_contact.hpp"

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
  // Contingent planners (ConCERRT, ConCET): a guarded action ends at its target when no
  // contact changes on the way, and what is observed there selects the branch. Conformant
  // planners: it must end in a contact change, travelling up to a margin past the target.
  bool contingent = false;
};

struct PolicyNode {
  std::vector<Eigen::VectorXd> particles;
  Eigen::VectorXd mean;
  Eigen::MatrixXd covariance;
  double sqrt_trace = 0.0;
  robot::ContactState contact;
  bool is_goal = false;
  // A contingency the planner has not connected to the goal (yet): an anytime contingent
  // policy returned before P(pi) = 1 ends there without an action.
  bool unsolved = false;
  static PolicyNode fromBelief(const belief::Belief& b, bool is_goal = false);
};

struct PolicyEdge {
  int from = -1;
  int to = -1;
  Action action;
  // The contact state expected after the action: for tactile and force sensing that of the
  // partition's first particle, compared through Policy::sensing (what the sensors see of it).
  robot::ContactState observation;
  double probability = 1.0;  // fraction of the source belief's particles that end in `observation`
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
  // Contingencies: the branches beyond one per action (sum over nodes of out-degree - 1).
  int branchCount() const;
  // Joint-space length of the nominal (mean) path along the first branch.
  double pathLength() const;
  // How observations select edges (contact_state for the conformant planners).
  SensorModel sensing;

 private:
  std::vector<PolicyNode> nodes_;
  std::vector<PolicyEdge> edges_;
};

// P(pi): the probability mass that reaches a goal node, following edge probabilities from the
// root (unsolved contingencies contribute 0). 0 for an empty policy; the edges must form a DAG.
double successProbability(const Policy& policy);

// The structure a received policy must have, on names (what the wire carries) so that the
// motion planner's clients and the contingency executor check the same rules: edges join
// existing, distinct nodes; edges leaving one node share one action and target, and their
// probabilities are in [0, 1] and sum to 1; siblings expect distinct observations (under the
// policy's sensor model); every node that is neither a goal nor an unsolved contingency has an
// action; no cycle. Errors name `where` and the entry ("policy.edges[3] expects the same
// observation as edges[2] ({left}) from node 1").
struct GraphNode {
  bool is_goal = false;
  bool unsolved = false;
};
struct GraphEdge {
  int from = -1, to = -1;
  ActionType type = ActionType::kConnect;
  Eigen::VectorXd target;
  robot::NamedContacts observation;
  double probability = 1.0;
};
Status checkPolicyGraph(const std::vector<GraphNode>& nodes, const std::vector<GraphEdge>& edges,
                        const SensorModel& sensing, const std::string& where);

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
  // The contact state by name, for the sensor model. Default: links "link<i>", surfaces
  // "surface<j>" (enough for the contact_state and per-link tactile models).
  virtual robot::NamedContacts named(const robot::ContactState& c) const;
};

struct ValidationResult {
  int runs = 0;
  int successes = 0;
  double success_rate() const { return runs ? static_cast<double>(successes) / runs : 0.0; }
  std::map<std::string, int> failures;  // reason -> count
  // Failed runs per policy edge (index into Policy::edges()): the edge whose action failed
  // or whose observation did not match; "goal not reached" counts on the last edge run.
  std::vector<int> edge_failures;
  // Each run in order: where it stopped (the leaf it reached, else the configuration before
  // the action that failed or met an unexpected observation) and why ("" for a success).
  struct RunEnd {
    Eigen::VectorXd q;
    std::string failure;
  };
  std::vector<RunEnd> ends;
  // Pools another batch of replays of the same policy into this one.
  void add(const ValidationResult& other);
};

// Replays the policy `runs` times from fresh start samples with fresh motion noise. At a
// node the (shared) action of its outgoing edges is executed and the edge that the observed
// contact state selects (selectBranch under policy.sensing) is followed; none is the failure
// "<ACTION>: unexpected observation". A run that reaches an unsolved contingency fails with
// "unsolved contingency"; one that ends in another leaf succeeds when the simulator says the
// goal is reached.
ValidationResult validatePolicy(const Policy& policy, PolicySimulator& sim, int runs, std::uint64_t seed);

}  // namespace ece::policy
