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

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <thread>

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

// The simulator (Fast DDS) and the executor (Cyclone DDS) on their shipped configs, and a
// client of the executor, on `domain`.
class Loop {
 public:
  Loop(int domain, const std::string& name, std::vector<std::string> sim_args = {})
      : dir_(std::filesystem::path(testing::TempDir()) / ("robot_loop_" + name)) {
    std::filesystem::create_directories(dir_);
    sim_args.insert(sim_args.begin(), {"--domain", std::to_string(domain)});
    sim_ = std::make_unique<test::ChildProcess>(ECE_SIMULATOR_BIN, sim_args, std::vector<std::string>{},
                                                (dir_ / "simulator.log").string());
    exec_ = std::make_unique<test::ChildProcess>(ECE_EXECUTOR_BIN,
                                                 std::vector<std::string>{"--domain", std::to_string(domain)},
                                                 std::vector<std::string>{}, (dir_ / "executor.log").string());
    bus::ParticipantOptions options;
    options.name = "robot_loop_test";
    options.domain_id = domain;
    p_ = bus::createParticipant(options);
    client_ = std::make_unique<bus::Client<msg::ExecuteRequest, msg::ExecuteResult>>(
        *p_, bus::topics::kExecuteRequest, bus::topics::kExecuteReply, "robot_loop_test");
    joints_ = std::make_unique<bus::Subscriber<msg::JointState>>(*p_, bus::topics::kJointStates);
  }

  // Waits until the executor serves and the simulator's joint states flow.
  bool ready() {
    if (!sim_->started() || !exec_->started() || !client_->waitForServer(20s)) return false;
    if (!joints_->takeFor(20s)) return false;
    std::this_thread::sleep_for(1s);  // and the executor has had time to hear them too
    return true;
  }

  std::optional<msg::ExecuteResult> run(const HybridAutomaton& ha, std::string* error,
                                        const std::optional<msg::Policy>& approach = std::nullopt) {
    msg::ExecuteRequest req;
    req.plan_id(ha.name);
    req.automaton(convert::toMsg(ha));
    if (approach) req.approach(*approach);
    req.time_limit_s(40);
    std::optional<msg::ExecuteResult> r;
    for (int i = 0; i < 5 && !r; ++i) {  // the executor may not have heard the robot yet
      r = client_->call(req, 50s, error);
      if (r && !r->success() && r->error().find("the robot was not moved") != std::string::npos) {
        r.reset();
        std::this_thread::sleep_for(1s);
      }
    }
    return r;
  }

  std::string logs() const { return exec_->output() + "\n" + sim_->output(); }
  test::ChildProcess& executor() { return *exec_; }
  bus::Client<msg::ExecuteRequest, msg::ExecuteResult>& client() { return *client_; }
  bus::Subscriber<msg::JointState>& joints() { return *joints_; }

 private:
  std::filesystem::path dir_;
  std::unique_ptr<test::ChildProcess> sim_, exec_;
  std::shared_ptr<bus::Participant> p_;
  std::unique_ptr<bus::Client<msg::ExecuteRequest, msg::ExecuteResult>> client_;
  std::unique_ptr<bus::Subscriber<msg::JointState>> joints_;
};

TEST(RobotLoop, ExecutorRunsAnAutomatonOnTheSimulator) {
  Loop loop(231, "go_down");
  ASSERT_TRUE(loop.ready()) << loop.logs();
  const HybridAutomaton ha = goDown();
  ASSERT_TRUE(validate(ha)) << validate(ha).error();
  std::string error;
  const auto r = loop.run(ha, &error);
  ASSERT_TRUE(r) << error << "\n" << loop.logs();
  EXPECT_TRUE(r->success()) << r->error() << "\n" << loop.logs();
  EXPECT_EQ(r->final_mode(), "touching");
  EXPECT_EQ(r->modes(), (std::vector<std::string>{"above", "down", "touching"}));
}

// A 60 N spike injected by the simulator when the hand first touches the floor trips the
// force limit: the run ends in the safe mode naming the switch, not in "touching".
TEST(RobotLoop, AnInjectedForceSpikeTripsTheSafetySwitch) {
  const auto faults = std::filesystem::path(testing::TempDir()) / "robot_loop_spike.yaml";
  std::ofstream(faults) << "faults:\n  - {type: force_spike, on_contact: true, duration_s: 0.2, force: [0, 0, 60]}\n";
  Loop loop(232, "spike", {"--faults", faults.string()});
  ASSERT_TRUE(loop.ready()) << loop.logs();
  std::string error;
  const auto r = loop.run(goDown(), &error);
  ASSERT_TRUE(r) << error << "\n" << loop.logs();
  EXPECT_FALSE(r->success());
  EXPECT_EQ(r->final_mode(), "safety_stop");
  EXPECT_NE(r->error().find("down_force_limit"), std::string::npos) << r->error();
}

// A sensing fault against a motion policy: the simulator reports a finger touching a bin
// wall that it does not touch. The policy's one edge expects free space, so the executor
// stops the robot after the edge and names what it got and what the policy expects; the
// automaton after the approach never starts.
TEST(RobotLoop, APhantomContactTheApproachPolicyDoesNotContainStopsTheRobot) {
  const auto faults = std::filesystem::path(testing::TempDir()) / "robot_loop_phantom.yaml";
  std::ofstream(faults) << "faults:\n  - {type: phantom_contact, at_s: 0, duration_s: 0, link: panda_leftfinger, "
                           "surface: bin_wall_1, normal: [1, 0, 0]}\n";
  Loop loop(143, "phantom", {"--faults", faults.string()});
  ASSERT_TRUE(loop.ready()) << loop.logs();
  const std::optional<msg::JointState> js = loop.joints().takeFor(5s);
  ASSERT_TRUE(js);
  msg::Policy approach;
  approach.planner("robot_loop_test");
  for (std::size_t i = 0; i < 7; ++i) approach.joint_names().push_back(js->name()[i]);
  approach.nodes().resize(2);
  approach.nodes()[1].id(1);
  approach.nodes()[1].is_goal(true);
  msg::PolicyEdge e;
  e.from_node(0);
  e.to_node(1);
  e.action(msg::ACTION_CONNECT);
  std::vector<double> q(js->position().begin(), js->position().begin() + 7);
  q[0] += 0.05;  // a small turn of the base joint, in free space
  e.target().q(q);
  e.probability(1.0);
  approach.edges().push_back(e);  // expected_contact empty: free space
  std::string error;
  const auto r = loop.run(goDown(), &error, approach);
  ASSERT_TRUE(r) << error << "\n" << loop.logs();
  EXPECT_FALSE(r->success());
  EXPECT_EQ(r->error(), "unexpected observation: got {panda_leftfinger/bin_wall_1}, policy expects free space")
      << loop.logs();
  EXPECT_EQ(r->final_mode(), "approach:node_0");
  EXPECT_EQ(std::count(r->modes().begin(), r->modes().end(), "above"), 0) << "the automaton must not start";
}

// The executor killed in the middle of the descent: no more set-points, and the arm stays put.
// The executor streams set-points one control cycle ahead, so the arm comes to rest at the
// last one at once; the simulator's watchdog (simulator_test, simulator_service_test) is for
// a robot still moving towards a farther target when its commands stop.
TEST(RobotLoop, KillingTheExecutorMidMotionStopsTheRobot) {
  Loop loop(230, "kill");
  ASSERT_TRUE(loop.ready()) << loop.logs();
  HybridAutomaton slow = goDown();
  slow.modes[0].controllers[0].matrices["v_max"] = Eigen::Vector2d(0.05, 0.2);  // a long move
  msg::ExecuteRequest req;
  req.plan_id("slow");
  req.automaton(convert::toMsg(slow));
  req.time_limit_s(40);
  std::thread caller([&] { loop.client().call(req, 5s); });
  // Wait until the arm moves, then kill the executor.
  std::optional<msg::JointState> first = loop.joints().takeFor(5s);
  ASSERT_TRUE(first);
  bool moving = false;
  for (int i = 0; i < 300 && !moving; ++i) {
    const auto js = loop.joints().takeFor(1s);
    ASSERT_TRUE(js);
    double d = 0.0;
    for (std::size_t k = 0; k < js->position().size(); ++k) d += std::abs(js->position()[k] - first->position()[k]);
    moving = d > 0.01;
  }
  ASSERT_TRUE(moving) << loop.logs();
  loop.executor().signal(SIGKILL);
  ASSERT_TRUE(loop.executor().waitExit(5s));
  caller.join();
  std::this_thread::sleep_for(1s);
  const auto a = loop.joints().takeFor(2s);
  std::this_thread::sleep_for(1s);
  const auto b = loop.joints().takeFor(2s);
  ASSERT_TRUE(a && b);
  double drift = 0.0;
  for (std::size_t k = 0; k < a->position().size(); ++k) drift += std::abs(a->position()[k] - b->position()[k]);
  EXPECT_LT(drift, 1e-6) << "the arm still moves 1 s after the executor died";
}

}  // namespace
}  // namespace ece
