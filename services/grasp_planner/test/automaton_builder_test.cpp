#include "common/hybrid_automaton/evaluator.hpp"
#include "services/grasp_planner/bin_picking.hpp"
#include "services/grasp_planner/grasp_planner.hpp"
#include "services/grasp_planner/strategy_geometry.hpp"
#include "services/grasp_planner/test/test_graphs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <set>

namespace ece::grasp {
namespace {

using test::tableScene;
using test::WallSetup;

const HaController& controllerIn(const HybridAutomaton& ha, const std::string& mode, const std::string& role) {
  const HaControlMode* m = ha.findMode(mode);
  EXPECT_NE(m, nullptr) << mode;
  static const HaController none;
  if (!m) return none;
  for (const HaController& c : m->controllers) {
    if (c.attributes.count("role") && c.attributes.at("role") == role) return c;
  }
  ADD_FAILURE() << "no " << role << " controller in mode " << mode;
  return none;
}

const HaControlSwitch& switchNamed(const HybridAutomaton& ha, const std::string& name) {
  for (const HaControlSwitch& s : ha.switches) {
    if (s.name == name) return s;
  }
  ADD_FAILURE() << "no switch " << name;
  static const HaControlSwitch none;
  return none;
}

// The switch a Soma HA manager takes from `mode`, given the readings at mode entry and now
// ("" when none fires).
std::string fires(const HybridAutomaton& ha, const std::string& mode, const HaReadings& entry, const HaReadings& now) {
  auto m = HaModeMonitor::enter(ha, mode, entry);
  EXPECT_TRUE(m) << m.error();
  if (!m) return "?";
  auto s = m->firstActive(now);
  EXPECT_TRUE(s) << s.error();
  return s && *s ? (*s)->name : "";
}

bool holdsNow(const HaJumpCondition& c, const HaReadings& now) {
  auto r = conditionHolds(c, c.goal, now, now);
  EXPECT_TRUE(r) << r.error();
  return r && *r;
}

// A hand at pose X, still, with joint speeds zero.
HaReadings at(const Eigen::Matrix4d& X, double t = 0.0) {
  HaReadings r;
  r.time_s = t;
  r.ee_pose = X;
  r.joint_positions = Eigen::VectorXd::Zero(7);
  r.joint_velocities = Eigen::VectorXd::Zero(7);
  return r;
}

// The world-frame reaction force f on a hand at pose X, as the wrist sensor reports it.
HaReadings pushed(HaReadings r, const Eigen::Vector3d& f_W) {
  r.wrench.head<3>() = r.ee_pose.topLeftCorner<3, 3>().transpose() * f_W;
  return r;
}

Eigen::Matrix4d moved(Eigen::Matrix4d X, const Eigen::Vector3d& t_W) {
  X.topRightCorner<3, 1>() += t_W;
  return X;
}

// Where a slide controller moves the hand, in the world frame: its EE-frame displacement
// per second, scaled to the slide's distance, turned by the hand orientation R_WH.
Eigen::Vector3d slideWorld(const HaController& slide, const Eigen::Matrix3d& R_WH) {
  const Eigen::Vector3d per_s = slide.matrices.at("desired_displacement").topRightCorner(3, 1);
  return R_WH * per_s.normalized() * slide.parameters.at("desired_distance");
}

// Structure every generated automaton must have. The safety limits are the hardware
// config's, raised to what the strategy's own push reaches: sqrt(2) x 1.4 F_grasp in the
// L1 force, and that at 0.1 m in the L1 torque (17 N: 33.7 N, 3.37 N m).
void checkStructure(const HybridAutomaton& ha, HardwareConfig hw, bool heavy = false) {
  const double f_max = std::sqrt(2.0) * 1.4 * (heavy ? hw.strategy.heavy_grasp_force_n : hw.strategy.grasp_force_n);
  hw.safety.max_force_l1_n = std::max(hw.safety.max_force_l1_n, f_max);
  hw.safety.max_torque_l1_nm = std::max(hw.safety.max_torque_l1_nm, 0.1 * f_max);
  ASSERT_TRUE(validate(ha)) << validate(ha).error();
  ASSERT_NE(ha.findMode("safety_stop"), nullptr);
  EXPECT_TRUE(ha.switchesFrom("safety_stop").empty());
  EXPECT_TRUE(ha.findMode("safety_stop")->is_safe);
  for (const HaControlMode& m : ha.modes) {
    EXPECT_FALSE(m.controllers.empty()) << m.name;
    // Every parameter a Soma controller reads is written (it warns about each missing one).
    for (const HaController& c : m.controllers) {
      for (const char* key : {"kp", "kv", "v_max", "completion_times", "a_max"}) {
        EXPECT_TRUE(c.matrices.count(key)) << m.name << "/" << c.name << " has no " << key;
      }
      for (const char* key : {"reinterpolation", "priority"}) {
        EXPECT_TRUE(c.parameters.count(key)) << m.name << "/" << c.name << " has no " << key;
      }
      if (c.goal_is_relative && c.goal.rows() == 4) {
        EXPECT_TRUE(c.attributes.count("reference_frame")) << m.name << "/" << c.name;
      }
    }
    if (m.name == "safety_stop") continue;
    std::set<std::string> kinds;
    for (const HaControlSwitch* s : ha.switchesFrom(m.name)) {
      if (!s->is_safety) continue;
      EXPECT_EQ(s->target, "safety_stop");
      ASSERT_EQ(s->conditions.size(), 1u);
      const HaJumpCondition& c = s->conditions[0];
      EXPECT_TRUE(c.negate);
      kinds.insert(c.sensor_type + "/" + std::to_string(c.epsilon));
      // The limits fire where the hardware config says, and not before.
      HaReadings r = at(Eigen::Matrix4d::Identity());
      if (c.sensor_type == "ForceTorqueSensor" && c.epsilon == hw.safety.max_force_l1_n) {
        r.wrench << 20, -(c.epsilon - 20.5), 0, 5, 5, 5;  // L1 force 0.5 N below the limit; torques ignored here
        EXPECT_FALSE(holdsNow(c, r)) << s->name;
        r.wrench(2) = 1.0;  // 0.5 N above
        EXPECT_TRUE(holdsNow(c, r)) << s->name;
      }
      if (c.sensor_type == "ForceTorqueSensor" && c.epsilon == hw.safety.max_torque_l1_nm) {
        r.wrench << 100, 100, 100, c.epsilon / 2, -(c.epsilon / 2 - 0.1), 0;  // L1 torque 0.1 N m below
        EXPECT_FALSE(holdsNow(c, r)) << s->name;
        r.wrench(5) = 0.2;  // 0.1 N m above
        EXPECT_TRUE(holdsNow(c, r)) << s->name;
      }
      if (c.sensor_type == "JointVelocitySensor") {
        r.joint_velocities = Eigen::VectorXd::Constant(c.norm_weights.rows(), 2.9);
        r.joint_velocities(r.joint_velocities.size() - 1) = -3.9;
        EXPECT_FALSE(holdsNow(c, r)) << s->name;
        r.joint_velocities(r.joint_velocities.size() - 1) = 4.1;
        EXPECT_TRUE(holdsNow(c, r)) << s->name;
        r.joint_velocities(r.joint_velocities.size() - 1) = 0.0;
        r.joint_velocities(0) = -3.1;
        EXPECT_TRUE(holdsNow(c, r)) << s->name;
        ASSERT_EQ(static_cast<std::size_t>(c.norm_weights.rows()), hw.safety.max_joint_speed_rad_s.size());
        EXPECT_DOUBLE_EQ(c.norm_weights(0, 0), 1.0 / 3.0);                          // > 3 rad/s
        EXPECT_DOUBLE_EQ(c.norm_weights(c.norm_weights.rows() - 1, 0), 1.0 / 4.0);  // > 4 rad/s for the last joint
        EXPECT_EQ(c.criterion, JumpCriterion::kNormLInf);
      }
    }
    // joint speed, force L1 and torque L1 (the limits above) on every working mode.
    EXPECT_EQ(kinds, (std::set<std::string>{"ForceTorqueSensor/" + std::to_string(hw.safety.max_force_l1_n),
                                            "ForceTorqueSensor/" + std::to_string(hw.safety.max_torque_l1_nm),
                                            "JointVelocitySensor/" + std::to_string(1.0)}))
        << m.name;
  }
  // Following regular switches from the initial mode reaches "finished"; every mode is
  // reachable.
  std::set<std::string> seen{ha.initial_mode};
  std::vector<std::string> todo{ha.initial_mode};
  while (!todo.empty()) {
    const std::string m = todo.back();
    todo.pop_back();
    for (const HaControlSwitch* s : ha.switchesFrom(m)) {
      if (seen.insert(s->target).second) todo.push_back(s->target);
    }
  }
  EXPECT_TRUE(seen.count("finished"));
  EXPECT_EQ(seen.size(), ha.modes.size());
}

class Automaton : public ::testing::Test {
 protected:
  PlannerConfig config = test::defaultConfig();
  GraspPlanner planner{config};
  GraspRequest request;

  // The config with the cell's Panda (hand and TCP as deploy/cell/grasp_arm.yaml) at base_xyz.
  PlannerConfig withArm(const std::string& base_xyz, const std::string& yaw = "1.5707963267948966") const {
    auto hw = parseHardwareConfig("arm:\n  robot: {urdf: " + std::string(ECE_SHARED_DIR) +
                                  "/data/robots/panda/panda_arm_hand.urdf, base_xyz: " + base_xyz +
                                  ", base_rpy: [0, 0, " + yaw + "],\n"
                                  "          tcp_link: panda_hand, tcp_xyz: [0, 0, 0.1034], tcp_rpy: [0, -1.5707963267948966, 0]}\n"
                                  "  seed_rad: [0, -0.3, 0, -2.2, 0, 1.9, 0.785, 0.04, 0.04]\n");
    EXPECT_TRUE(hw) << hw.error();
    PlannerConfig c = config;
    c.hardware = *hw;
    return c;
  }
};

TEST_F(Automaton, WallGraspUsesTheSection613Parameters) {
  const EceGraph scene = tableScene(5, WallSetup::kBeside);
  const GraspPlanResult r = planner.plan(scene, request);
  ASSERT_TRUE(r.success) << r.error;
  const HybridAutomaton& ha = r.automaton;
  checkStructure(ha, config.hardware);
  std::vector<std::string> names;
  for (const HaControlMode& m : ha.modes) names.push_back(m.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"above", "approach", "descend", "slide", "grasp", "lift", "finished", "safety_stop"}));
  EXPECT_EQ(ha.initial_mode, "above");
  // First above the pre-approach pose by approach_above_m, then down to it.
  EXPECT_NEAR(controllerIn(ha, "above", "cartesian_move").goal(2, 3) - controllerIn(ha, "approach", "cartesian_move").goal(2, 3),
              0.20, 1e-9);

  // Approach: palm up, fingers towards the wall (+x), the tips down by theta = 15 deg (the ramp).
  const HaController& go = controllerIn(ha, "approach", "cartesian_move");
  const Eigen::Matrix3d R = go.goal.topLeftCorner(3, 3);
  EXPECT_NEAR(R.col(0).z(), -std::sin(15.0 * M_PI / 180.0), 1e-9);
  EXPECT_GT(R.col(2).z(), 0.9);  // palm up
  EXPECT_NEAR(R.col(0).x(), std::cos(15.0 * M_PI / 180.0), 1e-9);
  EXPECT_EQ(r.strategy.hand_yaw_deg, 0);
  controllerIn(ha, "approach", "hand_open");
  // The strategy's own standoff (the arm check's fall-back for a hand with no room in front
  // of a pile): 0 touches down at the target region's edge, standoff closer along the slide.
  GraspStrategy at_edge = r.strategy;
  at_edge.approach_standoff_m = 0.0;
  const HybridAutomaton edge = planner.toHybridAutomaton(scene, at_edge, request);
  const HaController& go_edge = controllerIn(edge, "approach", "cartesian_move");
  EXPECT_NEAR(go_edge.goal(0, 3) - go.goal(0, 3), config.hardware.strategy.approach_standoff_m, 1e-9);
  EXPECT_NEAR(go_edge.goal(1, 3), go.goal(1, 3), 1e-9);

  // Guarded descent until the table pushes back; slide at 0.1 m/s for 0.30 m; F_grasp = 17 N.
  const HaControlSwitch& contact = switchNamed(ha, "support_contact");
  EXPECT_EQ(contact.source, "descend");
  EXPECT_EQ(contact.target, "slide");
  EXPECT_DOUBLE_EQ(contact.conditions[0].goal(2, 0), config.hardware.strategy.contact_force_n);
  const HaController& sl = controllerIn(ha, "slide", "slide");
  EXPECT_DOUBLE_EQ(sl.matrices.at("v_max")(0, 0), 0.1);
  EXPECT_NEAR(sl.matrices.at("desired_displacement").topRightCorner(3, 1).norm(), 0.1, 1e-12);
  const Eigen::Vector3d slide_W = slideWorld(sl, R);
  EXPECT_NEAR(slide_W.x(), 0.30, 1e-9);  // along +x, into the wall
  EXPECT_NEAR(slide_W.y(), 0.0, 1e-9);
  EXPECT_NEAR(slide_W.z(), 0.0, 1e-9);
  // ForceHTransformController keeps 3 +- 1 N along the press direction (down, in EE).
  const Eigen::Vector3d press_H = sl.matrices.at("desired_force_dimension").topRows(3);
  EXPECT_NEAR((R * press_H).z(), -1.0, 1e-9);
  EXPECT_DOUBLE_EQ(sl.parameters.at("desired_min_force"), -4.0);
  EXPECT_DOUBLE_EQ(sl.parameters.at("desired_max_force"), -2.0);

  // The automaton run the way a Soma HA manager runs it, on the readings of a good grasp.
  const Eigen::Matrix4d X_pre = go.goal;
  EXPECT_EQ(fires(ha, "approach", at(Eigen::Matrix4d::Identity()), at(X_pre)), "pre_approach_reached");
  EXPECT_EQ(fires(ha, "approach", at(Eigen::Matrix4d::Identity()), at(moved(X_pre, {0.03, 0, 0}))), "");  // 3 cm off
  Eigen::Matrix4d X_turned = X_pre;
  X_turned.topLeftCorner<3, 3>() = R * Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_EQ(fires(ha, "approach", at(Eigen::Matrix4d::Identity()), at(X_turned)), "pre_approach_reached");
  const Eigen::Matrix4d X_touch = moved(X_pre, {0, 0, -0.1});
  const HaReadings biased = pushed(at(X_pre), {0.2, 0.0, 1.5});  // sensor bias when descending starts
  EXPECT_EQ(fires(ha, "descend", biased, pushed(at(X_touch), {0.2, 0.0, 5.0})), "");  // 3.5 N more: not yet
  EXPECT_EQ(fires(ha, "descend", biased, pushed(at(X_touch), {0.7, -0.5, 7.0})), "support_contact");
  EXPECT_EQ(fires(ha, "descend", biased, pushed(at(X_touch), {-0.7, 0.5, 7.0})), "support_contact");
  const HaReadings slide_start = pushed(at(X_touch, 3.0), {0, 0, 3.0});  // pressing with 3 N
  EXPECT_EQ(fires(ha, "slide", slide_start, pushed(at(moved(X_touch, {0.2, 0, 0}), 5.0), {-10, 1, 3})), "");
  EXPECT_EQ(fires(ha, "slide", slide_start, pushed(at(moved(X_touch, {0.2, 0, 0}), 5.0), {-17.5, 1, 3})),
            "grasp_force");  // the wall pushes back
  EXPECT_EQ(fires(ha, "slide", slide_start, pushed(at(moved(X_touch, {0.299, 0, 0}), 6.0), {-2, 0, 3})),
            "slide_distance");
  // Held at the wall by the robot-side guard, short of F_grasp along the motion: on after
  // 1.5 x the slide's 3 s + 2 s, not before.
  const HaReadings held = pushed(at(moved(X_touch, {0.2, 0, 0}), 9.0), {-12, 1, 12});
  EXPECT_EQ(fires(ha, "slide", slide_start, held), "");
  EXPECT_EQ(fires(ha, "slide", slide_start, at(held.ee_pose, 9.6)), "slide_timed_out");
  const HaReadings grasp_start = at(moved(X_touch, {0.2, 0, 0}), 10.0);
  EXPECT_EQ(fires(ha, "grasp", grasp_start, at(grasp_start.ee_pose, 11.5)), "");
  EXPECT_EQ(fires(ha, "grasp", grasp_start, at(grasp_start.ee_pose, 12.0)), "hand_closed");
  const HaReadings lift_start = at(grasp_start.ee_pose, 12.0);
  // Up, and back from the wall (+x) by the overshoot that the guard stopped the hand short of.
  const double back = config.hardware.strategy.wall_overshoot_m;
  EXPECT_EQ(fires(ha, "lift", lift_start, at(moved(lift_start.ee_pose, {-back, 0, 0.10}), 13.0)), "");
  EXPECT_EQ(fires(ha, "lift", lift_start, at(moved(lift_start.ee_pose, {0, 0, 0.15}), 13.5)), "");
  EXPECT_EQ(fires(ha, "lift", lift_start, at(moved(lift_start.ee_pose, {-back, 0, 0.15}), 13.5)), "lifted");
  // The lift leaves the wall and the support: not a guarded move (a robot-side guard would
  // hold it while the wall's friction rises with the first step).
  EXPECT_EQ(controllerIn(ha, "lift", "cartesian_move").goal_is_relative, true);
  HaReadings hit = pushed(at(X_touch), {30, 10, 0});  // 40 N: the safety switch
  EXPECT_EQ(fires(ha, "slide", slide_start, hit), "slide_force_limit");
  // Grasp: fingers close while the wrist rotates (Sec. 7.2.4), then a timed switch.
  controllerIn(ha, "grasp", "hand_close");
  const HaController& roll = controllerIn(ha, "grasp", "wrist_rotation");
  // The roll raises the fingertips (objects roll towards the palm), about the hand's y.
  const Eigen::Matrix3d R_roll = roll.goal.topLeftCorner<3, 3>();
  EXPECT_GT((R_roll * Eigen::Vector3d::UnitX()).z(), 0.2) << "the fingertips must rise, not dig into the support";
  EXPECT_NEAR((R_roll * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-9);
  EXPECT_EQ(switchNamed(ha, "hand_closed").conditions[0].sensor_type, "ClockSensor");
}

TEST_F(Automaton, HeavyObjectsGetFasterHandAndHigherForce) {
  request.object_type = "tennis_ball_180g";
  const GraspPlanResult r = planner.plan(tableScene(5, WallSetup::kBeside, "tennis_ball_180g"), request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_TRUE(r.strategy.heavy);
  checkStructure(r.automaton, config.hardware, true);
  EXPECT_DOUBLE_EQ(controllerIn(r.automaton, "slide", "slide").matrices.at("v_max")(0, 0), 0.25);
  EXPECT_NEAR(switchNamed(r.automaton, "grasp_force").conditions[0].goal(2, 0), 25.0, 1e-9);
  // The safety limit stays above the strategy's own 25 N push, seen in the tilted hand frame
  // (sqrt(2) x 1.4 x 25 N); light objects keep Soma's 35 N.
  EXPECT_NEAR(switchNamed(r.automaton, "slide_force_limit").conditions[0].epsilon, std::sqrt(2.0) * 1.4 * 25.0, 1e-9);
  const GraspPlanResult light = planner.plan(tableScene(5, WallSetup::kBeside), GraspRequest{});
  ASSERT_TRUE(light.success) << light.error;
  EXPECT_DOUBLE_EQ(switchNamed(light.automaton, "slide_force_limit").conditions[0].epsilon, 35.0);
  // The torque limit: that push 0.1 m from the TCP, above Soma's 2 N m for both.
  EXPECT_NEAR(switchNamed(r.automaton, "grasp_torque_limit").conditions[0].epsilon, 0.1 * std::sqrt(2.0) * 1.4 * 25.0,
              1e-9);
  EXPECT_NEAR(switchNamed(light.automaton, "grasp_torque_limit").conditions[0].epsilon,
              0.1 * std::sqrt(2.0) * 1.4 * 17.0, 1e-9);
}

TEST_F(Automaton, ConnectPileAddsPushAndRetreat) {
  const GraspPlanResult r = planner.plan(tableScene(5, WallSetup::kReachable), request);
  ASSERT_TRUE(r.success) << r.error;
  ASSERT_TRUE(r.strategy.usesConnectPile());
  checkStructure(r.automaton, config.hardware);
  std::vector<std::string> names;
  for (const HaControlMode& m : r.automaton.modes) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"above", "approach", "descend", "push_pile", "retreat", "slide", "grasp", "lift",
                                             "finished", "safety_stop"}));
  // Push from behind the pile (x = -0.13) to the wall at 0.45: 0.58 m + overshoot.
  const Eigen::Matrix3d R = controllerIn(r.automaton, "approach", "cartesian_move").goal.topLeftCorner(3, 3);
  EXPECT_NEAR(slideWorld(controllerIn(r.automaton, "push_pile", "slide"), R).x(), 0.58 + 0.02, 1e-9);
  const HaController& back_off = controllerIn(r.automaton, "retreat", "guarded_move");
  EXPECT_NEAR(back_off.goal(0, 3), -0.10, 1e-9);
  EXPECT_EQ(back_off.attributes.at("reference_frame"), "world");
  // The retreat converges on the relative goal, from wherever the push ended.
  const Eigen::Matrix4d X_end = moved(controllerIn(r.automaton, "approach", "cartesian_move").goal, {0.6, 0, -0.1});
  EXPECT_EQ(fires(r.automaton, "retreat", at(X_end), at(moved(X_end, {-0.10, 0, 0}))), "retreat_done");
  EXPECT_EQ(fires(r.automaton, "retreat", at(X_end), at(moved(X_end, {-0.05, 0, 0}))), "");
}

TEST_F(Automaton, PileAloneAndSurfaceAndBin) {
  const GraspPlanResult pile = planner.plan(tableScene(25, WallSetup::kNone), request);
  ASSERT_TRUE(pile.success);
  checkStructure(pile.automaton, config.hardware);
  EXPECT_EQ(pile.automaton.findMode("grasp")->controllers.size(), 1u);  // no wrist roll without a wall

  const GraspPlanResult surface = planner.plan(tableScene(1, WallSetup::kNone), request);
  ASSERT_TRUE(surface.success);
  ASSERT_EQ(surface.strategy.kind, StrategyKind::kSurface);
  checkStructure(surface.automaton, config.hardware);
  EXPECT_EQ(surface.automaton.findMode("slide"), nullptr);
  const Eigen::MatrixXd X = controllerIn(surface.automaton, "approach", "cartesian_move").goal;
  EXPECT_NEAR(X(2, 2), -1.0, 1e-9);  // palm down

  // In the bin theta is 30 deg (Sec. 6.2.3).
  const GraspPlanResult bin = planner.plan(makeBinPickingGraph(10), request);
  ASSERT_TRUE(bin.success) << bin.error;
  checkStructure(bin.automaton, config.hardware);
  const Eigen::MatrixXd B = controllerIn(bin.automaton, "approach", "cartesian_move").goal;
  EXPECT_NEAR(Eigen::Vector3d(B.block<3, 1>(0, 0)).z(), -std::sin(30.0 * M_PI / 180.0), 1e-9);
  // Corner C0 at (-0.3, -0.2): the hand slides along the bisector towards it, yaw 225 deg.
  EXPECT_EQ(bin.strategy.ec_node, "C0");
  EXPECT_EQ(bin.strategy.hand_yaw_deg, 225);
}

TEST_F(Automaton, AlphaBetaAndOrientationSet) {
  request.alpha_deg = 30;
  request.beta_deg = -10;
  const GraspPlanResult r = planner.plan(tableScene(5, WallSetup::kBeside), request);
  ASSERT_TRUE(r.success);
  EXPECT_EQ(r.strategy.hand_yaw_deg, 15);  // 30 - 10 = 20, snapped to the 15 deg grid of R
  // The orientation set rules: restrict the wall to 90 deg only.
  EceGraph g = tableScene(5, WallSetup::kBeside);
  g.nodes[2].orientations_deg = {90};
  request.alpha_deg = 0;
  request.beta_deg = 0;
  const GraspPlanResult snapped = planner.plan(g, request);
  ASSERT_TRUE(snapped.success);
  EXPECT_EQ(snapped.strategy.hand_yaw_deg, 90);
  const Eigen::Matrix3d R = controllerIn(snapped.automaton, "approach", "cartesian_move").goal.topLeftCorner(3, 3);
  EXPECT_NEAR(slideWorld(controllerIn(snapped.automaton, "slide", "slide"), R).y(), 0.30, 1e-9);  // now along +y
}

TEST_F(Automaton, HomeJointMoveWhenConfigured) {
  PlannerConfig c = config;
  c.hardware.home_joint_config_rad = {0, 0.7, 0, 1.57, 0, 0, 0};
  GraspPlanner p(c);
  const GraspPlanResult r = p.plan(tableScene(5, WallSetup::kBeside), request);
  ASSERT_TRUE(r.success);
  checkStructure(r.automaton, c.hardware);
  EXPECT_EQ(r.automaton.initial_mode, "home");
  EXPECT_EQ(controllerIn(r.automaton, "home", "joint_move").goal.rows(), 7);
}

TEST_F(Automaton, SomaXmlRoundTrip) {
  const GraspPlanResult r = planner.plan(tableScene(5, WallSetup::kReachable), request);
  ASSERT_TRUE(r.success);
  const std::string xml = toXml(r.automaton);
  EXPECT_NE(xml.find("<HybridAutomaton name=\"grasp_wall_P\" current_control_mode=\"above\">"), std::string::npos);
  EXPECT_NE(xml.find("<ControlSwitch name=\"push_pile_force_limit\" source=\"push_pile\" target=\"safety_stop\">"),
            std::string::npos);
  EXPECT_NE(xml.find("<ControlSet type=\"NakamuraControlSet\" name=\"safety_stop_set\" role=\"safety\""),
            std::string::npos);
  EXPECT_NE(xml.find("type=\"SoftHandController\""), std::string::npos);
  EXPECT_NE(xml.find("valve_times=\"[6,2]0,2;0,2;0,2;0,2;0,2;0,2\""), std::string::npos);
  const auto back = fromXml(xml);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(toXml(*back), xml);
  EXPECT_EQ(back->modes.size(), r.automaton.modes.size());
  EXPECT_EQ(back->switches.size(), r.automaton.switches.size());
  for (std::size_t i = 0; i < back->switches.size(); ++i) {
    EXPECT_EQ(back->switches[i].is_safety, r.automaton.switches[i].is_safety) << back->switches[i].name;
  }
}

// With an arm in the hardware config, strategies whose hand poses the arm cannot reach, or
// whose path takes the arm into a wall, are dropped with the pose or the link and the wall;
// the rest are kept, and the automaton takes the arm to the checked configuration first.
TEST_F(Automaton, StrategiesTheArmCannotReachAreDropped) {
  const EceGraph bin = makeBinPickingGraph(10);
  const GraspPlanResult far = GraspPlanner(withArm("[3.0, 0, 0]")).plan(bin, request);
  EXPECT_FALSE(far.success);
  ASSERT_FALSE(far.rejected.empty());
  EXPECT_NE(far.rejected.front().find("(the above pose)"), std::string::npos) << far.rejected.front();
  EXPECT_EQ(far.rejected.front().rfind("MoveHand(free,S) MoveHand(S,C0) GraspObject(P,C0): the arm cannot reach (", 0), 0u)
      << far.rejected.front();

  // Beside the -y wall the arm reaches over it, but the corner grasps of P (in the -x, -y
  // corner, next to the robot) take the wrist into the walls.
  const GraspPlanResult beside = GraspPlanner(withArm("[0, -0.4, 0]")).plan(bin, request);
  bool hit_wall = false;
  for (const std::string& why : beside.rejected) {
    if (why.rfind("MoveHand(free,S) MoveHand(S,C0) GraspObject(P,C0): ", 0) == 0) {
      hit_wall = why.find(" hits W") != std::string::npos || why.find(" mm of W") != std::string::npos;
      EXPECT_TRUE(hit_wall) << why;
    }
  }
  EXPECT_TRUE(hit_wall);

  // Facing the pile from +x: the wall grasp is kept (the corner grasps bring the hand's back
  // into the side walls); its automaton goes home, then by a joint move to the configuration
  // the check found.
  const PlannerConfig near_cfg = withArm("[0.5, -0.1, 0]", "3.141592653589793");
  const GraspPlanner near(near_cfg);
  const GraspPlanResult r = near.plan(bin, request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.strategy.ec_node, "W0");
  ASSERT_EQ(r.strategy.arm_q.size(), 9u);
  const auto again = near.armCheck(bin, r.strategy, request);
  ASSERT_TRUE(again) << again.error();
  EXPECT_EQ(*again, r.strategy.arm_q);  // deterministic
  EXPECT_EQ(r.automaton.initial_mode, "home");
  const HaController& above = controllerIn(r.automaton, "above", "joint_move");
  ASSERT_EQ(above.goal.rows(), 7);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(above.goal(i, 0), r.strategy.arm_q[static_cast<std::size_t>(i)]);
  EXPECT_EQ(controllerIn(r.automaton, "home", "joint_move").goal(3, 0), -2.2);
  // The slide is a guarded move that the wall stops: the arm is checked as far as the wall,
  // not to the slide's target (1 m past it here, out of the arm's reach).
  PlannerConfig long_slide = near_cfg;
  long_slide.hardware.strategy.slide_distance_m = 1.0;
  const GraspPlanResult to_wall = GraspPlanner(long_slide).plan(bin, request);
  ASSERT_TRUE(to_wall.success) << to_wall.error;
  EXPECT_EQ(to_wall.strategy.ec_node, "W0");
  EXPECT_NEAR(switchNamed(to_wall.automaton, "slide_distance").conditions[0].epsilon, 1.0, 0.01);  // the target
  // A path the motion planner found round an obstacle (GraspStrategy::arm_path): one joint
  // move per waypoint between home and the first pose, in order.
  GraspStrategy detour = r.strategy;
  detour.arm_path = {std::vector<double>(9, 0.1), std::vector<double>(9, 0.2)};
  const HybridAutomaton via = near.toHybridAutomaton(bin, detour, request);
  checkStructure(via, near_cfg.hardware);
  EXPECT_EQ(switchNamed(via, "home_reached").target, "via_1");
  EXPECT_EQ(switchNamed(via, "via_1_reached").target, "via_2");
  EXPECT_EQ(switchNamed(via, "via_2_reached").target, "above");
  EXPECT_EQ(controllerIn(via, "via_1", "joint_move").goal, Eigen::MatrixXd::Constant(7, 1, 0.1));
  EXPECT_EQ(controllerIn(via, "via_2", "joint_move").goal, Eigen::MatrixXd::Constant(7, 1, 0.2));
  // The cell's arm file (the grasp planner's arm: key) replaces the hardware file's section.
  const std::string dir = test::configDir();
  const auto cell = loadPlannerConfig(dir + "/grasp_model.yaml", dir + "/hardware.yaml",
                                      std::string(ECE_SOURCE_DIR) + "/deploy/cell/grasp_arm.yaml");
  ASSERT_TRUE(cell) << cell.error();
  ASSERT_TRUE(cell->hardware.arm.robot);
  EXPECT_EQ(cell->hardware.arm.robot->model.dof(), 9);
  EXPECT_EQ(cell->hardware.arm.ik_attempts, 16);
  // ... and its strategy: keys override the hardware file's (the Panda needs a steeper ramp).
  EXPECT_EQ(cell->hardware.strategy.finger_slope_bin_deg, 60.0);
  EXPECT_EQ(cell->hardware.strategy.finger_slope_deg, config.hardware.strategy.finger_slope_deg);
  const std::string bad = testing::TempDir() + "/arm_bad_section.yaml";
  std::ofstream(bad) << "arm: {}\nstrategy: {finger_slope_bin_deg: 45}\nsafety: {max_force_l1_n: 1}\n";
  EXPECT_EQ(loadPlannerConfig(dir + "/grasp_model.yaml", dir + "/hardware.yaml", bad).error(),
            bad + ": unknown section 'safety' (an arm file has arm: and strategy:)");
  EXPECT_EQ(loadPlannerConfig(dir + "/grasp_model.yaml", dir + "/hardware.yaml", dir + "/grasp_model.yaml").error(),
            dir + "/grasp_model.yaml: expected a map with an arm: section");
  EXPECT_EQ(parseHardwareConfig("arm: {robot: {urdf: nope.urdf, tcp_link: a}}", "hw.yaml").error().rfind(
                "hw.yaml: arm.robot.urdf: cannot read URDF file", 0),
            0u);
}

// A pile along the wall W0 but pushed into its corner with W1: the Panda's hand does not fit
// in front of the pile's centre, so the wall grasp touches down beside it, towards the bin's
// centre and within the pile's width, and the automaton goes there.
TEST_F(Automaton, AHandThatDoesNotFitAtThePilesCentreTouchesDownBesideIt) {
  EceGraph bin = makeBinPickingGraph(10);
  EceNode& pile = bin.nodes[*bin.find("P")];
  pile.X_WN.translation() = Eigen::Vector3d(-0.25, 0.12, 0.03);
  pile.hand_region.X_WB.translation() = pile.X_WN.translation();
  pile.hand_region.half_extents_m = Eigen::Vector3d(0.05, 0.08, 0.03);
  const PlannerConfig c = withArm("[0.5, -0.1, 0]", "3.141592653589793");
  const GraspPlanner p(c);
  const GraspPlanResult r = p.plan(bin, request);
  ASSERT_TRUE(r.success) << r.error;
  const GraspStrategy* wall = nullptr;
  for (const GraspStrategy& g : r.candidates) {
    if (g.kind == StrategyKind::kWall && g.ec_node == "W0" && g.target_node == "P" && !g.usesConnectPile()) wall = &g;
  }
  ASSERT_NE(wall, nullptr) << "the wall grasp of P with W0 was dropped";
  // At the centre the hand meets W1 ...
  GraspStrategy centre = *wall;
  centre.lateral_offset_m = 0.0;
  centre.approach_standoff_m = -1.0;
  const auto at_centre = p.armCheck(bin, centre, request);
  ASSERT_FALSE(at_centre);
  EXPECT_NE(at_centre.error().find("W1"), std::string::npos) << at_centre.error();
  // It was tried from the home, the configuration of the one strategy that passed before
  // (the planner remembers the last 8) and 15 random starts; a fresh planner has no memory.
  ASSERT_EQ(r.candidates.size(), 1u);
  EXPECT_NE(at_centre.error().find("(and from 16 other IK starts)"), std::string::npos) << at_centre.error();
  EXPECT_NE(GraspPlanner(c).armCheck(bin, centre, request).error().find("(and from 15 other IK starts)"),
            std::string::npos);
  // ... beside it, towards -y (the bin's centre), within the pile's half-width, it does not.
  EXPECT_TRUE(p.armCheck(bin, *wall, request));
  const HybridAutomaton ha = p.toHybridAutomaton(bin, *wall, request);
  const double y_touch = controllerIn(ha, "approach", "cartesian_move").goal(1, 3);
  EXPECT_LT(y_touch, 0.12 - 0.03) << wall->lateral_offset_m;
  EXPECT_GT(y_touch, 0.12 - 0.08 - 1e-6) << wall->lateral_offset_m;

  // Goods are obstacles on the way to the first hand pose: an object standing where the hand
  // would be there drops the strategy (from every IK start; the reason is the home's).
  EceGraph crowded = bin;
  EceNode box;
  box.id = "O";
  box.kind = EcKind::kObject;
  box.X_WN.translation() = computeGeometry(bin, *wall, request, c.hardware).p_pre_W;
  box.hand_region.X_WB.translation() = box.X_WN.translation();
  box.hand_region.half_extents_m = Eigen::Vector3d(0.03, 0.03, 0.03);
  crowded.nodes.push_back(box);
  EXPECT_TRUE(GraspPlanner(c).armCheck(bin, *wall, request));
  EXPECT_FALSE(GraspPlanner(c).armCheck(crowded, *wall, request));
}

TEST_F(Automaton, HandTypeAndSafeModeFromTheHardwareConfig) {
  PlannerConfig c = config;
  c.hardware.controllers.hand = "SimpleRBOHandController";
  c.hardware.safety.safe_mode = SafeMode::kGravityCompensation;
  GraspPlanner p(c);
  const GraspPlanResult r = p.plan(tableScene(5, WallSetup::kBeside), request);
  ASSERT_TRUE(r.success) << r.error;
  ASSERT_TRUE(validate(r.automaton)) << validate(r.automaton).error();
  const HaController& close = controllerIn(r.automaton, "grasp", "hand_close");
  EXPECT_EQ(close.type, "SimpleRBOHandController");
  EXPECT_EQ(close.goal, Eigen::MatrixXd::Constant(1, 1, 1.0));
  EXPECT_EQ(controllerIn(r.automaton, "approach", "hand_open").goal, Eigen::MatrixXd::Constant(1, 1, 0.0));
  const HaControlMode* safe = r.automaton.findMode("safety_stop");
  ASSERT_NE(safe, nullptr);
  EXPECT_TRUE(safe->is_safe);
  EXPECT_EQ(safe->control_set_type, "rxControlSet");  // Soma's gravity compensation
  EXPECT_TRUE(safe->controllers.empty());

  // Gains come from the config.
  c.hardware.gains.joint_kp = {1, 2, 3, 4, 5, 6, 7};
  c.hardware.home_joint_config_rad = {0, 0.7, 0, 1.57, 0, 0, 0};
  GraspPlanner q(c);
  const GraspPlanResult h = q.plan(tableScene(5, WallSetup::kBeside), request);
  ASSERT_TRUE(h.success);
  EXPECT_EQ(controllerIn(h.automaton, "home", "joint_move").matrices.at("kp"),
            (Eigen::MatrixXd(7, 1) << 1, 2, 3, 4, 5, 6, 7).finished());
}

}  // namespace
}  // namespace ece::grasp
