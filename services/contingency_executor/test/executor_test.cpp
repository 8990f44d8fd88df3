// The executor against the in-process fake robot on a simulated clock: the grasp planner's
// corner grasp (as the Soma library wrote it back) runs to "finished", contact ends the
// descent and the wall the slide, a force spike stops the robot in the same cycle, sensor
// silence and the time limit stop it, approach policies branch on contact observations,
// and bad plans are refused before the robot moves.
#include "services/contingency_executor/executor.hpp"
#include "fake_robot.hpp"

#include "common/core/file.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <map>
#include <memory>
#include <set>

namespace {

using namespace ece;
using namespace ece::executor;
using ece::executor::test::FakeRobot;
using ece::executor::test::solveIk;

const std::string kSourceDir = ECE_SOURCE_DIR;
const std::string kFixture = kSourceDir + "/common/hybrid_automaton/test/data/soma_writeback_corner_grasp.xml";
constexpr double kDt = 0.01;  // 100 Hz, the default control rate

robot::RobotSetup gantry() {
  YAML::Node n = YAML::Load("{urdf: gantry.urdf, tcp_link: tool}");
  return robot::loadRobotSetup(n, kSourceDir + "/services/contingency_executor/test/data").value();
}

robot::RobotSetup panda() {
  // The default `robot:` section of config/contingency_executor.yaml.
  YAML::Node n = YAML::Load("{urdf: " + std::string(ECE_SHARED_DIR) +
                            "/data/robots/panda/panda_arm_hand.urdf, tcp_link: panda_hand, tcp_xyz: [0, 0, 0.1034], "
                            "tcp_rpy: [0, -1.5707963267948966, 0]}");
  return robot::loadRobotSetup(n, "").value();
}

HybridAutomaton fixture() {
  auto xml = readFile(kFixture);
  EXPECT_TRUE(xml) << xml.error();
  return fromXml(*xml).value();
}

const HaControlSwitch* findSwitch(const HybridAutomaton& ha, const std::string& name) {
  for (const auto& s : ha.switches) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

Eigen::Isometry3d toIso(const Eigen::MatrixXd& m) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(Eigen::Matrix3d(m.topLeftCorner<3, 3>())).normalized().toRotationMatrix();
  X.translation() = m.topRightCorner<3, 1>();
  return X;
}

// An event with where the TCP was when it was emitted.
struct Seen {
  ExecutionEventRecord event;
  double t;
  Eigen::Isometry3d tcp;
};

struct Bench {
  explicit Bench(robot::RobotSetup s, const Eigen::VectorXd& q0, ExecutorConfig config = {})
      : setup(std::make_unique<robot::RobotSetup>(std::move(s))), robot(*setup, q0), exec(*setup, config, robot) {
    exec.setEventSink([this](const ExecutionEventRecord& e) { events.push_back({e, t, robot.tcp()}); });
    robot.step(t);
  }
  // Runs cycles until the run ends (or max_s); `each` is called before every robot step.
  void run(double max_s = 60.0, const std::function<void(Bench&)>& each = {}) {
    const double end = t + max_s;
    while (exec.running() && t < end) {
      t += kDt;
      if (each) each(*this);
      robot.step(t);
      exec.step(t);
    }
  }
  const Seen* event(ExecutionEventRecord::Type type, const std::string& switch_name = "") const {
    for (const Seen& s : events) {
      if (s.event.type == type && (switch_name.empty() || s.event.switch_name == switch_name)) return &s;
    }
    return nullptr;
  }
  std::vector<std::string> switches() const {
    std::vector<std::string> out;
    for (const Seen& s : events) {
      if (s.event.type == ExecutionEventRecord::Type::kModeSwitched) out.push_back(s.event.switch_name);
    }
    return out;
  }

  std::unique_ptr<robot::RobotSetup> setup;
  FakeRobot robot;
  Executor exec;
  std::vector<Seen> events;
  double t = 0.0;
};

// The corner-grasp scene on the gantry: the hand starts 8 cm above the pre-approach pose,
// turned by 0.2 rad; a floor at z = 0 and a wall 12 cm from where the slide begins.
struct CornerGrasp {
  HybridAutomaton ha = fixture();
  Eigen::Isometry3d X_pre = toIso(ha.findMode("approach")->findController("go_to_pre_approach")->goal);
  // The direction the wall pushes the hand: the z axis of grasp_force's sensor frame.
  Eigen::Vector3d u =
      Eigen::Vector3d(findSwitch(ha, "grasp_force")->conditions[0].sensor_transform.block<3, 1>(0, 2)).normalized();
  std::unique_ptr<Bench> bench;

  // floor_tilt_deg > 0: the floor falls away along the slide, so the press must follow it.
  explicit CornerGrasp(ExecutorConfig config = {}, double floor_tilt_deg = 0.0) {
    robot::RobotSetup s = gantry();
    const ArmJoints arm = armJoints(s);
    Eigen::Isometry3d X_start = X_pre;
    X_start.translation().z() += 0.08;
    X_start.linear() = X_pre.linear() * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::VectorXd q = Eigen::VectorXd::Zero(s.model.dof());
    q = solveIk(s, arm, X_start, q, 500);
    EXPECT_LT((s.tcpPose(q).translation() - X_start.translation()).norm(), 1e-6);
    bench = std::make_unique<Bench>(std::move(s), q, config);
    const Eigen::Vector3d down_slope = -Eigen::Vector3d(u.x(), u.y(), 0).normalized();  // the slide's way
    const double tilt = floor_tilt_deg * M_PI / 180.0;
    const Eigen::Vector3d floor_normal = std::cos(tilt) * Eigen::Vector3d::UnitZ() + std::sin(tilt) * down_slope;
    bench->robot.addPlane("floor", floor_normal, Eigen::Vector3d(X_pre.translation().x(), X_pre.translation().y(), 0));
    Eigen::Vector3d slide_start(X_pre.translation().x(), X_pre.translation().y(), 0.0);
    bench->robot.addPlane("wall", u, slide_start - 0.12 * u);
  }
  ExecutionPlan plan(double time_limit_s = 0.0) const { return {"corner", ha, {}, time_limit_s}; }
};

TEST(Executor, ArmJointsAreThePathToTheTcp) {
  const robot::RobotSetup p = panda();
  const ArmJoints arm = armJoints(p);
  ASSERT_EQ(p.model.dof(), 9);  // seven arm joints and two fingers
  ASSERT_EQ(arm.size(), 7);
  EXPECT_EQ(arm.names.front(), "panda_joint1");
  EXPECT_EQ(arm.names.back(), "panda_joint7");
  EXPECT_EQ(armJoints(gantry()).size(), 7);  // the finger is not on the path
}

TEST(Executor, SomaCornerGraspRunsToFinished) {
  CornerGrasp g;
  Bench& b = *g.bench;
  ASSERT_TRUE(b.exec.start(g.plan(), b.t));
  b.run();
  ASSERT_TRUE(b.exec.result());
  const RunResult& r = *b.exec.result();
  EXPECT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.final_mode, "finished");
  EXPECT_EQ(r.modes, (std::vector<std::string>{"approach", "descend", "slide", "grasp", "lift", "finished"}));
  EXPECT_EQ(b.switches(), (std::vector<std::string>{"pre_approach_reached", "support_contact", "grasp_force",
                                                    "hand_closed", "lifted"}));
  ASSERT_EQ(b.events.front().event.type, ExecutionEventRecord::Type::kStarted);
  EXPECT_EQ(b.events.back().event.type, ExecutionEventRecord::Type::kSucceeded);
  EXPECT_EQ(b.robot.hand_closure, 1.0);  // closed in "grasp" and kept
  EXPECT_GT(r.duration_s, 3.0);
  EXPECT_LT(r.duration_s, 15.0);

  // Support contact ended the descent at the floor, not the guarded move's goal 15 cm down.
  const Seen* contact = b.event(ExecutionEventRecord::Type::kModeSwitched, "support_contact");
  ASSERT_TRUE(contact);
  EXPECT_NEAR(contact->tcp.translation().z(), -0.005, 0.004);
  // The wall ended the slide (grasp_force), 12 cm in, long before slide_distance's 29.5 cm.
  const Seen* wall = b.event(ExecutionEventRecord::Type::kModeSwitched, "grasp_force");
  ASSERT_TRUE(wall);
  const double travelled = -(wall->tcp.translation() - contact->tcp.translation()).dot(g.u);
  EXPECT_NEAR(travelled, 0.12 + 0.017, 0.01);  // 17 N at 1000 N/m behind the wall
  // Lifted by 15 cm from the grasp.
  const Seen* lifted = b.event(ExecutionEventRecord::Type::kModeSwitched, "lifted");
  ASSERT_TRUE(lifted);
  EXPECT_NEAR(lifted->tcp.translation().z() - wall->tcp.translation().z(), 0.15, 0.006);

  // Hand opened during the approach, and the finished mode holds the arm joints.
  bool opened = false;
  for (const auto& s : b.robot.sent)
    opened |= s.command.type == RobotCommand::Type::kHand && s.command.positions[0] == 0.0;
  EXPECT_TRUE(opened);
  const RobotCommand& last = b.robot.sent.back().command;
  EXPECT_EQ(last.type, RobotCommand::Type::kJointPosition);
  EXPECT_EQ(last.joint_names, b.exec.arm().names);
}

// guard_force_n goes with guarded moves and the wall grasp's wrist roll (the robot then holds
// instead of pressing on); a slide's guard stays above its own force switch (F_grasp), so
// that the switch can fire; free moves carry none.
TEST(Executor, GuardedMovesWristRollsAndSlidesCarryTheGuardForce) {
  ExecutorConfig config;
  config.guard_force_n = 20;
  CornerGrasp g(config);
  const HaControlMode* grasp = g.ha.findMode("grasp");
  ASSERT_NE(grasp->findController("rotate_wrist"), nullptr);  // the Soma fixture rolls the wrist
  EXPECT_EQ(grasp->findController("rotate_wrist")->attributes.at("role"), "wrist_rotation");
  Bench& b = *g.bench;
  const Status started = b.exec.start(g.plan(), b.t);
  ASSERT_TRUE(started) << started.error();
  b.run();
  ASSERT_TRUE(b.exec.result());
  EXPECT_TRUE(b.exec.result()->success) << b.exec.result()->error;
  // The mode each command was sent in, from the mode switch events.
  std::map<std::string, std::set<double>> guard_by_mode;
  for (const auto& s : b.robot.sent) {
    if (s.command.type != RobotCommand::Type::kCartesianPose) continue;
    std::string mode = "approach";
    for (const Seen& e : b.events)
      if (e.event.type == ExecutionEventRecord::Type::kModeSwitched && e.t <= s.t) mode = e.event.mode;
    guard_by_mode[mode].insert(s.command.max_force_n);
  }
  EXPECT_EQ(guard_by_mode["approach"], (std::set<double>{0.0}));
  const HaJumpCondition& wall = findSwitch(g.ha, "grasp_force")->conditions.at(0);
  const double f_grasp = Eigen::Map<const Eigen::VectorXd>(wall.goal.data(), wall.goal.size()).head<3>().norm();
  ASSERT_EQ(guard_by_mode["slide"].size(), 1u);
  EXPECT_NEAR(*guard_by_mode["slide"].begin(), std::max(20.0, 1.2 * f_grasp), 1e-9);
  for (const char* mode : {"descend", "grasp"}) EXPECT_EQ(guard_by_mode[mode], (std::set<double>{20.0})) << mode;
}

TEST(Executor, SlideKeepsThePressForceInItsBand) {
  // The floor drops 3.5 mm/s under the slide (2 deg at 0.1 m/s); force_gradient follows at 5 mm/s.
  CornerGrasp g({}, 2.0);
  Bench& b = *g.bench;
  ASSERT_TRUE(b.exec.start(g.plan(), b.t));
  std::vector<double> press;  // the floor's reaction in the second half of the slide
  b.run(60.0, [&](Bench& x) {
    const RobotReadings r = x.robot.readings();
    if (x.exec.currentMode() == "slide" && describe(r.contacts) == "{tool/floor}") {
      press.push_back(r.wrench_EE.head<3>().norm());
    }
  });
  ASSERT_GT(press.size(), 40u);
  // The slide's band is [2, 4] N of press (desired_min/max_force -4/-2). Early samples still
  // carry the descent's overshoot; the samples before the wall touch are the floor's alone.
  for (std::size_t i = press.size() / 2; i < press.size(); ++i) {
    EXPECT_GT(press[i], 1.5) << i;
    EXPECT_LT(press[i], 4.5) << i;
  }
}

TEST(Executor, ForceSpikeTripsTheSafetySwitchWithinOneCycle) {
  CornerGrasp g;
  Bench& b = *g.bench;
  ASSERT_TRUE(b.exec.start(g.plan(), b.t));
  double spike_at = -1.0;
  b.run(60.0, [&](Bench& x) {
    if (spike_at < 0 && x.exec.currentMode() == "descend") {
      spike_at = x.t;
      // 40 N > max_force_l1_n = 35, pulling the hand up (so support_contact, listed first, holds not)
      x.robot.extra_wrench_EE.head<3>() = x.robot.tcp().linear().transpose() * Eigen::Vector3d(0, 0, -40);
    }
  });
  ASSERT_GT(spike_at, 0);
  const RunResult& r = *b.exec.result();
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.final_mode, "safety_stop");
  EXPECT_NE(r.error.find("safety switch \"descend_force_limit\" fired in mode \"descend\" (ForceTorqueSensor NORM_L1 "),
            std::string::npos)
      << r.error;
  EXPECT_NE(r.error.find(" > 35)"), std::string::npos) << r.error;  // what it measured, against the limit
  ASSERT_TRUE(b.event(ExecutionEventRecord::Type::kSafetyStop, "descend_force_limit"));
  // The stop went out in the cycle whose readings carried the spike.
  std::optional<double> stop_at;
  for (const auto& s : b.robot.sent) {
    if (s.command.type == RobotCommand::Type::kStop && !stop_at) stop_at = s.t;
    if (stop_at) {
      EXPECT_EQ(s.command.type, RobotCommand::Type::kStop) << "a motion command after the stop";
    }
  }
  ASSERT_TRUE(stop_at);
  EXPECT_LE(*stop_at - spike_at, kDt + 1e-9);
  EXPECT_TRUE(b.robot.stopped());
}

TEST(Executor, JointStateSilenceStopsTheRobot) {
  CornerGrasp g;
  Bench& b = *g.bench;
  ASSERT_TRUE(b.exec.start(g.plan(), b.t));
  b.run(60.0, [](Bench& x) {
    if (x.t > 1.0) x.robot.publish_joints = false;
  });
  const RunResult& r = *b.exec.result();
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.error.find("sensor silence: no joint state for"), std::string::npos) << r.error;
  EXPECT_NEAR(b.t, 1.0 + 0.2, 2 * kDt);
  EXPECT_EQ(b.robot.sent.back().command.type, RobotCommand::Type::kStop);
}

TEST(Executor, WrenchSilenceStopsTheRobot) {
  CornerGrasp g;
  Bench& b = *g.bench;
  ASSERT_TRUE(b.exec.start(g.plan(), b.t));
  b.run(60.0, [](Bench& x) {
    if (x.t > 0.5) x.robot.publish_wrench = false;
  });
  const RunResult& r = *b.exec.result();
  EXPECT_NE(r.error.find("sensor silence: no wrench for"), std::string::npos) << r.error;
  EXPECT_EQ(b.robot.sent.back().command.type, RobotCommand::Type::kStop);
}

TEST(Executor, TimeLimitStopsTheRobot) {
  CornerGrasp g;
  Bench& b = *g.bench;
  ASSERT_TRUE(b.exec.start(g.plan(1.0), b.t));
  b.run();
  const RunResult& r = *b.exec.result();
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.error, "time limit of 1 s exceeded in mode \"approach\"");
  EXPECT_NEAR(r.duration_s, 1.0, 1.5 * kDt);
  EXPECT_EQ(b.robot.sent.back().command.type, RobotCommand::Type::kStop);
  EXPECT_EQ(b.events.back().event.type, ExecutionEventRecord::Type::kFailed);
}

TEST(Executor, RefusesWithoutFreshReadingsAndWhileBusy) {
  CornerGrasp g;
  Bench& b = *g.bench;
  b.t = 1.0;  // the fake measured at t = 0 only
  Status s = b.exec.start(g.plan(), b.t);
  EXPECT_FALSE(s);
  EXPECT_NE(s.error().find("no joint state from the robot within sensor_timeout_s"), std::string::npos) << s.error();
  EXPECT_TRUE(b.robot.sent.empty());
  b.robot.step(b.t);
  ASSERT_TRUE(b.exec.start(g.plan(), b.t));
  s = b.exec.start(g.plan(), b.t);
  EXPECT_EQ(s.error(), "busy: plan \"corner\" is running (one run at a time)");
  EXPECT_TRUE(b.exec.running());
}

TEST(Executor, RefusesWhatItCannotRunBeforeMoving) {
  CornerGrasp g;
  Bench& b = *g.bench;
  auto refused = [&](HybridAutomaton ha) {
    Status s = b.exec.start({"bad", std::move(ha), {}, 0.0}, b.t);
    EXPECT_TRUE(b.robot.sent.empty());
    return s.error();
  };
  HybridAutomaton ha = g.ha;
  ha.modes[1].controllers[0].attributes["role"] = "dance";
  EXPECT_EQ(refused(ha),
            "automaton: mode \"descend\", controller \"guarded_descent\": unknown role \"dance\" (known: "
            "cartesian_move, guarded_move, slide, wrist_rotation, hand_open, hand_close, hold, joint_move)");
  ha = g.ha;
  ha.modes[1].controllers[0].attributes.erase("role");
  EXPECT_NE(refused(ha).find("controller \"guarded_descent\" (type InterpolatedHTransformController) has no role"),
            std::string::npos);
  ha = g.ha;
  ha.modes[0].controllers[0].matrices["v_max"] = Eigen::MatrixXd::Constant(3, 1, 0.1);
  EXPECT_NE(refused(ha).find("v_max must be [linear m/s, angular rad/s] (2 values), got 3x1"), std::string::npos);
  ha = g.ha;
  ha.modes[2].controllers[0].parameters.erase("desired_distance");
  EXPECT_EQ(refused(ha), "automaton: mode \"slide\", controller \"slide_into_pile\": desired_distance is missing");
  ha = g.ha;
  ha.modes[1].controllers.push_back(ha.modes[0].controllers[0]);
  EXPECT_NE(refused(ha).find("a second arm controller (the first is \"guarded_descent\")"), std::string::npos);
  // The fixture's joint-speed limits have 7 weights; a 6-joint arm cannot evaluate them.
  ha = g.ha;
  for (auto& sw : ha.switches) {
    for (auto& c : sw.conditions) {
      if (c.sensor_type == "JointVelocitySensor") {
        c.goal = Eigen::MatrixXd::Zero(6, 1);
        c.norm_weights = Eigen::MatrixXd::Ones(6, 1);
      }
    }
  }
  const std::string e = refused(ha);
  EXPECT_NE(e.find("automaton: switch \"approach_joint_speed_limit\" condition 0 (JointVelocitySensor)"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("the arm has 7 joints"), std::string::npos) << e;
  ha = g.ha;
  ha.switches[0].target = "nowhere";
  EXPECT_NE(refused(ha).find("automaton: "), std::string::npos);
  Status s = b.exec.start({"bad", g.ha, {}, std::nan("")}, b.t);
  EXPECT_EQ(s.error(), "time_limit_s = nan must be finite and >= 0 (0: the default)");
}

TEST(Executor, MotionThatCannotBeTimedFailsTheRunNamingTheController) {
  CornerGrasp g;
  Bench& b = *g.bench;
  HybridAutomaton ha = g.ha;
  ha.modes[0].controllers[0].matrices["v_max"] = Eigen::MatrixXd::Zero(2, 1);
  ASSERT_TRUE(b.exec.start({"zero", ha, {}, 0.0}, b.t));
  const RunResult& r = *b.exec.result();
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.error.find("controller \"go_to_pre_approach\": the goal is"), std::string::npos) << r.error;
  EXPECT_EQ(b.robot.sent.back().command.type, RobotCommand::Type::kStop);
}

// ---- approach policies ------------------------------------------------------------------

// A hold mode that ends after 0.1 s in "finished" (the automaton after the approach).
HybridAutomaton holdThenFinish() {
  HybridAutomaton ha;
  ha.name = "hold";
  ha.initial_mode = "wait";
  HaController hold;
  hold.name = "hold_pose";
  hold.type = "InterpolatedJointController";
  hold.attributes["role"] = "hold";
  ha.modes.push_back({"wait", "rxControlSet", "wait_set", {hold}, {}, false});
  ha.modes.push_back({"finished", "rxControlSet", "finished_set", {hold}, {}, false});
  HaJumpCondition clock;
  clock.sensor_type = "ClockSensor";
  clock.criterion = JumpCriterion::kThreshUpperBound;
  clock.goal = Eigen::MatrixXd::Constant(1, 1, 0.1);
  clock.goal_is_relative = true;
  ha.switches.push_back({"waited", "wait", "finished", {clock}, false});
  return ha;
}

struct PolicyScene {
  std::unique_ptr<Bench> bench;
  ArmJoints arm;
  Eigen::VectorXd q0;
  PolicyScene() {
    robot::RobotSetup s = gantry();
    arm = armJoints(s);
    q0 = Eigen::VectorXd::Zero(s.model.dof());
    q0[2] = 0.3;  // z: the TCP 30 cm above the floor
    bench = std::make_unique<Bench>(std::move(s), q0);
    bench->robot.addPlane("floor", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero());
  }
  Eigen::VectorXd at(double x, double z) const {
    Eigen::VectorXd q = q0.head(7);
    q[0] = x;
    q[2] = z;
    return q;
  }
  ContactSet floor() const { return {{"tool", "floor", Eigen::Vector3d::UnitZ()}}; }
};

TEST(Executor, ApproachChainThenAutomaton) {
  PolicyScene p;
  Bench& b = *p.bench;
  ApproachPolicy pol;
  pol.joint_names = p.arm.names;
  pol.node_count = 3;
  pol.nodes = {{}, {}, {true, false}};
  pol.edges = {{0, 1, ece::policy::ActionType::kConnect, p.at(0.1, 0.2), {}},
               {1, 2, ece::policy::ActionType::kConnect, p.at(0.2, 0.1), {}}};
  ASSERT_TRUE(b.exec.start({"chain", holdThenFinish(), pol, 0.0}, b.t));
  b.run();
  const RunResult& r = *b.exec.result();
  EXPECT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.modes,
            (std::vector<std::string>{"approach:node_0", "approach:node_1", "approach:node_2", "wait", "finished"}));
  EXPECT_EQ(b.switches(), (std::vector<std::string>{"approach:edge_0", "approach:edge_1", "approach:done", "waited"}));
  EXPECT_NEAR(b.robot.tcp().translation().x(), 0.2, 0.011);
  EXPECT_NEAR(b.robot.tcp().translation().z(), 0.1, 0.011);
  // 0.1 rad... m at 0.5 per s: two edges of 0.2 s nominal each, plus rests and the hold.
  EXPECT_LT(r.duration_s, 2.0);
}

TEST(Executor, ApproachBranchFollowsTheObservedContact) {
  PolicyScene p;
  Bench& b = *p.bench;
  ApproachPolicy pol;
  pol.joint_names = p.arm.names;
  pol.node_count = 3;
  pol.nodes = {{}, {true, false}, {true, false}};
  // A guarded move towards 5 cm below the floor: it stops at contact; the contact branch wins.
  pol.edges = {{0, 1, ece::policy::ActionType::kGuardedMove, p.at(0.0, -0.05), {}, 0.5},
               {0, 2, ece::policy::ActionType::kGuardedMove, p.at(0.0, -0.05), p.floor(), 0.5}};
  ASSERT_TRUE(b.exec.start({"branch", holdThenFinish(), pol, 0.0}, b.t));
  b.run();
  const RunResult& r = *b.exec.result();
  EXPECT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.modes[1], "approach:node_2");
  EXPECT_GT(b.robot.tcp().translation().z(), -0.005);  // stopped at the floor, not 5 cm in
  const Seen* edge = b.event(ExecutionEventRecord::Type::kModeSwitched, "approach:edge_1");
  ASSERT_TRUE(edge);
  EXPECT_EQ(edge->event.policy_node, 2);
  EXPECT_EQ(describe(edge->event.contacts), "{tool/floor}");
}

TEST(Executor, UnexpectedObservationStopsTheRobot) {
  PolicyScene p;
  Bench& b = *p.bench;
  ApproachPolicy pol;
  pol.joint_names = p.arm.names;
  pol.node_count = 3;
  pol.nodes = {{}, {true, false}, {true, false}};
  pol.edges = {
      {0, 1, ece::policy::ActionType::kConnect, p.at(0.0, 0.1), {}, 0.5},
      {0, 2, ece::policy::ActionType::kConnect, p.at(0.0, 0.1), {{"tool", "wall", Eigen::Vector3d::UnitX()}}, 0.5}};
  b.robot.reported_contacts = ContactSet{{"tool", "table", Eigen::Vector3d::UnitZ()}};  // a sensing fault
  ASSERT_TRUE(b.exec.start({"fault", holdThenFinish(), pol, 0.0}, b.t));
  b.run();
  const RunResult& r = *b.exec.result();
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.error, "unexpected observation: got {tool/table}, policy expects free space or {tool/wall}");
  EXPECT_EQ(r.final_mode, "approach:node_0");
  EXPECT_EQ(b.robot.sent.back().command.type, RobotCommand::Type::kStop);
  EXPECT_TRUE(b.robot.stopped());
}

TEST(Executor, TactileSensingBranchesOnThePatchNotTheSurface) {
  // The policy expects the tool patch in contact with the floor; the robot touches the table
  // with it. Under tactile sensing that is the same observation (the patch is all a tactile
  // sensor reports); under contact_state sensing it is not.
  PolicyScene p;
  Bench& b = *p.bench;
  ApproachPolicy pol;
  pol.joint_names = p.arm.names;
  pol.node_count = 3;
  pol.nodes = {{}, {true, false}, {true, false}};
  pol.sensing.kind = policy::SensorKind::kTactile;
  pol.edges = {{0, 1, ece::policy::ActionType::kConnect, p.at(0.0, 0.1), {}, 0.5},
               {0, 2, ece::policy::ActionType::kConnect, p.at(0.0, 0.1), p.floor(), 0.5}};
  b.robot.reported_contacts = ContactSet{{"tool", "table", Eigen::Vector3d::UnitZ()}};
  ASSERT_TRUE(b.exec.start({"tactile", holdThenFinish(), pol, 0.0}, b.t));
  b.run();
  const RunResult& r = *b.exec.result();
  EXPECT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.modes[1], "approach:node_2");
}

// A guarded action ends where its planner's contact state changes: a finger joining the
// palm on the floor is no change when hand and finger are one contact_state patch (one body).
TEST(Executor, AGuardedActionEndsAtAContactChangeAsThePlannerSawIt) {
  const ContactSet palm{{"palm", "floor", Eigen::Vector3d::UnitZ()}};
  const ContactSet palm_and_finger{{"palm", "floor", Eigen::Vector3d::UnitZ()},
                                   {"finger", "floor", Eigen::Vector3d::UnitZ()}};
  const ContactSet finger_on_wall{{"palm", "floor", Eigen::Vector3d::UnitZ()},
                                  {"finger", "wall", Eigen::Vector3d::UnitX()}};
  policy::SensorModel per_link;
  policy::SensorModel hand{policy::SensorKind::kContactState, {{"palm", "hand"}, {"finger", "hand"}}};
  policy::SensorModel tactile{policy::SensorKind::kTactile, {{"palm", "hand"}, {"finger", "hand"}}};
  EXPECT_TRUE(contactChanged(per_link, palm_and_finger, palm));
  EXPECT_FALSE(contactChanged(hand, palm_and_finger, palm));
  EXPECT_TRUE(contactChanged(hand, finger_on_wall, palm));
  EXPECT_TRUE(contactChanged(tactile, palm_and_finger, palm));  // its planners' states are per link
  EXPECT_FALSE(contactChanged(hand, palm, palm));
}

TEST(Executor, AnUnsolvedContingencyEndsTheRun) {
  PolicyScene p;
  Bench& b = *p.bench;
  ApproachPolicy pol;
  pol.joint_names = p.arm.names;
  pol.node_count = 3;
  pol.nodes = {{}, {false, true}, {true, false}};
  pol.edges = {{0, 1, ece::policy::ActionType::kConnect, p.at(0.0, 0.1), {}, 0.2},
               {0, 2, ece::policy::ActionType::kConnect, p.at(0.0, 0.1), p.floor(), 0.8}};
  ASSERT_TRUE(b.exec.start({"unsolved", holdThenFinish(), pol, 0.0}, b.t));
  b.run();
  const RunResult& r = *b.exec.result();
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.error.find("unsolved contingency: the policy ends at node 1"), std::string::npos) << r.error;
  EXPECT_TRUE(b.robot.stopped());
}

TEST(Executor, RefusesPoliciesItCannotRun) {
  PolicyScene p;
  Bench& b = *p.bench;
  auto refused = [&](ApproachPolicy pol) { return b.exec.start({"bad", holdThenFinish(), pol, 0.0}, b.t).error(); };
  ApproachPolicy good;
  good.joint_names = p.arm.names;
  good.node_count = 2;
  good.nodes = {{}, {true, false}};
  good.edges = {{0, 1, ece::policy::ActionType::kConnect, p.at(0.1, 0.2), {}}};

  ApproachPolicy pol = good;
  pol.joint_names[2] = "elbow";
  EXPECT_EQ(refused(pol),
            "approach.joint_names[2] = \"elbow\" is not an active joint of gantry (joints: x, y, z, yaw, "
            "pitch, roll, spin, finger)");
  pol = good;
  pol.edges[0].target = Eigen::VectorXd::Zero(3);
  EXPECT_EQ(refused(pol), "approach.edges[0].target has 3 values, approach.joint_names has 7");
  pol = good;
  pol.edges[0].target[0] = 9.0;
  EXPECT_EQ(refused(pol), "approach.edges[0].target[0] = 9 is outside the limits [-5, 5] of x");
  pol = good;
  pol.edges[0].to = 5;
  EXPECT_EQ(refused(pol), "approach.edges[0] joins nodes 0 -> 5, but approach has 2 nodes");
  pol = good;
  pol.edges.push_back({1, 0, ece::policy::ActionType::kConnect, p.at(0.0, 0.2), {}});
  EXPECT_EQ(refused(pol), "approach: the edges form a cycle through node 0");
  pol = good;
  pol.node_count = 3;
  pol.edges.push_back({0, 2, ece::policy::ActionType::kConnect, p.at(0.1, 0.2), {}});
  EXPECT_EQ(refused(pol), "approach.edges[1] expects the same observation as edges[0] (no contact) from node 0");
  pol.edges[1].action = ece::policy::ActionType::kGuardedMove;
  EXPECT_NE(refused(pol).find("with another action or target"), std::string::npos);
  // A leaf that is neither a goal nor an unsolved contingency, and probabilities that do not add up.
  pol = good;
  pol.nodes[1].is_goal = false;
  EXPECT_EQ(refused(pol), "approach.nodes[1] has no action but is neither a goal nor an unsolved contingency");
  pol = good;
  pol.node_count = 3;
  pol.nodes.push_back({true, false});
  pol.edges.push_back({0, 2, ece::policy::ActionType::kConnect, p.at(0.1, 0.2), p.floor(), 0.5});
  EXPECT_EQ(refused(pol), "approach: the probabilities of the edges leaving node 0 sum to 1.500000, not 1");
  EXPECT_TRUE(b.robot.sent.empty());
}

// ---- the default robot ------------------------------------------------------------------

TEST(Executor, PandaDescendsUntilSupportContact) {
  robot::RobotSetup s = panda();
  Eigen::VectorXd q(9);
  q << 0, -0.785, 0, -2.356, 0, 1.571, 0.785, 0.02, 0.02;
  const double z0 = s.tcpPose(q).translation().z();
  Bench b(std::move(s), q);
  b.robot.addPlane("table", Eigen::Vector3d::UnitZ(), Eigen::Vector3d(0, 0, z0 - 0.1));

  HybridAutomaton ha = holdThenFinish();
  ha.initial_mode = "descend";
  HaController down;
  down.name = "guarded_descent";
  down.type = "InterpolatedHTransformController";
  down.goal = Eigen::Matrix4d::Identity();
  down.goal(2, 3) = -0.2;
  down.goal_is_relative = true;
  down.matrices["v_max"] = (Eigen::MatrixXd(2, 1) << 0.1, 0.5).finished();
  down.attributes = {{"role", "guarded_move"},
                     {"reference_frame", "world"},
                     {"interpolation_type", "linear"},
                     {"operational_frame", "EE"}};
  ha.modes.push_back({"descend", "rxControlSet", "descend_set", {down}, {}, false});
  HaJumpCondition contact;
  contact.sensor_type = "ForceTorqueSensor";
  contact.sensor_frame = "world";
  contact.criterion = JumpCriterion::kThreshUpperBound;
  contact.goal = (Eigen::MatrixXd(6, 1) << 0, 0, 5, 0, 0, 0).finished();
  contact.norm_weights = (Eigen::MatrixXd(6, 1) << 0, 0, 1, 0, 0, 0).finished();
  contact.goal_is_relative = true;
  ha.switches.push_back({"support_contact", "descend", "finished", {contact}, false});

  ASSERT_TRUE(b.exec.start({"panda", ha, {}, 0.0}, b.t));
  b.run();
  const RunResult& r = *b.exec.result();
  EXPECT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.modes, (std::vector<std::string>{"descend", "finished"}));
  EXPECT_NEAR(b.robot.tcp().translation().z(), z0 - 0.105, 0.003);
  const RobotCommand& hold = b.robot.sent.back().command;
  EXPECT_EQ(hold.type, RobotCommand::Type::kJointPosition);
  EXPECT_EQ(hold.joint_names.size(), 7u);  // the arm; the fingers are the hand's
}

TEST(Executor, ConfigIsValidated) {
  ExecutorConfig c;
  EXPECT_TRUE(validate(c));
  c.sensor_timeout_s = -1;
  EXPECT_EQ(validate(c).error(), "sensor_timeout_s = -1 must be in (0, 60]");
  c = {};
  c.default_time_limit_s = 700;
  EXPECT_EQ(validate(c).error(), "default_time_limit_s = 700 is above max_time_limit_s = 600");
}

}  // namespace
