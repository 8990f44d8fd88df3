#include "common/hybrid_automaton/soma_conventions.hpp"

#include "common/core/yaml.hpp"

#include <gtest/gtest.h>

namespace ece::soma {
namespace {

std::string readError(const std::string& text, const std::string& prefix) {
  Conventions c;
  try {
    readSections(YAML::Load(text), prefix, &c.controllers, &c.gains, &c.safety);
  } catch (const Error& e) {
    return e.what();
  }
  return "(accepted)";
}

TEST(SomaConventions, ReadsTheSectionsAndKeepsDefaults) {
  Conventions c;
  readSections(YAML::Load("controllers: {hand: SimpleRBOHandController}\n"
                          "gains: {joint_priority: 2}\n"
                          "safety: {safe_mode: gravity_compensation, max_force_l1_n: 20}"),
               "", &c.controllers, &c.gains, &c.safety);
  EXPECT_EQ(c.controllers.hand, "SimpleRBOHandController");
  EXPECT_EQ(c.controllers.hold, "InterpolatedJointController");
  EXPECT_EQ(c.gains.joint_priority, 2.0);
  EXPECT_EQ(c.gains.joint_kp.size(), 7u);
  EXPECT_EQ(c.safety.safe_mode, SafeMode::kGravityCompensation);
  EXPECT_EQ(c.safety.max_force_l1_n, 20.0);
  EXPECT_TRUE(validate(c, KeyPaths::under("")));
}

TEST(SomaConventions, ReadErrorsNameTheKeyUnderThePrefix) {
  EXPECT_EQ(readError("safety: {safe_mode: float}", "hardware"),
            "hardware.safety.safe_mode: \"float\" is not hold or gravity_compensation");
  EXPECT_EQ(readError("safety: {safe_mode: float}", ""),
            "safety.safe_mode: \"float\" is not hold or gravity_compensation");
  EXPECT_EQ(readError("gains: [1]", "hardware"), "hardware.gains: expected a map");
  EXPECT_EQ(readError("gains: {joint_kp: fast}", ""), "gains.joint_kp: expected a list of numbers, got 'fast'");
}

TEST(SomaConventions, ValidateNamesTheKey) {
  const KeyPaths hw = KeyPaths::under("hardware");
  Conventions c;
  c.gains.joint_kv[3] = -1;
  EXPECT_EQ(validate(c, hw).error(), "hardware.gains.joint_kv[3] must be >= 0");
  c = {};
  c.gains.cartesian_kp = {1};
  EXPECT_EQ(validate(c, KeyPaths::under("")).error(), "gains.cartesian_kp must have 6 values (x, y, z, roll, pitch, yaw)");
  c = {};
  c.controllers.hand_valves = 0;
  EXPECT_EQ(validate(c, hw).error(), "hardware.controllers.hand_valves must be in [1, 64]");
  c = {};
  c.convergence_epsilon = 0;
  EXPECT_EQ(validate(c, KeyPaths{"", "frame", "strategy.rotation", "strategy.eps"}).error(),
            "strategy.eps must be > 0");
  c = {};
  c.operational_frame.clear();
  EXPECT_EQ(validate(c, hw).error(), "hardware.operational_frame is empty");
}

TEST(SomaConventions, WriterControllersAndConditions) {
  Conventions conv;
  conv.controllers.hand_valves = 2;
  const Writer w(conv);
  const HaController close = w.hand("close", true, 1.5);
  EXPECT_EQ(close.type, "SoftHandController");
  EXPECT_EQ(close.goal, (Eigen::MatrixXd(2, 2) << 1, 0, 1, 0).finished());
  EXPECT_EQ(close.matrices.at("valve_times"), (Eigen::MatrixXd(2, 2) << 0, 1.5, 0, 1.5).finished());
  EXPECT_EQ(close.attributes.at("role"), "hand_close");

  const HaController up = w.guardedMove("up", "X", Eigen::Vector3d(0, 0, 0.1), 0.2);
  EXPECT_TRUE(up.goal_is_relative);
  EXPECT_EQ(up.goal(2, 3), 0.1);
  EXPECT_EQ(up.matrices.at("v_max"), (Eigen::MatrixXd(2, 1) << 0.2, 0.5).finished());
  const HaJumpCondition done = w.converged(up);
  EXPECT_EQ(done.sensor_type, "FramePoseSensor");
  EXPECT_EQ(done.sensor_reference_frame, "world");
  EXPECT_EQ(done.epsilon, 0.005);
  EXPECT_TRUE(done.goal_is_relative);

  const HaController stop = w.hold("stop");
  EXPECT_EQ(stop.goal.rows(), 7);
  EXPECT_EQ(stop.parameters.at("priority"), 0.0);
}

TEST(SomaConventions, FinishAddsThreeSafetySwitchesPerModeAndTheSafeMode) {
  Conventions conv;
  const Writer w(conv);
  const HaController move = w.cartesianMove("go", Eigen::Matrix4d::Identity(), 0.1);
  HybridAutomaton ha;
  ha.name = "t";
  w.finish(ha, {{w.mode("a", {move}), {{"reached", "b", w.converged(move)}}}, {w.mode("b", {w.hold("h")}), {}}});
  ASSERT_TRUE(validate(ha)) << validate(ha).error();
  EXPECT_EQ(ha.initial_mode, "a");
  ASSERT_EQ(ha.switches.size(), 7u);
  EXPECT_EQ(ha.switches[0].name, "reached");
  EXPECT_EQ(ha.switches[1].name, "a_joint_speed_limit");
  EXPECT_TRUE(ha.switches[1].is_safety);
  EXPECT_EQ(ha.switches[3].name, "a_torque_limit");
  const HaControlMode* safe = ha.findMode("safety_stop");
  ASSERT_NE(safe, nullptr);
  EXPECT_TRUE(safe->is_safe);
  EXPECT_EQ(safe->control_set_type, "NakamuraControlSet");
  EXPECT_EQ(safe->control_set_matrices.count("js_kp"), 1u);
  ASSERT_EQ(safe->controllers.size(), 1u);

  conv.safety.safe_mode = SafeMode::kGravityCompensation;
  HybridAutomaton gc;
  gc.name = "g";
  Writer(conv).finish(gc, {{w.mode("a", {move}), {}}});
  EXPECT_EQ(gc.findMode("safety_stop")->control_set_type, "rxControlSet");
  EXPECT_TRUE(gc.findMode("safety_stop")->controllers.empty());
}

}  // namespace
}  // namespace ece::soma
