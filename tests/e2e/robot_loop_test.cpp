// The robot interface end to end: the simulator process (one vendor) and the contingency
// executor process (the other vendor), written independently against the README's "Robot
// interface", run a hybrid automaton together over DDS. What it proves: joint states and
// wrenches flow, both sides mean the same TCP pose (same robot: section), Cartesian set-points
// are tracked through the simulator's IK, and the simulated floor contact fires a SoMa-style
// force condition evaluated by the shared evaluator.
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"
#include "tests/support/child_process.hpp"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <filesystem>

namespace ece {
namespace {

using namespace std::chrono_literals;

Eigen::Matrix4d pose(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.topLeftCorner<3, 3>() = R;
  X.topRightCorner<3, 1>() = p;
  return X;
}

HaController controller(const std::string& name, const std::string& type, const std::string& role) {
  HaController c;
  c.name = name;
  c.type = type;
  c.attributes["role"] = role;
  c.attributes["operational_frame"] = "EE";
  c.attributes["reference_frame"] = "world";
  c.matrices["v_max"] = Eigen::Vector2d(0.15, 0.5);
  return c;
}

// Over the bin's centre with the fingers down, then down until the floor pushes back 4 N
// (GoDown's surface threshold), then hold. A force above 35 N anywhere is a safety stop.
HybridAutomaton goDown() {
  HybridAutomaton ha;
  ha.name = "go_down";
  ha.initial_mode = "above";
  Eigen::Matrix3d fingers_down;
  fingers_down.col(0) = -Eigen::Vector3d::UnitZ();
  fingers_down.col(1) = Eigen::Vector3d::UnitY();
  fingers_down.col(2) = Eigen::Vector3d::UnitX();
  HaControlMode above;
  above.name = "above";
  HaController move = controller("go_above", "InterpolatedHTransformController", "cartesian_move");
  move.goal = pose(fingers_down, Eigen::Vector3d(0.0, 0.0, 0.30));
  above.controllers.push_back(move);
  HaControlMode down;
  down.name = "down";
  HaController descend = controller("descend", "InterpolatedHTransformController", "guarded_move");
  descend.goal = pose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -0.40));
  descend.goal_is_relative = true;
  down.controllers.push_back(descend);
  HaControlMode hold;
  hold.name = "touching";
  HaController stay = controller("stay", "InterpolatedJointController", "hold");
  stay.goal = Eigen::VectorXd::Zero(7);
  stay.goal_is_relative = true;
  hold.controllers.push_back(stay);
  HaControlMode safe;
  safe.name = "safety_stop";
  safe.is_safe = true;
  ha.modes = {above, down, hold, safe};

  HaControlSwitch reached{"above_reached", "above", "down", {}, false};
  HaJumpCondition conv;
  conv.sensor_type = "FramePoseSensor";
  conv.sensor_frame = "EE";
  conv.sensor_reference_frame = "world";
  conv.criterion = JumpCriterion::kNormTransform;
  conv.controller = "go_above";
  conv.norm_weights = Eigen::Vector2d(0.1, 1.0);
  conv.epsilon = 0.005;
  reached.conditions.push_back(conv);
  HaControlSwitch contact{"floor_contact", "down", "touching", {}, false};
  HaJumpCondition f;
  f.sensor_type = "ForceTorqueSensor";
  f.sensor_frame = "world";
  f.sensor_transform = Eigen::Matrix4d::Identity();  // z: up, the floor's normal
  f.criterion = JumpCriterion::kThreshUpperBound;
  f.goal = (Eigen::VectorXd(6) << 0, 0, 4, 0, 0, 0).finished();
  f.norm_weights = (Eigen::VectorXd(6) << 0, 0, 1, 0, 0, 0).finished();
  f.goal_is_relative = true;
  contact.conditions.push_back(f);
  ha.switches = {reached, contact};
  for (const char* mode : {"above", "down"}) {
    HaControlSwitch limit{std::string(mode) + "_force_limit", mode, "safety_stop", {}, true};
    HaJumpCondition l1;
    l1.sensor_type = "ForceTorqueSensor";
    l1.sensor_frame = "EE";
    l1.criterion = JumpCriterion::kNormL1;
    l1.goal = Eigen::VectorXd::Zero(6);
    l1.norm_weights = (Eigen::VectorXd(6) << 1, 1, 1, 0, 0, 0).finished();
    l1.epsilon = 35;
    l1.negate = true;
    limit.conditions.push_back(l1);
    ha.switches.push_back(limit);
  }
  return ha;
}

TEST(RobotLoop, ExecutorRunsAnAutomatonOnTheSimulator) {
  const int domain = 231;
  const auto dir = std::filesystem::path(testing::TempDir()) / "robot_loop";
  std::filesystem::create_directories(dir);
  test::ChildProcess sim(ECE_SIMULATOR_BIN, {"--domain", std::to_string(domain)}, {}, (dir / "simulator.log").string());
  test::ChildProcess exec(ECE_EXECUTOR_BIN, {"--domain", std::to_string(domain)}, {}, (dir / "executor.log").string());
  ASSERT_TRUE(sim.started());
  ASSERT_TRUE(exec.started());

  bus::ParticipantOptions options;
  options.name = "robot_loop_test";
  options.domain_id = domain;
  auto p = bus::createParticipant(options);
  bus::Client<msg::ExecuteRequest, msg::ExecuteResult> executor(*p, bus::topics::kExecuteRequest,
                                                                bus::topics::kExecuteReply, "robot_loop_test");
  ASSERT_TRUE(executor.waitForServer(20s)) << exec.output();
  // The simulator is up once its joint states flow (the executor refuses a run before that).
  bus::Subscriber<msg::JointState> joints(*p, bus::topics::kJointStates);
  ASSERT_TRUE(joints.takeFor(20s)) << sim.output();
  std::this_thread::sleep_for(1s);  // and the executor has had time to hear them too
  msg::ExecuteRequest req;
  req.plan_id("go_down");
  const HybridAutomaton ha = goDown();
  ASSERT_TRUE(validate(ha)) << validate(ha).error();
  req.automaton(convert::toMsg(ha));
  req.time_limit_s(40);
  std::string error;
  std::optional<msg::ExecuteResult> r;
  for (int i = 0; i < 5 && !r; ++i) {  // the executor may not have heard the robot yet
    r = executor.call(req, 50s, &error);
    if (r && !r->success() && r->error().find("the robot was not moved") != std::string::npos) {
      r.reset();
      std::this_thread::sleep_for(1s);
    }
  }
  ASSERT_TRUE(r) << error << "\n" << exec.output() << "\n" << sim.output();
  EXPECT_TRUE(r->success()) << r->error() << "\n" << exec.output();
  EXPECT_EQ(r->final_mode(), "touching");
  EXPECT_EQ(r->modes(), (std::vector<std::string>{"above", "down", "touching"}));
}

}  // namespace
}  // namespace ece
