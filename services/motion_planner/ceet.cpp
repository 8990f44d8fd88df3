// CEET (thesis Alg. 2-4) with the two escape strategies CEET_b (backtracking to the parent
// sphere) and CEET_e (random exploration of C_valid until a sphere ahead is reached).
//
// Decisions where the pseudo-code is ambiguous (each marked "Decision" below):
// - Alg. 2 line 24 reads "r_next + r_s >= r_next (1+alpha)^k_s"; the text says the planner is
//   stuck once the virtually grown next sphere covers the current one, so we escape when
//   r_next (1+alpha)^k_s >= r_next + r_s (the printed inequality is the "keep trying" case).
// - Alg. 4 line 6 "while |p_new - p_sample| < eps" is read as "until within eps", line 7 as
//   dx = T_sample - T_new and line 8 as J*(q_new) (the Jacobian at the current iterate).
// - SAMPLE: N(p_s, beta r_s) is read with beta r_s as the standard deviation: at beta = 1
//   samples then cover the sphere, which is what Sec. 3.2.3 describes.
// - Line 13's "new sphere" is one after s: "the next sphere or one even closer to the goal"
//   (Sec. 3.2.4). A belief whose mean tool frame lands in a sphere before s -- one the tree
//   had skipped -- is no progress. Counting it (reading line 13 as "any unvisited sphere")
//   sent s back toward a next sphere the tree had already passed, where no node could count
//   until the escape rule fired: about 80 % of CEET_e's iterations on grasping-maze, thesis
//   CEET_b up to 9x slower (bench/RESULTS.md, sessions 23-24).
//   Backtracking from s makes s current again when a belief re-enters it (see search()).
// - gamma_schedule: the NN weight of the thesis' Fig. 3.10 heuristics (scheduledGamma()).
// - epsilon_position defaults to min(delta_step, min_sphere_radius / 2) (see steer()).
// - Extension: restarts on a new sphere sequence after Luby multiples of restart_iterations
//   without progress along the sequence (see PlannerParams::restart_iterations and solve()).
// - Extension: a plan the acceptance test rejects prunes a subtree; in CEET_b s then drops to
//   the furthest sphere up to s that still holds an unpruned node, and the attempt's progress
//   mark for restarts with it (see resyncSphere()); CEET_e keeps s (see search()).
#include "services/motion_planner/planners.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace ece::motion_planner {

CeetPlanner::CeetPlanner(const PlanningProblem& problem, std::uint64_t seed, bool escape_by_backtracking)
    : BeliefTreePlanner(problem, seed), backtrack_(escape_by_backtracking) {
  for (int i = 0; i < 3; ++i) task_axes_[i] = problem.workspace_max[i] > problem.workspace_min[i];
}

void CeetPlanner::setup() {
  BeliefTreePlanner::setup();
  spheres_ = computeSpheres(problem_, rng_);
}

void CeetPlanner::clear() {
  BeliefTreePlanner::clear();
  backtracks_ = random_phases_ = reached_ = 0;
}

int CeetPlanner::resyncSphere(int s) const {
  for (; s > 0; --s)
    for (const auto& n : tree_)
      if (!n.pruned && spheres_.spheres[static_cast<size_t>(s)].contains(n.p_tool)) return s;
  return 0;
}

CeetPlanner::Steered CeetPlanner::steer(const belief::Belief& near, const Eigen::Vector3d& p_sample,
                                        const Eigen::Quaterniond& R_sample) {
  using policy::ActionType;
  const auto& model = problem_.model;
  const Eigen::VectorXd q_near = near.mean();
  const robot::ContactState& c0 = near.contact();
  // Decision (Table 3.1 gives no epsilon_position): default min(delta_step, min_sphere_radius / 2).
  // STEER's target is a sample near a sphere of radius >= min_sphere_radius; a stop precision
  // coarser than that returns without moving whenever a node's tool frame is within
  // delta_step of the sample (delta_step is a joint step, not a tool distance), which only
  // grows beta and drives the backtracking (measured: bench/RESULTS.md, "STEER precision").
  const double eps_pos = params_.epsilon_position > 0 ? params_.epsilon_position
                                                      : std::min(params_.delta_step, 0.5 * params_.min_sphere_radius);
  const bool use_rot = params_.orientation_weight > 0;
  std::vector<int> rows;
  for (int i = 0; i < 3; ++i)
    if (task_axes_[i]) rows.push_back(i);
  if (use_rot)
    for (int i = 3; i < 6; ++i) rows.push_back(i);

  // Alg. 4 lines 1-4: CONNECT from free space or when the potential is (anti)parallel to the
  // contact normal (it breaks contact); otherwise SLIDE.
  ActionType u = ActionType::kConnect;
  if (!c0.empty()) {
    const Eigen::Vector3d P = p_sample - model->linkPose(q_near, tool_).translation();
    const Eigen::Vector3d n = c0.contacts.front().normal_W;
    if (P.norm() > 1e-9 && n.cross(P.normalized()).norm() >= params_.epsilon_angle) u = ActionType::kSlide;
  }
  Steered out;
  Eigen::VectorXd q = q_near;
  for (int it = 0; it < params_.max_steer_steps; ++it) {
    const Eigen::Isometry3d X = model->linkPose(q, tool_);
    const Eigen::Vector3d dp = p_sample - X.translation();
    Eigen::Vector3d dp_task = dp;
    for (int i = 0; i < 3; ++i)
      if (!task_axes_[i]) dp_task[i] = 0;
    if (dp_task.norm() < eps_pos) break;
    Eigen::VectorXd dx(static_cast<int>(rows.size()));
    const Eigen::MatrixXd J6 = model->jacobian(q, tool_);
    Eigen::MatrixXd J(static_cast<int>(rows.size()), q.size());
    Eigen::Vector3d rot_err = Eigen::Vector3d::Zero();
    if (use_rot) {
      const Eigen::AngleAxisd aa(R_sample.toRotationMatrix() * X.linear().transpose());
      rot_err = params_.orientation_weight * aa.angle() * aa.axis();
    }
    for (size_t r = 0; r < rows.size(); ++r) {
      J.row(static_cast<int>(r)) = J6.row(rows[r]);
      dx[static_cast<int>(r)] = rows[r] < 3 ? dp[rows[r]] : rot_err[rows[r] - 3];
    }
    Eigen::VectorXd dq;
    const double manipulability = std::sqrt(std::max(0.0, (J * J.transpose()).determinant()));
    if (manipulability < params_.singularity_threshold) {
      dq = robot::jointDifference(*model, q, sampleUniform());  // Alg. 4 line 11: RAND() at a singularity
    } else {
      dq = dampedSolve(J, dx);
    }
    if (dq.norm() < 1e-12) break;
    if (dq.norm() > params_.delta_step) dq *= params_.delta_step / dq.norm();  // INTERPOLATE
    Eigen::VectorXd q_next = q + dq;
    if (!model->withinLimits(q_next)) break;
    if (u == ActionType::kConnect) {
      const auto s = checker_->check(q_next);
      if (!s.valid() || (!s.contact.empty() && s.contact != c0)) {
        // Free-space motion ends in contact: a guarded move aimed through the contact.
        u = ActionType::kGuardedMove;
        q = q_next;
        break;
      }
    } else {
      sim_->projectToContact(q_next, c0);  // task projection back onto the surface
      const auto s = checker_->check(q_next);
      if (!s.valid() && s.reason != robot::Validity::kPenetration) break;
      if (!s.valid() || s.contact != c0) {
        u = ActionType::kGuardedSlide;  // the slide ends in a different contact state
        q = q_next;
        break;
      }
    }
    q = q_next;
  }
  out.action.type = u;
  out.action.dq = q - q_near;
  out.action.q_target = q;
  out.moved = out.action.dq.norm() > 1e-9;
  return out;
}

int CeetPlanner::expandGuided(int s, int s_next, double beta) {
  const auto& sn = spheres_.spheres[static_cast<size_t>(s_next)];
  // SAMPLE (Alg. 3 line 1): position ~ N(p_s, beta r_s) on the explored axes, uniform
  // orientation; with probability beta projected onto one EC of s_next or s.
  Eigen::Vector3d p = sn.center;
  for (int i = 0; i < 3; ++i)
    if (task_axes_[i]) p[i] += beta * sn.radius * belief::standardNormal(rng_);
  Eigen::Quaterniond R(belief::standardNormal(rng_), belief::standardNormal(rng_), belief::standardNormal(rng_),
                       belief::standardNormal(rng_));
  R.normalize();
  std::vector<const SphereEc*> ecs;
  for (const auto& e : sn.ecs) ecs.push_back(&e);
  for (const auto& e : spheres_.spheres[static_cast<size_t>(s)].ecs) ecs.push_back(&e);
  if (!ecs.empty() && std::uniform_real_distribution<double>(0.0, 1.0)(rng_) < beta) {
    const SphereEc* e =
        ecs[static_cast<size_t>(std::uniform_int_distribution<int>(0, static_cast<int>(ecs.size()) - 1)(rng_))];
    p = closestPointOnSurface(problem_.environment, e->surface, p);
  }
  const int near = nearestByToolPosition(p);  // NEAREST_NEIGHBOUR (line 2)
  const auto& nb = tree_[static_cast<size_t>(near)].belief;
  const Steered st = steer(nb, p, R);  // line 3
  if (!st.moved) return -1;
  auto r = simulateFrom(near, st.action);  // line 4
  if (!r.valid || (r.belief.mean() - nb.mean()).norm() < 1e-6) return -1;
  return addNode(std::move(r.belief), near, st.action, std::move(r.sentinels));
}

// Decision: with a tool-space goal GOAL_CONNECT is a STEER of the tool to the goal's tool
// position, as EXPAND steers to samples, not a joint-space CONNECT to q_goal: q_goal is one
// of the arm's many configurations there, and a tree that reaches the goal's sphere in
// another (a 7-DOF arm's null space, steered by position only) would sweep the hand through
// the walls around the goal on a joint-space CONNECT (Panda: every one of its GOAL_CONNECTs
// within 0.1 m of the goal failed so, 1.1 rad from q_goal on average; bench/RESULTS.md).
bool CeetPlanner::goalAction(int from, policy::Action* a) {
  if (!params_.goalInToolSpace()) return BeliefTreePlanner::goalAction(from, a);
  const auto& b = tree_[static_cast<size_t>(from)].belief;
  const Eigen::Isometry3d X_goal = problem_.model->linkPose(problem_.q_goal, tool_);
  const Steered st = steer(b, X_goal.translation(), Eigen::Quaterniond(X_goal.linear()));
  if (!st.moved) return false;
  *a = st.action;
  return true;
}

double CeetPlanner::scheduledGamma(double beta, int k_s, int s_next) const {
  using G = planning::PlannerParams::GammaSchedule;
  switch (params_.gamma_schedule) {
    case G::kConstant: return params_.gamma;
    case G::kBetaInit: return params_.beta_init;
    case G::kBeta: return beta;
    case G::kStuckCount:
      // Decision: capped at 1, the weight's range (k_s grows past log(2) / log(1 + alpha)
      // only for spheres much larger than their successor).
      return std::min(1.0, params_.beta_init * std::pow(1.0 + params_.alpha, k_s));
    case G::kSphereRadius: {
      // Decision: the thesis prints "gamma = 1 [r_next / max r_s]"; read as 1 - r_next / r_max,
      // the only reading in which a smaller next sphere weights uncertainty more, as the text says.
      double r_max = 0.0;
      for (const auto& sp : spheres_.spheres) r_max = std::max(r_max, sp.radius);
      return r_max > 0 ? 1.0 - spheres_.spheres[static_cast<size_t>(s_next)].radius / r_max : params_.gamma;
    }
  }
  return params_.gamma;
}

long lubyTerm(long i) {
  // i = 2^k - 1 ends a block and has the term 2^(k-1); inside a block the sequence repeats
  // from its start: term(i) = term(i - (2^(k-1) - 1)) for 2^(k-1) - 1 < i < 2^k - 1.
  while (true) {
    int k = 1;
    while ((1L << k) - 1 < i) ++k;
    if ((1L << k) - 1 == i) return 1L << (k - 1);
    i -= (1L << (k - 1)) - 1;
  }
}

bool CeetPlanner::solve(const Termination& termination) {
  for (long attempt = 1;; ++attempt) {
    const long patience = params_.restart_iterations > 0 ? params_.restart_iterations * lubyTerm(attempt) : -1;
    const Attempt a = search(termination, patience);
    if (a == Attempt::kSolved) return true;
    if (a == Attempt::kFailed) {
      // A restart's new start sample can be invalid by chance where the first one was valid
      // (a start close to contact): sample it again instead of ending the search.
      if (restarts_ == 0 || !tree_.empty() || termination(iterations_)) return false;
      failure_.clear();
      continue;
    }
    // Decision (extension, see PlannerParams::restart_iterations): a new sequence and a new
    // tree. The old tree is not kept: its nodes sit where the old sequence led, and the
    // nearest-neighbour rule would keep expanding them toward the new spheres.
    ++restarts_;
    tree_.clear();  // ensureStart() samples a new root
    spheres_ = computeSpheres(problem_, rng_);
  }
}

CeetPlanner::Attempt CeetPlanner::search(const Termination& termination, long patience) {
  if (!ensureStart()) return Attempt::kFailed;
  if (spheres_.spheres.empty()) {
    failure_ = "wavefront produced no spheres";
    return Attempt::kFailed;
  }
  if (goalConnect(0)) return Attempt::kSolved;
  // Progress of this attempt: the furthest sphere of its sequence reached (reached_), and when.
  reached_ = 0;
  long last_progress = iterations_;
  const int last = static_cast<int>(spheres_.spheres.size()) - 1;
  int s = 0;
  double beta = params_.beta_init;
  int k_s = 0;
  bool random_mode = false;
  // s becomes `sphere`, and the search state of Alg. 2 starts over there.
  auto enter = [&](int sphere) {
    s = sphere;
    beta = params_.beta_init;
    k_s = 0;
    random_mode = false;
  };
  using Event = planning::SearchTrace::Event;
  // The trace of an iteration: the state it ends in and what happened in it.
  auto trace = [&](Event event) {
    if (!problem_.trace) return;
    planning::SearchTrace t;
    t.event = event;
    t.iteration = iterations_;
    t.elapsed_s = termination.elapsed();
    t.sphere = s;
    t.next_sphere = std::min(s + 1, last);
    t.beta = beta;
    t.stuck_count = k_s;
    t.gamma = gamma_;
    if (event == Event::kNewSequence)
      for (const auto& sp : spheres_.spheres)
        t.spheres.emplace_back(sp.center.x(), sp.center.y(), sp.center.z(), sp.radius);
    problem_.trace(t);
  };
  trace(Event::kNewSequence);
  while (!termination(iterations_)) {
    if (patience >= 0 && iterations_ - last_progress >= patience) return Attempt::kOutOfPatience;
    ++iterations_;
    const int s_next = std::min(s + 1, last);
    gamma_ = scheduledGamma(beta, k_s, s_next);
    const int n = random_mode ? expandToward(sampleUniform()) : expandGuided(s, s_next, beta);
    Event event = Event::kIteration;
    // The iteration's bookkeeping (Alg. 2 lines 11-27); the trace follows it.
    [&] {
      if (n >= 0) {
        // Line 13's new sphere: one after s (see header).
        const int reached = spheres_.containing(tree_[static_cast<size_t>(n)].p_tool, s);
        if (reached >= 0) {
          enter(reached);
          if (reached > reached_) {
            reached_ = reached;
            last_progress = iterations_;
          }
          event = Event::kSphereReached;
          return;
        }
        if (random_mode) return;
        beta *= 1.0 + params_.alpha;  // valid but no new sphere
      } else {
        if (random_mode) return;
        beta *= (1.0 + params_.alpha) * (1.0 + params_.alpha);  // expansion failed
      }
      if (beta <= 1.0) return;
      beta = params_.beta_init;
      ++k_s;
      const double r_next = spheres_.spheres[static_cast<size_t>(s_next)].radius;
      const double r_s = spheres_.spheres[static_cast<size_t>(s)].radius;
      // Decision: escape once the grown next sphere covers the current one (see header).
      if (r_next * std::pow(1.0 + params_.alpha, k_s) >= r_next + r_s) {
        k_s = 0;
        if (backtrack_) {
          // Decision: the sphere it was stuck in is ahead of s again, so a new belief entering
          // it counts as progress ("combing through the haystack multiple times", Sec. 3.3.2).
          // Kept as reached, beta would run out again and the planner cascaded back to the
          // first sphere (WAM: from the deepening's entrance to sphere 0 within 30 s,
          // thousands of nodes near the start).
          s = std::max(0, s - 1);  // parent of s in the sequence
          ++backtracks_;
          event = Event::kBacktrack;
        } else {
          random_mode = true;
          ++random_phases_;
          event = Event::kRandomPhase;
        }
      }
    }();
    // GOAL_CONNECT after the bookkeeping, so that the trace's last iteration is the solving one.
    const int rejected = rejected_plans_;
    const bool solved = n >= 0 && goalConnect(n);
    if (rejected_plans_ != rejected) {
      event = Event::kPlanRejected;
      // Decision: only CEET_b drops s. CEET_e left at the pruned sphere escapes by its random
      // phase, which spreads the tree; dropped, its guided search offered the same region's
      // plans again (checked CEET_e, grasping-maze: 43.8 rejections per run against 6.9;
      // bench/RESULTS.md, sessions 24-25).
      const int live = backtrack_ ? resyncSphere(s) : s;
      if (live != s) {
        enter(live);
        reached_ = std::min(reached_, live);
      }
    }
    trace(event);
    if (solved) return Attempt::kSolved;
  }
  failure_ = "time limit reached without a solution";
  if (restarts_ > 0) failure_ += " (" + std::to_string(restarts_ + 1) + " attempts, see restart_iterations)";
  failure_ += failureHints();
  return Attempt::kFailed;
}

}  // namespace ece::motion_planner
