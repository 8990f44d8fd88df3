#pragma once
// Planner parameters. Names follow thesis Table 3.1 where the thesis has them; the rest
// are implementation choices documented in README.md.
#include <Eigen/Core>

#include <string>

namespace ece::motion_planner {

struct PlannerParams {
  // --- Table 3.1 ---
  int particles = 20;               // N
  double delta_step = 0.05;         // delta_step: simulation step (joint-space length)
  double epsilon_goal = 0.1;        // epsilon_goal: every particle within this distance of the goal
  // Goal metric. false: joint-space distance to q_goal (2-DOF scenes). true: distance of the
  // tool position to the tool position at q_goal [m] -- for redundant arms contact fixes the
  // tool but not the null space, so a joint-space region would be unreachable by design.
  bool goal_in_tool_space = false;
  double gamma = 0.3;               // gamma: weight of d_Sigma in the NN metric; CERRT/CET: P(contact action)
  double beta_init = 0.1;           // beta_init
  double alpha = 0.1;               // alpha: rate of beta increase
  Eigen::VectorXd sigma_init;       // sigma_init (per joint)
  Eigen::VectorXd sigma_motion;     // sigma_motion (per joint)
  // --- implementation parameters ---
  double contact_tolerance = 0.01;  // distance below which a link / surface pair is in contact [m]
  double goal_bias = 0.1;           // CERRT/CET/RRTConnect: P(sample = q_goal) (thesis: 10 %)
  double range = 1.0;               // max joint-space length of CONNECT / SLIDE extensions
  double epsilon_ec = 0.05;         // wavefront: surfaces within r_s + epsilon_ec of a sphere are its ECs [m]
  double epsilon_position = 0.0;    // STEER stop precision [m]; 0 -> min(delta_step, min_sphere_radius / 2)
  double epsilon_angle = 0.2;       // STEER: |n x potential| below this breaks contact (CONNECT) [-]
  double singularity_threshold = 1e-4;  // STEER: sqrt(det(J J^T)) below this is singular
  double orientation_weight = 0.0;  // STEER: weight of the orientation error (0: position only)
  double min_sphere_radius = 0.05;  // wavefront: smallest free-space sphere [m]
  double robot_radius = 0.0;        // wavefront: clearance for the robot body around the tool point [m]
  int sphere_samples = 24;          // wavefront: candidate children per expanded sphere
  int max_steer_steps = 200;        // STEER iteration cap
  // CEET restarts (extension, not in Alg. 2): an attempt that has gone this many iterations
  // without reaching a sphere further along the sequence than before is dropped, and CEET
  // starts over with a new wavefront sphere sequence, start sample and tree. The k-th
  // attempt's patience is restart_iterations times the k-th term of the Luby sequence
  // (1, 1, 2, 1, 1, 2, 4, ...), the schedule within a log factor of the best fixed one for
  // an unknown run-time distribution (Luby, Sinclair & Zuckerman 1993) that still gives an
  // attempt any patience eventually. Why: CEET's run time is heavy-tailed in the sampled
  // sequence -- on uman-windows 5 of 10 seeds solved within 1500 iterations (<= 5 s), the
  // others needed 21k-220k or did not finish in 120 s, while 12 of the 13 attempts that
  // succeeded under a fixed 5000-iteration budget needed <= 1500 (bench/RESULTS.md).
  // Measured from the last progress rather than the attempt's start, so that long
  // sequences are not cut off while they advance (grasping-large-maze still does better
  // without restarts and sets 0). Counted in iterations, not seconds, so that a seed gives
  // the same plan on any machine. 0: off.
  int restart_iterations = 1000;
  // Acceptance test (extension): a candidate plan is replayed this many times with fresh
  // start samples and motion noise (the executor's model) before it is returned, and
  // rejected if fewer than acceptance_threshold of the replays succeed; the search then
  // continues without the edge where most replays failed (Planner::acceptCandidate). The
  // belief's own validity test is optimistic twice over: N = 20 samples miss the tails, and
  // the search keeps exactly those particle sets that happened to fit. 0: off.
  // Decision: the threshold sits above the 0.95 target because the search offers candidates
  // until one passes, so a plan whose true success is 0.92 passes 100 replays at >= 0.95
  // with ~18 % probability per try; at >= 0.97 with ~4 % (a 0.97 plan still passes ~65 %).
  // A candidate that passes is replayed acceptance_runs times more and must pass on the
  // pooled replays (Planner::acceptCandidate).
  int acceptance_runs = 100;
  double acceptance_threshold = 0.97;
  // Conservative belief (extension, Sec. 3.1 leaves the particle approximation's quality
  // open): every action is also simulated for "sentinel" particles, the N particles with
  // their deviation from the mean (start offset and motion noise) scaled by this factor; an
  // action is valid only if the sentinels are valid too and end in the belief's contact
  // state, and a goal is reached only if they end in the goal region as well. N = 20
  // samples under-represent the tails (the largest of 20 normal draws is ~1.9 sigma, a
  // fresh sample exceeds it with ~3 % probability per direction); scaled by 1.5 the support
  // reaches ~2.8 sigma (0.3 % per direction). 2 (~3.7 sigma) was measured to be slower in
  // the mazes without better replays (BENCHMARKS.md). Sentinels are not part of the belief.
  // <= 1: off.
  double belief_inflation = 1.5;
  // Guarded actions travel at most |dq| + overshoot * max(1, belief_inflation) *
  // sqrt(tr Sigma + |dq| |sigma_motion|^2) + 2 delta_step.
  double guard_overshoot = 3.0;
  // Threads propagating a belief's particles (1 or 2; the CI machines have 2 cores). The
  // plan does not depend on it (the collision-query count does: each thread stops only at
  // its own first failure).
  int threads = 2;

  // The same parameters for one thread (the executor, and the second thread's own simulator).
  PlannerParams serial() const {
    PlannerParams p = *this;
    p.threads = 1;
    return p;
  }

  // Returns an empty string when valid, otherwise the first problem, naming the field.
  std::string validate(int dof) const;
};

}  // namespace ece::motion_planner
