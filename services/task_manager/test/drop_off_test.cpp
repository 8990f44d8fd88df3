// The drop-off automata validate and mean what they should: their switches fire, as a Soma
// HA manager computes it (common/hybrid_automaton/evaluator.hpp), on the expected readings.
#include "services/task_manager/drop_off.hpp"
#include "common/hybrid_automaton/evaluator.hpp"
#include "services/task_manager/task_config.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

namespace ece::task {
namespace {

HaReadings at(const Eigen::Matrix4d& X, double t = 0.0) {
  HaReadings r;
  r.time_s = t;
  r.ee_pose = X;
  r.joint_positions = Eigen::VectorXd::Zero(7);
  r.joint_velocities = Eigen::VectorXd::Zero(7);
  return r;
}

Eigen::Matrix4d moved(Eigen::Matrix4d X, const Eigen::Vector3d& t_W) {
  X.topRightCorner<3, 1>() += t_W;
  return X;
}

// The switch taken from `mode` given the readings at entry and now ("" when none fires).
std::string fires(const HybridAutomaton& ha, const std::string& mode, const HaReadings& entry, const HaReadings& now) {
  auto m = HaModeMonitor::enter(ha, mode, entry);
  EXPECT_TRUE(m) << m.error();
  if (!m) return "?";
  auto s = m->firstActive(now);
  EXPECT_TRUE(s) << s.error();
  return s && *s ? (*s)->name : "";
}

const HaController& only(const HybridAutomaton& ha, const std::string& mode) {
  const HaControlMode* m = ha.findMode(mode);
  EXPECT_TRUE(m && m->controllers.size() == 1) << mode;
  static const HaController none;
  return m && !m->controllers.empty() ? m->controllers[0] : none;
}

std::vector<std::string> modeNames(const HybridAutomaton& ha) {
  std::vector<std::string> out;
  for (const HaControlMode& m : ha.modes) out.push_back(m.name);
  return out;
}

TEST(DropOff, TheToteAndBinAutomataValidateAndHaveTheirModes) {
  const TaskConfig cfg;
  for (const DropOffPlace& place : {cfg.tote, cfg.bin}) {
    const HybridAutomaton ha = buildDropOffAutomaton(cfg.drop_off, place);
    ASSERT_TRUE(validate(ha)) << validate(ha).error();
    EXPECT_EQ(ha.name, "drop_off_" + place.name);
    EXPECT_EQ(ha.initial_mode, "raise");
    EXPECT_EQ(modeNames(ha), (std::vector<std::string>{"raise", "home", "move_above", "open_hand", "return", "finished",
                                                       "safety_stop"}));
    EXPECT_TRUE(ha.findMode("safety_stop")->is_safe);
    EXPECT_TRUE(ha.switchesFrom("safety_stop").empty());
    // Only safety switches leave the final hold.
    for (const HaControlSwitch* s : ha.switchesFrom("finished")) EXPECT_TRUE(s->is_safety) << s->name;
    // The XML a Soma manager reads comes back the same.
    auto back = fromXml(toXml(ha));
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(toXml(*back), toXml(ha));
  }
  // The raise also ends after 3x its nominal time (at the edge of reach it may not converge).
  const HybridAutomaton tote = buildDropOffAutomaton(cfg.drop_off, cfg.tote);
  std::vector<std::string> from_raise;
  for (const HaControlSwitch* s : tote.switchesFrom("raise"))
    if (!s->is_safety) from_raise.push_back(s->name + "->" + s->target);
  EXPECT_EQ(from_raise, (std::vector<std::string>{"raised->home", "raise_timed_out->home"}));
  // Through the arm's home by joint moves, before the place and after it.
  const HybridAutomaton ha = buildDropOffAutomaton(cfg.drop_off, cfg.tote);
  for (const char* mode : {"home", "return"}) {
    ASSERT_NE(ha.findMode(mode), nullptr) << mode;
    const HaController& go = ha.findMode(mode)->controllers.at(0);
    EXPECT_EQ(go.attributes.at("role"), "joint_move");
    EXPECT_EQ(go.goal, soma::columnOf(cfg.drop_off.home_joint_config_rad));
    EXPECT_FALSE(go.goal_is_relative);
  }
  DropOffParams no_home = cfg.drop_off;
  no_home.home_joint_config_rad.clear();
  EXPECT_EQ(modeNames(buildDropOffAutomaton(no_home, cfg.tote)),
            (std::vector<std::string>{"raise", "move_above", "open_hand", "finished", "safety_stop"}));
  DropOffParams short_home = cfg.drop_off;
  short_home.home_joint_config_rad = {0, 0, 0};
  EXPECT_EQ(validate(short_home).error(),
            "drop_off.home_joint_config_rad has 3 values, the arm 7 joints (hardware.safety.max_joint_speed_rad_s)");
}

TEST(DropOff, ControllersAreTheGraspPlannersClassesAndRoles) {
  const TaskConfig cfg;
  const HybridAutomaton ha = buildDropOffAutomaton(cfg.drop_off, cfg.tote);
  const HaController& up = only(ha, "raise");
  EXPECT_EQ(up.type, "InterpolatedHTransformController");
  EXPECT_EQ(up.attributes.at("role"), "cartesian_move");  // leaves contact: not guarded
  EXPECT_EQ(up.attributes.at("reference_frame"), "world");
  EXPECT_TRUE(up.goal_is_relative);
  const HaController& move = only(ha, "move_above");
  EXPECT_EQ(move.type, "InterpolatedHTransformController");
  EXPECT_EQ(move.attributes.at("role"), "cartesian_move");
  EXPECT_EQ(move.attributes.at("reference_frame"), "world");
  EXPECT_FALSE(move.goal_is_relative);
  EXPECT_TRUE(move.goal.isApprox(cfg.tote.X_W_EE));
  const HaController& open = only(ha, "open_hand");
  EXPECT_EQ(open.type, "SoftHandController");
  EXPECT_EQ(open.attributes.at("role"), "hand_open");
  ASSERT_EQ(open.goal.rows(), 6);
  ASSERT_EQ(open.goal.cols(), 2);
  for (Eigen::Index i = 0; i < 6; ++i) {
    EXPECT_EQ(open.goal(i, 0), -1.0);
    EXPECT_EQ(open.goal(i, 1), 0.0);
    EXPECT_EQ(open.matrices.at("valve_times")(i, 1), cfg.drop_off.hand_open_time_s);
  }
  const HaController& hold = only(ha, "finished");
  EXPECT_EQ(hold.attributes.at("role"), "hold");
  EXPECT_EQ(hold.goal.rows(), 7);
  // Every parameter a Soma controller reads is written.
  for (const HaControlMode& m : ha.modes) {
    for (const HaController& c : m.controllers) {
      for (const char* key : {"kp", "kv", "v_max", "completion_times", "a_max"}) {
        EXPECT_TRUE(c.matrices.count(key)) << m.name << "/" << c.name << " has no " << key;
      }
      EXPECT_TRUE(c.parameters.count("priority")) << c.name;
    }
  }
}

TEST(DropOff, SwitchesFireOnTheExpectedReadings) {
  const TaskConfig cfg;
  const HybridAutomaton ha = buildDropOffAutomaton(cfg.drop_off, cfg.bin);
  // Lifted out of a grasp somewhere in the bin, palm up and tilted.
  Eigen::Matrix4d X_grasp = Eigen::Matrix4d::Identity();
  X_grasp.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitY()).toRotationMatrix();
  X_grasp.topRightCorner<3, 1>() = Eigen::Vector3d(-0.2, -0.1, 0.2);
  const HaReadings entry = at(X_grasp, 10.0);
  EXPECT_EQ(fires(ha, "raise", entry, at(X_grasp, 11.0)), "");
  EXPECT_EQ(fires(ha, "raise", entry, at(moved(X_grasp, {0, 0, 0.05}), 11.0)), "");
  EXPECT_EQ(fires(ha, "raise", entry, at(moved(X_grasp, {0, 0, cfg.drop_off.raise_m}), 12.0)), "raised");

  EXPECT_EQ(fires(ha, "move_above", entry, at(moved(X_grasp, {0, 0, 0.1}), 13.0)), "");
  EXPECT_EQ(fires(ha, "move_above", entry, at(moved(cfg.bin.X_W_EE, {0.02, 0, 0}), 14.0)), "");
  EXPECT_EQ(fires(ha, "move_above", entry, at(moved(cfg.bin.X_W_EE, {0.002, 0, 0}), 14.0)), "above_reached");

  const HaReadings above = at(cfg.bin.X_W_EE, 20.0);
  EXPECT_EQ(fires(ha, "open_hand", above, at(cfg.bin.X_W_EE, 20.0 + cfg.drop_off.hand_open_time_s - 0.01)), "");
  EXPECT_EQ(fires(ha, "open_hand", above, at(cfg.bin.X_W_EE, 20.0 + cfg.drop_off.hand_open_time_s)), "hand_opened");
  EXPECT_EQ(fires(ha, "finished", above, at(cfg.bin.X_W_EE, 1000.0)), "");

  // The safety switches of every working mode, at the grasp planner's limits, on the way
  // (away from every goal, so that no regular exit comes first).
  const HaReadings mid = at(moved(cfg.bin.X_W_EE, {0.1, 0, 0}), 20.0);
  for (const std::string mode : {"raise", "move_above", "open_hand", "finished"}) {
    HaReadings r = mid;
    r.wrench << 20, -15.5, 0, 0, 0, 0;  // 35.5 N L1
    EXPECT_EQ(fires(ha, mode, mid, r), mode + "_force_limit");
    r = mid;
    r.wrench << 0, 0, 0, 1.0, -1.1, 0;  // 2.1 N m
    EXPECT_EQ(fires(ha, mode, mid, r), mode + "_torque_limit");
    r = mid;
    r.joint_velocities(6) = 4.1;
    EXPECT_EQ(fires(ha, mode, mid, r), mode + "_joint_speed_limit");
  }
  // Just below every limit (34.5 N, 1.5 N m, 3.9 rad/s on the last joint): nothing fires.
  HaReadings r = mid;
  r.joint_velocities(6) = 3.9;
  r.wrench << 20, -14.5, 0, 0.5, 0.5, 0.5;
  for (const std::string mode : {"raise", "move_above", "open_hand", "finished"})
    EXPECT_EQ(fires(ha, mode, mid, r), "");
}

TEST(DropOff, VariantsValidate) {
  TaskConfig cfg;
  cfg.drop_off.raise_m = 0.0;
  cfg.drop_off.hardware.controllers.hand = "SimpleRBOHandController";
  cfg.drop_off.hardware.safety.safe_mode = SafeMode::kGravityCompensation;
  const HybridAutomaton ha = buildDropOffAutomaton(cfg.drop_off, cfg.tote);
  ASSERT_TRUE(validate(ha)) << validate(ha).error();
  EXPECT_EQ(ha.initial_mode, "home");  // no raise: straight to the home move
  EXPECT_EQ(only(ha, "open_hand").goal, (Eigen::MatrixXd(1, 1) << 0.0).finished());
  EXPECT_EQ(ha.findMode("safety_stop")->control_set_type, "rxControlSet");
  EXPECT_TRUE(ha.findMode("safety_stop")->controllers.empty());
}

TEST(DropOff, TheRetreatRaisesAndGoesHomeWithTheHandAsItIs) {
  TaskConfig cfg;
  const HybridAutomaton ha = buildRetreatAutomaton(cfg.drop_off);
  ASSERT_TRUE(validate(ha)) << validate(ha).error();
  EXPECT_EQ(ha.name, "retreat");
  EXPECT_EQ(modeNames(ha), (std::vector<std::string>{"raise", "home", "finished", "safety_stop"}));
  const Eigen::Matrix4d X = cfg.bin.X_W_EE;
  EXPECT_EQ(fires(ha, "raise", at(X), at(moved(X, Eigen::Vector3d(0, 0, cfg.drop_off.raise_m)))), "raised");
  EXPECT_EQ(only(ha, "home").goal, soma::columnOf(cfg.drop_off.home_joint_config_rad));
  for (const HaControlMode& m : ha.modes)
    for (const HaController& c : m.controllers) EXPECT_EQ(c.attributes.at("role").rfind("hand", 0), std::string::npos) << m.name;
  // Without a raise, only the home move; with neither, nothing but the final hold.
  cfg.drop_off.raise_m = 0.0;
  EXPECT_EQ(modeNames(buildRetreatAutomaton(cfg.drop_off)), (std::vector<std::string>{"home", "finished", "safety_stop"}));
  cfg.drop_off.home_joint_config_rad.clear();
  const HybridAutomaton none = buildRetreatAutomaton(cfg.drop_off);
  EXPECT_TRUE(validate(none)) << validate(none).error();
  EXPECT_EQ(none.initial_mode, "finished");
}

TEST(DropOff, BadParametersNameTheKey) {
  DropOffParams p;
  p.hand_open_time_s = 0.0;
  EXPECT_EQ(validate(p).error(), "drop_off.hand_open_time_s must be > 0");
  p = {};
  p.hardware.controllers.hand = "Gripper";
  EXPECT_NE(validate(p).error().find("hardware.controllers.hand \"Gripper\""), std::string::npos);
  p = {};
  p.hardware.gains.joint_kp = {1, 2};
  EXPECT_EQ(validate(p).error(),
            "hardware.gains.joint_kp has 2 values but hardware.safety.max_joint_speed_rad_s has 7 joints");
  p = {};
  p.hardware.safety.max_joint_speed_rad_s[3] = -1;
  EXPECT_EQ(validate(p).error(), "hardware.safety.max_joint_speed_rad_s[3] must be > 0");
  DropOffPlace bad{"tote_pose", Eigen::Matrix4d::Identity()};
  bad.X_W_EE(0, 0) = 2.0;
  EXPECT_EQ(validate(bad).error(), "drop_off.tote_pose pose: the rotation is not a rotation");
}

}  // namespace
}  // namespace ece::task
