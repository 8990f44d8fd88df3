#include "common/belief/belief.hpp"

#include <cmath>
#include <stdexcept>

namespace ece::belief {

double standardNormal(Rng& rng) {
  // 53-bit uniforms in (0, 1].
  const double u1 = (static_cast<double>(rng() >> 11) + 1.0) * (1.0 / 9007199254740992.0);
  const double u2 = static_cast<double>(rng() >> 11) * (1.0 / 9007199254740992.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

Belief::Belief(std::vector<Eigen::VectorXd> particles, robot::ContactState contact)
    : particles_(std::move(particles)), contact_(std::move(contact)) {
  if (particles_.empty()) return;
  const auto n = static_cast<double>(particles_.size());
  mean_ = Eigen::VectorXd::Zero(particles_.front().size());
  for (const auto& p : particles_) mean_ += p;
  mean_ /= n;
  covariance_ = Eigen::MatrixXd::Zero(mean_.size(), mean_.size());
  for (const auto& p : particles_) {
    const Eigen::VectorXd d = p - mean_;
    covariance_ += d * d.transpose();
  }
  covariance_ /= n;
  sqrt_trace_ = std::sqrt(std::max(0.0, covariance_.trace()));
}

double Belief::maxDistanceTo(const Eigen::VectorXd& q) const {
  double m = 0.0;
  for (const auto& p : particles_) m = std::max(m, (p - q).norm());
  return m;
}

Belief sampleInitialBelief(const Eigen::VectorXd& q0, const Eigen::VectorXd& sigma_init, int n, Rng& rng) {
  if (n <= 0) throw std::invalid_argument("particle count must be positive, got " + std::to_string(n));
  if (sigma_init.size() != q0.size())
    throw std::invalid_argument("sigma_init has " + std::to_string(sigma_init.size()) + " values, q0 has " +
                                std::to_string(q0.size()));
  if (!q0.allFinite() || !sigma_init.allFinite()) throw std::invalid_argument("q0 / sigma_init must be finite");
  if ((sigma_init.array() < 0).any()) throw std::invalid_argument("sigma_init must be non-negative");
  std::vector<Eigen::VectorXd> ps;
  ps.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    Eigen::VectorXd q = q0;
    for (int j = 0; j < q.size(); ++j) q[j] += sigma_init[j] * standardNormal(rng);
    ps.push_back(q);
  }
  return Belief(std::move(ps));
}

Eigen::VectorXd MotionModel::perturb(const Eigen::VectorXd& dq, Rng& rng) const {
  if (sigma_motion.size() != dq.size()) throw std::invalid_argument("sigma_motion size does not match the step");
  const double scale = std::sqrt(dq.norm());
  Eigen::VectorXd out = dq;
  for (int j = 0; j < dq.size(); ++j) out[j] += scale * sigma_motion[j] * standardNormal(rng);
  return out;
}

BeliefValidity checkBelief(Belief& b, robot::CollisionChecker& checker) {
  BeliefValidity v;
  if (b.size() == 0) {
    v.reason = robot::Validity::kNotFinite;
    return v;
  }
  for (int i = 0; i < b.size(); ++i) {
    auto s = checker.check(b.particles()[static_cast<size_t>(i)]);
    if (!s.valid()) {
      v.invalid_particle = i;
      v.reason = s.reason;
      return v;
    }
    if (i == 0) {
      v.contact = std::move(s.contact);
    } else if (s.contact != v.contact) {
      v.invalid_particle = i;
      v.contact_mismatch = true;
      return v;
    }
  }
  v.valid = true;
  b.setContact(v.contact);
  return v;
}

}  // namespace ece::belief
