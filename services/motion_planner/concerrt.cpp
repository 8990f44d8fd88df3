// ConCERRT and ConCET (thesis Ch. 4, Alg. 6 and 7). Decisions where the text is silent:
// - Actions are those of CERRT (connect, guarded move, guarded slide; slides only with
//   `slides: on`), chosen with gamma as there and defined as there: a CONNECT goes at most
//   `range`, a guarded action runs along the sample's direction towards the joint limits and
//   stops at the first contact change. They are contingent (policy::Action::contingent):
//   particles that end on different contacts are different outcomes; one that reaches the
//   joint limits first makes the action invalid, as in CERRT. Measured (bench/RESULTS.md):
//   guarded actions capped at `range` instead split the belief at the cap into contact and
//   no-contact outcomes -- on wam-container-force P(pi) = 0.76 after 60 s against 1.0 in
//   0.1 s, and 120-340 contingencies on the 2-D problem against 10-50.
//   A CONNECT that touches something stays invalid (not an outcome): measured on the 2-D
//   problem, such outcomes add many small contingencies and lower the score at sigma 0.2-0.4.
// - Every particle is simulated from its own contact state: one observation (a tactile patch)
//   may cover particles on different surfaces. A particle that fails (penetration, a
//   non-sensing link in contact, joint limits) makes the action invalid (Alg. 7 line 5).
// - Partitions smaller than N are refilled from the parent (simulatePartitioned); p(b'|b, u)
//   is the share of all draws that observe b', as the thesis' |partition| / N.
// - GOAL_CONNECT: a belief whose particles are all within epsilon_goal of the goal is a goal
//   belief; otherwise a CONNECT to q_goal is tried (every resulting partition must be in the
//   goal region), then CONNECTs to the means of the connected beliefs, nearest first, each
//   accepted when one partition results, it has the target's observation and every particle
//   has d_M < 2 (epsilon_M) from the target. Sigma_target + contact_tolerance^2 I keeps d_M
//   finite for beliefs collapsed by contact. A target from which this tree's root can be
//   reached is skipped (the policy stays a DAG). Cheap rejects first: a free-space CONNECT does
//   not shrink a belief, so the particles shifted onto the target's mean must already pass.
// - Alg. 6 expands every open tree in turn. We draw the tree to expand with probability
//   proportional to the probability of reaching its contingency (the product of the edge
//   probabilities from the start): P(pi) grows fastest where the unsolved mass is, and the
//   many rare outcomes that refilled partitions reveal do not take the time of the likely
//   ones (anytime planning). A contingency's tree starts at its partition alone.
#include "services/motion_planner/planners.hpp"

#include "common/robot/explain.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <utility>

namespace ece::motion_planner {

namespace {
constexpr double kEpsilonM = 2.0;       // Mahalanobis goal-connect threshold (Sec. 4.2.3)
constexpr int kRegenerationRounds = 1;  // see simulatePartitioned
}  // namespace

ConcerrtPlanner::ConcerrtPlanner(PlanningProblem problem, std::uint64_t seed, bool restrict_to_spheres)
    : problem_(std::move(problem)), params_(problem_.params), restrict_(restrict_to_spheres), rng_(seed) {}

void ConcerrtPlanner::setup() {
  checker_ = makeCollisionChecker(problem_);
  sim_ = std::make_unique<ActionSimulator>(*checker_, params_);
  tool_ = toolLinkIndex(problem_);
  goal_ = GoalRegion(problem_);
  if (restrict_) spheres_ = computeSpheres(problem_, rng_);
  clear();
}

void ConcerrtPlanner::clear() {
  nodes_.clear();
  trees_.clear();
  connected_.clear();
  parents_.clear();
  policy_ = policy::Policy();
  p_success_ = 0.0;
  iterations_ = 0;
  last_report_s_ = 0.0;
  failure_.clear();
}

PlannerStats ConcerrtPlanner::stats() const {
  PlannerStats s;
  s.iterations = iterations_;
  s.nodes = static_cast<long>(nodes_.size());
  s.collision_checks = (checker_ ? checker_->queryCount() : 0) + (sim_ ? sim_->workerQueries() : 0);
  return s;
}

int ConcerrtPlanner::openContingencies() const {
  int n = 0;
  for (const auto& t : trees_) n += t.solved ? 0 : 1;
  return n;
}

int ConcerrtPlanner::addNode(Node n) {
  nodes_.push_back(std::move(n));
  return static_cast<int>(nodes_.size()) - 1;
}

Eigen::VectorXd ConcerrtPlanner::sample() {
  // Goal bias p(b_g): the goal's mean.
  if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < params_.goal_bias) return problem_.q_goal;
  if (!restrict_) return sampleUniform(*problem_.model, rng_);
  return sampleInSpheres(
      spheres_, [this] { return sampleUniform(*problem_.model, rng_); },
      [this](const Eigen::VectorXd& q) { return toolPosition(q); });
}

Eigen::Vector3d ConcerrtPlanner::toolPosition(const Eigen::VectorXd& q) const {
  return problem_.model->linkPose(q, tool_).translation();
}

int ConcerrtPlanner::nearest(const Tree& t, const Eigen::VectorXd& q) const {
  // gamma (d_Sigma(b) + sum over Sib(b) of d_Sigma) + (1 - gamma) |mu_b - q_rand| (Sec. 4.2.3).
  int best = -1;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int i : t.nodes) {
    const Node& n = nodes_[static_cast<std::size_t>(i)];
    const double c = params_.gamma * n.family_sigma +
                     (1.0 - params_.gamma) * robot::jointDistance(*problem_.model, n.belief.mean(), q);
    if (c < best_cost) {
      best_cost = c;
      best = i;
    }
  }
  return best;
}

bool ConcerrtPlanner::simulatePartitioned(int from, const policy::Action& a, std::vector<Node>* partitions) {
  const Node& f = nodes_[static_cast<std::size_t>(from)];
  const int n = static_cast<int>(f.belief.particles().size());
  const int target = params_.particles;
  std::vector<ActionSimulator::ParticleResult> draws;
  std::vector<policy::Observation> obs;
  std::vector<std::vector<int>> groups;
  auto add = [&](std::vector<ActionSimulator::ParticleResult> res) {
    for (auto& r : res) {
      if (!r.ok) return false;
      obs.push_back(
          policy::observe(problem_.sensing, namedContacts(r.state.contact, *problem_.model, problem_.environment)));
      draws.push_back(std::move(r));
    }
    groups = policy::partitionByObservation(problem_.sensing, obs);
    return true;
  };
  if (!add(sim_->simulateEach(f.belief.particles(), f.contacts, a, rng_))) return false;
  // Decision (regeneration): a partition smaller than N is refilled by drawing parent
  // particles again (with replacement, fresh motion noise) -- the bootstrap of a particle
  // filter -- for up to kRegenerationRounds x N more draws. Without it the small, rare
  // partitions are represented by a handful of particles and the actions planned from them
  // fail in replays (measured: bench/RESULTS.md). The extra draws also find outcomes the
  // first N missed, make the transition probabilities |partition| / draws more exact, and
  // count for validity: one failing draw makes the action invalid. One round: with four
  // (4N draws) each iteration cost up to four times more and the 2-D scores were lower at
  // every sigma measured (bench/RESULTS.md, session 16).
  for (int round = 0; round < kRegenerationRounds; ++round) {
    if (std::all_of(groups.begin(), groups.end(),
                    [&](const std::vector<int>& g) { return static_cast<int>(g.size()) >= target; }))
      break;
    std::vector<Eigen::VectorXd> starts;
    std::vector<robot::ContactState> contacts;
    for (int k = 0; k < target; ++k) {
      const int j = std::uniform_int_distribution<int>(0, n - 1)(rng_);
      starts.push_back(f.belief.particles()[static_cast<std::size_t>(j)]);
      contacts.push_back(f.contacts[static_cast<std::size_t>(j)]);
    }
    if (!add(sim_->simulateEach(starts, contacts, a, rng_))) return false;
  }
  partitions->clear();
  double family = 0.0;
  for (const auto& g : groups) {
    // Each partition keeps its first N draws; its probability counts all of them.
    Node c;
    std::vector<Eigen::VectorXd> particles;
    for (std::size_t k = 0; k < g.size() && static_cast<int>(k) < target; ++k) {
      auto& r = draws[static_cast<std::size_t>(g[k])];
      particles.push_back(std::move(r.q));
      c.contacts.push_back(std::move(r.state.contact));
    }
    c.belief = belief::Belief(std::move(particles), c.contacts.front());
    c.observation = obs[static_cast<std::size_t>(g.front())];
    c.parent = from;
    c.action = a;
    c.probability = static_cast<double>(g.size()) / static_cast<double>(draws.size());
    family += c.belief.sqrtTrace();
    partitions->push_back(std::move(c));
  }
  for (auto& c : *partitions) c.family_sigma = family;
  return true;
}

double ConcerrtPlanner::mahalanobisMax(const std::vector<Eigen::VectorXd>& particles, const Eigen::VectorXd& shift,
                                       const Node& target) const {
  double worst = 0.0;
  for (const auto& q : particles) {
    const Eigen::VectorXd d = q + shift - target.belief.mean();
    worst = std::max(worst, std::sqrt(std::max(0.0, d.dot(target.precision * d))));
  }
  return worst;
}

bool ConcerrtPlanner::connectToGoalRegion(int x) {
  Node& n = nodes_[static_cast<std::size_t>(x)];
  if (goal_.contains(n.belief)) {
    n.is_goal = true;
    return true;
  }
  // A CONNECT cannot shrink the belief: its spread must already fit the region.
  if (goal_.spread(n.belief) > params_.epsilon_goal) return false;
  policy::Action a;
  a.type = policy::ActionType::kConnect;
  a.dq = robot::jointDifference(*problem_.model, n.belief.mean(), problem_.q_goal);
  a.q_target = problem_.q_goal;
  a.contingent = true;
  if (!sim_->simulateParticle(n.belief.mean(), a, n.belief.contact(), n.belief.sqrtTrace(), nullptr).ok) return false;
  std::vector<Node> parts;
  if (!simulatePartitioned(x, a, &parts)) return false;
  for (const auto& p : parts)
    if (!goal_.contains(p.belief)) return false;
  Node& m = nodes_[static_cast<std::size_t>(x)];
  m.out_action = a;
  m.out_children.clear();
  for (auto& p : parts) {
    p.is_goal = true;
    p.tree = -1;
    const int g = addNode(std::move(p));
    nodes_[static_cast<std::size_t>(x)].out_children.push_back(g);
  }
  return true;
}

bool ConcerrtPlanner::connectTo(int x, int target, const std::vector<char>& forbidden) {
  if (forbidden[static_cast<std::size_t>(target)]) return false;
  const Node& n = nodes_[static_cast<std::size_t>(x)];
  const Node& t = nodes_[static_cast<std::size_t>(target)];
  // A CONNECT ends on a contact only where it starts on it.
  if (!t.observation.empty() && !policy::sameObservation(problem_.sensing, n.observation, t.observation)) return false;
  const Eigen::VectorXd shift = robot::jointDifference(*problem_.model, n.belief.mean(), t.belief.mean());
  if (mahalanobisMax(n.belief.particles(), shift, t) >= kEpsilonM) return false;
  policy::Action a;
  a.type = policy::ActionType::kConnect;
  a.dq = shift;
  a.q_target = t.belief.mean();
  a.contingent = true;
  if (!sim_->simulateParticle(n.belief.mean(), a, n.belief.contact(), n.belief.sqrtTrace(), nullptr).ok) return false;
  std::vector<Node> parts;
  if (!simulatePartitioned(x, a, &parts) || parts.size() != 1) return false;
  const Node& p = parts.front();
  if (!policy::sameObservation(problem_.sensing, p.observation, t.observation)) return false;
  if (mahalanobisMax(p.belief.particles(), Eigen::VectorXd::Zero(shift.size()), t) >= kEpsilonM) return false;
  Node& m = nodes_[static_cast<std::size_t>(x)];
  m.out_action = a;
  m.out_children = {target};
  return true;
}

std::vector<char> ConcerrtPlanner::ancestors(int node) const {
  // Reverse reachability over the policy edges (parents_, built with the policy).
  std::vector<char> seen(nodes_.size(), 0);
  std::vector<int> stack{node};
  seen[static_cast<std::size_t>(node)] = 1;
  while (!stack.empty()) {
    const int v = stack.back();
    stack.pop_back();
    if (static_cast<std::size_t>(v) >= parents_.size()) continue;
    for (int p : parents_[static_cast<std::size_t>(v)])
      if (!seen[static_cast<std::size_t>(p)]) {
        seen[static_cast<std::size_t>(p)] = 1;
        stack.push_back(p);
      }
  }
  return seen;
}

bool ConcerrtPlanner::goalConnect(int x) {
  if (connectToGoalRegion(x)) return true;
  const int root = trees_[static_cast<std::size_t>(nodes_[static_cast<std::size_t>(x)].tree)].root;
  const std::vector<char> forbidden = ancestors(root);
  std::vector<int> targets = connected_;
  const Eigen::VectorXd mu = nodes_[static_cast<std::size_t>(x)].belief.mean();
  std::sort(targets.begin(), targets.end(), [&](int a, int b) {
    return robot::jointSquaredDistance(*problem_.model, nodes_[static_cast<std::size_t>(a)].belief.mean(), mu) <
           robot::jointSquaredDistance(*problem_.model, nodes_[static_cast<std::size_t>(b)].belief.mean(), mu);
  });
  for (int t : targets)
    if (connectTo(x, t, forbidden)) return true;
  return false;
}

void ConcerrtPlanner::solved(int t, int x) {
  trees_[static_cast<std::size_t>(t)].solved = true;
  // The path from the tree's root to x: every action on it enters the policy with all its
  // partitions; the partitions off the path are the new open contingencies.
  std::vector<int> path;
  for (int v = x; v >= 0; v = nodes_[static_cast<std::size_t>(v)].parent) {
    path.push_back(v);
    if (v == trees_[static_cast<std::size_t>(t)].root) break;
  }
  std::reverse(path.begin(), path.end());
  for (std::size_t i = 1; i < path.size(); ++i) {
    Node& u = nodes_[static_cast<std::size_t>(path[i - 1])];
    const Node& v = nodes_[static_cast<std::size_t>(path[i])];
    u.out_action = v.action;
    u.out_children = v.siblings;
    for (int s : v.siblings) {
      if (s == path[i]) continue;
      Tree nt;
      nt.root = s;
      nt.nodes = {s};
      nodes_[static_cast<std::size_t>(s)].tree = static_cast<int>(trees_.size());
      trees_.push_back(std::move(nt));
    }
  }
  const double tol2 = params_.contact_tolerance * params_.contact_tolerance;
  for (int v : path) {
    Node& n = nodes_[static_cast<std::size_t>(v)];
    if (n.is_goal) continue;
    n.connected = true;
    const Eigen::MatrixXd cov =
        n.belief.covariance() + tol2 * Eigen::MatrixXd::Identity(n.belief.dim(), n.belief.dim());
    n.precision = cov.ldlt().solve(Eigen::MatrixXd::Identity(cov.rows(), cov.cols()));
    connected_.push_back(v);
  }
  rebuildPolicy();
}

double ConcerrtPlanner::edgeProbability(int from, int to) const {
  // A CONNECT into a connected belief reaches it whole; a partition has its share.
  const Node& c = nodes_[static_cast<std::size_t>(to)];
  return c.parent != from ? 1.0 : c.probability;
}

void ConcerrtPlanner::rebuildPolicy() {
  policy_ = policy::Policy();
  policy_.sensing = problem_.sensing;
  std::vector<int> index(nodes_.size(), -1);
  std::vector<int> order{0};
  index[0] = policy_.addNode(policy::PolicyNode::fromBelief(nodes_[0].belief, nodes_[0].is_goal));
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int v = order[k];
    for (int c : nodes_[static_cast<std::size_t>(v)].out_children) {
      if (index[static_cast<std::size_t>(c)] >= 0) continue;
      const Node& cn = nodes_[static_cast<std::size_t>(c)];
      auto pn = policy::PolicyNode::fromBelief(cn.belief, cn.is_goal);
      pn.unsolved = !cn.is_goal && cn.out_children.empty();
      index[static_cast<std::size_t>(c)] = policy_.addNode(std::move(pn));
      order.push_back(c);
    }
  }
  for (int v : order) {
    const Node& n = nodes_[static_cast<std::size_t>(v)];
    for (int c : n.out_children) {
      policy_.addEdge({index[static_cast<std::size_t>(v)], index[static_cast<std::size_t>(c)], n.out_action,
                       nodes_[static_cast<std::size_t>(c)].belief.contact(), edgeProbability(v, c)});
    }
  }
  p_success_ = policy::successProbability(policy_);
  // Parents in the policy (cycle-safe GOAL_CONNECT targets) and the probability of reaching
  // each node from the start (Kahn order over the DAG).
  parents_.assign(nodes_.size(), {});
  std::vector<int> indegree(nodes_.size(), 0);
  for (int v : order)
    for (int c : nodes_[static_cast<std::size_t>(v)].out_children) {
      parents_[static_cast<std::size_t>(c)].push_back(v);
      ++indegree[static_cast<std::size_t>(c)];
    }
  for (auto& n : nodes_) n.reach = 0.0;
  nodes_[0].reach = 1.0;
  std::vector<int> ready{0};
  while (!ready.empty()) {
    const int v = ready.back();
    ready.pop_back();
    const Node& n = nodes_[static_cast<std::size_t>(v)];
    for (int c : n.out_children) {
      nodes_[static_cast<std::size_t>(c)].reach += n.reach * edgeProbability(v, c);
      if (--indegree[static_cast<std::size_t>(c)] == 0) ready.push_back(c);
    }
  }
}

int ConcerrtPlanner::chooseTree() {
  std::vector<int> open;
  std::vector<double> weight;
  for (std::size_t t = 0; t < trees_.size(); ++t)
    if (!trees_[t].solved) {
      open.push_back(static_cast<int>(t));
      weight.push_back(std::max(1e-9, nodes_[static_cast<std::size_t>(trees_[t].root)].reach));
    }
  if (open.size() == 1) return open.front();
  std::discrete_distribution<std::size_t> pick(weight.begin(), weight.end());
  return open[pick(rng_)];
}

void ConcerrtPlanner::report(const Termination& termination, bool improved) {
  if (!problem_.progress) return;
  const double now = termination.elapsed();
  if (!improved && now - last_report_s_ < 1.0) return;
  last_report_s_ = now;
  planning::PlanProgress p;
  p.elapsed_s = now;
  p.iterations = iterations_;
  p.success_probability = p_success_;
  p.open_contingencies = openContingencies();
  p.policy = improved ? &policy_ : nullptr;
  problem_.progress(p);
}

void ConcerrtPlanner::expand(int t, const Termination& termination) {
  const Eigen::VectorXd q_rand = sample();
  const int near = nearest(trees_[static_cast<std::size_t>(t)], q_rand);
  if (near < 0) return;
  const belief::Belief& nb = nodes_[static_cast<std::size_t>(near)].belief;
  Eigen::VectorXd dq = robot::jointDifference(*problem_.model, nb.mean(), q_rand);
  if (dq.norm() < 1e-9) return;
  // SELECT_ACTION (Alg. 7 line 3): with probability gamma a contact-exploiting action -- a
  // guarded move from free space, a guarded slide in contact -- otherwise a connect.
  policy::Action a;
  a.contingent = true;
  if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) >= params_.gamma) {
    a.type = policy::ActionType::kConnect;
  } else {
    a.type =
        nb.contact().empty() || !params_.slides ? policy::ActionType::kGuardedMove : policy::ActionType::kGuardedSlide;
  }
  if (a.type == policy::ActionType::kGuardedSlide) dq = sim_->tangentialPart(nb.mean(), nb.contact(), dq);
  const double len = dq.norm();
  if (len < 1e-9) return;
  if (a.type == policy::ActionType::kConnect) {
    if (len > params_.range) dq *= params_.range / len;
  } else {
    dq *= distanceToLimits(checker_->model(), nb.mean(), dq / len) / len;
  }
  a.dq = dq;
  a.q_target = nb.mean() + dq;
  const Eigen::VectorXd mean_before = nb.mean();
  std::vector<Node> parts;
  if (!simulatePartitioned(near, a, &parts)) return;
  Eigen::VectorXd mean_after = Eigen::VectorXd::Zero(mean_before.size());
  for (const auto& p : parts) mean_after += p.probability * p.belief.mean();
  if ((mean_after - mean_before).norm() < 1e-6) return;
  std::vector<int> ids;
  for (auto& p : parts) {
    p.tree = t;
    ids.push_back(addNode(std::move(p)));
  }
  for (int id : ids) {
    nodes_[static_cast<std::size_t>(id)].siblings = ids;
    trees_[static_cast<std::size_t>(t)].nodes.push_back(id);
  }
  // GOAL_CONNECT of every new partition (Alg. 7 line 9); the first that connects solves the tree.
  for (int id : ids)
    if (goalConnect(id)) {
      solved(t, id);
      reconnectOpen();
      report(termination, true);
      return;
    }
}

void ConcerrtPlanner::reconnectOpen() {
  // Decision: B_connected has grown, so GOAL_CONNECT is retried from the root of every open
  // contingency -- the new ones (often the siblings of the partition just connected, a step
  // beside it) and the older ones -- until none connects. Alg. 7 only tries new tree nodes;
  // without this a contingency that one CONNECT would solve waits for an expansion, and
  // every expansion adds partitions of its own.
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t t = 0; t < trees_.size(); ++t) {
      if (trees_[t].solved) continue;
      if (goalConnect(trees_[t].root)) {
        solved(static_cast<int>(t), trees_[t].root);
        changed = true;
      }
    }
  }
}

bool ConcerrtPlanner::solve(const Termination& termination) {
  if (nodes_.empty()) {
    auto b0 = belief::sampleInitialBelief(problem_.q_start, params_.sigma_init, params_.particles, rng_);
    Node root;
    std::vector<policy::Observation> obs;
    for (std::size_t i = 0; i < b0.particles().size(); ++i) {
      const auto s = checker_->check(b0.particles()[i]);
      if (!s.valid()) {
        failure_ = "start belief invalid: particle " + std::to_string(i) + ": " +
                   robot::explainInvalid(*checker_, b0.particles()[i]);
        return false;
      }
      root.contacts.push_back(s.contact);
      obs.push_back(policy::observe(problem_.sensing, namedContacts(s.contact, *problem_.model, problem_.environment)));
    }
    if (policy::partitionByObservation(problem_.sensing, obs).size() > 1) {
      failure_ = "start belief invalid: its particles observe different contacts";
      return false;
    }
    root.belief = belief::Belief(b0.particles(), root.contacts.front());
    root.observation = obs.front();
    root.family_sigma = root.belief.sqrtTrace();
    root.tree = 0;
    addNode(std::move(root));
    trees_.push_back(Tree{0, {0}, false});
    if (goalConnect(0)) {
      solved(0, 0);
      reconnectOpen();
      report(termination, true);
    }
  }
  while (openContingencies() > 0 && !termination(iterations_)) {
    ++iterations_;
    expand(chooseTree(), termination);
    report(termination, false);
  }
  if (policy_.empty()) {
    failure_ = termination.stopped() ? "cancelled" : "time limit reached without a solution";
    return false;
  }
  return true;
}

}  // namespace ece::motion_planner
