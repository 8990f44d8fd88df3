#include "services/contingency_executor/mode_program.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ece::executor {

namespace {

constexpr double kIdentityTolerance = 1e-9;
// Cubic interpolation is timed so that its peak speed (1.5 x the mean) is v_max.
constexpr double kCubicStretch = 1.5;

std::string quoted(const std::string& s) { return "\"" + s + "\""; }
std::string shape(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }
std::string num(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

const Eigen::MatrixXd* matrix(const HaController& c, const std::string& name) {
  const auto it = c.matrices.find(name);
  return it == c.matrices.end() ? nullptr : &it->second;
}
const double* scalar(const HaController& c, const std::string& name) {
  const auto it = c.parameters.find(name);
  return it == c.parameters.end() ? nullptr : &it->second;
}
const std::string* attribute(const HaController& c, const std::string& name) {
  const auto it = c.attributes.find(name);
  return it == c.attributes.end() ? nullptr : &it->second;
}

bool isIsometry(const Eigen::MatrixXd& m) {
  if (m.rows() != 4 || m.cols() != 4 || !m.allFinite()) return false;
  const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 && R.determinant() > 0 &&
         std::abs(m(3, 0)) + std::abs(m(3, 1)) + std::abs(m(3, 2)) + std::abs(m(3, 3) - 1.0) < 1e-9;
}
Eigen::Isometry3d toIsometry(const Eigen::MatrixXd& m) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  // Re-orthonormalise: the XML carries 16 digits, the robot wants an exact rotation.
  X.linear() = Eigen::Quaterniond(Eigen::Matrix3d(m.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
  X.translation() = m.topRightCorner<3, 1>();
  return X;
}

struct Reader {
  const HaControlMode& mode;
  const HaController& c;
  std::string where() const { return "mode " + quoted(mode.name) + ", controller " + quoted(c.name); }
  Status fail(const std::string& why) const { return Status::fail(where() + ": " + why); }

  // interpolation_type: "linear" or "cubic" (absent: cubic, the Soma default).
  Status interpolation(bool* cubic) const {
    const std::string* t = attribute(c, "interpolation_type");
    if (!t || *t == "cubic") {
      *cubic = true;
    } else if (*t == "linear") {
      *cubic = false;
    } else {
      return fail("interpolation_type " + quoted(*t) + " is not linear or cubic");
    }
    return Status::ok();
  }
  Status operationalFrameIsEE() const {
    const std::string* f = attribute(c, "operational_frame");
    if (f && *f != "EE") return fail("operational_frame " + quoted(*f) + " is not EE (the executor moves the TCP)");
    return Status::ok();
  }
  // reference_frame of a relative goal: "world" or EE (absent: EE, the library's default).
  Status relativeToWorld(bool* world) const {
    const std::string* f = attribute(c, "reference_frame");
    *world = f && *f == "world";
    if (f && *f != "world" && *f != "EE") return fail("reference_frame " + quoted(*f) + " is not world or EE");
    return Status::ok();
  }
  Status pose(const char* name, Eigen::Isometry3d* out) const {
    const Eigen::MatrixXd* m = matrix(c, name);
    if (!m) return fail(std::string(name) + " is missing");
    if (!isIsometry(*m)) return fail(std::string(name) + " is not a 4x4 rigid transform (" + shape(*m) + ")");
    *out = toIsometry(*m);
    return Status::ok();
  }
  Status number(const char* name, double* out) const {
    const double* v = scalar(c, name);
    if (!v) return fail(std::string(name) + " is missing");
    if (!std::isfinite(*v)) return fail(std::string(name) + " is not finite");
    *out = *v;
    return Status::ok();
  }
};

bool nearIdentityRotation(const Eigen::Isometry3d& X) {
  return (X.linear() - Eigen::Matrix3d::Identity()).norm() < 1e-6;
}

}  // namespace

Eigen::VectorXd ArmJoints::select(const Eigen::VectorXd& q_model) const {
  Eigen::VectorXd q(size());
  for (int i = 0; i < size(); ++i) q[i] = q_model[dofs[static_cast<std::size_t>(i)]];
  return q;
}

double interpolationProgress(double t, double duration_s, bool cubic) {
  if (!(duration_s > 0.0)) return 1.0;
  const double tau = std::clamp(t / duration_s, 0.0, 1.0);
  return cubic ? tau * tau * (3.0 - 2.0 * tau) : tau;
}

Result<ModeProgram> ModeProgram::compile(const HaControlMode& mode, const ArmJoints& arm, const ModeOptions& options) {
  using R = Result<ModeProgram>;
  ModeProgram p;
  p.mode_ = mode.name;
  p.arm_ = &arm;
  if (mode.is_safe) {
    // The safe mode stops the robot, whatever it lists: Soma's empty safe mode is gravity
    // compensation, which a position-controlled robot does not have, and our hold is what
    // CMD_STOP does on the robot side ("stop at once and hold").
    p.safe_ = true;
    return R::ok(std::move(p));
  }
  std::string hand_controller;
  for (const HaController& c : mode.controllers) {
    const Reader in{mode, c};
    const std::string* role_attr = attribute(c, "role");
    if (!role_attr) {
      return R::fail(in.where() + " (type " + c.type +
                     ") has no role attribute; the executor acts on roles (cartesian_move, guarded_move, slide, "
                     "wrist_rotation, hand_open, hand_close, hold, joint_move)");
    }
    const std::string& role = *role_attr;
    if (role == "hand_open" || role == "hand_close") {
      if (!hand_controller.empty()) {
        return R::fail(in.where() + ": a second hand controller (the first is " + quoted(hand_controller) + ")");
      }
      hand_controller = c.name;
      p.hand_closure_ = role == "hand_close" ? 1.0 : 0.0;
      continue;
    }
    const bool arm_role = role == "cartesian_move" || role == "guarded_move" || role == "wrist_rotation" ||
                          role == "slide" || role == "hold" || role == "joint_move";
    if (!arm_role) {
      return R::fail(in.where() + ": unknown role " + quoted(role) +
                     " (known: cartesian_move, guarded_move, slide, wrist_rotation, hand_open, hand_close, hold, "
                     "joint_move)");
    }
    if (!p.arm_controller_.empty()) {
      return R::fail(in.where() + ": a second arm controller (the first is " + quoted(p.arm_controller_) +
                     "); the robot takes one arm set-point per cycle");
    }
    p.arm_controller_ = c.name;

    if (role == "cartesian_move" || role == "guarded_move" || role == "wrist_rotation") {
      Cartesian m;
      if (Status s = in.operationalFrameIsEE(); !s) return R::fail(s);
      if (c.goal.size() == 0) return R::fail(in.where() + ": goal is missing");
      if (!isIsometry(c.goal))
        return R::fail(in.where() + ": goal is not a 4x4 rigid transform (" + shape(c.goal) + ")");
      m.goal = toIsometry(c.goal);
      m.relative = c.goal_is_relative;
      if (Status s = in.relativeToWorld(&m.relative_to_world); !s) return R::fail(s);
      if (!m.relative) {
        const std::string* f = attribute(c, "reference_frame");
        if (f && *f != "world") return R::fail(in.where() + ": an absolute goal in reference_frame " + quoted(*f));
      }
      const Eigen::MatrixXd* v = matrix(c, "v_max");
      if (!v || v->size() != 2) {
        return R::fail(in.where() + ": v_max must be [linear m/s, angular rad/s] (2 values), got " +
                       (v ? shape(*v) : std::string("none")));
      }
      m.v_linear = (*v)(0);
      m.v_angular = (*v)(1);
      if (!(m.v_linear >= 0.0) || !(m.v_angular >= 0.0) || !std::isfinite(m.v_linear) || !std::isfinite(m.v_angular)) {
        return R::fail(in.where() + ": v_max must be finite and >= 0");
      }
      if (Status s = in.interpolation(&m.cubic); !s) return R::fail(s);
      // A wrist rotation rolls the hand while it presses on the wall and the support (the
      // wall grasp's last phase): guarded like a guarded move, so it gives way to contact.
      if (role == "guarded_move" || role == "wrist_rotation") m.max_force_n = options.guard_force_n;
      p.motion_ = m;
    } else if (role == "slide") {
      Slide m;
      if (Status s = in.operationalFrameIsEE(); !s) return R::fail(s);
      bool world = false;
      if (Status s = in.relativeToWorld(&world); !s) return R::fail(s);
      if (world) return R::fail(in.where() + ": a slide's displacement is in the EE frame (reference_frame EE)");
      if (c.goal.size() != 0 && !(isIsometry(c.goal) && (c.goal - Eigen::MatrixXd::Identity(4, 4)).norm() < 1e-9)) {
        return R::fail(in.where() +
                       ": a slide's goal must be the relative identity (it moves by desired_displacement)");
      }
      Eigen::Isometry3d displacement, gradient;
      if (Status s = in.pose("desired_displacement", &displacement); !s) return R::fail(s);
      if (Status s = in.pose("force_gradient", &gradient); !s) return R::fail(s);
      if (!nearIdentityRotation(displacement) || !nearIdentityRotation(gradient)) {
        return R::fail(in.where() + ": desired_displacement and force_gradient must be pure translations");
      }
      m.velocity_EE = displacement.translation();
      m.gradient_EE = gradient.translation();
      if (Status s = in.number("desired_distance", &m.distance_m); !s) return R::fail(s);
      if (m.distance_m < 0) return R::fail(in.where() + ": desired_distance = " + num(m.distance_m) + " is negative");
      if (m.distance_m > 0 && m.velocity_EE.norm() < kIdentityTolerance) {
        return R::fail(in.where() + ": desired_displacement has no translation, so the slide cannot move");
      }
      if (Status s = in.number("desired_min_force", &m.min_force_n); !s) return R::fail(s);
      if (Status s = in.number("desired_max_force", &m.max_force_n); !s) return R::fail(s);
      if (m.min_force_n > m.max_force_n) {
        return R::fail(in.where() + ": desired_min_force = " + num(m.min_force_n) +
                       " is above desired_max_force = " + num(m.max_force_n));
      }
      const Eigen::MatrixXd* dim = matrix(c, "desired_force_dimension");
      if (!dim || dim->size() != 6 || !dim->allFinite()) {
        return R::fail(in.where() + ": desired_force_dimension must be 6 finite values, got " +
                       (dim ? shape(*dim) : std::string("none")));
      }
      const Eigen::VectorXd d = Eigen::Map<const Eigen::VectorXd>(dim->data(), 6);
      if (d.tail<3>().norm() > 1e-12 || d.head<3>().norm() < 1e-9) {
        return R::fail(in.where() + ": desired_force_dimension must select a force direction (torque part zero)");
      }
      m.press_EE = d.head<3>().normalized();
      m.guard_force_n = options.slide_guard_force_n;
      p.motion_ = m;
    } else if (role == "joint_move" || role == "hold") {
      Joint m;
      m.relative = c.goal_is_relative;
      const int n = arm.size();
      if (role == "hold") {
        // Hold means "stay where the mode started": a relative zero goal, or none.
        if (c.goal.size() != 0 && !(c.goal_is_relative && c.goal.isZero(0.0))) {
          return R::fail(in.where() + ": role hold with a goal other than a relative zero (use joint_move)");
        }
        p.motion_ = Hold{};
        continue;
      }
      if (c.goal.size() != n || !c.goal.allFinite()) {
        return R::fail(in.where() + ": goal has " + std::to_string(c.goal.size()) + " values, the arm has " +
                       std::to_string(n) + " joints");
      }
      m.goal = Eigen::Map<const Eigen::VectorXd>(c.goal.data(), n);
      const Eigen::MatrixXd* v = matrix(c, "v_max");
      if (!v || !(v->size() == n || v->size() == 1) || !v->allFinite() || (v->array() < 0).any()) {
        return R::fail(in.where() + ": v_max must be " + std::to_string(n) +
                       " (or 1) finite values >= 0 [rad/s], got " + (v ? shape(*v) : std::string("none")));
      }
      m.v_max = v->size() == 1 ? Eigen::VectorXd::Constant(n, (*v)(0))
                               : Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(v->data(), n));
      if (Status s = in.interpolation(&m.cubic); !s) return R::fail(s);
      p.motion_ = m;
    }
  }
  return R::ok(std::move(p));
}

Status ModeProgram::begin(const Eigen::Isometry3d& X_W_EE, const Eigen::VectorXd& q_arm, double now_s) {
  entry_s_ = now_s;
  q_entry_ = q_arm;
  const std::string where = "mode " + quoted(mode_) + ", controller " + quoted(arm_controller_);
  if (auto* m = std::get_if<Cartesian>(&motion_)) {
    m->X0 = X_W_EE;
    m->X1 = !m->relative ? m->goal : (m->relative_to_world ? m->goal * X_W_EE : X_W_EE * m->goal);
    const double distance = (m->X1.translation() - m->X0.translation()).norm();
    const double angle = Eigen::AngleAxisd(m->X0.linear().transpose() * m->X1.linear()).angle();
    double T = 0.0;
    // Sub-micrometre / micro-radian travel needs no speed (a pure rotation has v_linear 0).
    if (distance > 1e-6) {
      if (!(m->v_linear > 0))
        return Status::fail(where + ": the goal is " + num(distance) + " m away but v_max[0] = 0");
      T = std::max(T, distance / m->v_linear);
    }
    if (angle > 1e-6) {
      if (!(m->v_angular > 0))
        return Status::fail(where + ": the goal is " + num(angle) + " rad away but v_max[1] = 0");
      T = std::max(T, angle / m->v_angular);
    }
    m->duration_s = m->cubic ? kCubicStretch * T : T;
  } else if (auto* s = std::get_if<Slide>(&motion_)) {
    s->X0 = X_W_EE;
    s->offset_EE.setZero();
    s->last_s = now_s;
  } else if (auto* j = std::get_if<Joint>(&motion_)) {
    j->q0 = q_arm;
    j->q1 = j->relative ? Eigen::VectorXd(q_arm + j->goal) : j->goal;
    double T = 0.0;
    for (int i = 0; i < q_arm.size(); ++i) {
      const double d = std::abs(j->q1[i] - j->q0[i]);
      if (d <= 1e-6) continue;
      if (!(j->v_max[i] > 0)) {
        return Status::fail(where + ": joint " + arm_->names[static_cast<std::size_t>(i)] + " must move " + num(d) +
                            " rad but v_max is 0");
      }
      T = std::max(T, d / j->v_max[i]);
    }
    j->duration_s = j->cubic ? kCubicStretch * T : T;
  }
  return Status::ok();
}

std::vector<RobotCommand> ModeProgram::commands(double now_s, const Vector6d& wrench_EE) {
  std::vector<RobotCommand> out;
  if (safe_) {
    out.push_back(RobotCommand{});  // kStop
    return out;
  }
  const double t = now_s - entry_s_;
  RobotCommand arm;
  if (auto* m = std::get_if<Cartesian>(&motion_)) {
    const double s = interpolationProgress(t, m->duration_s, m->cubic);
    arm.type = RobotCommand::Type::kCartesianPose;
    arm.X_W_EE.translation() = m->X0.translation() + s * (m->X1.translation() - m->X0.translation());
    arm.X_W_EE.linear() =
        Eigen::Quaterniond(m->X0.linear()).slerp(s, Eigen::Quaterniond(m->X1.linear())).toRotationMatrix();
    arm.max_force_n = m->max_force_n;
  } else if (auto* sl = std::get_if<Slide>(&motion_)) {
    // Force along the press direction: negative while pressing. Outside [min, max] the
    // set-point moves along force_gradient (per second): into the surface when the press is
    // too weak (f > max), away from it when too strong (f < min).
    const double dt = std::max(0.0, now_s - sl->last_s);
    sl->last_s = now_s;
    const double f = sl->press_EE.dot(wrench_EE.head<3>());
    if (f > sl->max_force_n) sl->offset_EE += dt * sl->gradient_EE;
    if (f < sl->min_force_n) sl->offset_EE -= dt * sl->gradient_EE;
    const double speed = sl->velocity_EE.norm();
    const double travelled = speed > 0 ? std::min(speed * t, sl->distance_m) : 0.0;
    const Eigen::Vector3d along =
        speed > 0 ? Eigen::Vector3d(sl->velocity_EE / speed * travelled) : Eigen::Vector3d::Zero();
    arm.type = RobotCommand::Type::kCartesianPose;
    arm.X_W_EE = sl->X0 * Eigen::Translation3d(along + sl->offset_EE);
    arm.max_force_n = sl->guard_force_n;
  } else if (auto* j = std::get_if<Joint>(&motion_)) {
    const double s = interpolationProgress(t, j->duration_s, j->cubic);
    arm.type = RobotCommand::Type::kJointPosition;
    arm.joint_names = arm_->names;
    arm.positions = j->q0 + s * (j->q1 - j->q0);
  } else {
    arm.type = RobotCommand::Type::kJointPosition;
    arm.joint_names = arm_->names;
    arm.positions = q_entry_;
  }
  out.push_back(std::move(arm));
  if (hand_closure_) {
    RobotCommand hand;
    hand.type = RobotCommand::Type::kHand;
    hand.positions = Eigen::VectorXd::Constant(1, *hand_closure_);
    out.push_back(std::move(hand));
  }
  return out;
}

}  // namespace ece::executor
