#include "services/motion_planner/planners.hpp"

#include "common/robot/joint_space.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace ece::motion_planner {

policy::Policy waypointPolicy(const std::vector<Eigen::VectorXd>& path, robot::CollisionChecker& checker) {
  policy::Policy p;
  for (size_t i = 0; i < path.size(); ++i) {
    belief::Belief b({path[i]}, checker.check(path[i]).contact);
    p.addNode(policy::PolicyNode::fromBelief(b, i + 1 == path.size()));
    if (i > 0) {
      policy::Action a;
      a.type = policy::ActionType::kConnect;
      a.dq = robot::jointDifference(checker.model(), path[i - 1], path[i]);
      a.q_target = path[i];
      p.addEdge({static_cast<int>(i) - 1, static_cast<int>(i), a, b.contact(), 1.0});
    }
  }
  return p;
}

RrtConnectPlanner::RrtConnectPlanner(PlanningProblem problem, std::uint64_t seed)
    : problem_(std::move(problem)), params_(problem_.params), rng_(seed) {}

void RrtConnectPlanner::setup() {
  checker_ = makeCollisionChecker(problem_);
  toolLinkIndex(problem_);  // unused here; validated like every planner's
  clear();
}

void RrtConnectPlanner::clear() {
  ta_ = {};
  tb_ = {};
  nodes_ = 0;
  iterations_ = 0;
  policy_ = policy::Policy();
  failure_.clear();
}

PlannerStats RrtConnectPlanner::stats() const {
  PlannerStats s;
  s.iterations = iterations_;
  s.nodes = nodes_;
  s.collision_checks = checker_ ? checker_->queryCount() : 0;
  return s;
}

bool RrtConnectPlanner::motionValid(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  // End state first, then the interior points in bisection order: a blocked segment is
  // usually blocked away from its start, so this finds collisions with fewer queries.
  if (!checker_->isValid(b)) return false;
  const robot::RobotModel& model = *problem_.model;
  const Eigen::VectorXd ab = robot::jointDifference(model, a, b);
  const double len = ab.norm();
  const int steps = std::max(1, static_cast<int>(std::ceil(len / params_.delta_step)));
  std::queue<std::pair<int, int>> ranges;
  if (steps > 1) ranges.emplace(1, steps - 1);
  while (!ranges.empty()) {
    const auto [lo, hi] = ranges.front();
    ranges.pop();
    const int mid = (lo + hi) / 2;
    if (!checker_->isValid(a + ab * (static_cast<double>(mid) / steps))) return false;
    if (lo < mid) ranges.emplace(lo, mid - 1);
    if (mid < hi) ranges.emplace(mid + 1, hi);
  }
  return true;
}

RrtConnectPlanner::Extend RrtConnectPlanner::extend(Tree& t, const Eigen::VectorXd& target) {
  const robot::RobotModel& model = *problem_.model;
  const Nearest nn =
      nearestLinear(t.q.size(), [&](std::size_t i) { return robot::jointSquaredDistance(model, t.q[i], target); });
  const int near = std::max(nn.index, 0);  // no finite distance (a NaN sample): extend the root
  const Eigen::VectorXd& qn = t.q[static_cast<size_t>(near)];
  Eigen::VectorXd q_new = target;
  const double d = std::sqrt(nn.distance);
  bool reached = true;
  if (d > params_.range) {
    q_new = qn + robot::jointDifference(model, qn, target) * (params_.range / d);
    reached = false;
  }
  if (!motionValid(qn, q_new)) return Extend::kTrapped;
  t.q.push_back(q_new);
  t.parent.push_back(near);
  return reached ? Extend::kReached : Extend::kAdvanced;
}

bool RrtConnectPlanner::solve(const Termination& termination) {
  for (const auto& [what, q] : {std::pair{"start", &problem_.q_start}, std::pair{"goal", &problem_.q_goal}}) {
    if (const robot::StateCheck c = checker_->check(*q); !c.valid()) {
      failure_ = std::string(what) + " configuration invalid: " + robot::toString(c.reason);
      return false;
    }
  }
  ta_ = {{problem_.q_start}, {-1}};
  tb_ = {{problem_.q_goal}, {-1}};
  Tree* a = &ta_;
  Tree* b = &tb_;
  while (!termination(iterations_)) {
    ++iterations_;
    const Eigen::VectorXd q_rand = std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < params_.goal_bias
                                       ? (a == &ta_ ? problem_.q_goal : problem_.q_start)
                                       : sampleUniform(*problem_.model, rng_);
    if (extend(*a, q_rand) != Extend::kTrapped) {
      const Eigen::VectorXd q_new = a->q.back();
      Extend e;
      do {
        e = extend(*b, q_new);
      } while (e == Extend::kAdvanced);
      if (e == Extend::kReached) {
        // Both trees end in q_new: a's chain from its root, then b's chain back to its root.
        std::vector<Eigen::VectorXd> path;
        for (int n = static_cast<int>(a->q.size()) - 1; n >= 0; n = a->parent[static_cast<size_t>(n)])
          path.insert(path.begin(), a->q[static_cast<size_t>(n)]);
        for (int n = b->parent.back(); n >= 0; n = b->parent[static_cast<size_t>(n)])
          path.push_back(b->q[static_cast<size_t>(n)]);
        if (a != &ta_) std::reverse(path.begin(), path.end());
        policy_ = waypointPolicy(path, *checker_);
        nodes_ = static_cast<long>(ta_.q.size() + tb_.q.size());
        return true;
      }
    }
    std::swap(a, b);
  }
  nodes_ = static_cast<long>(ta_.q.size() + tb_.q.size());
  failure_ = "time limit reached without a solution";
  return false;
}

}  // namespace ece::motion_planner
