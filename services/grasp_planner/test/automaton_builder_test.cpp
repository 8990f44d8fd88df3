#include "services/grasp_planner/bin_picking.hpp"
#include "services/grasp_planner/grasp_planner.hpp"
#include "services/grasp_planner/test/test_graphs.hpp"

#include <gtest/gtest.h>

#include <cmath>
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

// Structure every generated automaton must have.
void checkStructure(const HybridAutomaton& ha, const HardwareConfig& hw) {
  ASSERT_TRUE(validate(ha)) << validate(ha).error();
  ASSERT_NE(ha.findMode("safety_stop"), nullptr);
  EXPECT_TRUE(ha.switchesFrom("safety_stop").empty());
  for (const HaControlMode& m : ha.modes) {
    EXPECT_FALSE(m.controllers.empty()) << m.name;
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
      if (c.sensor_type == "ForceTorqueSensor" && c.epsilon == hw.safety.max_force_l1_n) {
        Eigen::VectorXd w = Eigen::VectorXd::Zero(6);
        w << 20, -14.5, 0, 5, 5, 5;  // L1 force 34.5 N; torques ignored here
        EXPECT_EQ(conditionHolds(c, w, c.goal), false) << s->name;
        w(2) = 1.0;  // 35.5 N
        EXPECT_EQ(conditionHolds(c, w, c.goal), true) << s->name;
      }
      if (c.sensor_type == "ForceTorqueSensor" && c.epsilon == hw.safety.max_torque_l1_nm) {
        Eigen::VectorXd w = Eigen::VectorXd::Zero(6);
        w << 100, 100, 100, 1.0, -0.9, 0;
        EXPECT_EQ(conditionHolds(c, w, c.goal), false) << s->name;
        w(5) = 0.2;
        EXPECT_EQ(conditionHolds(c, w, c.goal), true) << s->name;
      }
      if (c.sensor_type == "JointVelocitySensor") {
        Eigen::VectorXd qd = Eigen::VectorXd::Constant(c.norm_weights.rows(), 2.9);
        qd(qd.size() - 1) = -3.9;
        EXPECT_EQ(conditionHolds(c, qd, c.goal), false) << s->name;
        qd(qd.size() - 1) = 4.1;
        EXPECT_EQ(conditionHolds(c, qd, c.goal), true) << s->name;
        qd(qd.size() - 1) = 0.0;
        qd(0) = -3.1;
        EXPECT_EQ(conditionHolds(c, qd, c.goal), true) << s->name;
        ASSERT_EQ(static_cast<std::size_t>(c.norm_weights.rows()), hw.safety.max_joint_speed_rad_s.size());
        EXPECT_DOUBLE_EQ(c.norm_weights(0, 0), 1.0 / 3.0);                          // > 3 rad/s
        EXPECT_DOUBLE_EQ(c.norm_weights(c.norm_weights.rows() - 1, 0), 1.0 / 4.0);  // > 4 rad/s for the last joint
        EXPECT_EQ(c.criterion, JumpCriterion::kNormLInf);
      }
    }
    // joint speed, force L1 > 35 N, torque L1 > 2 Nm on every working mode.
    EXPECT_EQ(kinds, (std::set<std::string>{"ForceTorqueSensor/" + std::to_string(35.0),
                                            "ForceTorqueSensor/" + std::to_string(2.0),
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
};

TEST_F(Automaton, WallGraspUsesTheSection613Parameters) {
  const GraspPlanResult r = planner.plan(tableScene(5, WallSetup::kBeside), request);
  ASSERT_TRUE(r.success) << r.error;
  const HybridAutomaton& ha = r.automaton;
  checkStructure(ha, config.hardware);
  std::vector<std::string> names;
  for (const HaControlMode& m : ha.modes) names.push_back(m.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"approach", "descend", "slide", "grasp", "lift", "finished", "safety_stop"}));
  EXPECT_EQ(ha.initial_mode, "approach");

  // Approach: palm up, fingers towards the wall (+x) and tilted up by theta = 15 deg.
  const HaController& go = controllerIn(ha, "approach", "cartesian_move");
  const Eigen::Matrix3d R = go.goal.topLeftCorner(3, 3);
  EXPECT_NEAR(R.col(0).z(), std::sin(15.0 * M_PI / 180.0), 1e-9);
  EXPECT_NEAR(R.col(0).x(), std::cos(15.0 * M_PI / 180.0), 1e-9);
  EXPECT_EQ(r.strategy.hand_yaw_deg, 0);
  controllerIn(ha, "approach", "hand_open");

  // Guarded descent until the table pushes back; slide at 0.1 m/s for 0.30 m; F_grasp = 17 N.
  const HaControlSwitch& contact = switchNamed(ha, "support_contact");
  EXPECT_EQ(contact.source, "descend");
  EXPECT_EQ(contact.target, "slide");
  EXPECT_DOUBLE_EQ(contact.conditions[0].goal(2, 0), config.hardware.strategy.contact_force_n);
  const HaController& sl = controllerIn(ha, "slide", "slide");
  EXPECT_DOUBLE_EQ(sl.matrices.at("v_max")(0, 0), 0.1);
  EXPECT_TRUE(sl.goal_is_relative);
  EXPECT_NEAR(sl.goal(0, 3), 0.30, 1e-9);  // along +x, into the wall
  EXPECT_NEAR(sl.goal(1, 3), 0.0, 1e-9);
  const HaControlSwitch& grasp_force = switchNamed(ha, "grasp_force");
  EXPECT_EQ(grasp_force.conditions[0].criterion, JumpCriterion::kThreshUpperBound);
  EXPECT_NEAR(grasp_force.conditions[0].goal(0, 0), -17.0, 1e-9);  // reaction against the motion
  Eigen::VectorXd reaction = Eigen::VectorXd::Zero(6);
  reaction << -16.0, 3.0, 8.0, 0, 0, 0;  // the wall pushes back with 16 N: keep sliding
  EXPECT_EQ(conditionHolds(grasp_force.conditions[0], reaction, grasp_force.conditions[0].goal), false);
  reaction(0) = -17.5;
  EXPECT_EQ(conditionHolds(grasp_force.conditions[0], reaction, grasp_force.conditions[0].goal), true);
  EXPECT_EQ(switchNamed(ha, "slide_distance").conditions[0].controller, "slide_into_pile");
  // Grasp: fingers close while the wrist rotates (Sec. 7.2.4), then a timed switch.
  controllerIn(ha, "grasp", "hand_close");
  controllerIn(ha, "grasp", "wrist_rotation");
  EXPECT_EQ(switchNamed(ha, "hand_closed").conditions[0].sensor_type, "ClockSensor");
}

TEST_F(Automaton, HeavyObjectsGetFasterHandAndHigherForce) {
  request.object_type = "tennis_ball_180g";
  const GraspPlanResult r = planner.plan(tableScene(5, WallSetup::kBeside, "tennis_ball_180g"), request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_TRUE(r.strategy.heavy);
  checkStructure(r.automaton, config.hardware);
  EXPECT_DOUBLE_EQ(controllerIn(r.automaton, "slide", "slide").matrices.at("v_max")(0, 0), 0.25);
  EXPECT_NEAR(switchNamed(r.automaton, "grasp_force").conditions[0].goal(0, 0), -25.0, 1e-9);
}

TEST_F(Automaton, ConnectPileAddsPushAndRetreat) {
  const GraspPlanResult r = planner.plan(tableScene(5, WallSetup::kReachable), request);
  ASSERT_TRUE(r.success) << r.error;
  ASSERT_TRUE(r.strategy.usesConnectPile());
  checkStructure(r.automaton, config.hardware);
  std::vector<std::string> names;
  for (const HaControlMode& m : r.automaton.modes) names.push_back(m.name);
  EXPECT_EQ(names, (std::vector<std::string>{"approach", "descend", "push_pile", "retreat", "slide", "grasp", "lift",
                                             "finished", "safety_stop"}));
  // Push from behind the pile (x = -0.13) to the wall at 0.45: 0.58 m + overshoot.
  EXPECT_NEAR(controllerIn(r.automaton, "push_pile", "slide").goal(0, 3), 0.58 + 0.02, 1e-9);
  EXPECT_NEAR(controllerIn(r.automaton, "retreat", "guarded_move").goal(0, 3), -0.10, 1e-9);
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
  EXPECT_NEAR(Eigen::Vector3d(B.block<3, 1>(0, 0)).z(), std::sin(30.0 * M_PI / 180.0), 1e-9);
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
  EXPECT_NEAR(controllerIn(snapped.automaton, "slide", "slide").goal(1, 3), 0.30, 1e-9);  // now along +y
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
  EXPECT_NE(xml.find("<HybridAutomaton name=\"grasp_wall_P\" current_control_mode=\"approach\">"), std::string::npos);
  EXPECT_NE(
      xml.find(
          "<ControlSwitch name=\"push_pile_force_limit\" source=\"push_pile\" target=\"safety_stop\" is_safety=\"1\">"),
      std::string::npos);
  const auto back = fromXml(xml);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(toXml(*back), xml);
  EXPECT_EQ(back->modes.size(), r.automaton.modes.size());
  EXPECT_EQ(back->switches.size(), r.automaton.switches.size());
}

}  // namespace
}  // namespace ece::grasp
