#include "services/motion_planner/planners.hpp"

#include "common/robot/joint_space.hpp"

#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/spaces/SO2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>

#include <cmath>
#include <utility>

namespace ece::motion_planner {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {
// One subspace per joint: SO2 for a continuous joint (distance and interpolation go the
// short way round), a 1-D real vector otherwise. Decision: the metric is Euclidean over the
// joints, as our rrt_connect's, not OMPL's compound default (the sum of the joints'
// distances), so `range` and delta_step mean the same for both planners; and a motion is
// checked every delta_step of that distance (the compound default counts per joint).
class JointStateSpace : public ob::CompoundStateSpace {
 public:
  explicit JointStateSpace(const robot::RobotModel& model) {
    for (int i = 0; i < model.dof(); ++i) {
      if (model.isContinuous(i)) {
        addSubspace(std::make_shared<ob::SO2StateSpace>(), 1.0);
      } else {
        auto joint = std::make_shared<ob::RealVectorStateSpace>(1);
        joint->setBounds(model.lowerLimits()[i], model.upperLimits()[i]);
        addSubspace(joint, 1.0);
      }
    }
    lock();
  }
  double distance(const ob::State* a, const ob::State* b) const override {
    double s = 0.0;
    for (unsigned i = 0; i < componentCount_; ++i) {
      const double d = components_[i]->distance(a->as<ob::CompoundState>()->components[i],
                                                b->as<ob::CompoundState>()->components[i]);
      s += d * d;
    }
    return std::sqrt(s);
  }
  double getMaximumExtent() const override {
    double s = 0.0;
    for (unsigned i = 0; i < componentCount_; ++i) s += std::pow(components_[i]->getMaximumExtent(), 2);
    return std::sqrt(s);
  }
  unsigned int validSegmentCount(const ob::State* a, const ob::State* b) const override {
    return ob::StateSpace::validSegmentCount(a, b);
  }
};

// OMPL seeds every RNG from one process-global generator; a locally seeded sampler makes a
// run depend only on our seed, like the other planners. Uniform draws are one per joint in
// joint order (as OMPL's RealVectorStateSampler).
class SeededSampler : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::StateSampler(space) {
    rng_.setLocalSeed(seed);
  }
  void sampleUniform(ob::State* state) override {
    const auto* space = space_->as<ob::CompoundStateSpace>();
    auto* s = state->as<ob::CompoundState>();
    for (unsigned i = 0; i < space->getSubspaceCount(); ++i) {
      if (space->getSubspace(i)->getType() == ob::STATE_SPACE_SO2) {
        s->as<ob::SO2StateSpace::StateType>(i)->value = rng_.uniformReal(-M_PI, M_PI);
      } else {
        const auto& bounds = space->getSubspace(i)->as<ob::RealVectorStateSpace>()->getBounds();
        s->as<ob::RealVectorStateSpace::StateType>(i)->values[0] = rng_.uniformReal(bounds.low[0], bounds.high[0]);
      }
    }
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    perturb(state, near, [&] { return rng_.uniformReal(-distance, distance); });
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    perturb(state, mean, [&] { return rng_.gaussian(0.0, stddev); });
  }

 private:
  template <class Draw>
  void perturb(ob::State* state, const ob::State* centre, const Draw& draw) {
    const auto* space = space_->as<ob::CompoundStateSpace>();
    space->copyState(state, centre);
    auto* s = state->as<ob::CompoundState>();
    for (unsigned i = 0; i < space->getSubspaceCount(); ++i) {
      if (space->getSubspace(i)->getType() == ob::STATE_SPACE_SO2) {
        s->as<ob::SO2StateSpace::StateType>(i)->value += draw();
      } else {
        s->as<ob::RealVectorStateSpace::StateType>(i)->values[0] += draw();
      }
    }
    space->enforceBounds(state);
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
  const robot::RobotModel& model = *problem_.model;
  const int n = model.dof();
  auto space = std::make_shared<JointStateSpace>(model);
  const auto sampler_seed = static_cast<std::uint_fast32_t>(rng_() & 0xffffffffu);
  space->setStateSamplerAllocator(
      [sampler_seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, sampler_seed); });
  og::SimpleSetup ss(space);
  auto value = [&model](const ob::State* s, int i) {
    const auto* c = s->as<ob::CompoundState>();
    return model.isContinuous(i) ? c->as<ob::SO2StateSpace::StateType>(static_cast<unsigned>(i))->value
                                 : c->as<ob::RealVectorStateSpace::StateType>(static_cast<unsigned>(i))->values[0];
  };
  auto toEigen = [n, &value](const ob::State* s) {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = value(s, i);
    return q;
  };
  ss.setStateValidityChecker([&](const ob::State* s) { return checker_->isValid(toEigen(s)); });
  // Same motion resolution as our rrt_connect: one check every delta_step of joint distance.
  ss.getSpaceInformation()->setStateValidityCheckingResolution(problem_.params.delta_step / space->getMaximumExtent());
  ob::ScopedState<> start(space), goal(space);
  auto set = [&model](ob::ScopedState<>& s, const Eigen::VectorXd& q) {
    auto* c = s->as<ob::CompoundState>();
    for (int i = 0; i < q.size(); ++i) {
      if (model.isContinuous(i)) {
        c->as<ob::SO2StateSpace::StateType>(static_cast<unsigned>(i))->value = robot::wrapAngle(q[i]);
      } else {
        c->as<ob::RealVectorStateSpace::StateType>(static_cast<unsigned>(i))->values[0] = q[i];
      }
    }
  };
  set(start, problem_.q_start);
  set(goal, problem_.q_goal);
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
  // OMPL's ends are the request's start and goal wrapped into [-pi, pi): give them back as
  // asked (the same poses; the waypoints' displacements go the short way either way).
  path.front() = problem_.q_start;
  path.back() = problem_.q_goal;
  policy_ = waypointPolicy(path, *checker_);
  return true;
}

}  // namespace ece::motion_planner
