#include "common/policy/policy.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

namespace ece::policy {

const char* toString(ActionType t) {
  switch (t) {
    case ActionType::kConnect: return "CONNECT";
    case ActionType::kGuardedMove: return "GUARDED_MOVE";
    case ActionType::kSlide: return "SLIDE";
    case ActionType::kGuardedSlide: return "GUARDED_SLIDE";
  }
  return "UNKNOWN";
}

bool actionTypeFromString(const std::string& s, ActionType* out) {
  for (auto t : {ActionType::kConnect, ActionType::kGuardedMove, ActionType::kSlide, ActionType::kGuardedSlide})
    if (s == toString(t)) {
      *out = t;
      return true;
    }
  return false;
}

PolicyNode PolicyNode::fromBelief(const belief::Belief& b, bool is_goal) {
  PolicyNode n;
  n.particles = b.particles();
  n.mean = b.mean();
  n.covariance = b.covariance();
  n.sqrt_trace = b.sqrtTrace();
  n.contact = b.contact();
  n.is_goal = is_goal;
  return n;
}

int Policy::addNode(PolicyNode n) {
  nodes_.push_back(std::move(n));
  return static_cast<int>(nodes_.size()) - 1;
}

void Policy::addEdge(PolicyEdge e) {
  const int n = static_cast<int>(nodes_.size());
  if (e.from < 0 || e.from >= n || e.to < 0 || e.to >= n || e.from == e.to)
    throw std::invalid_argument("policy edge " + std::to_string(e.from) + "->" + std::to_string(e.to) +
                                " names an unknown node");
  edges_.push_back(std::move(e));
}

std::vector<int> Policy::outgoing(int node) const {
  std::vector<int> out;
  for (size_t i = 0; i < edges_.size(); ++i)
    if (edges_[i].from == node) out.push_back(static_cast<int>(i));
  return out;
}

bool Policy::isChain() const {
  for (size_t i = 0; i < nodes_.size(); ++i)
    if (outgoing(static_cast<int>(i)).size() > 1) return false;
  return true;
}

int Policy::branchCount() const {
  int n = 0;
  for (std::size_t i = 0; i < nodes_.size(); ++i) n += std::max(0, static_cast<int>(outgoing(static_cast<int>(i)).size()) - 1);
  return n;
}

double Policy::pathLength() const {
  double len = 0.0;
  int node = root();
  for (size_t guard = 0; node >= 0 && guard <= edges_.size(); ++guard) {
    const auto out = outgoing(node);
    if (out.empty()) break;
    const auto& e = edges_[static_cast<size_t>(out.front())];
    len += (nodes_[static_cast<size_t>(e.to)].mean - nodes_[static_cast<size_t>(e.from)].mean).norm();
    node = e.to;
  }
  return len;
}

void ValidationResult::add(const ValidationResult& other) {
  runs += other.runs;
  successes += other.successes;
  for (const auto& [why, n] : other.failures) failures[why] += n;
  if (edge_failures.size() < other.edge_failures.size()) edge_failures.resize(other.edge_failures.size(), 0);
  for (size_t e = 0; e < other.edge_failures.size(); ++e) edge_failures[e] += other.edge_failures[e];
  ends.insert(ends.end(), other.ends.begin(), other.ends.end());
}

robot::NamedContacts PolicySimulator::named(const robot::ContactState& c) const {
  robot::NamedContacts out;
  for (const auto& x : c.contacts)
    out.push_back({"link" + std::to_string(x.link), "surface" + std::to_string(x.surface), x.normal_W});
  return out;
}

double successProbability(const Policy& policy) {
  if (policy.empty()) return 0.0;
  // Memoised over the DAG (shared sub-policies are reached through several parents).
  std::vector<double> p(policy.nodes().size(), -1.0);
  std::function<double(int)> at = [&](int v) {
    double& pv = p[static_cast<std::size_t>(v)];
    if (pv >= 0.0) return pv;
    const auto& n = policy.nodes()[static_cast<std::size_t>(v)];
    if (n.is_goal) return pv = 1.0;
    double sum = 0.0;
    for (int e : policy.outgoing(v)) {
      const auto& edge = policy.edges()[static_cast<std::size_t>(e)];
      sum += edge.probability * at(edge.to);
    }
    return pv = sum;
  };
  return at(policy.root());
}

Status checkPolicyGraph(const std::vector<GraphNode>& nodes, const std::vector<GraphEdge>& edges,
                        const SensorModel& sensing, const std::string& where) {
  const int n = static_cast<int>(nodes.size());
  // Entries are named "<where>.edges[i]" ("edges[i]" for an empty where), the whole graph "<where>".
  const std::string dot = where.empty() ? "" : where + ".";
  const std::string whole = where.empty() ? "policy" : where;
  std::vector<std::vector<int>> out(nodes.size());
  for (std::size_t i = 0; i < edges.size(); ++i) {
    const GraphEdge& e = edges[i];
    const std::string f = dot + "edges[" + std::to_string(i) + "]";
    if (e.from < 0 || e.from >= n || e.to < 0 || e.to >= n)
      return Status::fail(f + " joins nodes " + std::to_string(e.from) + " -> " + std::to_string(e.to) + ", but " +
                          whole + " has " + std::to_string(n) + " nodes");
    if (e.from == e.to) return Status::fail(f + " is a loop on node " + std::to_string(e.from));
    if (!(e.probability >= 0.0 && e.probability <= 1.0))
      return Status::fail(f + ".probability = " + std::to_string(e.probability) + " must be in [0, 1]");
    out[static_cast<std::size_t>(e.from)].push_back(static_cast<int>(i));
  }
  for (int v = 0; v < n; ++v) {
    const auto& o = out[static_cast<std::size_t>(v)];
    const GraphNode& node = nodes[static_cast<std::size_t>(v)];
    if (o.empty()) {
      if (!node.is_goal && !node.unsolved)
        return Status::fail(dot + "nodes[" + std::to_string(v) +
                            "] has no action but is neither a goal nor an unsolved contingency");
      continue;
    }
    if (node.unsolved)
      return Status::fail(dot + "nodes[" + std::to_string(v) + "] is an unsolved contingency but has an action");
    const GraphEdge& first = edges[static_cast<std::size_t>(o[0])];
    double sum = 0.0;
    std::vector<Observation> seen;
    for (std::size_t a = 0; a < o.size(); ++a) {
      const GraphEdge& e = edges[static_cast<std::size_t>(o[a])];
      const std::string f = dot + "edges[" + std::to_string(o[a]) + "]";
      // One action runs from a node; its children differ only in what is observed after it.
      if (e.type != first.type || e.target.size() != first.target.size() || !(e.target - first.target).isZero(1e-9))
        return Status::fail(f + " leaves node " + std::to_string(v) + " with another action or target than edges[" +
                            std::to_string(o[0]) + "] (edges leaving one node share one action)");
      const Observation obs = observe(sensing, e.observation);
      const int dup = selectBranch(sensing, seen, obs);
      if (dup >= 0)
        return Status::fail(f + " expects the same observation as edges[" + std::to_string(o[static_cast<size_t>(dup)]) +
                            "] (" + describe(obs) + ") from node " + std::to_string(v));
      seen.push_back(obs);
      sum += e.probability;
    }
    if (std::abs(sum - 1.0) > 1e-6)
      return Status::fail(whole + ": the probabilities of the edges leaving node " + std::to_string(v) + " sum to " +
                          std::to_string(sum) + ", not 1");
  }
  // A cycle would let a run go round until its time limit: refuse it.
  std::vector<int> state(nodes.size(), 0);  // 0 new, 1 on the stack, 2 done
  std::function<bool(int)> cyclic = [&](int v) {
    state[static_cast<std::size_t>(v)] = 1;
    for (int e : out[static_cast<std::size_t>(v)]) {
      const int w = edges[static_cast<std::size_t>(e)].to;
      if (state[static_cast<std::size_t>(w)] == 1) return true;
      if (state[static_cast<std::size_t>(w)] == 0 && cyclic(w)) return true;
    }
    state[static_cast<std::size_t>(v)] = 2;
    return false;
  };
  for (int v = 0; v < n; ++v)
    if (state[static_cast<std::size_t>(v)] == 0 && cyclic(v))
      return Status::fail(whole + ": the edges form a cycle through node " + std::to_string(v));
  return Status::ok();
}

ValidationResult validatePolicy(const Policy& policy, PolicySimulator& sim, int runs, std::uint64_t seed) {
  ValidationResult r;
  if (policy.empty() || runs <= 0) return r;
  belief::Rng rng(seed);
  r.edge_failures.assign(policy.edges().size(), 0);
  // The observation each edge expects, under the policy's sensor model.
  std::vector<Observation> expected;
  expected.reserve(policy.edges().size());
  for (const auto& e : policy.edges()) expected.push_back(observe(policy.sensing, sim.named(e.observation)));
  for (int run = 0; run < runs; ++run) {
    ++r.runs;
    Eigen::VectorXd q = sim.sampleStart(rng);
    int node = policy.root();
    std::string failure;
    int last_edge = -1;
    for (std::size_t step = 0; step <= policy.edges().size(); ++step) {
      const auto out = policy.outgoing(node);
      if (out.empty()) break;
      const auto& first = policy.edges()[static_cast<std::size_t>(out.front())];
      last_edge = out.front();
      auto outcome = sim.execute(first.action, policy.nodes()[static_cast<std::size_t>(node)], q, rng);
      if (!outcome.ok) {
        failure = std::string(toString(first.action.type)) + ": " + outcome.failure;
        break;
      }
      std::vector<Observation> candidates;
      for (int e : out) candidates.push_back(expected[static_cast<std::size_t>(e)]);
      const int k = selectBranch(policy.sensing, candidates, observe(policy.sensing, sim.named(outcome.contact)));
      if (k < 0) {
        failure = std::string(toString(first.action.type)) + ": unexpected observation";
        break;
      }
      last_edge = out[static_cast<std::size_t>(k)];
      q = outcome.q;
      node = policy.edges()[static_cast<std::size_t>(last_edge)].to;
    }
    if (failure.empty() && policy.nodes()[static_cast<std::size_t>(node)].unsolved) failure = "unsolved contingency";
    if (failure.empty() && !sim.reachedGoal(q)) failure = "goal not reached";
    r.ends.push_back({q, failure});
    if (failure.empty()) {
      ++r.successes;
    } else {
      ++r.failures[failure];
      if (last_edge >= 0) ++r.edge_failures[static_cast<std::size_t>(last_edge)];
    }
  }
  return r;
}

}  // namespace ece::policy
