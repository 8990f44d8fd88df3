#include "services/motion_planner/actions.hpp"

#include <algorithm>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <set>
#include <thread>

namespace ece::motion_planner {

Eigen::VectorXd dampedSolve(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, double lambda) {
  const Eigen::MatrixXd AAt = A * A.transpose() + lambda * lambda * Eigen::MatrixXd::Identity(A.rows(), A.rows());
  return A.transpose() * AAt.ldlt().solve(b);
}

ActionSimulator::ActionSimulator(robot::CollisionChecker& checker, const PlannerParams& params)
    : checker_(checker), params_(params), motion_{params.sigma_motion} {
  if (params_.threads > 1) worker_ = std::make_unique<Worker>(checker_, params_);
}

namespace {
// True when `s` is valid and still touches every (link, surface) pair of `contact`.
bool keepsContacts(const robot::StateCheck& s, const robot::ContactState& contact) {
  if (!s.valid()) return false;
  for (const auto& c : contact.contacts) {
    const bool kept = std::any_of(s.contact.contacts.begin(), s.contact.contacts.end(),
                                  [&](const robot::Contact& o) { return o.link == c.link && o.surface == c.surface; });
    if (!kept) return false;
  }
  return true;
}

// True when the separation from the surface's closest point to the link's closest point is
// not along the face normal: the link lies beyond the face's edge, not above the face.
bool leftFace(const Eigen::Vector3d& p_robot, const Eigen::Vector3d& p_env, const Eigen::Vector3d& n) {
  const Eigen::Vector3d sep = p_robot - p_env;
  const double len = sep.norm();
  return len > 1e-9 && std::abs(sep.dot(n)) < 0.9 * len;
}

// The links of two contact states that touch the same surfaces, when only the links differ;
// else none.
std::vector<int> linksOnlyDiffering(const robot::ContactState& a, const robot::ContactState& b) {
  std::set<int> surfaces_a, surfaces_b, links;
  for (const auto& c : a.contacts) {
    surfaces_a.insert(c.surface);
    links.insert(c.link);
  }
  for (const auto& c : b.contacts) {
    surfaces_b.insert(c.surface);
    links.insert(c.link);
  }
  if (surfaces_a != surfaces_b || links.size() < 2) return {};
  return {links.begin(), links.end()};
}

}  // namespace

Eigen::RowVectorXd ActionSimulator::contactRow(const Eigen::VectorXd& q, int link, const Eigen::Vector3d& n,
                                               const Eigen::Vector3d& p_W) const {
  return n.transpose() * checker_.model().jacobianAtPoint(q, link, p_W).topRows<3>();
}

Eigen::VectorXd ActionSimulator::tangentialPart(const Eigen::VectorXd& q, const robot::ContactState& contact,
                                                const Eigen::VectorXd& dq) const {
  if (contact.empty()) return dq;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(contact.contacts.size()), dq.size());
  for (size_t i = 0; i < contact.contacts.size(); ++i) {
    const auto& c = contact.contacts[i];
    A.row(static_cast<Eigen::Index>(i)) =
        contactRow(q, c.pointLink(), checker_.environment().surfaceNormal(c.surface), c.p_robot_W);
  }
  return dq - dampedSolve(A, A * dq);
}

robot::ContactState ActionSimulator::heldContacts(const Eigen::VectorXd& q, const robot::ContactState& contact,
                                                  const Eigen::VectorXd& dir) const {
  // Decision: a contact is left when the contact point's velocity points away from the
  // surface by more than ~6 degrees (normal part > 0.1 of its speed). A slide's direction is
  // tangential at the belief's mean; at a particle beside it (an arm's other configuration)
  // it is tangential only approximately, and the compliant controller keeps such a contact.
  robot::ContactState held;
  for (const auto& c : contact.contacts) {
    const Eigen::Vector3d v = checker_.model().jacobianAtPoint(q, c.pointLink(), c.p_robot_W).topRows<3>() * dir;
    const double away = checker_.environment().surfaceNormal(c.surface).dot(v);
    if (away <= 0.1 * v.norm()) held.contacts.push_back(c);
  }
  return held;
}

bool ActionSimulator::projectToContact(Eigen::VectorXd& q, const robot::ContactState& contact) {
  if (contact.empty()) return true;
  const double tol = checker_.contactTolerance();
  const double target_gap = 0.5 * tol;
  const int k = static_cast<int>(contact.contacts.size());
  std::vector<Eigen::Vector3d> p_robot(static_cast<size_t>(k));
  std::vector<int> p_link(static_cast<size_t>(k));  // the link each point lies on (a body's: any of its links)
  for (int i = 0; i < k; ++i) {
    p_robot[static_cast<size_t>(i)] = contact.contacts[static_cast<size_t>(i)].p_robot_W;
    p_link[static_cast<size_t>(i)] = contact.contacts[static_cast<size_t>(i)].pointLink();
  }
  std::vector<int> pen_count(static_cast<size_t>(k), 0);
  for (int iter = 0; iter < 16; ++iter) {
    Eigen::MatrixXd A(k, q.size());
    Eigen::VectorXd dg(k);
    bool converged = true;
    for (int i = 0; i < k; ++i) {
      const auto& c = contact.contacts[static_cast<size_t>(i)];
      bool pen = false;
      Eigen::Vector3d pr, pe;
      int pl = -1;
      const double d = checker_.bodySurfaceDistance(q, c.link, c.surface, &pr, &pe, &pen, &pl);
      const Eigen::Vector3d n = checker_.environment().surfaceNormal(c.surface);
      if (!pen && leftFace(pr, pe, n)) {
        // The link has moved past the face's edge (slid off): this pair cannot be restored
        // by moving along the normal, so it no longer constrains the projection.
        A.row(i).setZero();
        dg[i] = 0.0;
        continue;
      }
      if (!pen) {
        p_robot[static_cast<size_t>(i)] = pr;
        p_link[static_cast<size_t>(i)] = pl;
      }
      // Desired change of the gap along the outward normal: out of a penetration by one
      // tolerance, otherwise onto the middle of the contact band.
      // The push-out doubles while the pair stays penetrating, since the depth is unknown
      // (motion noise along the normal can be several tolerances deep).
      dg[i] = pen ? tol * std::pow(2.0, pen_count[static_cast<size_t>(i)]++) : target_gap - d;
      if (!pen) pen_count[static_cast<size_t>(i)] = 0;
      if (pen || d > tol) converged = false;
      A.row(i) = contactRow(q, p_link[static_cast<size_t>(i)], n, p_robot[static_cast<size_t>(i)]);
    }
    if (converged) return true;
    const Eigen::VectorXd dq = dampedSolve(A, dg);
    if (!dq.allFinite()) return false;
    q += dq;
  }
  for (const auto& c : contact.contacts) {
    bool pen = false;
    Eigen::Vector3d pr, pe;
    const double d = checker_.bodySurfaceDistance(q, c.link, c.surface, &pr, &pe, &pen);
    if (pen) return false;
    if (d > tol && !leftFace(pr, pe, checker_.environment().surfaceNormal(c.surface))) return false;
  }
  return true;
}

void ActionSimulator::bisect(Eigen::VectorXd& q_lo, robot::StateCheck& s_lo, Eigen::VectorXd q_hi,
                             const robot::ContactState* keep) {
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
                                                                  const robot::ContactState& start_contact,
                                                                  double start_sqrt_trace, belief::Rng* rng,
                                                                  double noise_scale) {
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
  // The margin covers the inflated belief that the planner checks (belief_inflation): a
  // sentinel at k times a particle's deviation needs k times its extra travel.
  const double margin = params_.guard_overshoot * std::max(1.0, params_.belief_inflation) * spread;
  // Contingent guarded actions get the same margin: particles that lag behind the mean reach
  // the contact that ends the action instead of becoming a "no contact" outcome at |dq|.
  const double travel = guarded ? len + margin + 2.0 * params_.delta_step : len;
  const int steps = std::max(1, static_cast<int>(std::ceil(travel / params_.delta_step - 1e-9)));
  const double step_len = travel / steps;
  // Decision (motion model): the noise of thesis Sec. 2.5 is drawn once per action, for the
  // commanded displacement: dq_hat = dq + N(0, sqrt(|dq|) sigma_motion). The particle then
  // moves along the straight line of dq_hat (guarded actions keep that direction and rate
  // beyond |dq|), simulated in steps of delta_step for collisions and contact events. Drawing
  // per delta_step instead gives the same end variance but a random walk whose step noise
  // (sqrt(delta_step) sigma = 0.045 for the 2-DOF scenes) is as large as the step itself:
  // no particle could leave a surface at less than ~45 degrees without penetrating it.
  // A slide holds only the start contacts that its direction presses into or moves along:
  // a contact is unilateral, a motion away from its surface releases it (and so ends a
  // guarded slide at the first step, as a contact change). Particles of one belief can touch
  // different surfaces with one patch, so this is per particle. Holding a released contact
  // made the task projection fight the motion at every step (16 iterations, most of the time
  // of a contingent plan: bench/RESULTS.md).
  const robot::ContactState held = sliding ? heldContacts(q0, start_contact, dir) : start_contact;
  // A slide's noise is only along the contact manifold (Sec. 2.3, Fig. 2.6: "if the arm
  // slides on the surface, the state uncertainty only increases along the manifold"): the
  // compliant controller keeps the contact, so the normal part of the draw is removed.
  // motion_noise: distance (PlannerParams::noise_per_distance, thesis Sec. 3.1) displaces a
  // guarded action's particle by sqrt(t) sigma_motion xi after a travel t (one draw
  // xi ~ N(0, I)), so that the variance is t sigma^2 wherever it stops at contact; line
  // spreads the draw for |dq| along the straight line (t^2 sigma^2 / |dq|). Both give Sec.
  // 2.5's dq_hat at t = |dq|. Connects and slides, which travel their whole |dq|, keep the
  // straight line in both: the sqrt(t) path leaves a surface at up to 45 degrees in its
  // first step (0.045 sideways per 0.05), and the replays showed connects from contact
  // failing by penetration for that alone.
  Eigen::VectorXd rate = dir;  // displacement per unit of commanded travel (line)
  Eigen::VectorXd deviation;   // sigma_motion xi, scaled (distance)
  if (rng) {
    Eigen::VectorXd noise = motion_.perturb(a.dq, *rng) - a.dq;  // N(0, sqrt(|dq|) sigma_motion)
    if (sliding) noise = tangentialPart(q0, held, noise);
    if (params_.noise_per_distance && guarded) {
      deviation = (noise_scale / std::sqrt(len)) * noise;
    } else {
      rate = dir + (noise_scale * noise) / len;
    }
  }
  r.state = checker_.check(r.q);
  for (int k = 0; k < steps; ++k) {
    Eigen::VectorXd next = r.q + rate * step_len;
    if (deviation.size() > 0) next += (std::sqrt((k + 1) * step_len) - std::sqrt(k * step_len)) * deviation;
    auto s = checker_.check(next);
    // Task projection onto the held contacts, where the step left their band (a step that
    // keeps them is what the projection would return unchanged). Where contact cannot be
    // restored (slid off an edge) the new check sees the change.
    if (sliding && !held.empty() && !keepsContacts(s, held)) {
      projectToContact(next, held);
      s = checker_.check(next);
    }
    if (!s.valid()) {
      if (s.reason == robot::Validity::kPenetration && (guarded || sliding)) {
        // A new surface was hit: end in contact with it.
        bisect(r.q, r.state, next, sliding && !held.empty() ? &held : nullptr);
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
  // A conformant guarded action is defined by its terminating contact event; running out of
  // travel without one means the particle does not behave as planned. For a contingent one
  // the observation there (no contact) is an outcome like any other.
  r.ok = !guarded || a.contingent;
  if (!r.ok) r.failure = "no contact change within the travel limit";
  return r;
}

Eigen::VectorXd ActionSimulator::sentinelScale(const belief::Belief& b, const Eigen::VectorXd* model_var) const {
  // Per-joint scale of the particle deviations up to the model variance: the search keeps
  // the beliefs whose random particle sets happened to fit (a corridor, a slide past an
  // edge), so a node's sample spread is biased low; the model spread is not. Capped at 3
  // so that one nearly collapsed joint is not blown up.
  Eigen::VectorXd scale = Eigen::VectorXd::Ones(b.dim());
  if (model_var && model_var->size() == b.dim())
    for (int j = 0; j < b.dim(); ++j) {
      const double v = b.covariance()(j, j);
      if (v > 1e-12 && (*model_var)[j] > v) scale[j] = std::min(3.0, std::sqrt((*model_var)[j] / v));
    }
  return scale;
}

int ActionSimulator::firstInvalidSentinelStart(const belief::Belief& b, const Eigen::VectorXd* model_var) {
  if (params_.belief_inflation <= 1.0 || !b.contact().empty()) return -1;
  const Eigen::VectorXd scale = sentinelScale(b, model_var);
  Eigen::VectorXd start;
  for (int i = 0; i < b.size(); ++i)
    if (!sentinelStart(b, i, scale, &start)) return i;
  return -1;
}

bool ActionSimulator::sentinelStart(const belief::Belief& b, int i, const Eigen::VectorXd& scale,
                                    Eigen::VectorXd* out) {
  const Eigen::VectorXd& q = b.particles()[static_cast<size_t>(i)];
  Eigen::VectorXd s = b.mean() + params_.belief_inflation * scale.cwiseProduct(q - b.mean()).eval();
  if (b.contact().empty()) {
    // Decision: an inflated free-space start inside an obstacle (or in contact) means the
    // belief is too close to it for its spread -- a fresh sample lies there with the
    // probability the sentinels stand for -- so every action from it fails.
    const auto st = checker_.check(s);
    if (!st.valid() || !st.contact.empty()) return false;
    *out = std::move(s);
    return true;
  }
  // In contact the spread normal to the surfaces is only the contact band, so the inflated
  // start is projected back onto the belief's contact manifold (inflating the tangential
  // spread only). Where that is impossible (the inflated start would lie beyond a surface's
  // edge or inside another obstacle) the particle itself is used: the action that led here
  // already checked its own sentinels against such contact changes.
  const bool ok = projectToContact(s, b.contact()) && [&] {
    const auto st = checker_.check(s);
    return st.valid() && st.contact == b.contact();
  }();
  *out = ok ? s : q;
  return true;
}

// The second thread of PlannerParams::threads = 2: its own collision checker (FCL objects
// are not thread-safe) and a serial simulator on it; one job at a time.
struct ActionSimulator::Worker {
  robot::CollisionChecker checker;
  ActionSimulator sim;
  std::mutex m;
  std::condition_variable cv;
  std::function<void(ActionSimulator&)> job;
  bool posted = false, finished = false, stop = false;
  std::exception_ptr error;
  std::thread thread;

  Worker(const robot::CollisionChecker& c, const PlannerParams& p) : checker(c.clone()), sim(checker, p.serial()) {
    thread = std::thread([this] { loop(); });
  }
  ~Worker() {
    {
      std::lock_guard<std::mutex> l(m);
      stop = true;
    }
    cv.notify_all();
    thread.join();
  }
  void loop() {
    for (;;) {
      std::function<void(ActionSimulator&)> j;
      {
        std::unique_lock<std::mutex> l(m);
        cv.wait(l, [this] { return posted || stop; });
        if (stop) return;
        j = std::move(job);
        posted = false;
      }
      std::exception_ptr e;
      try {
        j(sim);
      } catch (...) {
        e = std::current_exception();
      }
      {
        std::lock_guard<std::mutex> l(m);
        error = e;
        finished = true;
      }
      cv.notify_all();
    }
  }
  void post(std::function<void(ActionSimulator&)> j) {
    {
      std::lock_guard<std::mutex> l(m);
      job = std::move(j);
      posted = true;
      finished = false;
    }
    cv.notify_all();
  }
  void wait() {
    std::unique_lock<std::mutex> l(m);
    cv.wait(l, [this] { return finished; });
    if (error) std::rethrow_exception(error);
  }
};

ActionSimulator::~ActionSimulator() = default;

std::uint64_t ActionSimulator::workerQueries() const { return worker_ ? worker_->checker.queryCount() : 0; }

void ActionSimulator::forEach(int begin, int end, const std::function<bool(ActionSimulator&, int)>& f) {
  // Decision (determinism): with two threads the indices are split by parity and each thread
  // stops only at its own first failure -- never because the other one failed -- so the work
  // done (and the collision-query count) depends on the seed alone, not on timing.
  if (!worker_ || end - begin < 2) {
    for (int i = begin; i < end; ++i)
      if (!f(*this, i)) return;
    return;
  }
  worker_->post([&f, begin, end](ActionSimulator& s) {
    for (int i = begin + 1; i < end; i += 2)
      if (!f(s, i)) return;
  });
  std::exception_ptr mine;
  try {
    for (int i = begin; i < end; i += 2)
      if (!f(*this, i)) break;
  } catch (...) {
    mine = std::current_exception();
  }
  worker_->wait();
  if (mine) std::rethrow_exception(mine);
}

std::vector<ActionSimulator::ParticleResult> ActionSimulator::simulateEach(
    const std::vector<Eigen::VectorXd>& particles, const std::vector<robot::ContactState>& contacts,
    const policy::Action& a, belief::Rng& rng) {
  const int n = static_cast<int>(particles.size());
  std::vector<std::uint64_t> seeds(static_cast<size_t>(n));
  for (auto& s : seeds) s = rng();
  std::vector<ParticleResult> res(static_cast<size_t>(n));
  const double sqrt_trace = belief::Belief(particles).sqrtTrace();
  auto run = [&](ActionSimulator& s, int i) {
    belief::Rng prng(seeds[static_cast<size_t>(i)]);
    auto& r = res[static_cast<size_t>(i)];
    r = s.simulateParticle(particles[static_cast<size_t>(i)], a, contacts[static_cast<size_t>(i)], sqrt_trace, &prng);
    if (!r.ok && r.failure.empty()) r.failure = "failed";
    return r.ok;
  };
  run(*this, 0);  // the cheap reject, as in simulate()
  if (res[0].ok) forEach(1, n, run);
  return res;
}

ActionSimulator::BeliefResult ActionSimulator::simulate(const belief::Belief& b, const policy::Action& a,
                                                        belief::Rng& rng, const Eigen::VectorXd* model_var,
                                                        bool given_start) {
  BeliefResult out;
  const int n = b.size();
  const bool sentinels = params_.belief_inflation > 1.0;
  std::vector<std::uint64_t> seeds(static_cast<size_t>(sentinels ? 2 * n : n));
  for (auto& s : seeds) s = rng();
  // Cheap reject (n collision checks) before the particles are simulated: an invalid inflated
  // start in free space fails every action (16 % of CET's failed expansions on grasping-maze,
  // each of which had simulated all 20 particles first; bench/RESULTS.md, session 22).
  if (sentinels && !given_start) {
    const int bad = firstInvalidSentinelStart(b, model_var);
    if (bad >= 0) {
      out.failure = "sentinel " + std::to_string(bad) + ": inflated start invalid";
      return out;
    }
  }
  std::vector<ParticleResult> res(static_cast<size_t>(n));
  std::vector<char> done(static_cast<size_t>(n), 0);
  // A particle fails the belief if its motion fails or it ends in another contact state than
  // particle 0 (Alg. 2 validity).
  auto run = [&](ActionSimulator& s, int i) {
    belief::Rng prng(seeds[static_cast<size_t>(i)]);
    auto& r = res[static_cast<size_t>(i)];
    r = s.simulateParticle(b.particles()[static_cast<size_t>(i)], a, b.contact(), b.sqrtTrace(), &prng);
    done[static_cast<size_t>(i)] = 1;
    if (r.ok && i > 0 && r.state.contact != res[0].state.contact) {
      r.ok = false;
      r.failure = "contact differs";
    }
    return r.ok;
  };
  // Particle 0 alone first: most failing expansions fail for every particle, so this is the
  // cheap reject before the other particles are spread over the threads.
  run(*this, 0);
  if (res[0].ok) forEach(1, n, run);
  for (int i = 0; i < n; ++i) {
    const auto& r = res[static_cast<size_t>(i)];
    if (!done[static_cast<size_t>(i)] || r.ok) continue;
    out.failure = r.failure == "contact differs" ? "particles end in different contact states"
                                                 : "particle " + std::to_string(i) + ": " + r.failure;
    if (r.failure == "contact differs")
      out.same_surfaces_other_links = linksOnlyDiffering(res[0].state.contact, r.state.contact);
    return out;
  }
  const robot::ContactState shared = res[0].state.contact;
  if (sentinels) {
    const Eigen::VectorXd scale = sentinelScale(b, model_var);
    std::vector<ParticleResult> sres(static_cast<size_t>(n));
    std::vector<char> sdone(static_cast<size_t>(n), 0);
    forEach(0, n, [&](ActionSimulator& s, int i) {
      belief::Rng prng(seeds[static_cast<size_t>(n + i)]);
      auto& r = sres[static_cast<size_t>(i)];
      // Same travel cap as the executor (the node's own sqrt(tr Sigma)): a sentinel that
      // needs more travel than a replay would get fails the action.
      Eigen::VectorXd start;
      if (!s.sentinelStart(b, i, scale, &start)) {
        if (given_start) {
          start = b.particles()[static_cast<size_t>(i)];
        } else {
          r.ok = false;
          r.failure = "inflated start invalid";
          sdone[static_cast<size_t>(i)] = 1;
          return false;
        }
      }
      r = s.simulateParticle(start, a, b.contact(), b.sqrtTrace(), &prng, params_.belief_inflation);
      sdone[static_cast<size_t>(i)] = 1;
      if (r.ok && r.state.contact != shared) {
        r.ok = false;
        r.failure = "different contact state";
      }
      return r.ok;
    });
    for (int i = 0; i < n; ++i) {
      const auto& r = sres[static_cast<size_t>(i)];
      if (!sdone[static_cast<size_t>(i)] || r.ok) continue;
      out.failure = "sentinel " + std::to_string(i) + ": " + r.failure;
      return out;
    }
    out.sentinels.reserve(static_cast<size_t>(n));
    for (auto& r : sres) out.sentinels.push_back(std::move(r.q));
  }
  std::vector<Eigen::VectorXd> particles;
  particles.reserve(static_cast<size_t>(n));
  for (auto& r : res) particles.push_back(std::move(r.q));
  out.belief = belief::Belief(std::move(particles), shared);
  out.valid = true;
  return out;
}

}  // namespace ece::motion_planner
