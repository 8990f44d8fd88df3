#include "common/policy/policy.hpp"

#include <stdexcept>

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
}

ValidationResult validatePolicy(const Policy& policy, PolicySimulator& sim, int runs, std::uint64_t seed) {
  ValidationResult r;
  if (policy.empty() || runs <= 0) return r;
  belief::Rng rng(seed);
  r.edge_failures.assign(policy.edges().size(), 0);
  for (int run = 0; run < runs; ++run) {
    ++r.runs;
    Eigen::VectorXd q = sim.sampleStart(rng);
    int node = policy.root();
    std::string failure;
    int last_edge = -1;
    for (size_t step = 0; step <= policy.edges().size(); ++step) {
      const auto out = policy.outgoing(node);
      if (out.empty()) break;
      const auto& first = policy.edges()[static_cast<size_t>(out.front())];
      last_edge = out.front();
      auto outcome = sim.execute(first.action, policy.nodes()[static_cast<size_t>(node)], q, rng);
      if (!outcome.ok) {
        failure = std::string(toString(first.action.type)) + ": " + outcome.failure;
        break;
      }
      int next = -1;
      for (int e : out)
        if (policy.edges()[static_cast<size_t>(e)].observation == outcome.contact)
          next = policy.edges()[static_cast<size_t>(e)].to;
      if (next < 0) {
        failure = std::string(toString(first.action.type)) + ": unexpected contact state";
        break;
      }
      q = outcome.q;
      node = next;
    }
    if (failure.empty() && !sim.reachedGoal(q)) failure = "goal not reached";
    if (failure.empty()) {
      ++r.successes;
    } else {
      ++r.failures[failure];
      if (last_edge >= 0) ++r.edge_failures[static_cast<size_t>(last_edge)];
    }
  }
  return r;
}

}  // namespace ece::policy
