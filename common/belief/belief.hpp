#pragma once
// Particle beliefs and the noisy motion model of thesis Sec. 3.1.
//
//   Rng rng(seed);
//   Belief b0 = sampleInitialBelief(q0, sigma_init, 20, rng);     // N(q0, diag(sigma_init^2))
//   MotionModel m{sigma_motion};
//   Eigen::VectorXd dq_hat = m.perturb(dq, rng);                  // dq + N(0, sqrt(|dq|) sigma_motion)
//   BeliefValidity v = checkBelief(b0, checker);                   // all valid, one contact state
//
// Every random draw goes through an explicitly seeded Rng: same seed, same result.
#include "common/robot/collision.hpp"

#include <Eigen/Core>

#include <random>
#include <string>
#include <vector>

namespace ece::belief {

using Rng = std::mt19937_64;

// Standard normal draw. Box-Muller on the raw engine output so results do not depend on
// the standard library's normal_distribution implementation.
double standardNormal(Rng& rng);

class Belief {
 public:
  Belief() = default;
  explicit Belief(std::vector<Eigen::VectorXd> particles, robot::ContactState contact = {});

  const std::vector<Eigen::VectorXd>& particles() const { return particles_; }
  int size() const { return static_cast<int>(particles_.size()); }
  int dim() const { return particles_.empty() ? 0 : static_cast<int>(particles_.front().size()); }
  const Eigen::VectorXd& mean() const { return mean_; }
  // Sample covariance (normalised by N; zero for a single particle).
  const Eigen::MatrixXd& covariance() const { return covariance_; }
  // d_Sigma of the thesis: sqrt(tr(Sigma)).
  double sqrtTrace() const { return sqrt_trace_; }
  const robot::ContactState& contact() const { return contact_; }
  void setContact(robot::ContactState c) { contact_ = std::move(c); }
  // Largest joint-space distance of any particle from q.
  double maxDistanceTo(const Eigen::VectorXd& q) const;

 private:
  std::vector<Eigen::VectorXd> particles_;
  robot::ContactState contact_;
  Eigen::VectorXd mean_;
  Eigen::MatrixXd covariance_;
  double sqrt_trace_ = 0.0;
};

// N particles from N(q0, diag(sigma_init)^2). Throws std::invalid_argument on N <= 0,
// size mismatch, negative sigma or non-finite input.
Belief sampleInitialBelief(const Eigen::VectorXd& q0, const Eigen::VectorXd& sigma_init, int n, Rng& rng);

// delta_q_hat = delta_q + N(0, sqrt(|delta_q|) * sigma_motion), independent per joint.
struct MotionModel {
  Eigen::VectorXd sigma_motion;
  Eigen::VectorXd perturb(const Eigen::VectorXd& dq, Rng& rng) const;
};

struct BeliefValidity {
  bool valid = false;
  int invalid_particle = -1;  // first offending particle, -1 if none
  robot::Validity reason = robot::Validity::kValid;
  bool contact_mismatch = false;  // all particles valid but contact states differ
  robot::ContactState contact;    // the shared contact state when valid
};

// Alg. 2: valid iff every particle is valid (joint limits, no penetration, only sensing
// links in contact) and all particles share one contact state. On success the belief's
// contact state is set.
BeliefValidity checkBelief(Belief& b, robot::CollisionChecker& checker);

}  // namespace ece::belief
