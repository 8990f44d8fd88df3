// Integration: a real simulator process of one DDS vendor (ECE_SERVICE_BIN) driven by a
// test client of the other vendor, as the contingency executor drives it. Each test binary
// uses 5 domains of 200-209 (the fastdds client 200-204, the cyclonedds client 205-209) and
// reaps every process it starts by PID.
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "common/core/yaml.hpp"
#include "services/simulator/test/test_util.hpp"
#include "tests/support/service_process.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <fstream>

namespace {

using namespace std::chrono_literals;
using ece::test::ChildProcess;
namespace sim = ece::simulator;

int domain(int n) { return 200 + (ECE_DOMAIN_BASE - 200) / 2 + n; }

std::unique_ptr<ChildProcess> startService(int d, const std::string& name, std::vector<std::string> args = {}) {
  return ece::test::startService("simulator", d, name, std::move(args));
}

struct Peer {
  explicit Peer(int d)
      : participant(ece::bus::createParticipant({.domain_id = d, .name = "simulator_test", .profile_file = ""})),
        commands(*participant, ece::bus::topics::kRobotCommand),
        joints(*participant, ece::bus::topics::kJointStates),
        wrenches(*participant, ece::bus::topics::kWrench),
        events(*participant, ece::bus::topics::kContactEvents),
        health(*participant, ece::bus::topics::kHealth),
        heartbeats(*participant, ece::bus::topics::kHeartbeat),
        points(*participant, ece::bus::topics::kPoints) {}

  // The first joint state (the process is up and matched).
  ece::msg::JointState waitJoints(ChildProcess& service) {
    std::optional<ece::msg::JointState> js;
    for (int i = 0; i < 200 && !js; ++i) js = joints.takeFor(100ms);
    EXPECT_TRUE(js) << service.output();
    EXPECT_TRUE(commands.waitForSubscribers(1, 10s)) << service.output();
    EXPECT_TRUE(health.waitForPublishers(1, 10s)) << service.output();  // bad-command reports must not be lost
    return js.value_or(ece::msg::JointState{});
  }
  // The newest sample of a stream that never pauses (100 Hz): read for 100 ms, keep the last.
  template <class T>
  static std::optional<T> latest(ece::bus::Subscriber<T>& sub) {
    std::optional<T> last;
    const auto end = std::chrono::steady_clock::now() + 100ms;
    while (std::chrono::steady_clock::now() < end)
      if (auto x = sub.takeFor(20ms)) last = std::move(x);
    return last;
  }
  ece::msg::JointState latestJoints() { return latest(joints).value_or(ece::msg::JointState{}); }
  void send(const sim::Command& c, double max_force = 0) {
    ece::msg::RobotCommand m;
    m.header().frame_id(c.frame_id);
    m.sequence_number(++seq);
    switch (c.type) {
      case sim::CommandType::kJointPosition: m.type(ece::msg::CMD_JOINT_POSITION); break;
      case sim::CommandType::kJointVelocity: m.type(ece::msg::CMD_JOINT_VELOCITY); break;
      case sim::CommandType::kCartesianPose: m.type(ece::msg::CMD_CARTESIAN_POSE); break;
      case sim::CommandType::kHand: m.type(ece::msg::CMD_HAND); break;
      case sim::CommandType::kStop: m.type(ece::msg::CMD_STOP); break;
    }
    m.joint_names(c.joint_names);
    m.positions(c.positions);
    m.velocities(c.velocities);
    m.pose().position(ece::convert::toMsg(c.position));
    m.pose().orientation().x(c.orientation_xyzw[0]);
    m.pose().orientation().y(c.orientation_xyzw[1]);
    m.pose().orientation().z(c.orientation_xyzw[2]);
    m.pose().orientation().w(c.orientation_xyzw[3]);
    m.max_force(max_force > 0 ? max_force : c.max_force);
    commands.publish(m);
  }
  // Streams c at 50 Hz for `seconds`.
  void stream(const sim::Command& c, std::chrono::milliseconds d) {
    const auto end = std::chrono::steady_clock::now() + d;
    while (std::chrono::steady_clock::now() < end) {
      send(c);
      std::this_thread::sleep_for(20ms);
    }
  }
  std::optional<ece::msg::Health> waitHealth(const std::string& source, const std::string& needle) {
    return ece::test::waitHealth(health, source, needle, 10s);
  }
  // Sends c once a second until its health report arrives (10 s at most): our health reader
  // can match the service's writer before that writer matches it, and a report published in
  // between is lost. Within the services' health burst (5 a second per source).
  std::optional<ece::msg::Health> sendUntilHealth(const sim::Command& c, const std::string& source,
                                                  const std::string& needle) {
    for (int i = 0; i < 10; ++i) {
      send(c);
      if (auto h = ece::test::waitHealth(health, source, needle, 1s)) return h;
    }
    return std::nullopt;
  }

  std::shared_ptr<ece::bus::Participant> participant;
  ece::bus::Publisher<ece::msg::RobotCommand> commands;
  ece::bus::Subscriber<ece::msg::JointState> joints;
  ece::bus::Subscriber<ece::msg::WrenchStamped> wrenches;
  ece::bus::Subscriber<ece::msg::ContactEvent> events;
  ece::bus::Subscriber<ece::msg::Health> health;
  ece::bus::Subscriber<ece::msg::Heartbeat> heartbeats;
  ece::bus::Subscriber<ece::msg::PointCloud> points;
  std::uint64_t seq = 0;
};

sim::Command jointCommand(const std::string& joint, double q) {
  sim::Command c;
  c.type = sim::CommandType::kJointPosition;
  c.joint_names = {joint};
  c.positions = {q};
  return c;
}

TEST(SimulatorService, PublishesJointStatesWrenchAndCameraAndFollowsCommands) {
  const int d = domain(0);
  Peer peer(d);
  auto service = startService(d, "follows");
  ece::test::expectHeartbeatFromOtherVendor(peer.heartbeats, "simulator", ECE_CLIENT_VENDOR);
  const ece::msg::JointState first = peer.waitJoints(*service);
  ASSERT_EQ(first.name().size(), 9u) << service->output();
  EXPECT_EQ(first.name()[0], "panda_joint1");
  EXPECT_EQ(first.position().size(), 9u);
  EXPECT_EQ(first.velocity().size(), 9u);
  // About the control rate (100 Hz; best effort on a loaded machine: at least half).
  int n = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < 1s)
    if (peer.joints.takeFor(50ms)) ++n;
  EXPECT_GE(n, 50) << service->output();
  auto w = peer.wrenches.takeFor(2s);
  ASSERT_TRUE(w);
  EXPECT_EQ(w->header().frame_id(), "EE");
  // The camera: an organized cloud of the scene, soon after start.
  auto cloud = peer.points.takeFor(10s);
  ASSERT_TRUE(cloud) << service->output();
  EXPECT_EQ(cloud->width(), 640u);
  EXPECT_EQ(cloud->height(), 480u);
  // A streamed joint target is reached.
  peer.stream(jointCommand("panda_joint1", 0.3), 1500ms);
  const ece::msg::JointState js = peer.latestJoints();
  ASSERT_EQ(js.position().size(), 9u);
  EXPECT_NEAR(js.position()[0], 0.3, 0.01);
}

TEST(SimulatorService, BadCommandsAreReportedAndTheProcessKeepsRunning) {
  const int d = domain(1);
  Peer peer(d);
  auto service = startService(d, "bad");
  peer.waitJoints(*service);
  const std::string source = "input:ece/robot_command";
  EXPECT_TRUE(peer.sendUntilHealth(jointCommand("elbow", 0.1), source, "'elbow' is not an active joint of panda")) << service->output();
  sim::Command p;
  p.type = sim::CommandType::kCartesianPose;
  p.orientation_xyzw = Eigen::Vector4d(0, 0, 0, 2);
  EXPECT_TRUE(peer.sendUntilHealth(p, source, "not a unit quaternion (norm 2)")) << service->output();
  sim::Command h;
  h.type = sim::CommandType::kHand;
  h.positions = {std::nan("")};
  EXPECT_TRUE(peer.sendUntilHealth(h, source, "closure must be in [0, 1]")) << service->output();
  EXPECT_TRUE(service->running());
  EXPECT_TRUE(peer.joints.takeFor(2s));
  service->signal(SIGTERM);
  ASSERT_TRUE(service->waitExit(5s)) << service->output();
  EXPECT_EQ(service->exitCode(), 0) << service->output();
}

TEST(SimulatorService, DescendingOntoTheFloorReportsContactAndForce) {
  const int d = domain(2);
  Peer peer(d);
  auto service = startService(d, "contact");
  peer.waitJoints(*service);
  // Where the floor is: from the same config the process reads.
  auto local = sim::test::makeSim();
  const Eigen::Vector2d xy(0.0, -0.05);
  const double z0 = sim::test::floorZ(*local, xy);
  peer.stream(sim::test::pose(sim::test::topDown({xy.x(), xy.y(), z0 + 0.05})), 3000ms);
  while (peer.events.takeFor(10ms)) {
  }
  peer.stream(sim::test::pose(sim::test::topDown({xy.x(), xy.y(), z0 + 0.012 - 0.003})), 1500ms);
  std::optional<ece::msg::ContactEvent> made;
  for (int i = 0; i < 20 && !made; ++i) {
    auto e = peer.events.takeFor(100ms);
    if (e && e->made()) made = e;
  }
  ASSERT_TRUE(made) << service->output();
  ASSERT_FALSE(made->contact_state().contacts().empty());
  bool floor = false;
  for (const auto& c : made->contact_state().contacts()) floor |= c.surface() == "bin_floor" && c.normal().z() > 0.9;
  EXPECT_TRUE(floor);
  const auto w = Peer::latest(peer.wrenches);
  ASSERT_TRUE(w);
  const auto& f = w->wrench().force();
  EXPECT_GT(std::sqrt(f.x() * f.x() + f.y() * f.y() + f.z() * f.z()), 4.0);  // GoDown's surface threshold
}

TEST(SimulatorService, WatchdogStopsTheArmWhenCommandsStop) {
  const int d = domain(3);
  Peer peer(d);
  auto service = startService(d, "watchdog");
  peer.waitJoints(*service);
  // A 2 s move, then silence (a dead executor). Resent until the arm moves: our writer can
  // match the service's reader before that reader matches it, and a command sent in between
  // is lost. Each resend restarts the 0.5 s watchdog, which the arm outlives.
  const double q0 = peer.latestJoints().position().at(0);
  bool moving = false;
  for (int i = 0; i < 50 && !moving; ++i) {
    peer.send(jointCommand("panda_joint1", 2.5));
    moving = std::abs(peer.latestJoints().position().at(0) - q0) > 1e-3;
  }
  ASSERT_TRUE(moving) << service->output();
  EXPECT_TRUE(peer.waitHealth("watchdog", "no command for")) << service->output();
  const double q1 = peer.latestJoints().position().at(0);
  std::this_thread::sleep_for(300ms);
  EXPECT_NEAR(peer.latestJoints().position().at(0), q1, 1e-9);
  EXPECT_LT(q1, 1.5);
}

TEST(SimulatorService, BadConfigExitsTwoNamingTheKey) {
  for (const auto& [set, needle] : std::vector<std::pair<std::string, std::string>>{
           {"control_rate_hz=-1", "control_rate_hz: must be in (0, 1000]"},
           {"contact.stiffness_n_per_m=0", "contact.stiffness_n_per_m: must be > 0"},
           {"arm.speed=3", "arm.speed: unknown key"},
           {"robot.tcp_link=hand", "robot.tcp_link: \"hand\" is not a link of panda"}}) {
    auto service = startService(domain(4), "badconfig", {"--set", set});
    ASSERT_TRUE(service->waitExit(10s)) << service->output();
    EXPECT_EQ(service->exitCode(), 2) << service->output();
    EXPECT_NE(service->output().find(needle), std::string::npos) << service->output();
  }
}

TEST(SimulatorService, FaultsFileInjectsAPhantomContact) {
  const int d = domain(4);
  const std::string dir = ece::test::freshTempDir("simulator", "faults");
  std::ofstream(dir + "/faults.yaml") << "faults:\n  - {type: phantom_contact, at_s: 0.2, duration_s: 0.3, "
                                         "link: panda_leftfinger, surface: bin_wall_1, normal: [1, 0, 0]}\n";
  Peer peer(d);
  auto service = startService(d, "faults", {"--faults", dir + "/faults.yaml"});
  peer.waitJoints(*service);
  sim::Command h;
  h.type = sim::CommandType::kHand;
  h.positions = {0.0};
  ASSERT_TRUE(peer.events.waitForPublishers(1, 10s)) << service->output();
  // The first command that arrives starts the fault clock; it is resent until the contact is
  // made, since one sent before the service's reader matched our writer is lost (later ones
  // change nothing: the hand stays open).
  std::optional<ece::msg::ContactEvent> made, lost;
  for (int i = 0; i < 50 && !lost; ++i) {
    if (!made) peer.send(h);
    auto e = peer.events.takeFor(100ms);
    if (e && e->made()) made = e;
    if (e && !e->made() && made) lost = e;
  }
  ASSERT_TRUE(made) << service->output();
  ASSERT_EQ(made->contact_state().contacts().size(), 1u);
  EXPECT_EQ(made->contact_state().contacts()[0].surface(), "bin_wall_1");
  EXPECT_EQ(made->contact_state().contacts()[0].robot_link(), "panda_leftfinger");
  ASSERT_TRUE(lost) << service->output();
  EXPECT_TRUE(lost->contact_state().contacts().empty());
  EXPECT_TRUE(peer.waitHealth("fault", "injected phantom_contact #0")) << service->output();
}

}  // namespace
