#pragma once
// Concrete planners. Construct through makePlanner(name, ...) in registry.hpp.
#include "services/motion_planner/planner.hpp"
#include "services/motion_planner/registry.hpp"
#include "services/motion_planner/wavefront.hpp"

#include <limits>

namespace ece::motion_planner {

// Term i (1-based) of the Luby restart sequence 1, 1, 2, 1, 1, 2, 4, 1, 1, 2, ...
long lubyTerm(long i);

class CerrtPlanner : public Planner {
 public:
  CerrtPlanner(const PlanningProblem& problem, std::uint64_t seed, bool restrict_to_spheres);
  std::string name() const override { return restrict_ ? "cet" : "cerrt"; }
  void setup() override;
  bool solve(const Termination& termination) override;
  void clear() override;
  const SphereSequence& spheres() const { return spheres_; }

 protected:
  bool ensureStart();
  Eigen::VectorXd sample();
  bool restrict_;
  bool start_ready_ = false;
  SphereSequence spheres_;
};

// CEET (Alg. 2-4). escape_by_backtracking: CEET_b, otherwise CEET_e (random exploration).
class CeetPlanner : public CerrtPlanner {
 public:
  CeetPlanner(const PlanningProblem& problem, std::uint64_t seed, bool escape_by_backtracking);
  std::string name() const override { return backtrack_ ? "ceet_b" : "ceet_e"; }
  bool solve(const Termination& termination) override;
  void clear() override;
  // Counters exposed for tests and benchmarks.
  int backtracks() const { return backtracks_; }
  int randomPhases() const { return random_phases_; }
  int reachedSphere() const { return reached_; }  // furthest sphere of the current sequence

 private:
  struct Steered {
    policy::Action action;
    bool moved = false;
  };
  Steered steer(const belief::Belief& near, const Eigen::Vector3d& p_sample, const Eigen::Quaterniond& R_sample);
  int expandGuided(int s, int s_next, double beta);
  int unvisitedSphereAt(const Eigen::Vector3d& p) const;
  enum class Attempt { kSolved, kFailed, kOutOfPatience };
  // One CEET search (Alg. 2) on the current sphere sequence. Gives up after `patience`
  // iterations without reaching a sphere further along it (< 0: never).
  Attempt search(const Termination& termination, long patience);

  bool backtrack_;
  std::vector<bool> visited_;
  int backtracks_ = 0, random_phases_ = 0, reached_ = 0;
  Eigen::Matrix<bool, 3, 1> task_axes_;
};

// Uncertainty-unaware baseline: RRT-Connect (Kuffner & LaValle 2000) on the mean
// configuration; edges are CONNECT actions checked every delta_step.
class RrtConnectPlanner : public Planner {
 public:
  RrtConnectPlanner(const PlanningProblem& problem, std::uint64_t seed) : Planner(problem, seed) {}
  std::string name() const override { return "rrt_connect"; }
  bool solve(const Termination& termination) override;
  void clear() override;

 private:
  struct Tree {
    std::vector<Eigen::VectorXd> q;
    std::vector<int> parent;
  };
  enum class Extend { kTrapped, kAdvanced, kReached };
  Extend extend(Tree& t, const Eigen::VectorXd& target);
  bool motionValid(const Eigen::VectorXd& a, const Eigen::VectorXd& b);
  Tree ta_, tb_;
};

// OMPL's RRTConnect with the same collision checker (validity of the mean configuration).
class OmplRrtConnectPlanner : public Planner {
 public:
  OmplRrtConnectPlanner(const PlanningProblem& problem, std::uint64_t seed) : Planner(problem, seed) {}
  std::string name() const override { return "ompl_rrt_connect"; }
  bool solve(const Termination& termination) override;

 private:
  long ompl_nodes_ = 0;
};

// Policy for a mean-only waypoint path: single-particle nodes joined by CONNECT edges.
policy::Policy waypointPolicy(const std::vector<Eigen::VectorXd>& path, robot::CollisionChecker& checker);

}  // namespace ece::motion_planner
