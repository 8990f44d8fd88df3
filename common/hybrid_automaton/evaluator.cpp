#include "common/hybrid_automaton/evaluator.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace ece {

namespace {

std::string shape(const Eigen::MatrixXd& m) { return std::to_string(m.rows()) + "x" + std::to_string(m.cols()); }

Result<Eigen::Matrix4d> framePose(const std::string& frame_id, const HaReadings& r) {
  if (frame_id.empty() || frame_id == "EE") return Result<Eigen::Matrix4d>::ok(r.ee_pose);
  if (frame_id == "world") return Result<Eigen::Matrix4d>::ok(Eigen::Matrix4d::Identity());
  const auto it = r.frames.find(frame_id);
  if (it == r.frames.end()) return Result<Eigen::Matrix4d>::fail("no pose of frame \"" + frame_id + "\" in the readings");
  return Result<Eigen::Matrix4d>::ok(it->second);
}

// ForceTorqueSensor::transformWrench, including its use of the already rotated force in the
// moment term: that is what the library computes, so it is what a Soma file means.
Eigen::VectorXd transformWrench(const Eigen::VectorXd& w, const Eigen::Matrix4d& T) {
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  const Eigen::Vector3d p = T.topRightCorner<3, 1>();
  const Eigen::Vector3d f = R.transpose() * w.head<3>();
  const Eigen::Vector3d m = R.transpose() * (Eigen::Vector3d(w.tail<3>()) - p.cross(f));
  Eigen::VectorXd out(6);
  out << f, m;
  return out;
}

double rotationAngle(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

// The value this sensor captures when the mode starts, or now (the library reads both the
// same way, except FramePoseSensor's relative value).
Result<Eigen::MatrixXd> read(const HaJumpCondition& c, const HaReadings& r) {
  using R = Result<Eigen::MatrixXd>;
  const std::string& t = c.sensor_type;
  if (t == "ClockSensor") return R::ok(Eigen::MatrixXd::Constant(1, 1, r.time_s));
  if (t == "JointConfigurationSensor") return R::ok(r.joint_positions);
  if (t == "JointVelocitySensor") return R::ok(r.joint_velocities);
  if (t == "ForceTorqueSensor") {
    Eigen::VectorXd w = r.wrench;
    if (c.sensor_frame == "world") w = transformWrench(w, r.ee_pose.inverse());
    if (c.sensor_transform.size() > 0) {
      if (c.sensor_transform.rows() != 4 || c.sensor_transform.cols() != 4) {
        return R::fail("ForceTorqueSensor frame is " + shape(c.sensor_transform) + ", not 4x4");
      }
      w = transformWrench(w, c.sensor_transform);
    }
    return R::ok(w);
  }
  if (t == "FramePoseSensor" || t == "FrameOrientationSensor" || t == "FrameDisplacementSensor") {
    auto X = framePose(c.sensor_frame, r);
    if (!X) return R::fail(t + ": " + X.error());
    if (t == "FramePoseSensor") return R::ok(*X);
    if (t == "FrameOrientationSensor") return R::ok(Eigen::MatrixXd(X->topLeftCorner<3, 3>()));
    return R::ok(Eigen::MatrixXd(X->topRightCorner<3, 1>()));
  }
  return R::fail("sensor type \"" + t + "\" cannot be evaluated (known: ClockSensor, JointConfigurationSensor, "
                 "JointVelocitySensor, ForceTorqueSensor, FramePoseSensor, FrameOrientationSensor, "
                 "FrameDisplacementSensor)");
}

}  // namespace

Result<Eigen::MatrixXd> sensorValue(const HaJumpCondition& c, const HaReadings& r) { return read(c, r); }

Result<Eigen::MatrixXd> relativeSensorValue(const HaJumpCondition& c, const HaReadings& at_entry,
                                            const HaReadings& now) {
  using R = Result<Eigen::MatrixXd>;
  auto initial = read(c, at_entry);
  if (!initial) return initial;
  auto current = read(c, now);
  if (!current) return current;
  const Eigen::MatrixXd& X0 = *initial;
  const Eigen::MatrixXd& X = *current;
  if (X0.rows() != X.rows() || X0.cols() != X.cols()) {
    return R::fail(c.sensor_type + " value at mode entry is " + shape(X0) + " but now " + shape(X));
  }
  if (c.sensor_type == "FramePoseSensor") {
    if (c.sensor_reference_frame == "world") return R::ok(X * X0.inverse());
    return R::ok(X0.inverse() * X);  // "EE", the library's default
  }
  if (c.sensor_type == "FrameOrientationSensor") return R::ok(X0.inverse() * X);
  if (c.sensor_type == "FrameDisplacementSensor") {
    const Eigen::Matrix4d X0p = *framePose(c.sensor_frame, at_entry);  // read() succeeded above
    const Eigen::Matrix4d Xp = *framePose(c.sensor_frame, now);
    return R::ok(Eigen::MatrixXd((X0p.inverse() * Xp).topRightCorner<3, 1>()));
  }
  return R::ok(X - X0);
}

Result<double> criterionValue(const HaJumpCondition& c, const Eigen::MatrixXd& x, const Eigen::MatrixXd& y) {
  using R = Result<double>;
  if (x.rows() != y.rows() || x.cols() != y.cols()) {
    return R::fail(c.sensor_type + " value is " + shape(x) + " but the goal is " + shape(y));
  }
  if (c.criterion == JumpCriterion::kNormRotation) {
    if (x.rows() != 3 || x.cols() != 3) return R::fail("NORM_ROTATION needs 3x3 rotations, got " + shape(x));
    return R::ok(rotationAngle(Eigen::Matrix3d(x.inverse() * y)));
  }
  if (c.criterion == JumpCriterion::kNormTransform) {
    if (x.rows() != 4 || x.cols() != 4) return R::fail("NORM_TRANSFORM needs 4x4 poses, got " + shape(x));
    Eigen::Vector2d w(0.1, 1.0);  // the library's replacement for weights that are not 2x1
    if (c.norm_weights.rows() == 2 && c.norm_weights.cols() == 1) w = c.norm_weights.col(0);
    const double angle = rotationAngle(Eigen::Matrix3d(x.topLeftCorner<3, 3>().inverse() * y.topLeftCorner<3, 3>()));
    const double distance = (x.topRightCorner<3, 1>() - y.topRightCorner<3, 1>()).norm();
    return R::ok(w(0) * angle + w(1) * distance);
  }
  Eigen::MatrixXd w = Eigen::MatrixXd::Ones(x.rows(), x.cols());
  if (c.norm_weights.size() > 0) {
    if (c.norm_weights.rows() != x.rows() || c.norm_weights.cols() != x.cols()) {
      return R::fail(std::string(toString(c.criterion)) + " norm_weights are " + shape(c.norm_weights) + " but the " +
                     c.sensor_type + " value is " + shape(x));
    }
    w = c.norm_weights;
  }
  double ret = 0.0;  // the library starts every criterion at 0: max() terms are clamped below by 0
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    for (Eigen::Index j = 0; j < x.cols(); ++j) {
      const double d = x(i, j) - y(i, j);
      switch (c.criterion) {
        case JumpCriterion::kNormL1: ret += w(i, j) * std::abs(d); break;
        case JumpCriterion::kNormL2: ret += w(i, j) * d * d; break;
        case JumpCriterion::kNormLInf: ret = std::max(ret, w(i, j) * std::abs(d)); break;
        case JumpCriterion::kThreshUpperBound: ret = std::max(ret, w(i, j) * -d); break;
        case JumpCriterion::kThreshLowerBound: ret = std::max(ret, w(i, j) * d); break;
        default: return R::fail("unknown jump criterion");
      }
    }
  }
  if (c.criterion == JumpCriterion::kNormL2) ret = std::sqrt(ret);
  return R::ok(ret);
}

Result<bool> conditionHolds(const HaJumpCondition& c, const Eigen::MatrixXd& goal, const HaReadings& at_entry,
                            const HaReadings& now) {
  using R = Result<bool>;
  if (goal.size() == 0) return R::ok(false);
  auto v = c.goal_is_relative ? relativeSensorValue(c, at_entry, now) : sensorValue(c, now);
  if (!v) return R::fail(v.error());
  auto crit = criterionValue(c, *v, goal);
  if (!crit) return R::fail(crit.error());
  return R::ok(c.negate ? *crit > c.epsilon : *crit <= c.epsilon);
}

HaModeMonitor::HaModeMonitor(const HaControlMode& mode, std::vector<const HaControlSwitch*> switches, HaReadings entry)
    : mode_(&mode), entry_(std::move(entry)), switches_(std::move(switches)) {}

Result<HaModeMonitor> HaModeMonitor::enter(const HybridAutomaton& ha, const std::string& mode,
                                           const HaReadings& at_entry) {
  const HaControlMode* m = ha.findMode(mode);
  if (!m) return Result<HaModeMonitor>::fail("\"" + mode + "\" is not a mode of automaton \"" + ha.name + "\"");
  return Result<HaModeMonitor>::ok(HaModeMonitor(*m, ha.switchesFrom(mode), at_entry));
}

const Eigen::MatrixXd* HaModeMonitor::goalOf(const HaJumpCondition& c) const {
  if (c.controller.empty()) return &c.goal;
  const HaController* ctrl = mode_->findController(c.controller);
  return ctrl ? &ctrl->goal : nullptr;
}

std::string HaModeMonitor::measured(const HaControlSwitch& sw, const HaReadings& now) const {
  std::ostringstream os;
  os.precision(3);
  for (const HaJumpCondition& c : sw.conditions) {
    if (os.tellp() > 0) os << "; ";
    os << c.sensor_type << " " << toString(c.criterion) << " ";
    const Eigen::MatrixXd* goal = goalOf(c);
    auto v = c.goal_is_relative ? relativeSensorValue(c, entry_, now) : sensorValue(c, now);
    auto crit = goal && v ? criterionValue(c, *v, *goal) : Result<double>::fail("");
    if (!crit) {
      os << "(not evaluable)";
      continue;
    }
    os << *crit << (*crit > c.epsilon ? " > " : " <= ") << c.epsilon;
  }
  return os.str();
}

Result<const HaControlSwitch*> HaModeMonitor::firstActive(const HaReadings& now) const {
  using R = Result<const HaControlSwitch*>;
  for (const HaControlSwitch* s : switches_) {
    bool all = true;
    for (std::size_t k = 0; k < s->conditions.size() && all; ++k) {
      const HaJumpCondition& c = s->conditions[k];
      const Eigen::MatrixXd* goal = goalOf(c);
      if (!goal) {
        return R::fail("switch \"" + s->name + "\" condition " + std::to_string(k) + ": controller \"" +
                       c.controller + "\" is not in mode \"" + mode_->name + "\"");
      }
      auto holds = conditionHolds(c, *goal, entry_, now);
      if (!holds) {
        return R::fail("switch \"" + s->name + "\" condition " + std::to_string(k) + ": " + holds.error());
      }
      all = *holds;
    }
    if (all) return R::ok(s);
  }
  return R::ok(nullptr);
}

}  // namespace ece
