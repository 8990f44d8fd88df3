#pragma once
// Planner framework (OMPL style): a planner is constructed on a PlanningProblem and a seed,
// then setup(), solve(termination), policy(), clear(). Planners are built from parts instead
// of one base class: this header holds the problem, the termination condition, the `Planner`
// interface, the joint-space sampler and the executor's world model (ProblemSimulator);
// belief_tree_planner.hpp the belief tree shared by CERRT, CET and CEET; registry.hpp the
// planners by name.
#include "common/belief/belief.hpp"
#include "common/planning/request.hpp"
#include "common/policy/policy.hpp"
#include "common/robot/collision.hpp"
#include "common/robot/joint_space.hpp"
#include "services/motion_planner/actions.hpp"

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

// The interface every planner implements. setup() builds what the planner needs from its
// problem (collision checker, simulator, wavefront spheres) and throws std::invalid_argument
// for an unknown tool link; an invalid start is a solve() failure, reported by failure().
class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string name() const = 0;
  virtual void setup() = 0;
  virtual bool solve(const Termination& termination) = 0;
  // Drops the search state and the result (setup() calls it).
  virtual void clear() = 0;
  virtual const policy::Policy& policy() const = 0;
  virtual PlannerStats stats() const = 0;
  virtual const std::string& failure() const = 0;
  // Numbers one search-tree node holds (PlanRequest::max_tree_values): one configuration
  // here, a belief of particles x dof in the belief tree planners.
  virtual long valuesPerNode() const = 0;
  // Whether the planner plans from the start belief N(q_start, sigma_init) (planMotion then
  // checks that belief before planning) rather than from q_start alone.
  virtual bool plansFromBelief() const = 0;
};

// The contact bodies of the problem's checkers (robot::CollisionChecker's `bodies`).
std::map<std::string, std::string> contactBodies(const PlanningProblem& problem);
// The problem's collision checker (validity and contact state of a configuration).
std::unique_ptr<robot::CollisionChecker> makeCollisionChecker(const PlanningProblem& problem);
// Index of the problem's tool link; throws std::invalid_argument for an unknown one.
int toolLinkIndex(const PlanningProblem& problem);
// Joint-space sampler: uniform within the joint limits, one draw per joint in joint order.
Eigen::VectorXd sampleUniform(const robot::RobotModel& model, belief::Rng& rng);

// Joint-space length from q along the unit direction dir to the joint-limit box (one full
// turn for a continuous joint).
double distanceToLimits(const robot::RobotModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& dir);
// Why the request's start or goal cannot be planned from, before any planning time is spent:
// q_start or q_goal invalid (the joint outside its limit, the link touching what), or, for a
// planner that plans from the start belief, more than 1 % of N(q_start, sigma_init) invalid
// (a sigma in the wrong unit, a start too close to a wall). "" when both are fine.
std::string checkStartAndGoal(const PlanningProblem& problem, bool from_belief, std::uint64_t seed);
// The contact state by link and surface name (the sensor models' input).
robot::NamedContacts namedContacts(const robot::ContactState& c, const robot::RobotModel& model,
                                   const robot::Environment& env);

// The problem's goal region, one test for the planners (GOAL_CONNECT) and the executor: a
// configuration is in it within epsilon_goal of q_goal in joint space, or of q_goal's tool
// position for goal_space: tool (PlannerParams::goalInToolSpace); a belief when every
// particle is.
class GoalRegion {
 public:
  GoalRegion() = default;
  explicit GoalRegion(const PlanningProblem& problem);
  bool contains(const Eigen::VectorXd& q) const;
  bool contains(const belief::Belief& b) const;
  // The belief and its sentinel particles (GOAL_CONNECT with margin).
  bool contains(const belief::Belief& b, const std::vector<Eigen::VectorXd>& sentinels) const;
  // Largest goal-metric distance of any particle from the belief's mean.
  double spread(const belief::Belief& b) const;

 private:
  Eigen::Vector3d toolPosition(const Eigen::VectorXd& q) const { return model_->linkPose(q, tool_).translation(); }
  std::shared_ptr<const robot::RobotModel> model_;
  int tool_ = -1;
  bool tool_space_ = false;
  double epsilon_ = 0.0;
  Eigen::VectorXd q_goal_;
  Eigen::Vector3d p_goal_ = Eigen::Vector3d::Zero();  // tool position of q_goal (tool space)
};

// The executor's world model: single particles through the planner's action simulator,
// starts from N(q_start, sigma_init), goal test with the problem's goal metric.
class ProblemSimulator : public policy::PolicySimulator {
 public:
  explicit ProblemSimulator(const PlanningProblem& problem);
  Eigen::VectorXd sampleStart(belief::Rng& rng) override;
  Outcome execute(const policy::Action& a, const policy::PolicyNode& from, const Eigen::VectorXd& q,
                  belief::Rng& rng) override;
  bool reachedGoal(const Eigen::VectorXd& q) override;
  robot::NamedContacts named(const robot::ContactState& c) const override;

 private:
  const PlanningProblem& problem_;
  std::unique_ptr<robot::CollisionChecker> checker_;  // makeCollisionChecker: the planner's own
  ActionSimulator sim_;
  GoalRegion goal_;
};

}  // namespace ece::motion_planner
