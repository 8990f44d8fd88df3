#include "services/motion_planner/actions.hpp"

#include <cmath>

namespace ece::motion_planner {

Eigen::VectorXd dampedSolve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double lambda) {
  const Eigen::MatrixXd AAt = A * A.transpose() + lambda * lambda * Eigen::MatrixXd::Identity(A.rows(), A.rows());
  return A.transpose() * AAt.ldlt().solve(b);
}

ActionSimulator::ActionSimulator(robot::CollisionChecker& checker, const PlannerParams& params)
    : checker_(checker), params_(params), motion_{params.sigma_motion} {}

bool ActionSimulator::projectToContact(Eigen::VectorXd& q, const robot::ContactState& contact) {
  if (contact.empty()) return true;
  const double tol = checker_.contactTolerance();
  const double target_gap = 0.5 * tol;
  const int k = static_cast<int>(contact.contacts.size());
  std::vector<Eigen::Vector3d> p_robot(static_cast<size_t>(k));
  for (int i = 0; i < k; ++i) p_robot[static_cast<size_t>(i)] = contact.contacts[static_cast<size_t>(i)].p_robot_W;
  std::vector<int> pen_count(static_cast<size_t>(k), 0);
  for (int iter = 0; iter < 16; ++iter) {
    Eigen::MatrixXd A(k, q.size());
    Eigen::VectorXd dg(k);
    bool converged = true;
    for (int i = 0; i < k; ++i) {
      const auto& c = contact.contacts[static_cast<size_t>(i)];
      bool pen = false;
      Eigen::Vector3d pr, pe;
      const double d = checker_.linkSurfaceDistance(q, c.link, c.surface, &pr, &pe, &pen);
      if (!pen) p_robot[static_cast<size_t>(i)] = pr;
      // Desired change of the gap along the outward normal: out of a penetration by one
      // tolerance, otherwise onto the middle of the contact band.
      // The push-out doubles while the pair stays penetrating, since the depth is unknown
      // (motion noise along the normal can be several tolerances deep).
      dg[i] = pen ? tol * std::pow(2.0, pen_count[static_cast<size_t>(i)]++) : target_gap - d;
      if (!pen) pen_count[static_cast<size_t>(i)] = 0;
      if (pen || d > tol) converged = false;
      const Eigen::Vector3d n = checker_.environment().surfaceNormal(c.surface);
      const Eigen::MatrixXd J = checker_.model().jacobianAtPoint(q, c.link, p_robot[static_cast<size_t>(i)]);
      A.row(i) = n.transpose() * J.topRows<3>();
    }
    if (converged) return true;
    const Eigen::VectorXd dq = dampedSolve(A, dg);
    if (!dq.allFinite()) return false;
    q += dq;
  }
  for (const auto& c : contact.contacts) {
    bool pen = false;
    const double d = checker_.linkSurfaceDistance(q, c.link, c.surface, nullptr, nullptr, &pen);
    if (pen || d > tol) return false;
  }
  return true;
}

void ActionSimulator::bisect(Eigen::VectorXd& q_lo, robot::StateCheck& s_lo, Eigen::VectorXd q_hi, const robot::ContactState* keep) {
  for (int i = 0; i < 10; ++i) {
    Eigen::VectorXd mid = 0.5 * (q_lo + q_hi);
    if (keep) projectToContact(mid, *keep);
    auto s = checker_.check(mid);
    if (s.valid()) {
      q_lo = mid;
      s_lo = std::move(s);
      if (!s_lo.contact.empty() && (q_hi - q_lo).norm() < 0.25 * checker_.contactTolerance()) return;
    } else {
      q_hi = mid;
    }
  }
}

ActionSimulator::ParticleResult ActionSimulator::simulateParticle(const Eigen::VectorXd& q0, const policy::Action& a,
                                                                  const robot::ContactState& start_contact, double start_sqrt_trace,
                                                                  belief::Rng* rng) {
  using policy::ActionType;
  ParticleResult r;
  r.q = q0;
  const double len = a.dq.norm();
  const bool guarded = a.type == ActionType::kGuardedMove || a.type == ActionType::kGuardedSlide;
  const bool sliding = a.type == ActionType::kSlide || a.type == ActionType::kGuardedSlide;
  if (len < 1e-12) {
    r.state = checker_.check(r.q);
    r.ok = r.state.valid();
    if (!r.ok) r.failure = robot::toString(r.state.reason);
    return r;
  }
  const Eigen::VectorXd dir = a.dq / len;
  // Guarded travel cap: the start spread plus the motion noise accumulated over |dq|
  // (variance |dq| sigma_motion^2), times guard_overshoot.
  const double spread = std::sqrt(start_sqrt_trace * start_sqrt_trace + len * params_.sigma_motion.squaredNorm());
  const double travel = guarded ? len + params_.guard_overshoot * spread + 2.0 * params_.delta_step : len;
  const int steps = std::max(1, static_cast<int>(std::ceil(travel / params_.delta_step - 1e-9)));
  const double step_len = travel / steps;
  r.state = checker_.check(r.q);
  for (int k = 0; k < steps; ++k) {
    Eigen::VectorXd step = dir * step_len;
    if (rng) step = motion_.perturb(step, *rng);
    Eigen::VectorXd next = r.q + step;
    // Task projection; where contact cannot be restored (slid off an edge) the contact
    // state check below sees the change.
    if (sliding) projectToContact(next, start_contact);
    auto s = checker_.check(next);
    if (!s.valid()) {
      if (s.reason == robot::Validity::kPenetration && (guarded || sliding)) {
        // A new surface was hit: end in contact with it.
        bisect(r.q, r.state, next, sliding ? &start_contact : nullptr);
        if (r.state.contact == start_contact || r.state.contact.empty()) {
          r.failure = "stopped before contact";
          return r;
        }
        r.ok = true;
        return r;
      }
      r.failure = robot::toString(s.reason);
      return r;
    }
    r.q = next;
    r.state = std::move(s);
    if (a.type == ActionType::kGuardedMove && !r.state.contact.empty() && r.state.contact != start_contact) {
      r.ok = true;
      return r;
    }
    if (sliding && r.state.contact != start_contact) {  // contact gained or lost
      r.ok = true;
      return r;
    }
  }
  // A guarded action is defined by its terminating contact event; running out of travel
  // without one means the particle does not behave as planned.
  r.ok = !guarded;
  if (guarded) r.failure = "no contact change within the travel limit";
  return r;
}

ActionSimulator::BeliefResult ActionSimulator::simulate(const belief::Belief& b, const policy::Action& a, belief::Rng& rng) {
  BeliefResult out;
  std::vector<Eigen::VectorXd> particles;
  particles.reserve(static_cast<size_t>(b.size()));
  std::vector<std::uint64_t> seeds(static_cast<size_t>(b.size()));
  for (auto& s : seeds) s = rng();
  robot::ContactState shared;
  for (int i = 0; i < b.size(); ++i) {
    belief::Rng prng(seeds[static_cast<size_t>(i)]);
    auto r = simulateParticle(b.particles()[static_cast<size_t>(i)], a, b.contact(), b.sqrtTrace(), &prng);
    if (!r.ok) {
      out.failure = "particle " + std::to_string(i) + ": " + r.failure;
      return out;
    }
    if (i == 0) {
      shared = r.state.contact;
    } else if (r.state.contact != shared) {
      out.failure = "particles end in different contact states";
      return out;
    }
    particles.push_back(std::move(r.q));
  }
  out.belief = belief::Belief(std::move(particles), shared);
  out.valid = true;
  return out;
}

}  // namespace ece::motion_planner
