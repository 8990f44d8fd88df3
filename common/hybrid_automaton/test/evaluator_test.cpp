// The meaning of jump conditions, stated as the cases a Soma HA manager (tu-rbo's
// hybrid-automaton-library, JumpCondition::isActive) decides; each expectation is what that
// library computes for the same file and sensor readings.
#include "common/hybrid_automaton/evaluator.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace ece {
namespace {

Eigen::Matrix4d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.topLeftCorner<3, 3>() = R;
  X.topRightCorner<3, 1>() = p;
  return X;
}

Eigen::Matrix<double, 6, 1> wrench(double fx, double fy, double fz, double mx = 0, double my = 0, double mz = 0) {
  return (Eigen::Matrix<double, 6, 1>() << fx, fy, fz, mx, my, mz).finished();
}

bool holds(const HaJumpCondition& c, const Eigen::MatrixXd& goal, const HaReadings& entry, const HaReadings& now) {
  const Result<bool> r = conditionHolds(c, goal, entry, now);
  EXPECT_TRUE(r) << r.error();
  return r && *r;
}

HaJumpCondition poseConvergence(const Eigen::Vector2d& weights) {
  HaJumpCondition c;
  c.sensor_type = "FramePoseSensor";
  c.sensor_frame = "EE";
  c.sensor_reference_frame = "world";
  c.criterion = JumpCriterion::kNormTransform;
  c.norm_weights = weights;
  c.epsilon = 0.005;
  return c;
}

const Eigen::Matrix4d kGoal = pose(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 0, 1)).toRotationMatrix(),
                                   Eigen::Vector3d(0.4, -0.1, 0.35));

TEST(Evaluator, NormTransformWeightsAreRotationThenTranslation) {
  HaReadings off;  // 3 cm from the goal, same orientation
  off.ee_pose = kGoal;
  off.ee_pose(0, 3) += 0.03;
  HaReadings turned;  // at the goal, rotated by 0.02 rad
  turned.ee_pose = kGoal;
  turned.ee_pose.topLeftCorner<3, 3>() =
      kGoal.topLeftCorner<3, 3>() * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()).toRotationMatrix();

  const HaJumpCondition ours = poseConvergence({0.1, 1.0});  // 0.1 * angle + 1 * distance
  EXPECT_FALSE(holds(ours, kGoal, off, off));                // 0.03 > 0.005
  EXPECT_TRUE(holds(ours, kGoal, turned, turned));           // 0.002 <= 0.005
  EXPECT_NEAR(*criterionValue(ours, off.ee_pose, kGoal), 0.03, 1e-12);
  EXPECT_NEAR(*criterionValue(ours, turned.ee_pose, kGoal), 0.002, 1e-12);

  // [1, 0.1] (meant as translation, rotation) fires 3 cm away and not at the goal.
  const HaJumpCondition swapped = poseConvergence({1.0, 0.1});
  EXPECT_TRUE(holds(swapped, kGoal, off, off));
  EXPECT_FALSE(holds(swapped, kGoal, turned, turned));

  // Weights that are not 2x1 become the library's [0.1, 1].
  HaJumpCondition defaulted = poseConvergence({0.1, 1.0});
  defaulted.norm_weights = Eigen::MatrixXd();
  EXPECT_NEAR(*criterionValue(defaulted, off.ee_pose, kGoal), 0.03, 1e-12);
}

// A contact condition in the style of our old files: THRESH_UPPER_BOUND with the contact
// direction u as the weights (meant as the projection u . F > u . goal).
HaJumpCondition projectionStyleContact(const Eigen::Vector3d& u, double f) {
  HaJumpCondition c;
  c.sensor_type = "ForceTorqueSensor";
  c.sensor_frame = "world";
  c.criterion = JumpCriterion::kThreshUpperBound;
  c.goal = wrench(u.x() * f, u.y() * f, u.z() * f);
  c.norm_weights = wrench(u.x(), u.y(), u.z());
  return c;
}

// SoMa's style, which the grasp planner writes: the direction in the sensor's frame (its z
// axis), a one-hot weight on that component, the value relative to mode entry.
HaJumpCondition framedContact(const Eigen::Vector3d& u, double f) {
  HaJumpCondition c;
  c.sensor_type = "ForceTorqueSensor";
  c.sensor_frame = "world";
  Eigen::Matrix3d R;
  R.col(2) = u.normalized();
  R.col(0) = R.col(2).unitOrthogonal();
  R.col(1) = R.col(2).cross(R.col(0));
  c.sensor_transform = pose(R, Eigen::Vector3d::Zero());
  c.criterion = JumpCriterion::kThreshUpperBound;
  c.goal = wrench(0, 0, f);
  c.norm_weights = wrench(0, 0, 1);
  c.goal_is_relative = true;
  return c;
}

TEST(Evaluator, ThresholdsArePerComponentNotAProjection) {
  const Eigen::Vector3d u = Eigen::Vector3d(0.01, -0.01, 0.9999).normalized();  // a support's normal
  HaReadings idle;
  HaReadings straight, noise_a, noise_b;
  straight.wrench = wrench(0, 0, 20);
  noise_a.wrench = wrench(0.5, -0.5, 20);
  noise_b.wrench = wrench(-0.5, 0.5, 20);

  const HaJumpCondition old = projectionStyleContact(u, 5.0);
  EXPECT_FALSE(holds(old, old.goal, idle, straight));  // 0.01 * (0.05 - 0) > 0
  EXPECT_TRUE(holds(old, old.goal, idle, noise_a));    // the sign of sideways noise decides
  EXPECT_FALSE(holds(old, old.goal, idle, noise_b));

  const HaJumpCondition soma = framedContact(u, 5.0);
  EXPECT_TRUE(holds(soma, soma.goal, idle, straight));
  EXPECT_TRUE(holds(soma, soma.goal, idle, noise_a));
  EXPECT_TRUE(holds(soma, soma.goal, idle, noise_b));
  HaReadings light;
  light.wrench = wrench(3, -3, 4.5);  // 4.5 N along the normal: not yet
  EXPECT_FALSE(holds(soma, soma.goal, idle, light));

  HaJumpCondition below = soma;  // THRESH_LOWER_BOUND: every weighted component at most its goal
  below.criterion = JumpCriterion::kThreshLowerBound;
  EXPECT_TRUE(holds(below, below.goal, idle, light));
  EXPECT_FALSE(holds(below, below.goal, idle, straight));
}

TEST(Evaluator, ForceConditionsRelativeToModeEntry) {
  const HaJumpCondition contact = framedContact(Eigen::Vector3d::UnitZ(), 5.0);
  HaReadings entry;  // a 3 N bias when the mode starts (the sensor is zeroed there)
  entry.wrench = wrench(0, 0, 3);
  HaReadings now;
  now.wrench = wrench(0, 0, 7);
  EXPECT_FALSE(holds(contact, contact.goal, entry, now));  // 4 N more than at entry
  now.wrench = wrench(0, 0, 8.5);
  EXPECT_TRUE(holds(contact, contact.goal, entry, now));
  HaJumpCondition raw = contact;
  raw.goal_is_relative = false;
  now.wrench = wrench(0, 0, 7);
  EXPECT_TRUE(holds(raw, raw.goal, entry, now));  // the raw reading already exceeds 5 N
}

TEST(Evaluator, ForceTorqueFramesFollowTheLibrary) {
  // A palm-down hand: EE z points down. The support pushes up (+z world) = -z in EE.
  HaReadings r;
  r.ee_pose = pose(Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix(), Eigen::Vector3d(0.3, 0, 0.2));
  r.wrench = wrench(0, 0, -20);
  HaJumpCondition c;
  c.sensor_type = "ForceTorqueSensor";
  c.sensor_frame = "world";
  const Eigen::MatrixXd world = *sensorValue(c, r);
  EXPECT_NEAR(world(2, 0), 20.0, 1e-9);
  c.sensor_frame = "EE";
  EXPECT_NEAR((*sensorValue(c, r))(2, 0), -20.0, 1e-9);
  c.sensor_frame = "";  // the library's default is EE
  EXPECT_NEAR((*sensorValue(c, r))(2, 0), -20.0, 1e-9);

  // A `frame` with a translation p shifts the moment by -p x f, as transformWrench does.
  HaReadings push;
  push.wrench = wrench(1, 0, 0);
  c.sensor_transform = pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.1));
  const Eigen::MatrixXd shifted = *sensorValue(c, push);
  EXPECT_NEAR(shifted(4, 0), -0.1, 1e-12);
  EXPECT_NEAR(shifted(0, 0), 1.0, 1e-12);
}

// The lift: a relative controller goal [I, (0, 0, 0.15)] in reference frame world, reached
// from a rotated hand away from the origin.
TEST(Evaluator, RelativeGoalsNeedGoalIsRelativeAndTheirReferenceFrame) {
  const Eigen::Matrix4d lift = pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0.15));
  HaReadings entry;
  entry.ee_pose = pose(Eigen::AngleAxisd(0.9, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix(),
                       Eigen::Vector3d(0.5, 0.2, 0.3));
  HaReadings lifted = entry;
  lifted.ee_pose(2, 3) += 0.15;

  HaJumpCondition c = poseConvergence({0.1, 1.0});
  c.goal_is_relative = true;
  EXPECT_TRUE(holds(c, lift, entry, lifted));   // X X_entry^-1 = [I, 0.15 z]
  EXPECT_FALSE(holds(c, lift, entry, entry));   // not lifted yet
  c.sensor_reference_frame = "EE";              // X_entry^-1 X: the lift seen from the tilted hand
  EXPECT_FALSE(holds(c, lift, entry, lifted));
  c.sensor_reference_frame = "";                // the library's default is EE too
  EXPECT_FALSE(holds(c, lift, entry, lifted));

  c.sensor_reference_frame = "world";
  c.goal_is_relative = false;                   // compares the pose with the raw relative goal
  EXPECT_FALSE(holds(c, lift, entry, lifted));  // false after the full lift...
  HaReadings at_origin;
  at_origin.ee_pose = lift;                     // ...true near the world origin
  EXPECT_TRUE(holds(c, lift, at_origin, at_origin));
}

TEST(Evaluator, DisplacementClockJointsAndNegate) {
  HaJumpCondition moved;  // the slide's length trigger: moved more than 0.295 m
  moved.sensor_type = "FrameDisplacementSensor";
  moved.sensor_frame = "EE";
  moved.criterion = JumpCriterion::kNormL2;
  moved.goal = Eigen::Vector3d::Zero();
  moved.goal_is_relative = true;
  moved.epsilon = 0.295;
  moved.negate = true;
  HaReadings entry;
  entry.ee_pose = pose(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix(), Eigen::Vector3d(1, 2, 0.1));
  HaReadings now = entry;
  now.ee_pose.topRightCorner<3, 1>() += Eigen::Vector3d(0.2, -0.2, 0.0);  // 0.283 m
  EXPECT_FALSE(holds(moved, moved.goal, entry, now));
  now.ee_pose.topRightCorner<3, 1>() += Eigen::Vector3d(0.01, -0.01, 0.0);  // 0.297 m
  EXPECT_TRUE(holds(moved, moved.goal, entry, now));

  HaJumpCondition clock;  // hand_closed: 2 s after the mode started
  clock.sensor_type = "ClockSensor";
  clock.criterion = JumpCriterion::kThreshUpperBound;
  clock.goal = Eigen::MatrixXd::Constant(1, 1, 2.0);
  clock.goal_is_relative = true;
  HaReadings t0, t1;
  t0.time_s = 10.0;
  t1.time_s = 11.9;
  EXPECT_FALSE(holds(clock, clock.goal, t0, t1));
  t1.time_s = 12.0;
  EXPECT_TRUE(holds(clock, clock.goal, t0, t1));

  HaJumpCondition speed;  // safety: any |qdot_i| / limit_i > 1
  speed.sensor_type = "JointVelocitySensor";
  speed.criterion = JumpCriterion::kNormLInf;
  speed.goal = Eigen::Vector3d::Zero();
  speed.norm_weights = Eigen::Vector3d(1.0 / 3.0, 1.0 / 3.0, 1.0 / 4.0);
  speed.epsilon = 1.0;
  speed.negate = true;
  HaReadings q;
  q.joint_velocities = Eigen::Vector3d(2.9, -2.9, 3.9);
  EXPECT_FALSE(holds(speed, speed.goal, q, q));
  q.joint_velocities = Eigen::Vector3d(0, -3.1, 0);
  EXPECT_TRUE(holds(speed, speed.goal, q, q));
  q.joint_velocities = Eigen::Vector3d(0, 0, 4.1);
  EXPECT_TRUE(holds(speed, speed.goal, q, q));

  HaJumpCondition force;  // safety: |F|_1 > 35 N, torques masked out
  force.sensor_type = "ForceTorqueSensor";
  force.criterion = JumpCriterion::kNormL1;
  force.goal = Eigen::VectorXd::Zero(6);
  force.norm_weights = wrench(1, 1, 1, 0, 0, 0);
  force.epsilon = 35;
  force.negate = true;
  HaReadings f;
  f.wrench = wrench(10, -10, 10, 5, 5, 5);
  EXPECT_FALSE(holds(force, force.goal, f, f));
  f.wrench = wrench(20, -10, 10);
  EXPECT_TRUE(holds(force, force.goal, f, f));
}

HybridAutomaton twoExits() {
  HybridAutomaton ha;
  ha.name = "two_exits";
  ha.initial_mode = "a";
  HaControlMode a;
  a.name = "a";
  HaController move;
  move.name = "move";
  move.type = "InterpolatedHTransformController";
  move.goal = kGoal;
  a.controllers.push_back(move);
  HaControlMode b;
  b.name = "b";
  HaControlMode c;
  c.name = "c";
  ha.modes = {a, b, c};
  HaControlSwitch timeout;
  timeout.name = "timeout";
  timeout.source = "a";
  timeout.target = "b";
  HaJumpCondition clock;
  clock.sensor_type = "ClockSensor";
  clock.criterion = JumpCriterion::kThreshUpperBound;
  clock.goal = Eigen::MatrixXd::Constant(1, 1, 1.0);
  clock.goal_is_relative = true;
  timeout.conditions.push_back(clock);
  HaControlSwitch reached;
  reached.name = "reached";
  reached.source = "a";
  reached.target = "c";
  HaJumpCondition conv = poseConvergence({0.1, 1.0});
  conv.controller = "move";
  reached.conditions.push_back(conv);
  ha.switches = {timeout, reached};
  return ha;
}

TEST(ModeMonitor, FirstActiveSwitchInDeclarationOrderWithTheControllersGoal) {
  const HybridAutomaton ha = twoExits();
  HaReadings entry;
  entry.time_s = 5.0;
  auto m = HaModeMonitor::enter(ha, "a", entry);
  ASSERT_TRUE(m) << m.error();
  HaReadings now = entry;
  now.time_s = 5.5;
  EXPECT_EQ(*m->firstActive(now), nullptr);
  now.ee_pose = kGoal;  // the controller's goal is reached
  ASSERT_NE(*m->firstActive(now), nullptr);
  EXPECT_EQ((*m->firstActive(now))->name, "reached");
  now.time_s = 6.0;  // both hold: the first declared wins, as in HybridAutomaton::step
  EXPECT_EQ((*m->firstActive(now))->name, "timeout");
}

TEST(ModeMonitor, ErrorsNameTheSwitchAndTheProblem) {
  HybridAutomaton ha = twoExits();
  EXPECT_EQ(HaModeMonitor::enter(ha, "z", HaReadings()).error(), "\"z\" is not a mode of automaton \"two_exits\"");
  ha.switches[0].conditions[0].goal = Eigen::Vector2d(1, 2);
  auto m = HaModeMonitor::enter(ha, "a", HaReadings());
  ASSERT_TRUE(m);
  EXPECT_EQ(m->firstActive(HaReadings()).error(),
            "switch \"timeout\" condition 0: ClockSensor value is 1x1 but the goal is 2x1");

  HaJumpCondition c;
  c.sensor_type = "AcousticSensor";
  c.goal = Eigen::MatrixXd::Constant(1, 1, 1.0);
  EXPECT_NE(conditionHolds(c, c.goal, HaReadings(), HaReadings()).error().find("sensor type \"AcousticSensor\" cannot"),
            std::string::npos);
  c.sensor_type = "FramePoseSensor";
  c.sensor_frame = "camera";
  EXPECT_EQ(sensorValue(c, HaReadings()).error(), "FramePoseSensor: no pose of frame \"camera\" in the readings");
  c.sensor_type = "JointVelocitySensor";
  c.criterion = JumpCriterion::kNormL1;
  c.norm_weights = Eigen::Vector2d(1, 1);
  HaReadings q;
  q.joint_velocities = Eigen::Vector3d::Zero();
  EXPECT_EQ(conditionHolds(c, Eigen::Vector3d::Zero(), q, q).error(),
            "NORM_L1 norm_weights are 2x1 but the JointVelocitySensor value is 3x1");
  c.norm_weights = Eigen::MatrixXd();
  EXPECT_EQ(*conditionHolds(c, Eigen::MatrixXd(), q, q), false);  // no goal yet: never holds
}

}  // namespace
}  // namespace ece
