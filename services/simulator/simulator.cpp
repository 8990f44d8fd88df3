#include "services/simulator/simulator.hpp"

#include "common/robot/inverse_kinematics.hpp"
#include "common/robot/joint_space.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ece::simulator {

namespace {

std::string num(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

const char* toString(CommandType t) {
  switch (t) {
    case CommandType::kJointPosition: return "CMD_JOINT_POSITION";
    case CommandType::kJointVelocity: return "CMD_JOINT_VELOCITY";
    case CommandType::kCartesianPose: return "CMD_CARTESIAN_POSE";
    case CommandType::kHand: return "CMD_HAND";
    case CommandType::kStop: return "CMD_STOP";
  }
  return "?";
}

Result<std::unique_ptr<Simulator>> Simulator::create(robot::RobotSetup setup, SimScene scene, SimulatorConfig config) {
  using R = Result<std::unique_ptr<Simulator>>;
  const robot::RobotModel& m = setup.model;
  auto names = m.jointNames();
  auto known = [&](const std::string& name) { return std::find(names.begin(), names.end(), name) != names.end(); };
  for (const auto& [name, v] : config.joint_velocity_limits) {
    if (!known(name)) return R::fail("arm.joint_velocity_limits." + name + ": not an active joint of " + m.name());
    if (!(v > 0)) return R::fail("arm.joint_velocity_limits." + name + ": must be > 0");
  }
  for (const auto& [name, v] : config.initial_positions)
    if (!known(name)) return R::fail("arm.initial_positions." + name + ": not an active joint of " + m.name());
  for (const auto& name : config.hand_joints)
    if (!known(name)) return R::fail("hand.joints: '" + name + "' is not an active joint of " + m.name());
  for (const auto& name : config.contact_links)
    if (m.linkIndex(name) < 0) return R::fail("contact.links: '" + name + "' is not a link of " + m.name());
  for (std::size_t i = 0; i < config.faults.size(); ++i) {
    const FaultSpec& f = config.faults[i];
    if (f.kind == FaultSpec::Kind::kPhantomContact && m.linkIndex(f.link) < 0)
      return R::fail("faults[" + std::to_string(i) + "].link: '" + f.link + "' is not a link of " + m.name());
  }
  std::unique_ptr<Simulator> sim(new Simulator(std::move(setup), std::move(scene), std::move(config)));
  const SimulatorConfig& c = sim->config_;
  const robot::RobotModel& sm = sim->setup_.model;
  if (!c.hand_open.empty() && c.hand_open.size() != sim->hand_dofs_.size())
    return R::fail("hand.open: expected " + std::to_string(sim->hand_dofs_.size()) + " values (one per hand joint)");
  if (!c.hand_closed.empty() && c.hand_closed.size() != sim->hand_dofs_.size())
    return R::fail("hand.closed: expected " + std::to_string(sim->hand_dofs_.size()) + " values (one per hand joint)");
  for (std::size_t i = 0; i < sim->hand_dofs_.size(); ++i) {
    if (!c.hand_open.empty()) sim->hand_open_[static_cast<long>(i)] = c.hand_open[i];
    if (!c.hand_closed.empty()) sim->hand_closed_[static_cast<long>(i)] = c.hand_closed[i];
  }
  sim->setHandJoints(&sim->q_, 0.0);
  sim->q_target_ = sim->q_;
  for (int i = 0; i < sm.dof(); ++i)
    if (!sm.isContinuous(i) && (sim->q_[i] < sm.lowerLimits()[i] - 1e-9 || sim->q_[i] > sm.upperLimits()[i] + 1e-9))
      return R::fail("arm.initial_positions." + names[static_cast<size_t>(i)] + " = " + num(sim->q_[i]) +
                     " is outside its limits [" + num(sm.lowerLimits()[i]) + ", " + num(sm.upperLimits()[i]) + "]");
  return R::ok(std::move(sim));
}

Simulator::Simulator(robot::RobotSetup setup, SimScene scene, SimulatorConfig config)
    : setup_(std::move(setup)),
      scene_(std::move(scene)),
      config_(std::move(config)),
      pile_model_(config_.pile),
      rng_(config_.seed),
      outcome_rng_(config_.seed ^ 0x9e3779b97f4a7c15ULL) {
  const robot::RobotModel& m = setup_.model;
  const int n = m.dof();
  hand_links_ = setup_.handLinks();
  const auto names = m.jointNames();
  if (config_.hand_joints.empty()) {
    for (const robot::Joint& j : m.joints())
      if (j.dof >= 0 && std::binary_search(hand_links_.begin(), hand_links_.end(), j.child_link))
        hand_dofs_.push_back(j.dof);
  } else {
    for (const auto& name : config_.hand_joints) {
      const auto it = std::find(names.begin(), names.end(), name);
      if (it != names.end()) hand_dofs_.push_back(static_cast<int>(it - names.begin()));
    }
  }
  hand_open_.resize(static_cast<long>(hand_dofs_.size()));
  hand_closed_.resize(static_cast<long>(hand_dofs_.size()));
  for (std::size_t i = 0; i < hand_dofs_.size(); ++i) {
    hand_open_[static_cast<long>(i)] = m.upperLimits()[hand_dofs_[i]];
    hand_closed_[static_cast<long>(i)] = m.lowerLimits()[hand_dofs_[i]];
  }
  // Velocity limits: the URDF's (the model does not keep them), scaled, overridden by config.
  vmax_ = Eigen::VectorXd::Constant(n, config_.default_joint_velocity);
  if (auto urdf = urdf::parseURDFFile(setup_.urdf_path)) {
    for (int i = 0; i < n; ++i) {
      auto j = urdf->getJoint(names[static_cast<size_t>(i)]);
      if (j && j->limits && j->limits->velocity > 0) vmax_[i] = j->limits->velocity;
    }
  }
  vmax_ *= config_.velocity_scale;
  for (const auto& [name, v] : config_.joint_velocity_limits) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end()) vmax_[it - names.begin()] = v;
  }
  q_ = Eigen::VectorXd::Zero(n).cwiseMax(m.lowerLimits()).cwiseMin(m.upperLimits());
  for (const auto& [name, v] : config_.initial_positions) {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it != names.end()) q_[it - names.begin()] = v;
  }
  qd_ = Eigen::VectorXd::Zero(n);
  q_target_ = q_;
  v_target_ = Eigen::VectorXd::Zero(n);
  std::vector<int> contact_links;
  if (config_.contact_links.empty()) {
    contact_links = hand_links_;
  } else {
    for (const auto& name : config_.contact_links)
      if (m.linkIndex(name) >= 0) contact_links.push_back(m.linkIndex(name));
  }
  contact_model_ =
      std::make_unique<ContactModel>(setup_, scene_.environment(), contact_links, hand_links_, config_.contact);
  for (const FaultSpec& f : config_.faults) faults_.push_back({f, -1, false});
}

std::vector<Eigen::Isometry3d> Simulator::linkPoses(const Eigen::VectorXd& q) const {
  std::vector<Eigen::Isometry3d> X = setup_.model.forwardKinematics(q);
  for (auto& x : X) x = setup_.X_WB * x;
  return X;
}

void Simulator::setHandJoints(Eigen::VectorXd* q, double closure) const {
  for (std::size_t i = 0; i < hand_dofs_.size(); ++i) {
    const long k = static_cast<long>(i);
    (*q)[hand_dofs_[i]] = hand_open_[k] + closure * (hand_closed_[k] - hand_open_[k]);
  }
}

void Simulator::teleport(const Eigen::VectorXd& q) {
  q_ = q;
  setHandJoints(&q_, closure_);
  q_target_ = q_;
  X_target_ = setup_.tcpPose(q_);
  mode_ = ArmMode::kHold;
  X_WL_prev_.clear();
}

void Simulator::hold() {
  mode_ = ArmMode::kHold;
  q_target_ = q_;
  v_target_.setZero();
  closure_target_ = closure_;
  max_force_ = 0;
}

bool Simulator::moving() const {
  if (std::abs(closure_target_ - closure_) > 1e-9) return true;
  switch (mode_) {
    case ArmMode::kHold: return false;
    case ArmMode::kJoint: {
      for (int i = 0; i < q_.size(); ++i) {
        if (std::find(hand_dofs_.begin(), hand_dofs_.end(), i) != hand_dofs_.end()) continue;
        const double e = setup_.model.isContinuous(i) ? robot::wrapAngle(q_target_[i] - q_[i]) : q_target_[i] - q_[i];
        if (std::abs(e) > 1e-4) return true;
      }
      return false;
    }
    case ArmMode::kVelocity: return v_target_.cwiseAbs().maxCoeff() > 0;
    case ArmMode::kCartesian: {
      const auto e = robot::poseError(tcpPose(), X_target_);
      return e.head<3>().norm() > config_.position_tolerance_m ||
             e.tail<3>().norm() > config_.orientation_tolerance_rad;
    }
  }
  return false;
}

Status Simulator::command(const Command& c) {
  const robot::RobotModel& m = setup_.model;
  const auto names = m.jointNames();
  auto fail = [&](const std::string& why) { return Status::fail(std::string(toString(c.type)) + ": " + why); };
  if (!std::isfinite(c.max_force) || c.max_force < 0)
    return fail("max_force = " + num(c.max_force) + " must be finite and >= 0 (0 = no guard)");
  // Joint commands: names known and unique, one value each, finite (positions within limits).
  auto jointIndices = [&](const std::vector<double>& values, const char* field, std::vector<int>* out) -> Status {
    if (c.joint_names.empty()) return fail("joint_names is empty");
    if (values.size() != c.joint_names.size())
      return fail(std::string(field) + " has " + std::to_string(values.size()) + " values for " +
                  std::to_string(c.joint_names.size()) + " joint_names");
    for (std::size_t i = 0; i < c.joint_names.size(); ++i) {
      const auto it = std::find(names.begin(), names.end(), c.joint_names[i]);
      if (it == names.end()) {
        std::string all;
        for (const auto& nm : names) all += (all.empty() ? "" : ", ") + nm;
        return fail("joint_names[" + std::to_string(i) + "] = '" + c.joint_names[i] + "' is not an active joint of " +
                    m.name() + " (joints: " + all + ")");
      }
      const int k = static_cast<int>(it - names.begin());
      if (std::find(out->begin(), out->end(), k) != out->end())
        return fail("joint_names[" + std::to_string(i) + "] = '" + c.joint_names[i] + "' appears twice");
      if (!std::isfinite(values[i]))
        return fail(std::string(field) + "[" + std::to_string(i) + "] = " + num(values[i]) + " is not finite");
      out->push_back(k);
    }
    return Status::ok();
  };
  switch (c.type) {
    case CommandType::kJointPosition: {
      std::vector<int> idx;
      if (Status s = jointIndices(c.positions, "positions", &idx); !s) return s;
      for (std::size_t i = 0; i < idx.size(); ++i) {
        const int k = idx[i];
        if (!m.isContinuous(k) &&
            (c.positions[i] < m.lowerLimits()[k] - 1e-9 || c.positions[i] > m.upperLimits()[k] + 1e-9))
          return fail("positions[" + std::to_string(i) + "] = " + num(c.positions[i]) + " is outside " +
                      names[static_cast<size_t>(k)] + "'s limits [" + num(m.lowerLimits()[k]) + ", " +
                      num(m.upperLimits()[k]) + "]");
      }
      q_target_ = q_;
      double hand_sum = 0;
      int hand_n = 0;
      for (std::size_t i = 0; i < idx.size(); ++i) {
        const auto h = std::find(hand_dofs_.begin(), hand_dofs_.end(), idx[i]);
        if (h == hand_dofs_.end()) {
          q_target_[idx[i]] = c.positions[i];
        } else {
          const long hk = h - hand_dofs_.begin();
          const double span = hand_closed_[hk] - hand_open_[hk];
          hand_sum += span != 0 ? (c.positions[i] - hand_open_[hk]) / span : 0.0;
          ++hand_n;
        }
      }
      // Hand joints in a joint command move the hand: their mean closure.
      if (hand_n) closure_target_ = std::clamp(hand_sum / hand_n, 0.0, 1.0);
      mode_ = ArmMode::kJoint;
      break;
    }
    case CommandType::kJointVelocity: {
      std::vector<int> idx;
      if (Status s = jointIndices(c.velocities, "velocities", &idx); !s) return s;
      v_target_.setZero();
      for (std::size_t i = 0; i < idx.size(); ++i) {
        if (std::find(hand_dofs_.begin(), hand_dofs_.end(), idx[i]) != hand_dofs_.end())
          return fail("joint_names[" + std::to_string(i) + "] = '" + c.joint_names[i] +
                      "' is a hand joint: use CMD_HAND");
        v_target_[idx[i]] = std::clamp(c.velocities[i], -vmax_[idx[i]], vmax_[idx[i]]);
      }
      mode_ = ArmMode::kVelocity;
      break;
    }
    case CommandType::kCartesianPose: {
      if (!c.frame_id.empty() && c.frame_id != "world")
        return fail("header.frame_id = '" + c.frame_id + "': poses are accepted in 'world' only");
      if (!c.position.allFinite()) return fail("pose.position is not finite");
      if (!c.orientation_xyzw.allFinite()) return fail("pose.orientation is not finite");
      const double norm = c.orientation_xyzw.norm();
      if (std::abs(norm - 1.0) > 1e-3)
        return fail("pose.orientation is not a unit quaternion (norm " + num(norm) + ")");
      const Eigen::Quaterniond qn(c.orientation_xyzw[3], c.orientation_xyzw[0], c.orientation_xyzw[1],
                                  c.orientation_xyzw[2]);
      X_target_ = Eigen::Isometry3d::Identity();
      X_target_.linear() = qn.normalized().toRotationMatrix();
      X_target_.translation() = c.position;
      mode_ = ArmMode::kCartesian;
      break;
    }
    case CommandType::kHand: {
      if (c.positions.empty()) return fail("positions is empty (positions[0] = closure, 0 open .. 1 closed)");
      const double v = c.positions[0];
      if (!std::isfinite(v) || v < 0 || v > 1) return fail("positions[0] = " + num(v) + ": closure must be in [0, 1]");
      closure_target_ = v;
      break;
    }
    case CommandType::kStop: hold(); break;
  }
  if (c.type != CommandType::kHand && c.type != CommandType::kStop) max_force_ = c.max_force;
  last_command_t_ = t_;
  watchdog_fired_ = false;
  if (!first_command_t_) first_command_t_ = t_;
  return Status::ok();
}

Eigen::VectorXd Simulator::armIncrement(double dt) const {
  const robot::RobotModel& m = setup_.model;
  const int n = m.dof();
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(n);
  auto isHand = [&](int i) { return std::find(hand_dofs_.begin(), hand_dofs_.end(), i) != hand_dofs_.end(); };
  switch (mode_) {
    case ArmMode::kHold: break;
    case ArmMode::kJoint: {
      double scale = 1.0;
      for (int i = 0; i < n; ++i) {
        if (isHand(i)) continue;
        dq[i] = m.isContinuous(i) ? robot::wrapAngle(q_target_[i] - q_[i]) : q_target_[i] - q_[i];
        if (std::abs(dq[i]) > vmax_[i] * dt) scale = std::min(scale, vmax_[i] * dt / std::abs(dq[i]));
      }
      dq *= scale;  // every joint arrives together: a straight line in joint space
      break;
    }
    case ArmMode::kVelocity: {
      for (int i = 0; i < n; ++i) {
        if (isHand(i)) continue;
        dq[i] = v_target_[i] * dt;
        if (!m.isContinuous(i)) dq[i] = std::clamp(q_[i] + dq[i], m.lowerLimits()[i], m.upperLimits()[i]) - q_[i];
      }
      break;
    }
    case ArmMode::kCartesian: {
      const auto e = robot::poseError(tcpPose(), X_target_);
      if (e.head<3>().norm() <= 0.2 * config_.position_tolerance_m &&
          e.tail<3>().norm() <= 0.2 * config_.orientation_tolerance_rad)
        break;
      robot::IkOptions o;
      o.damping = config_.ik_damping;
      o.max_linear_step_m = config_.max_tcp_speed_m_s * dt;
      o.max_angular_step_rad = config_.max_tcp_angular_speed_rad_s * dt;
      o.max_joint_step = vmax_ * dt;
      o.locked.assign(static_cast<size_t>(n), false);
      for (int i : hand_dofs_) o.locked[static_cast<size_t>(i)] = true;
      dq = robot::ikStep(setup_, q_, X_target_, o);
      break;
    }
  }
  return dq;
}

Wrench6 Simulator::measure(const std::vector<SimContact>& contacts, const Eigen::Isometry3d& X_WT) {
  Wrench6 w = ContactModel::wrench(contacts, X_WT);
  for (const ActiveFault& f : faults_) {
    if (f.spec.kind != FaultSpec::Kind::kForceSpike || f.start < 0 || f.done) continue;
    w.force += f.spec.force_T;
    w.torque += f.spec.torque_T;
  }
  return w;
}

StepOutput Simulator::step(double dt) {
  StepOutput out;
  if (!(dt > 0) || !std::isfinite(dt)) return out;
  t_ += dt;
  const robot::RobotModel& m = setup_.model;
  if (!watchdog_fired_ && moving() && t_ - last_command_t_ > config_.command_timeout_s) {
    const double silent = t_ - last_command_t_;
    hold();
    watchdog_fired_ = true;
    out.health.push_back({true, "watchdog",
                          "no command for " + num(std::round(silent * 1000) / 1000) +
                              " s while moving (command_timeout_s = " + num(config_.command_timeout_s) +
                              "): stopped, holding"});
  }
  // Faults whose time has come (time after the first command).
  for (ActiveFault& f : faults_) {
    if (f.done) continue;
    if (f.start < 0 && f.spec.at_s >= 0 && first_command_t_ && t_ - *first_command_t_ >= f.spec.at_s) {
      f.start = t_;
      out.health.push_back({false, "fault", "injected " + f.spec.name});
    }
    if (f.start >= 0 && f.spec.duration_s > 0 && t_ - f.start > f.spec.duration_s) f.done = true;
  }

  Eigen::VectorXd dq = armIncrement(dt);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int i = 0; i < dq.size(); ++i)
    if (dq[i] != 0) dq[i] += N(rng_) * (config_.noise_relative * std::abs(dq[i]) + config_.noise_absolute);
  Eigen::VectorXd q_next = q_ + dq;
  for (int i = 0; i < q_next.size(); ++i)
    if (!m.isContinuous(i)) q_next[i] = std::clamp(q_next[i], m.lowerLimits()[i], m.upperLimits()[i]);
  const double previous_closure = closure_;
  const double dc = config_.hand_speed_per_s * dt;
  closure_ += std::clamp(closure_target_ - closure_, -dc, dc);
  setHandJoints(&q_next, closure_);

  if (X_WL_prev_.empty()) X_WL_prev_ = linkPoses(q_);
  // Guard: the arm holds while the measured force exceeds max_force, unless the step does not
  // raise the force (backing out of a contact, or lifting along a wall the hand is pressed
  // against, whose friction keeps the force as it is, stays possible). A step that would
  // raise it past max_force is cut where it reaches it (bisection to 1/64 of the step): a
  // robot's own guard runs faster than our control cycle, and one heavy slide step (2.5 mm
  // into three 2000 N/m contacts of hand and fingers on a wall) added 30 N.
  guard_holding_ = false;
  const auto is_arm = [&](int i) { return std::find(hand_dofs_.begin(), hand_dofs_.end(), i) == hand_dofs_.end(); };
  bool arm_moves = false;
  for (int i = 0; i < dq.size(); ++i) arm_moves = arm_moves || (dq[i] != 0 && is_arm(i));
  if (max_force_ > 0 && arm_moves) {
    const Eigen::VectorXd q_full = q_next;
    const auto partial = [&](double s) {  // the fraction s of the arm's step, the hand's whole
      Eigen::VectorXd q = q_full;
      for (int i = 0; i < q.size(); ++i)
        if (is_arm(i)) q[i] = q_[i] + s * (q_full[i] - q_[i]);
      return q;
    };
    const auto forceAt = [&](double s) {  // |F| after it
      const Eigen::VectorXd q = partial(s);
      const Eigen::Isometry3d X_WT = setup_.tcpPose(q);
      const auto c = contact_model_->evaluate(linkPoses(q), &X_WL_prev_, dt, contact_pairs_, X_WT.translation());
      return measure(c, X_WT).force.norm();
    };
    const double f_now = wrench_.force.norm();
    if (forceAt(1.0) > std::max(max_force_, f_now) + 1e-9) {
      double lo = 0.0, hi = 1.0;
      if (f_now <= max_force_) {
        for (int k = 0; k < 6; ++k) {
          const double mid = 0.5 * (lo + hi);
          (forceAt(mid) > max_force_ ? hi : lo) = mid;
        }
      }
      q_next = partial(lo);
      guard_holding_ = true;
    }
  }
  qd_ = (q_next - q_) / dt;
  const bool pushes = held_.count == 0 && closure_ < config_.grasp_closure;  // the open, empty hand
  const Eigen::Vector3d tcp_before =
      pushes ? Eigen::Vector3d(setup_.tcpPose(q_).translation()) : Eigen::Vector3d::Zero();
  q_ = q_next;

  const auto X_WL = linkPoses(q_);
  const Eigen::Isometry3d X_WT = setup_.tcpPose(q_);
  if (pushes) {  // what is in its way
    scene_.push(tcp_before, X_WT.translation(),
                config_.end_effector == EndEffector::kShovel ? config_.pile.shovel_width_m : config_.pile.hand_width_m);
  }
  contacts_ = contact_model_->evaluate(X_WL, &X_WL_prev_, dt, contact_pairs_, X_WT.translation());
  X_WL_prev_ = X_WL;
  std::set<std::pair<int, int>> pairs;
  for (const SimContact& c : contacts_) pairs.insert({c.link, c.obstacle});
  const bool made_new =
      std::any_of(pairs.begin(), pairs.end(), [&](const auto& p) { return !contact_pairs_.count(p); });
  contact_pairs_ = pairs;
  if (made_new && !any_contact_made_) {
    any_contact_made_ = true;
    for (ActiveFault& f : faults_)
      if (!f.done && f.start < 0 && f.spec.on_contact) {
        f.start = t_;
        out.health.push_back({false, "fault", "injected " + f.spec.name + " (first contact)"});
      }
  }
  wrench_ = measure(contacts_, X_WT);
  if (config_.wrench_noise_n > 0) {
    for (int i = 0; i < 3; ++i) {
      wrench_.force[i] += config_.wrench_noise_n * N(rng_);
      wrench_.torque[i] += 0.1 * config_.wrench_noise_n * N(rng_);
    }
  }

  // The reported contact set: the physical contacts and the active phantoms.
  robot::NamedContacts now;
  const robot::Environment& env = scene_.environment();
  for (const SimContact& c : contacts_)
    now.push_back(
        {m.links()[static_cast<size_t>(c.link)].name, env.obstacles[static_cast<size_t>(c.obstacle)].name, c.normal_W});
  for (const ActiveFault& f : faults_)
    if (f.spec.kind == FaultSpec::Kind::kPhantomContact && f.start >= 0 && !f.done)
      now.push_back({f.spec.link, f.spec.surface, f.spec.normal_W});
  std::sort(now.begin(), now.end());
  now.erase(
      std::unique(now.begin(), now.end(),
                  [](const robot::NamedContact& a, const robot::NamedContact& b) { return !(a < b) && !(b < a); }),
      now.end());
  robot::NamedContacts lost, made;
  std::set_difference(reported_.begin(), reported_.end(), now.begin(), now.end(), std::back_inserter(lost));
  std::set_difference(now.begin(), now.end(), reported_.begin(), reported_.end(), std::back_inserter(made));
  if (!lost.empty()) {
    robot::NamedContacts after;
    std::set_difference(reported_.begin(), reported_.end(), lost.begin(), lost.end(), std::back_inserter(after));
    out.contact_events.push_back({false, after, wrench_});
  }
  if (!made.empty()) out.contact_events.push_back({true, now, wrench_});
  reported_ = now;

  graspOrRelease(previous_closure, &out);
  return out;
}

void Simulator::graspOrRelease(double previous_closure, StepOutput* out) {
  const Eigen::Vector3d p_T = tcpPose().translation();
  if (previous_closure < config_.grasp_closure && closure_ >= config_.grasp_closure && held_.count == 0) {
    std::vector<int> pile = scene_.pileAt(p_T, config_.capture_radius_m);
    if (pile.empty()) return;
    const auto& objs = scene_.renderScene().objects;
    auto dist = [&](int i) { return (objs[static_cast<size_t>(i)].X_WO.translation() - p_T).norm(); };
    std::sort(pile.begin(), pile.end(), [&](int a, int b) { return dist(a) < dist(b); });
    const ObjectType type = objs[static_cast<size_t>(pile.front())].type;
    pile.erase(
        std::remove_if(pile.begin(), pile.end(), [&](int i) { return objs[static_cast<size_t>(i)].type != type; }),
        pile.end());
    // Walls near the TCP support the pile (two non-parallel ones: a corner).
    std::vector<Eigen::Vector3d> wall_normals;
    const robot::Environment& env = scene_.environment();
    for (std::size_t o = 0; o < env.obstacles.size(); ++o) {
      if (!scene_.isWall(static_cast<int>(o))) continue;
      const robot::Obstacle& ob = env.obstacles[o];
      const Eigen::Vector3d p_O = ob.X_WO.inverse() * p_T;
      const double d = (p_O.cwiseAbs() - 0.5 * ob.size).cwiseMax(0.0).norm();
      if (d > config_.support_distance_m) continue;
      int axis = 0;
      (p_O.cwiseAbs() - 0.5 * ob.size).maxCoeff(&axis);
      wall_normals.push_back(ob.X_WO.linear().col(axis));
    }
    Support support = wall_normals.empty() ? Support::kNone : Support::kWall;
    for (std::size_t a = 0; a < wall_normals.size(); ++a)
      for (std::size_t b = a + 1; b < wall_normals.size(); ++b)
        if (std::abs(wall_normals[a].dot(wall_normals[b])) < 0.5) support = Support::kCorner;
    const PileSituation s{static_cast<int>(pile.size()), support, type, config_.end_effector};
    int k = pile_model_.draw(s, outcome_rng_);
    ++grasps_;
    std::ostringstream os;
    os << "hand closed in a pile of " << pile.size() << " " << objectSpec(type).name
       << " (support: " << toString(support)
       << ", P(>=1) = " << std::round(pile_model_.successProbability(s) * 1000) / 1000 << "): holds ";
    for (ActiveFault& f : faults_) {  // a grasp_count fault replaces the draw of its grasp
      if (f.spec.kind != FaultSpec::Kind::kGraspCount || f.done || f.spec.grasp != grasps_) continue;
      f.done = true;
      os << "(drawn " << k << ", fault '" << f.spec.name << "') ";
      k = std::min(f.spec.count, static_cast<int>(pile.size()));
      out->health.push_back(
          {false, "fault",
           "injected " + f.spec.name + ": grasp " + std::to_string(grasps_) + " holds " + std::to_string(k)});
    }
    os << k;
    out->health.push_back({false, "grasp", os.str()});
    if (k == 0) return;
    held_objects_ = scene_.take(std::vector<int>(pile.begin(), pile.begin() + k));
    held_ = {type, k};
    out->held_changed = out->scene_changed = true;
  } else if (previous_closure > config_.release_closure && closure_ <= config_.release_closure && held_.count > 0) {
    const int count = held_.count;
    const std::string type = objectSpec(*held_.type).name;
    const DropOutcome o = scene_.drop(std::move(held_objects_), p_T);
    held_objects_.clear();
    if (o == DropOutcome::kDelivered) delivered_ += count;
    out->health.push_back({false, "release",
                           "hand opened: " + std::to_string(count) + " " + type + " " + toString(o) +
                               (o == DropOutcome::kLost ? " (released outside the bin and the tote)" : "")});
    held_ = {};
    out->held_changed = out->scene_changed = true;
  }
}

}  // namespace ece::simulator
