// CERRT and CET (thesis Alg. 5): belief-space RRT with contact-exploiting actions. CERRT
// samples the whole configuration space (W_explore = W); CET accepts only samples whose tool
// frame lies inside the wavefront sphere sequence S (W_explore = S). Both use 10 % goal bias.
#include "services/motion_planner/planners.hpp"

namespace ece::motion_planner {

CerrtPlanner::CerrtPlanner(const PlanningProblem& problem, std::uint64_t seed, bool restrict_to_spheres)
    : BeliefTreePlanner(problem, seed), restrict_(restrict_to_spheres) {}

void CerrtPlanner::setup() {
  BeliefTreePlanner::setup();
  if (restrict_) spheres_ = computeSpheres(problem_, rng_);
}

Eigen::VectorXd CerrtPlanner::sample() {
  if (std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < params_.goal_bias) return problem_.q_goal;
  if (!restrict_) return sampleUniform();
  return sampleInSpheres(
      spheres_, [this] { return sampleUniform(); }, [this](const Eigen::VectorXd& q) { return toolPosition(q); });
}

bool CerrtPlanner::solve(const Termination& termination) {
  if (!ensureStart()) return false;
  if (goalConnect(0)) return true;
  while (!termination(iterations_)) {
    ++iterations_;
    const int n = expandToward(sample());
    if (n >= 0 && goalConnect(n)) return true;
  }
  failure_ = "time limit reached without a solution";
  failure_ += failureHints();
  return false;
}

}  // namespace ece::motion_planner
