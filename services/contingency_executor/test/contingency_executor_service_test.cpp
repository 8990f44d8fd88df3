// Integration: a real contingency_executor process of one vendor (ECE_SERVICE_BIN) against a
// test client and a fake robot peer linked with the other vendor's bus. The peer is the
// unit tests' kinematic fake behind the README's robot topics: it applies RobotCommands and
// answers with joint states, wrenches and contact events at 100 Hz. Domains ECE_EXEC_DOMAIN
// + 0..4 (210-219 over both client vendors); every process is reaped by PID.
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "common/convert/planning.hpp"
#include "fake_robot.hpp"
#include "services/contingency_executor/wire.hpp"
#include "tests/support/service_process.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <signal.h>

#include <atomic>
#include <fstream>
#include <iostream>
#include <future>
#include <mutex>
#include <thread>

namespace {

using namespace ece;
using namespace std::chrono_literals;
using ece::executor::RobotCommand;
using ece::executor::test::FakeRobot;
using ece::test::ChildProcess;
using ExecClient = bus::Client<msg::ExecuteRequest, msg::ExecuteResult>;

const std::string kGantry = std::string(ECE_SOURCE_DIR) + "/services/contingency_executor/test/data/gantry.urdf";

// The executor's config for the gantry (the unit tests' robot): a TCP that reaches any pose.
std::string gantryConfig(const std::string& name) {
  const std::string dir = ece::test::freshTempDir("contingency_executor", name);
  const std::string path = dir + "/executor.yaml";
  std::ofstream(path) << "robot:\n  urdf: " << kGantry << "\n  tcp_link: tool\nsensor_timeout_s: 0.3\n";
  return path;
}

robot::RobotSetup gantry() {
  return robot::loadRobotSetup(YAML::Load("{urdf: " + kGantry + ", tcp_link: tool}"), "").value();
}

std::unique_ptr<ChildProcess> startService(int domain, const std::string& name) {
  return ece::test::startService("contingency_executor", domain, name, {"--config", gantryConfig(name)});
}

// The robot side of the README's robot interface, over the bus.
class RobotPeer {
 public:
  RobotPeer(bus::Participant& p, const robot::RobotSetup& setup, const Eigen::VectorXd& q0)
      : setup_(setup),
        fake_(setup, q0),
        joints_(p, bus::topics::kJointStates),
        wrench_(p, bus::topics::kWrench),
        contacts_(p, bus::topics::kContactEvents),
        commands_(p, bus::topics::kRobotCommand, [this](msg::RobotCommand&& m) { onCommand(m); }) {
    fake_.addPlane("floor", Eigen::Vector3d::UnitZ(), Eigen::Vector3d::Zero());
    thread_ = std::thread([this] { loop(); });
  }
  ~RobotPeer() {
    stop_ = true;
    thread_.join();
  }
  std::atomic<bool> silent{false};
  // The executor reads our sensor topics (best effort: samples before matching are lost).
  bool matched(std::chrono::milliseconds timeout) {
    return joints_.waitForSubscribers(1, timeout) && wrench_.waitForSubscribers(1, timeout) &&
           commands_.waitForPublishers(1, timeout);
  }
  std::vector<msg::RobotCommand> received() {
    std::lock_guard lock(mutex_);
    return received_;
  }
  Eigen::Isometry3d tcp() {
    std::lock_guard lock(mutex_);
    return fake_.tcp();
  }

 private:
  void onCommand(const msg::RobotCommand& m) {
    RobotCommand c;
    switch (m.type()) {
      case msg::CMD_JOINT_POSITION: c.type = RobotCommand::Type::kJointPosition; break;
      case msg::CMD_CARTESIAN_POSE: c.type = RobotCommand::Type::kCartesianPose; break;
      case msg::CMD_HAND: c.type = RobotCommand::Type::kHand; break;
      default: c.type = RobotCommand::Type::kStop;
    }
    c.joint_names = m.joint_names();
    c.positions =
        Eigen::Map<const Eigen::VectorXd>(m.positions().data(), static_cast<Eigen::Index>(m.positions().size()));
    if (auto X = convert::fromMsg(m.pose())) c.X_W_EE = *X;
    std::lock_guard lock(mutex_);
    const std::size_t foreign = fake_.foreign.size();
    fake_.send(c);
    if (fake_.foreign.size() == foreign) {
      received_.push_back(m);
      return;
    }
    std::string names;
    for (const std::string& n : c.joint_names) names += " " + n;
    std::cerr << "robot peer: ignored a joint command for joints the gantry lacks:" << names << "\n";
  }
  void loop() {
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t events = 0;
    while (!stop_) {
      std::this_thread::sleep_for(10ms);
      if (silent) continue;
      msg::JointState js;
      msg::WrenchStamped w;
      std::optional<msg::ContactEvent> event;
      {
        std::lock_guard lock(mutex_);
        fake_.step(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        const executor::RobotReadings r = fake_.readings();
        js.name(setup_.model.jointNames());
        js.position(std::vector<double>(r.q.data(), r.q.data() + r.q.size()));
        js.velocity(std::vector<double>(r.qdot.data(), r.qdot.data() + r.qdot.size()));
        w.header().frame_id("EE");
        w.wrench().force(convert::toMsg(Eigen::Vector3d(r.wrench_EE.head<3>())));
        w.wrench().torque(convert::toMsg(Eigen::Vector3d(r.wrench_EE.tail<3>())));
        if (r.contact_events != events) {
          events = r.contact_events;
          event.emplace();
          event->contact_state(ece::convert::toMsg(r.contacts));
          event->made(!r.contacts.empty());
        }
      }
      js.header().stamp(bus::timeNow());
      w.header().stamp(bus::timeNow());
      joints_.publish(js);
      wrench_.publish(w);
      if (event) contacts_.publish(*event);
    }
  }

  const robot::RobotSetup& setup_;
  std::mutex mutex_;
  FakeRobot fake_;
  std::vector<msg::RobotCommand> received_;
  std::atomic<bool> stop_{false};
  bus::Publisher<msg::JointState> joints_;
  bus::Publisher<msg::WrenchStamped> wrench_;
  bus::Publisher<msg::ContactEvent> contacts_;
  bus::Subscriber<msg::RobotCommand> commands_;
  std::thread thread_;
};

// descend: down 20 cm at 0.1 m/s until the floor pushes back 5 N, then finished (hold); a
// force limit to the safe mode. Or, with wait_s > 0, a hold that ends after wait_s.
HybridAutomaton automaton(double wait_s = 0.0) {
  HybridAutomaton ha;
  ha.name = "short";
  ha.initial_mode = "descend";
  HaController hold;
  hold.name = "hold_pose";
  hold.type = "InterpolatedJointController";
  hold.attributes["role"] = "hold";
  HaController down;
  down.name = "guarded_descent";
  down.type = "InterpolatedHTransformController";
  down.goal = Eigen::Matrix4d::Identity();
  down.goal(2, 3) = -0.2;
  down.goal_is_relative = true;
  down.matrices["v_max"] = (Eigen::MatrixXd(2, 1) << 0.1, 0.5).finished();
  down.attributes = {{"role", "guarded_move"}, {"reference_frame", "world"}, {"interpolation_type", "linear"}};
  ha.modes.push_back({"descend", "rxControlSet", "descend_set", {wait_s > 0 ? hold : down}, {}, false});
  ha.modes.push_back({"finished", "rxControlSet", "finished_set", {hold}, {}, false});
  ha.modes.push_back({"safety_stop", "rxControlSet", "safety_set", {}, {}, true});
  HaJumpCondition c;
  if (wait_s > 0) {
    c.sensor_type = "ClockSensor";
    c.goal = Eigen::MatrixXd::Constant(1, 1, wait_s);
  } else {
    c.sensor_type = "ForceTorqueSensor";
    c.sensor_frame = "world";
    c.goal = (Eigen::MatrixXd(6, 1) << 0, 0, 5, 0, 0, 0).finished();
    c.norm_weights = (Eigen::MatrixXd(6, 1) << 0, 0, 1, 0, 0, 0).finished();
  }
  c.criterion = JumpCriterion::kThreshUpperBound;
  c.goal_is_relative = true;
  ha.switches.push_back({"support_contact", "descend", "finished", {c}, false});
  HaJumpCondition limit;
  limit.sensor_type = "ForceTorqueSensor";
  limit.sensor_frame = "EE";
  limit.criterion = JumpCriterion::kNormL1;
  limit.goal = Eigen::MatrixXd::Zero(6, 1);
  limit.norm_weights = (Eigen::MatrixXd(6, 1) << 1, 1, 1, 0, 0, 0).finished();
  limit.epsilon = 35;
  limit.negate = true;
  ha.switches.push_back({"descend_force_limit", "descend", "safety_stop", {limit}, true});
  return ha;
}

msg::ExecuteRequest request(const HybridAutomaton& ha, const std::string& plan_id) {
  msg::ExecuteRequest m;
  m.plan_id(plan_id);
  m.automaton(convert::toMsg(ha));
  m.time_limit_s(20);
  return m;
}

// TCP 8 cm above the floor.
Eigen::VectorXd startPose(const robot::RobotSetup& s) {
  Eigen::VectorXd q = Eigen::VectorXd::Zero(s.model.dof());
  q[2] = 0.08;
  return q;
}

struct Peer {
  explicit Peer(int domain)
      : participant(bus::createParticipant({.domain_id = domain, .name = "executor_test", .profile_file = ""})),
        setup(gantry()),
        robot(*participant, setup, startPose(setup)),
        client(*participant, bus::topics::kExecuteRequest, bus::topics::kExecuteReply, "executor_test"),
        events(*participant, bus::topics::kExecutionEvents),
        health(*participant, bus::topics::kHealth) {}

  // Replies reach us once the process answers a request it refuses at once.
  void connect(ChildProcess& service) {
    ASSERT_TRUE(client.waitForServer(20s)) << service.output();
    ASSERT_TRUE(robot.matched(20s)) << service.output();
    ASSERT_TRUE(ece::test::answersPing(client, msg::ExecuteRequest{})) << service.output();
  }
  msg::ExecuteResult call(const msg::ExecuteRequest& req, std::chrono::milliseconds timeout = 40s) {
    std::string error;
    auto rep = client.call(req, timeout, &error);
    EXPECT_TRUE(rep.has_value()) << error;
    return rep.value_or(msg::ExecuteResult{});
  }
  std::vector<msg::ExecutionEvent> eventsOf(const std::string& plan_id, std::chrono::milliseconds wait = 2s) {
    std::vector<msg::ExecutionEvent> out;
    const auto end = std::chrono::steady_clock::now() + wait;
    while (std::chrono::steady_clock::now() < end) {
      auto e = events.takeFor(100ms);
      if (!e || e->plan_id() != plan_id) continue;
      out.push_back(*e);
      if (e->type() == msg::EXEC_SUCCEEDED || e->type() == msg::EXEC_FAILED) break;
    }
    return out;
  }

  std::shared_ptr<bus::Participant> participant;
  robot::RobotSetup setup;
  RobotPeer robot;
  ExecClient client;
  bus::Subscriber<msg::ExecutionEvent> events;
  bus::Subscriber<msg::Health> health;
};

TEST(ContingencyExecutorService, ShortAutomatonCompletesAcrossVendors) {
  const int domain = ECE_EXEC_DOMAIN + 0;
  auto service = startService(domain, "complete");
  Peer peer(domain);
  ASSERT_EQ(std::string(peer.participant->vendor()), ECE_CLIENT_VENDOR);
  bus::Subscriber<msg::Heartbeat> heartbeats(*peer.participant, bus::topics::kHeartbeat);
  peer.connect(*service);
  ece::test::expectHeartbeatFromOtherVendor(heartbeats, "contingency_executor", ECE_CLIENT_VENDOR);

  const msg::ExecuteResult r = peer.call(request(automaton(), "short-1"));
  EXPECT_TRUE(r.success()) << r.error() << "\n" << service->output();
  EXPECT_EQ(r.plan_id(), "short-1");
  EXPECT_EQ(r.final_mode(), "finished");
  EXPECT_EQ(r.modes(), (std::vector<std::string>{"descend", "finished"}));
  EXPECT_GT(r.duration_s(), 0.5);                                  // 8 cm at 0.1 m/s
  EXPECT_NEAR(peer.robot.tcp().translation().z(), -0.005, 0.004);  // stopped by the floor's 5 N

  const auto events = peer.eventsOf("short-1");
  ASSERT_GE(events.size(), 3u);
  EXPECT_EQ(events.front().type(), msg::EXEC_STARTED);
  EXPECT_EQ(events[1].type(), msg::EXEC_MODE_SWITCHED);
  EXPECT_EQ(events[1].switch_name(), "support_contact");
  EXPECT_EQ(events[1].mode(), "finished");
  EXPECT_EQ(events.back().type(), msg::EXEC_SUCCEEDED);

  const auto commands = peer.robot.received();
  ASSERT_GT(commands.size(), 50u);  // streamed at 100 Hz
  EXPECT_EQ(commands.front().type(), msg::CMD_CARTESIAN_POSE);
  EXPECT_EQ(commands.back().type(), msg::CMD_JOINT_POSITION);  // finished holds the joints
  EXPECT_EQ(commands.back().joint_names().size(), 7u);
  for (std::size_t i = 1; i < commands.size(); ++i) {
    EXPECT_GT(commands[i].sequence_number(), commands[i - 1].sequence_number());
  }
}

TEST(ContingencyExecutorService, BadRequestsAreRefusedWithReasons) {
  const int domain = ECE_EXEC_DOMAIN + 1;
  auto service = startService(domain, "bad");
  Peer peer(domain);
  peer.connect(*service);

  HybridAutomaton ha = automaton();
  ha.modes[0].controllers[0].attributes["role"] = "dance";
  msg::ExecuteResult r = peer.call(request(ha, "bad-role"));
  EXPECT_FALSE(r.success());
  EXPECT_NE(r.error().find("invalid request: automaton: mode \"descend\", controller \"guarded_descent\": unknown role "
                           "\"dance\""),
            std::string::npos)
      << r.error();
  EXPECT_TRUE(ece::test::waitHealth(peer.health, "input:ece/execute/request", "unknown role", 5s));

  msg::ExecuteRequest m = request(automaton(), "bad-policy");
  m.approach().joint_names({"x", "elbow"});
  m.approach().nodes().resize(2);
  m.approach().nodes()[1].id(1);
  msg::PolicyEdge e;
  e.from_node(0);
  e.to_node(1);
  e.target().q({0.0, 0.0});
  m.approach().edges().push_back(e);
  r = peer.call(m);
  EXPECT_NE(r.error().find("invalid request: approach.joint_names[1] = \"elbow\" is not an active joint of gantry"),
            std::string::npos)
      << r.error();

  m = request(automaton(), "nan");
  m.time_limit_s(std::nan(""));
  EXPECT_EQ(peer.call(m).error(), "invalid request: time_limit_s = nan must be finite and >= 0 (0: the default)");
  for (const auto& c : peer.robot.received()) EXPECT_NE(c.type(), msg::CMD_CARTESIAN_POSE) << "a refused plan moved";

  // Still serving.
  EXPECT_TRUE(peer.call(request(automaton(), "good")).success());
}

TEST(ContingencyExecutorService, SecondRequestWhileRunningIsRefused) {
  const int domain = ECE_EXEC_DOMAIN + 2;
  auto service = startService(domain, "busy");
  Peer peer(domain);
  peer.connect(*service);
  ExecClient second(*peer.participant, bus::topics::kExecuteRequest, bus::topics::kExecuteReply, "second");
  ASSERT_TRUE(second.waitForServer(10s));

  auto first = std::async(std::launch::async, [&] { return peer.call(request(automaton(3.0), "long")); });
  // Wait until it runs.
  bool started = false;
  for (int i = 0; i < 50 && !started; ++i) {
    auto e = peer.events.takeFor(100ms);
    started = e && e->plan_id() == "long" && e->type() == msg::EXEC_STARTED;
  }
  ASSERT_TRUE(started) << service->output();
  const auto t = std::chrono::steady_clock::now();
  std::string error;
  auto busy = second.call(request(automaton(), "intruder"), 5s, &error);
  ASSERT_TRUE(busy) << error;
  EXPECT_LT(std::chrono::steady_clock::now() - t, 2s);  // at once, not after the run
  EXPECT_FALSE(busy->success());
  EXPECT_EQ(busy->error(), "busy: plan \"long\" is running (one run at a time); ask again when it has ended");
  const msg::ExecuteResult r = first.get();
  EXPECT_TRUE(r.success()) << r.error();
  EXPECT_EQ(r.plan_id(), "long");
  // The refused plan never runs later from the queue.
  std::this_thread::sleep_for(500ms);
  for (const auto& e : peer.eventsOf("intruder", 300ms)) ADD_FAILURE() << "intruder event " << e.detail();
}

TEST(ContingencyExecutorService, SilentRobotIsStopped) {
  const int domain = ECE_EXEC_DOMAIN + 3;
  auto service = startService(domain, "silence");
  Peer peer(domain);
  peer.connect(*service);
  auto run = std::async(std::launch::async, [&] { return peer.call(request(automaton(5.0), "silence")); });
  std::this_thread::sleep_for(1s);
  peer.robot.silent = true;
  const msg::ExecuteResult r = run.get();
  EXPECT_FALSE(r.success());
  EXPECT_NE(r.error().find("sensor silence: no joint state for"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("(sensor_timeout_s = 0.3)"), std::string::npos) << r.error();
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(peer.robot.received().back().type(), msg::CMD_STOP);
  peer.robot.silent = false;
}

TEST(ContingencyExecutorService, SigtermDuringARunStopsTheRobotAndExits) {
  const int domain = ECE_EXEC_DOMAIN + 4;
  auto service = startService(domain, "sigterm");
  Peer peer(domain);
  peer.connect(*service);
  auto run = std::async(std::launch::async, [&] {
    std::string error;
    return peer.client.call(request(automaton(10.0), "term"), 15s, &error);
  });
  std::this_thread::sleep_for(1s);
  ASSERT_EQ(::kill(service->pid(), SIGTERM), 0);
  const auto t = std::chrono::steady_clock::now();
  ASSERT_TRUE(service->waitExit(5s)) << service->output();
  EXPECT_LT(std::chrono::steady_clock::now() - t, 3s);
  EXPECT_EQ(service->exitCode().value_or(-1), 0) << service->output();
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(peer.robot.received().back().type(), msg::CMD_STOP);
  const auto reply = run.get();  // the cancelled run's reply, if it made it out
  if (reply) {
    EXPECT_NE(reply->error().find("cancelled: the executor is shutting down"), std::string::npos) << reply->error();
  }
}

}  // namespace
