#include "services/motion_planner/belief_tree_planner.hpp"

#include "services/motion_planner/acceptance.hpp"

#include "common/robot/explain.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <thread>
#include <utility>

namespace ece::motion_planner {

BeliefTreePlanner::BeliefTreePlanner(PlanningProblem problem, std::uint64_t seed)
    : problem_(std::move(problem)), params_(problem_.params), rng_(seed) {}

void BeliefTreePlanner::setup() {
  checker_ = makeCollisionChecker(problem_);
  sim_ = std::make_unique<ActionSimulator>(*checker_, params_);
  tool_ = toolLinkIndex(problem_);
  goal_ = GoalRegion(problem_);
  worlds_.clear();
  clear();
}

void BeliefTreePlanner::clear() {
  tree_.clear();
  policy_ = policy::Policy();
  iterations_ = 0;
  failure_.clear();
  rejected_plans_ = restarts_ = 0;
  acceptance_replays_ = 0;
  failed_expansions_ = same_surface_failures_ = 0;
  same_surface_links_.clear();
  last_rejection_.clear();
  gamma_ = params_.gamma;
}

PlannerStats BeliefTreePlanner::stats() const {
  PlannerStats s;
  s.iterations = iterations_;
  s.nodes = static_cast<long>(tree_.size());
  s.collision_checks = (checker_ ? checker_->queryCount() : 0) + (sim_ ? sim_->workerQueries() : 0);
  s.rejected_plans = rejected_plans_;
  s.restarts = restarts_;
  s.acceptance_replays = acceptance_replays_;
  return s;
}

Eigen::Vector3d BeliefTreePlanner::toolPosition(const Eigen::VectorXd& q) const {
  return problem_.model->linkPose(q, tool_).translation();
}

int BeliefTreePlanner::addNode(belief::Belief b, int parent, policy::Action a, std::vector<Eigen::VectorXd> sentinels) {
  TreeNode n;
  n.sentinels = std::move(sentinels);
  const int dof = b.dim();
  Eigen::VectorXd sample_var(dof);
  for (int j = 0; j < dof; ++j) sample_var[j] = b.covariance()(j, j);
  if (parent < 0) {
    n.model_var = params_.sigma_init.size() == dof ? params_.sigma_init.cwiseAbs2().cwiseMax(sample_var) : sample_var;
  } else if (a.type != policy::ActionType::kConnect &&
             b.contact() != tree_[static_cast<size_t>(parent)].belief.contact()) {
    // A contact event ended the action (guarded move onto a surface, slide into a wall or
    // off an edge): the event localizes the belief, so its sample spread is the new start.
    n.model_var = sample_var;
  } else {
    // Free-space motion or a slide that keeps its contacts: the motion model's variance
    // accumulates (along the contact normals the sentinels are projected back anyway).
    const auto& pv = tree_[static_cast<size_t>(parent)].model_var;
    n.model_var = (pv + a.dq.norm() * params_.sigma_motion.cwiseAbs2()).cwiseMax(sample_var);
  }
  // A node that can take no action (ActionSimulator::firstInvalidSentinelStart) stays in the
  // tree -- it may lie in the goal region itself -- but nearest-neighbour queries skip it:
  // samples drawn to it would all fail (bench/RESULTS.md, session 22).
  n.pruned = parent >= 0 && sim_->firstInvalidSentinelStart(b, &n.model_var) >= 0;
  n.p_tool = toolPosition(b.mean());
  n.belief = std::move(b);
  n.parent = parent;
  n.action = std::move(a);
  tree_.push_back(std::move(n));
  return static_cast<int>(tree_.size()) - 1;
}

Eigen::VectorXd BeliefTreePlanner::sampleUniform() { return motion_planner::sampleUniform(*problem_.model, rng_); }

bool BeliefTreePlanner::ensureStart() {
  if (!tree_.empty()) return true;
  auto b0 = belief::sampleInitialBelief(problem_.q_start, params_.sigma_init, params_.particles, rng_);
  const auto v = belief::checkBelief(b0, *checker_);
  if (!v.valid) {
    failure_ = "start belief invalid: " +
               (v.contact_mismatch
                    ? std::string("particles in different contact states")
                    : "particle " + std::to_string(v.invalid_particle) + ": " +
                          robot::explainInvalid(*checker_, b0.particles()[static_cast<size_t>(v.invalid_particle)]));
    return false;
  }
  addNode(std::move(b0), -1, {});
  return true;
}

ActionSimulator::BeliefResult BeliefTreePlanner::simulateFrom(int node, const policy::Action& a) {
  const auto& n = tree_[static_cast<size_t>(node)];
  auto r = sim_->simulate(n.belief, a, rng_, &n.model_var, n.parent < 0);
  if (!r.valid) {
    ++failed_expansions_;
    if (!r.same_surfaces_other_links.empty()) {
      ++same_surface_failures_;
      same_surface_links_.insert(r.same_surfaces_other_links.begin(), r.same_surfaces_other_links.end());
    }
  }
  return r;
}

std::string BeliefTreePlanner::failureHints() const {
  std::string out;
  if (rejected_plans_ > 0) {
    out += "; " + std::to_string(rejected_plans_) + " candidate plan" + (rejected_plans_ == 1 ? "" : "s") +
           " failed the acceptance test (the last " + last_rejection_ + ")";
  }
  // Decision: worth saying from 5 % of the failures on (the Panda with its hand as three
  // sensors: 9-53 %, bench/RESULTS.md); below, other causes dominate.
  if (same_surface_failures_ < 20 || 20 * same_surface_failures_ < failed_expansions_) return out;
  std::string links, patches;
  for (int l : same_surface_links_) {
    const std::string& name = problem_.model->links()[static_cast<std::size_t>(l)].name;
    links += (links.empty() ? "" : ", ") + name;
    patches += (patches.empty() ? "" : ", ") + name + ": body";
  }
  return out + "; " + std::to_string(100 * same_surface_failures_ / failed_expansions_) +
         " % of the failed expansions left the particles on the same surfaces with different sensing links (" + links +
         "): if these links sense as one body, make them one contact_state patch (sensing: {model: "
         "contact_state, patches: {" +
         patches + "}})";
}

double BeliefTreePlanner::distanceToLimits(const Eigen::VectorXd& q, const Eigen::VectorXd& dir) const {
  return motion_planner::distanceToLimits(*problem_.model, q, dir);
}

int BeliefTreePlanner::nearestByConfiguration(const Eigen::VectorXd& q) const {
  // Alg. 5 NEAREST_NEIGHBOUR: gamma * d_Sigma + (1 - gamma) * joint distance.
  return nearestNode([&](const TreeNode& n) { return robot::jointDistance(*problem_.model, n.belief.mean(), q); });
}

int BeliefTreePlanner::nearestByToolPosition(const Eigen::Vector3d& p) const {
  // Alg. 3 NEAREST_NEIGHBOUR: gamma * d_Sigma + (1 - gamma) * |T_b - T_sample|.
  return nearestNode([&](const TreeNode& n) { return (n.p_tool - p).norm(); });
}

bool BeliefTreePlanner::goalConnect(int from) {
  const auto& b = tree_[static_cast<size_t>(from)].belief;
  if (goal_.contains(b, tree_[static_cast<size_t>(from)].sentinels)) {
    buildPolicy(from);
    return acceptCandidate(false);
  }
  // Cheap reject: the goal must be reachable within the goal region by every particle, so
  // the spread alone must already fit (a free-space CONNECT cannot shrink the belief).
  if (goal_.spread(b) > params_.epsilon_goal) return false;
  policy::Action a;
  if (!goalAction(from, &a)) return false;
  const auto nominal = sim_->simulateParticle(b.mean(), a, b.contact(), b.sqrtTrace(), nullptr);
  if (!nominal.ok) return false;
  auto r = simulateFrom(from, a);
  if (!r.valid || !goal_.contains(r.belief, r.sentinels)) return false;
  const int g = addNode(std::move(r.belief), from, a, std::move(r.sentinels));
  buildPolicy(g);
  return acceptCandidate(true);
}

bool BeliefTreePlanner::acceptCandidate(bool goal_node_appended) {
  if (params_.acceptance_runs <= 0) return true;
  SequentialAcceptance test(params_.acceptance_target, params_.acceptance_good, params_.acceptance_error,
                            params_.acceptance_runs);
  // Replay i draws from seed base + i, so that the decision does not depend on the threads:
  // with two, replays run in pairs (each thread its own world: FCL objects are not shared) and
  // the second of a pair that comes after the decision is dropped.
  const std::uint64_t base = rng_();
  const int workers = params_.threads > 1 ? 2 : 1;
  while (static_cast<int>(worlds_.size()) < workers) worlds_.push_back(std::make_unique<ProblemSimulator>(problem_));
  std::vector<policy::ValidationResult> pair(static_cast<size_t>(workers));
  policy::ValidationResult v;
  while (test.decision() == SequentialAcceptance::Decision::kUndecided) {
    const auto first = static_cast<std::uint64_t>(test.runs());
    auto replay = [&](int w) {
      pair[static_cast<size_t>(w)] =
          policy::validatePolicy(policy_, *worlds_[static_cast<size_t>(w)], 1, base + first + w);
    };
    if (workers == 2) {
      // An exception on either thread reaches the caller (a planner never terminates).
      std::exception_ptr error;
      std::thread second([&] {
        try {
          replay(1);
        } catch (...) {
          error = std::current_exception();
        }
      });
      try {
        replay(0);
      } catch (...) {
        second.join();
        throw;
      }
      second.join();
      if (error) std::rethrow_exception(error);
    } else {
      replay(0);
    }
    for (const auto& one : pair) {
      if (test.decision() != SequentialAcceptance::Decision::kUndecided) break;
      test.add(one.successes == 1);
      v.add(one);
    }
  }
  acceptance_replays_ += test.runs();
  if (test.decision() == SequentialAcceptance::Decision::kAccept) return true;
  // Not robust enough: drop the goal node and keep searching. Decision (extension): the
  // edge where most replays failed is cut out of the search -- its target node and the
  // subtree below it are pruned -- so that the planner does not offer the same weak edge
  // again through another GOAL_CONNECT below it. A failing GOAL_CONNECT edge just goes with
  // the dropped goal node.
  int worst = -1;
  for (size_t e = 0; e < v.edge_failures.size(); ++e)
    if (worst < 0 || v.edge_failures[e] > v.edge_failures[static_cast<size_t>(worst)]) worst = static_cast<int>(e);
  const bool worst_is_goal_edge = goal_node_appended && worst + 2 == static_cast<int>(policy_path_.size());
  if (worst >= 0 && !worst_is_goal_edge) {
    const int cut = policy_path_[static_cast<size_t>(worst) + 1];  // chain: edge i ends at policy node i + 1
    tree_[static_cast<size_t>(cut)].pruned = true;
    // Parents precede their children in tree_, so one pass marks the whole subtree.
    for (size_t i = static_cast<size_t>(cut) + 1; i < tree_.size(); ++i)
      if (tree_[i].parent >= 0 && tree_[static_cast<size_t>(tree_[i].parent)].pruned) tree_[i].pruned = true;
  }
  if (goal_node_appended) tree_.pop_back();
  policy_ = policy::Policy();
  ++rejected_plans_;
  last_rejection_ = test.summary();
  return false;
}

bool BeliefTreePlanner::goalAction(int from, policy::Action* a) {
  const auto& b = tree_[static_cast<size_t>(from)].belief;
  a->type = policy::ActionType::kConnect;
  a->dq = robot::jointDifference(*problem_.model, b.mean(), problem_.q_goal);
  a->q_target = problem_.q_goal;
  return true;
}

void BeliefTreePlanner::buildPolicy(int goal_node) {
  std::vector<int> path;
  for (int n = goal_node; n >= 0; n = tree_[static_cast<size_t>(n)].parent) path.insert(path.begin(), n);
  policy_path_ = path;
  policy_ = policy::Policy();
  for (size_t i = 0; i < path.size(); ++i) {
    const auto& n = tree_[static_cast<size_t>(path[i])];
    policy_.addNode(policy::PolicyNode::fromBelief(n.belief, i + 1 == path.size()));
    if (i > 0) policy_.addEdge({static_cast<int>(i) - 1, static_cast<int>(i), n.action, n.belief.contact(), 1.0});
  }
}

int BeliefTreePlanner::expandToward(const Eigen::VectorXd& q_rand) {
  const int near = nearestByConfiguration(q_rand);
  const auto& nb = tree_[static_cast<size_t>(near)].belief;
  Eigen::VectorXd dq = robot::jointDifference(*problem_.model, nb.mean(), q_rand);
  if (dq.norm() < 1e-9) return -1;
  // SELECT_ACTION (Alg. 5): with probability gamma a contact-exploiting action: a guarded
  // move from free space, a slide or guarded slide (equally likely) from contact.
  policy::Action a;
  const bool exploit = std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < params_.gamma;
  if (!exploit) {
    a.type = policy::ActionType::kConnect;
  } else if (nb.contact().empty()) {
    a.type = policy::ActionType::kGuardedMove;
  } else {
    a.type =
        std::uniform_int_distribution<int>(0, 1)(rng_) ? policy::ActionType::kSlide : policy::ActionType::kGuardedSlide;
  }
  const bool sliding = a.type == policy::ActionType::kSlide || a.type == policy::ActionType::kGuardedSlide;
  // Decision: a slide moves along the contact manifold, so the sample direction loses its
  // components along the contact normals first (otherwise the task projection cancels them
  // and a sample below a shelf yields a slide that barely moves).
  if (sliding) dq = sim_->tangentialPart(nb.mean(), nb.contact(), dq);
  const double len = dq.norm();
  if (len < 1e-9) return -1;
  // CONNECT and SLIDE extend at most `range` (RRT step). Guarded actions are defined by the
  // contact event that ends them (Sieverling et al. 2017: move toward the sample and stop
  // when contact is gained), not by the sample's distance: they run along the sample's
  // direction up to the joint limits, so that a surface behind the sample still ends them.
  if (a.type == policy::ActionType::kConnect || a.type == policy::ActionType::kSlide) {
    if (len > params_.range) dq *= params_.range / len;
  } else {
    dq *= distanceToLimits(nb.mean(), dq / len) / len;
  }
  a.dq = dq;
  a.q_target = nb.mean() + dq;
  auto r = simulateFrom(near, a);
  if (!r.valid) return -1;
  if ((r.belief.mean() - nb.mean()).norm() < 1e-6) return -1;
  return addNode(std::move(r.belief), near, a, std::move(r.sentinels));
}

}  // namespace ece::motion_planner
