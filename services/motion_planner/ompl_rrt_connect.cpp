#include "services/motion_planner/planners.hpp"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <utility>

namespace ece::motion_planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {
// OMPL seeds every RNG from one process-global generator; a locally seeded sampler makes a
// run depend only on our seed, like the other planners.
class SeededSampler : public ob::RealVectorStateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};
}  // namespace

OmplRrtConnectPlanner::OmplRrtConnectPlanner(PlanningProblem problem, std::uint64_t seed)
    : problem_(std::move(problem)), rng_(seed) {}

void OmplRrtConnectPlanner::setup() {
  checker_ = makeCollisionChecker(problem_);
  toolLinkIndex(problem_);  // unused here; validated like every planner's
  clear();
}

void OmplRrtConnectPlanner::clear() {
  nodes_ = 0;
  policy_ = policy::Policy();
  failure_.clear();
}

PlannerStats OmplRrtConnectPlanner::stats() const {
  PlannerStats s;
  s.nodes = nodes_;  // iterations: OMPL does not report them
  s.collision_checks = checker_ ? checker_->queryCount() : 0;
  return s;
}

bool OmplRrtConnectPlanner::solve(const Termination& termination) {
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
  const int n = problem_.model->dof();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(n));
  ob::RealVectorBounds bounds(static_cast<unsigned>(n));
  for (int i = 0; i < n; ++i) {
    bounds.setLow(static_cast<unsigned>(i), problem_.model->lowerLimits()[i]);
    bounds.setHigh(static_cast<unsigned>(i), problem_.model->upperLimits()[i]);
  }
  space->setBounds(bounds);
  const auto sampler_seed = static_cast<std::uint_fast32_t>(rng_() & 0xffffffffu);
  space->setStateSamplerAllocator(
      [sampler_seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, sampler_seed); });
  og::SimpleSetup ss(space);
  auto toEigen = [n](const ob::State* s) {
    const auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = rv->values[i];
    return q;
  };
  ss.setStateValidityChecker([&](const ob::State* s) { return checker_->isValid(toEigen(s)); });
  // Same motion resolution as our rrt_connect: one check every delta_step of joint distance.
  ss.getSpaceInformation()->setStateValidityCheckingResolution(problem_.params.delta_step / space->getMaximumExtent());
  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < n; ++i) {
    start[static_cast<unsigned>(i)] = problem_.q_start[i];
    goal[static_cast<unsigned>(i)] = problem_.q_goal[i];
  }
  ss.setStartAndGoalStates(start, goal);
  auto planner = std::make_shared<og::RRTConnect>(ss.getSpaceInformation());
  planner->setRange(problem_.params.range);
  ss.setPlanner(planner);
  ss.setup();
  const ob::PlannerStatus status = ss.solve(ob::PlannerTerminationCondition([&] { return termination(0); }));
  ob::PlannerData data(ss.getSpaceInformation());
  ss.getPlannerData(data);
  nodes_ = static_cast<long>(data.numVertices());
  if (status != ob::PlannerStatus::EXACT_SOLUTION) {
    failure_ = "time limit reached without a solution";
    return false;
  }
  std::vector<Eigen::VectorXd> path;
  for (const auto* s : ss.getSolutionPath().getStates()) path.push_back(toEigen(s));
  policy_ = waypointPolicy(path, *checker_);
  return true;
}

}  // namespace ece::motion_planner
