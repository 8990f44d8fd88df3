#include "services/motion_planner/planner.hpp"

#include "common/core/format.hpp"
#include "common/robot/explain.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace ece::motion_planner {

Termination::Termination(double seconds, long max_iterations, std::function<bool()> stop)
    : start_(std::chrono::steady_clock::now()),
      deadline_(start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                             std::chrono::duration<double>(seconds))),
      max_iterations_(max_iterations),
      stop_(std::move(stop)) {}

bool Termination::operator()(long iteration) const {
  if (max_iterations_ >= 0 && iteration >= max_iterations_) return true;
  return std::chrono::steady_clock::now() >= deadline_ || stopped();
}

double Termination::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

std::map<std::string, std::string> contactBodies(const PlanningProblem& problem) {
  // The contact_state model's patches are bodies that sense as one: the planners' contact
  // states, which they compare particle by particle, are then per patch. With the tactile
  // and force models the contact states stay per link (finer than the observation, which
  // the contingent planners partition by), so a patch there may span links that move apart.
  if (problem.sensing.kind != policy::SensorKind::kContactState) return {};
  return problem.sensing.patches;
}

std::unique_ptr<robot::CollisionChecker> makeCollisionChecker(const PlanningProblem& problem) {
  return std::make_unique<robot::CollisionChecker>(problem.model, problem.environment, problem.sensing_links,
                                                   problem.params.contact_tolerance, contactBodies(problem));
}

int toolLinkIndex(const PlanningProblem& problem) {
  const int tool = problem.model->linkIndex(problem.tool_link);
  if (tool < 0) throw std::invalid_argument("tool_link '" + problem.tool_link + "' is not a link of the robot");
  return tool;
}

Eigen::VectorXd sampleUniform(const robot::RobotModel& model, belief::Rng& rng) {
  const auto& lo = model.lowerLimits();
  const auto& hi = model.upperLimits();
  Eigen::VectorXd q(lo.size());
  for (int i = 0; i < q.size(); ++i)
    q[i] = lo[i] + (hi[i] - lo[i]) * std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  return q;
}

GoalRegion::GoalRegion(const PlanningProblem& problem)
    : model_(problem.model),
      tool_(problem.model->linkIndex(problem.tool_link)),
      tool_space_(problem.params.goalInToolSpace()),
      epsilon_(problem.params.epsilon_goal),
      q_goal_(problem.q_goal) {
  if (tool_space_ && tool_ >= 0) p_goal_ = toolPosition(q_goal_);
}

bool GoalRegion::contains(const Eigen::VectorXd& q) const {
  if (!tool_space_) return robot::jointDistance(*model_, q, q_goal_) <= epsilon_;
  return (toolPosition(q) - p_goal_).norm() <= epsilon_;
}

bool GoalRegion::contains(const belief::Belief& b) const {
  for (const auto& p : b.particles())
    if (!contains(p)) return false;
  return true;
}

bool GoalRegion::contains(const belief::Belief& b, const std::vector<Eigen::VectorXd>& sentinels) const {
  if (!contains(b)) return false;
  for (const auto& q : sentinels)
    if (!contains(q)) return false;
  return true;
}

double GoalRegion::spread(const belief::Belief& b) const {
  if (!tool_space_) return b.maxDistanceTo(b.mean());
  const Eigen::Vector3d m = toolPosition(b.mean());
  double spread = 0.0;
  for (const auto& p : b.particles()) spread = std::max(spread, (toolPosition(p) - m).norm());
  return spread;
}

ProblemSimulator::ProblemSimulator(const PlanningProblem& problem)
    : problem_(problem),
      checker_(makeCollisionChecker(problem)),
      sim_(*checker_, problem.params.serial()),  // the executor replays one particle at a time
      goal_(problem) {}

Eigen::VectorXd ProblemSimulator::sampleStart(belief::Rng& rng) {
  return belief::sampleInitialBelief(problem_.q_start, problem_.params.sigma_init, 1, rng).particles().front();
}

policy::PolicySimulator::Outcome ProblemSimulator::execute(const policy::Action& a, const policy::PolicyNode& from,
                                                           const Eigen::VectorXd& q, belief::Rng& rng) {
  Outcome o;
  // Slides keep, and guarded actions change, the particle's own contact state: after a
  // contingent branch the particles of one observation may touch different surfaces.
  const robot::ContactState own = a.contingent ? checker_->check(q).contact : from.contact;
  auto r = sim_.simulateParticle(q, a, own, from.sqrt_trace, &rng);
  o.ok = r.ok;
  o.q = r.q;
  o.contact = r.state.contact;
  o.failure = r.failure;
  return o;
}

bool ProblemSimulator::reachedGoal(const Eigen::VectorXd& q) { return goal_.contains(q); }

robot::NamedContacts ProblemSimulator::named(const robot::ContactState& c) const {
  return namedContacts(c, *problem_.model, problem_.environment);
}

std::string checkStartAndGoal(const PlanningProblem& problem, bool from_belief, std::uint64_t seed) {
  auto checker = makeCollisionChecker(problem);
  for (const auto& [field, q] : {std::pair{"q_start", &problem.q_start}, std::pair{"q_goal", &problem.q_goal}}) {
    if (std::string why = robot::explainInvalid(*checker, *q); !why.empty())
      return std::string(field) + " is invalid: " + why;
  }
  if (!from_belief) return "";
  // Decision: 200 draws decide "more than 1 %" well enough at a cost of milliseconds (a 3 %
  // invalid share is refused with probability 0.94, a 5 % one with 0.998); below 1 % the
  // planner's own draw of 20 particles holds an invalid one with under 18 % probability.
  constexpr int kDraws = 200;
  belief::Rng rng(seed ^ 0x5eedb0a7u);
  const belief::Belief b = belief::sampleInitialBelief(problem.q_start, problem.params.sigma_init, kDraws, rng);
  int invalid = 0;
  std::string first;
  const Eigen::VectorXd* first_q = nullptr;
  for (const auto& q : b.particles()) {
    std::string why = robot::explainInvalid(*checker, q);
    if (why.empty()) continue;
    if (++invalid == 1) {
      first = std::move(why);
      first_q = &q;
    }
  }
  if (invalid * 100 <= kDraws) return "";
  std::string hint;
  const robot::RobotModel& model = *problem.model;
  for (int i = 0; i < model.dof(); ++i) {
    const double qi = (*first_q)[i];
    if (model.dofJoint(i).type == robot::JointType::kPrismatic && problem.params.sigma_init[i] > 0 &&
        (qi < model.lowerLimits()[i] || qi > model.upperLimits()[i])) {
      hint = "; sigma_init[" + std::to_string(i) + "] = " + formatNumber(problem.params.sigma_init[i]) +
             " is in metres for this prismatic joint (a sigma is in its joint's unit, m or rad: give one value "
             "per joint)";
    }
  }
  return "start belief invalid: " + std::to_string(invalid * 100 / kDraws) +
         " % of the particles drawn from N(q_start, sigma_init) are invalid, e.g. " + first + hint;
}

robot::NamedContacts namedContacts(const robot::ContactState& c, const robot::RobotModel& model,
                                   const robot::Environment& env) {
  robot::NamedContacts out;
  for (const auto& x : c.contacts)
    out.push_back({model.links()[static_cast<std::size_t>(x.link)].name, env.surfaceName(x.surface), x.normal_W});
  return out;
}

double distanceToLimits(const robot::RobotModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& dir) {
  const auto& lo = model.lowerLimits();
  const auto& hi = model.upperLimits();
  double t = std::numeric_limits<double>::infinity();
  for (int i = 0; i < q.size(); ++i) {
    if (model.isContinuous(i)) continue;
    if (dir[i] > 1e-12) t = std::min(t, (hi[i] - q[i]) / dir[i]);
    if (dir[i] < -1e-12) t = std::min(t, (lo[i] - q[i]) / dir[i]);
  }
  // Continuous joints have infinite limits: one full turn at most.
  return std::isfinite(t) ? std::max(t, 0.0) : 2.0 * M_PI;
}

}  // namespace ece::motion_planner
