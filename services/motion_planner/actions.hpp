#pragma once
// Action simulation (thesis Sec. 2.3, 2.5.1, 3.1): CONNECT, GUARDED_MOVE, SLIDE and
// GUARDED_SLIDE, each simulated per particle in steps of delta_step with the noisy motion
// model (noise drawn once per action, see simulateParticle). Actions are open-loop joint
// displacements `dq` applied to every particle.
//
// - CONNECT: straight joint-space line; any invalid step fails the particle.
// - GUARDED_MOVE: CONNECT that stops at the first contact state different from the start
//   (bisection on the penetrating step puts the particle within contact_tolerance). It keeps
//   going past |dq| up to |dq| + guard_overshoot * max(1, belief_inflation) *
//   sqrt(tr Sigma + |dq| |sigma_motion|^2) + 2 delta_step, so particles that started farther away still reach the
//   surface: this is what collapses uncertainty. No contact event within that travel fails the particle.
// - SLIDE: every step is followed by task projection onto the start contact manifold,
//   q <- q + J_M^+ dx_distance with J_M = n^T J_p (Sec. 2.3); it ends after |dq| or when
//   the contact state changes.
// - GUARDED_SLIDE: SLIDE that continues (same travel cap as GUARDED_MOVE) until the contact
//   state changes (a new contact is gained or one is lost); no change fails the particle.
#include "common/belief/belief.hpp"
#include "common/planning/params.hpp"
#include "common/policy/policy.hpp"
#include "common/robot/collision.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace ece::motion_planner {

using planning::PlannerParams;

class ActionSimulator {
 public:
  // With params.threads > 1 a second thread (with a clone of `checker`) propagates half of
  // the particles; results are the same as with one thread.
  ActionSimulator(robot::CollisionChecker& checker, const PlannerParams& params);
  ~ActionSimulator();
  ActionSimulator(const ActionSimulator&) = delete;
  ActionSimulator& operator=(const ActionSimulator&) = delete;

  struct ParticleResult {
    bool ok = false;
    Eigen::VectorXd q;
    robot::StateCheck state;
    std::string failure;
  };
  // rng == nullptr simulates the nominal (noise-free) motion. noise_scale multiplies the
  // motion noise draws (sentinels, see PlannerParams::belief_inflation).
  ParticleResult simulateParticle(const Eigen::VectorXd& q0, const policy::Action& a,
                                  const robot::ContactState& start_contact, double start_sqrt_trace, belief::Rng* rng,
                                  double noise_scale = 1.0);

  struct BeliefResult {
    bool valid = false;
    belief::Belief belief;
    // End configurations of the sentinel particles (PlannerParams::belief_inflation > 1).
    std::vector<Eigen::VectorXd> sentinels;
    std::string failure;
    // Particles ended on the same surfaces with different sensing links (the hand in one,
    // a finger in another): those links, sorted. Empty for every other outcome.
    std::vector<int> same_surfaces_other_links;
  };
  // Propagates every particle (each with its own stream seeded from `rng`, so the result
  // does not depend on evaluation order) and applies the belief validity test of Alg. 2.
  // With belief_inflation > 1 the sentinels must pass the same test (same contact state).
  // model_var (optional, per joint): variance the belief should have at least (see
  // Planner::TreeNode::model_var); the sentinels' spread is scaled up to it.
  // given_start: b is the problem's start belief, not one the search chose; a sentinel whose
  // inflated start is invalid then uses its particle instead of failing the action (the
  // planner has to leave the start however close to an obstacle it is).
  BeliefResult simulate(const belief::Belief& b, const policy::Action& a, belief::Rng& rng,
                        const Eigen::VectorXd* model_var = nullptr, bool given_start = false);

  // Index of the first sentinel whose inflated start (see simulate()) is not a valid free-space
  // configuration, -1 if none is (always -1 in contact, where an invalid start falls back to
  // its particle, and without sentinels). A belief with one, unless it is the given start, can
  // take no action at all: every simulate() from it fails.
  int firstInvalidSentinelStart(const belief::Belief& b, const Eigen::VectorXd* model_var);

  // Contingent planners: every particle from its own contact state (particles of one
  // observation may touch different surfaces), each with its own noise stream seeded from
  // `rng`; no shared-contact test and no sentinels -- the caller partitions by observation.
  // Particles after the first failure of either thread may be left unsimulated (ok = false,
  // failure empty): one failure makes the belief invalid.
  std::vector<ParticleResult> simulateEach(const std::vector<Eigen::VectorXd>& particles,
                                           const std::vector<robot::ContactState>& contacts, const policy::Action& a,
                                           belief::Rng& rng);

  // Task projection of q onto the contact manifold of every (link, surface) pair of
  // `contact`; true if all pairs end within (0, contact_tolerance]. A pair whose link has moved
  // past its face's edge (slid off) is dropped from the projection and does not count.
  bool projectToContact(Eigen::VectorXd& q, const robot::ContactState& contact);
  // dq without its components along the contact normals of `contact` at q (joint space,
  // through the contact Jacobians n^T J_p): the direction a slide can actually take.
  Eigen::VectorXd tangentialPart(const Eigen::VectorXd& q, const robot::ContactState& contact,
                                 const Eigen::VectorXd& dq) const;
  // The pairs of `contact` that a motion along dir at q presses into or moves along; it
  // leaves the others (their contact point moves away from the surface).
  robot::ContactState heldContacts(const Eigen::VectorXd& q, const robot::ContactState& contact,
                                   const Eigen::VectorXd& dir) const;

  robot::CollisionChecker& checker() { return checker_; }
  // Collision queries made by the second thread's checker (0 with one thread).
  std::uint64_t workerQueries() const;
  const PlannerParams& params() const { return params_; }

 private:
  // Contact Jacobian row n^T J_p of `link` at the world point p_W.
  Eigen::RowVectorXd contactRow(const Eigen::VectorXd& q, int link, const Eigen::Vector3d& n,
                                const Eigen::Vector3d& p_W) const;
  // Per-joint factor on the particles' deviations from the mean that brings the sentinels'
  // spread up to model_var (see simulate()).
  Eigen::VectorXd sentinelScale(const belief::Belief& b, const Eigen::VectorXd* model_var) const;
  // Start configuration of the sentinel of particle i (see PlannerParams::belief_inflation);
  // false when it is not a valid configuration in the belief's contact state.
  bool sentinelStart(const belief::Belief& b, int i, const Eigen::VectorXd& scale, Eigen::VectorXd* out);
  // Bisection between a valid q_lo and an invalid q_hi (optionally re-projecting onto
  // `keep`), returning the last valid configuration and its state.
  void bisect(Eigen::VectorXd& q_lo, robot::StateCheck& s_lo, Eigen::VectorXd q_hi, const robot::ContactState* keep);

  // Calls f(simulator, i) for i in [begin, end) on up to two threads; a thread stops at its
  // first false.
  void forEach(int begin, int end, const std::function<bool(ActionSimulator&, int)>& f);

  robot::CollisionChecker& checker_;
  PlannerParams params_;
  belief::MotionModel motion_;
  struct Worker;
  std::unique_ptr<Worker> worker_;
};

// Damped least-squares pseudo-inverse solve: dq = A^T (A A^T + lambda^2 I)^-1 b.
Eigen::VectorXd dampedSolve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double lambda = 1e-4);

}  // namespace ece::motion_planner
