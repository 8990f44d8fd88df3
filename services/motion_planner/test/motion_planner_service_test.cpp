// Integration: a real motion_planner process of one DDS vendor (ECE_SERVICE_BIN) against a
// test client linked with the other vendor's bus. Each test picks its own ECE domain
// (ECE_DOMAIN_BASE + n, within 80-99) and reaps every process it starts by PID.
#include "common/bus/bus.hpp"
#include "common/convert/planning.hpp"
#include "common/planning/scene.hpp"
#include "services/motion_planner/motion_planner.hpp"
#include "services/motion_planner/test/test_util.hpp"
#include "tests/support/service_process.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <regex>

namespace {

namespace fs = std::filesystem;
namespace mp = ece::motion_planner;
using namespace std::chrono_literals;
using ece::test::ChildProcess;
using PlanClient = ece::bus::Client<ece::msg::PlanRequest, ece::msg::PlanResult>;

const std::string kScenes = std::string(ECE_SOURCE_DIR) + "/deploy/scenes";
const std::string kRequestSource = "input:ece/plan/request";

std::string tempDir(const std::string& name) { return ece::test::freshTempDir("motion_planner", name); }

std::unique_ptr<ChildProcess> startService(int domain, const std::string& name, std::vector<std::string> args = {}) {
  return ece::test::startService("motion_planner", domain, name, std::move(args));
}

// grasping-pomdp by name: Table 3.1 particles, the scene's noise, a generous time limit
// (ceet_b solves it in well under a second).
ece::msg::PlanRequest sceneRequest(const std::string& planner = "ceet_b", std::uint64_t seed = 3) {
  ece::msg::PlanRequest m;
  m.scene("grasping-pomdp");
  m.planner(planner);
  m.particles(20);
  m.time_limit(15.0);
  m.seed(seed);
  return m;
}

// The same problem where no plan exists: every particle within 1e-6 of the goal.
ece::msg::PlanRequest unsolvableRequest(double time_limit) {
  ece::msg::PlanRequest m = sceneRequest("cerrt");
  m.goal_tolerance(1e-6);
  m.time_limit(time_limit);
  return m;
}

struct Peer {
  explicit Peer(int domain)
      : participant(
            ece::bus::createParticipant({.domain_id = domain, .name = "motion_planner_test", .profile_file = ""})),
        client(*participant, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply, "motion_planner_test"),
        health(*participant, ece::bus::topics::kHealth) {}

  // Matched both ways is not yet "replies reach us" (see the grasp planner test): ask with a
  // request that is rejected at once until one reply comes back.
  void connect(ChildProcess& service) {
    ASSERT_TRUE(client.waitForServer(20s)) << service.output();
    ASSERT_TRUE(ece::test::answersPing(client, sceneRequest("connection_check"))) << service.output();
  }
  ece::msg::PlanResult call(const ece::msg::PlanRequest& req, std::chrono::milliseconds timeout = 30s) {
    std::string error;
    auto rep = client.call(req, timeout, &error);
    EXPECT_TRUE(rep.has_value()) << error;
    return rep.value_or(ece::msg::PlanResult{});
  }
  std::optional<ece::msg::Health> waitHealth(const std::string& source, const std::string& needle) {
    return ece::test::waitHealth(health, source, needle, 10s);
  }

  std::shared_ptr<ece::bus::Participant> participant;
  PlanClient client;
  ece::bus::Subscriber<ece::msg::Health> health;
};

// Exact equality of everything the wire carries in a policy.
void expectSamePolicy(const ece::msg::Policy& a, const ece::msg::Policy& b) {
  ASSERT_EQ(a.nodes().size(), b.nodes().size());
  ASSERT_EQ(a.edges().size(), b.edges().size());
  for (std::size_t i = 0; i < a.nodes().size(); ++i) {
    const auto& x = a.nodes()[i].belief();
    const auto& y = b.nodes()[i].belief();
    ASSERT_EQ(x.particles().size(), y.particles().size()) << "node " << i;
    for (std::size_t k = 0; k < x.particles().size(); ++k) EXPECT_EQ(x.particles()[k].q(), y.particles()[k].q());
    EXPECT_EQ(x.mean().q(), y.mean().q()) << "node " << i;
    EXPECT_EQ(x.covariance(), y.covariance()) << "node " << i;
    EXPECT_EQ(x.contact_state().contacts().size(), y.contact_state().contacts().size()) << "node " << i;
    EXPECT_EQ(a.nodes()[i].is_goal(), b.nodes()[i].is_goal());
  }
  for (std::size_t i = 0; i < a.edges().size(); ++i) {
    EXPECT_EQ(a.edges()[i].from_node(), b.edges()[i].from_node());
    EXPECT_EQ(a.edges()[i].to_node(), b.edges()[i].to_node());
    EXPECT_EQ(a.edges()[i].action(), b.edges()[i].action());
    EXPECT_EQ(a.edges()[i].target().q(), b.edges()[i].target().q());
    ASSERT_EQ(a.edges()[i].expected_contact().contacts().size(), b.edges()[i].expected_contact().contacts().size());
    for (std::size_t k = 0; k < a.edges()[i].expected_contact().contacts().size(); ++k) {
      EXPECT_EQ(a.edges()[i].expected_contact().contacts()[k].surface(),
                b.edges()[i].expected_contact().contacts()[k].surface());
    }
  }
}

TEST(MotionPlannerService, CrossVendorPlansGraspingPomdpDeterministically) {
  const int domain = ECE_DOMAIN_BASE + 0;
  auto service = startService(domain, "plan");
  Peer peer(domain);
  ASSERT_EQ(std::string(peer.participant->vendor()), ECE_CLIENT_VENDOR);
  ece::bus::Subscriber<ece::msg::Heartbeat> heartbeats(*peer.participant, ece::bus::topics::kHeartbeat);
  peer.connect(*service);

  const ece::msg::PlanResult rep = peer.call(sceneRequest());
  ASSERT_TRUE(rep.success()) << rep.error() << "\n" << service->output();
  EXPECT_EQ(rep.error(), "");
  EXPECT_EQ(rep.request().client_id(), peer.client.id());
  EXPECT_GT(rep.planning_time(), 0.0);
  EXPECT_LT(rep.planning_time(), 15.0);
  EXPECT_GT(rep.collision_checks(), 0u);

  // A conformant plan: a chain 0 -> 1 -> ... -> goal.
  const ece::msg::Policy& p = rep.policy();
  EXPECT_EQ(p.planner(), "ceet_b");
  EXPECT_NE(p.header().stamp().sec(), 0);
  ASSERT_GE(p.nodes().size(), 2u);
  EXPECT_GE(rep.tree_nodes(), p.nodes().size() - 1);
  EXPECT_EQ(p.root(), 0u);
  ASSERT_EQ(p.edges().size(), p.nodes().size() - 1);
  for (std::size_t i = 0; i < p.edges().size(); ++i) {
    EXPECT_EQ(p.edges()[i].from_node(), i);
    EXPECT_EQ(p.edges()[i].to_node(), i + 1);
    EXPECT_EQ(p.edges()[i].probability(), 1.0);
  }
  for (std::size_t i = 0; i + 1 < p.nodes().size(); ++i) EXPECT_FALSE(p.nodes()[i].is_goal()) << "node " << i;
  EXPECT_TRUE(p.nodes().back().is_goal());
  EXPECT_EQ(p.nodes().front().belief().particles().size(), 20u);

  // The policy decodes against the scene's robot and environment ...
  const ece::planning::Scene scene = ece::planning::loadScene(kScenes + "/grasping-pomdp").value();
  const auto model = ece::robot::RobotModel::fromUrdfFile(scene.request.robot_urdf_path);
  EXPECT_EQ(p.joint_names(), model.jointNames());
  auto policy = ece::convert::fromMsg(p, model, scene.request.environment);
  ASSERT_TRUE(policy) << policy.error();
  // ... ends where the scene's goal is and expects contact on the way (the corner).
  EXPECT_LT((policy->nodes().back().mean - scene.request.q_goal).norm(), scene.request.params.epsilon_goal);
  bool contact = false;
  for (const auto& e : policy->edges()) contact = contact || !e.observation.empty();
  EXPECT_TRUE(contact);

  // Same seed, same plan: again over DDS, and as the domain library plans it in-process.
  const ece::msg::PlanResult again = peer.call(sceneRequest());
  ASSERT_TRUE(again.success()) << again.error();
  expectSamePolicy(again.policy(), p);
  mp::PlanRequest local = scene.request;
  local.planner = "ceet_b";
  local.seed = 3;
  local.time_limit_s = 15;
  const mp::PlanResult expected = mp::planMotion(local);
  ASSERT_TRUE(expected.solved()) << expected.error;
  expectSamePolicy(ece::convert::toMsg(expected.policy, model, scene.request.environment, "ceet_b"), p);

  // Another seed, another plan (the seed reaches the planner).
  const ece::msg::PlanResult other = peer.call(sceneRequest("ceet_b", 4));
  ASSERT_TRUE(other.success()) << other.error();
  EXPECT_NE(other.policy().nodes()[1].belief().mean().q(), p.nodes()[1].belief().mean().q());

  ece::test::expectHeartbeatFromOtherVendor(heartbeats, "motion_planner", peer.participant->vendor());
}

TEST(MotionPlannerService, ContingentPolicyAndItsProgressReachAClientOfTheOtherVendor) {
  const int domain = ECE_DOMAIN_BASE + 8;
  auto service = startService(domain, "concerrt");
  Peer peer(domain);
  ece::bus::Subscriber<ece::msg::PlanProgress> progress(*peer.participant, ece::bus::topics::kPlanProgress);
  peer.connect(*service);
  ASSERT_TRUE(progress.waitForPublishers(1, 10s));

  ece::msg::PlanRequest req;
  req.scene("gripper-2d-tactile");
  req.planner("concerrt");
  req.particles(50);
  req.time_limit(3.0);
  req.seed(1);
  const ece::msg::PlanResult rep = peer.call(req);
  ASSERT_TRUE(rep.success()) << rep.error() << "\n" << service->output();
  const ece::msg::Policy& p = rep.policy();
  EXPECT_EQ(p.planner(), "concerrt");
  EXPECT_EQ(p.sensing().model(), "tactile");
  EXPECT_TRUE(p.contingent());
  // A DAG that branches on what the fingers feel, with P(pi) the mass that reaches a goal.
  const ece::planning::Scene scene = ece::planning::loadScene(kScenes + "/gripper-2d-tactile").value();
  const auto model = ece::robot::RobotModel::fromUrdfFile(scene.request.robot_urdf_path);
  auto policy = ece::convert::fromMsg(p, model, scene.request.environment);
  ASSERT_TRUE(policy) << policy.error();
  EXPECT_GT(policy->branchCount(), 0);
  EXPECT_GT(p.success_probability(), 0.0);
  EXPECT_LE(p.success_probability(), 1.0 + 1e-9);
  EXPECT_NEAR(p.success_probability(), ece::policy::successProbability(*policy), 1e-9);

  // Progress went out while planning, for this request, each message with the best policy so
  // far (a keep-last-1 topic: a slow reader may miss some, never the latest), P(pi) growing,
  // the last one the returned policy's.
  std::vector<ece::msg::PlanProgress> seen;
  while (auto m = progress.takeFor(2s)) {
    seen.push_back(std::move(*m));
    if (!seen.back().policy().nodes().empty() &&
        std::abs(seen.back().success_probability() - p.success_probability()) < 1e-12)
      break;
  }
  ASSERT_FALSE(seen.empty()) << service->output();
  double last = 0.0;
  for (const auto& m : seen) {
    EXPECT_EQ(m.request().client_id(), peer.client.id());
    EXPECT_EQ(m.planner(), "concerrt");
    if (m.policy().nodes().empty()) continue;
    EXPECT_GE(m.success_probability(), last - 1e-12);
    last = m.success_probability();
    auto mp = ece::convert::fromMsg(m.policy(), model, scene.request.environment);
    ASSERT_TRUE(mp) << mp.error();
    EXPECT_NEAR(ece::policy::successProbability(*mp), m.success_probability(), 1e-9);
  }
  EXPECT_NEAR(last, p.success_probability(), 1e-12);
}

TEST(MotionPlannerService, BadRequestsGetReasonsAndServiceKeepsServing) {
  const int domain = ECE_DOMAIN_BASE + 1;
  auto service = startService(domain, "bad_requests");
  Peer peer(domain);
  peer.connect(*service);

  auto expectRejected = [&](const ece::msg::PlanRequest& req, const std::string& reason) {
    const ece::msg::PlanResult rep = peer.call(req);
    EXPECT_FALSE(rep.success());
    EXPECT_NE(rep.error().find(reason), std::string::npos) << rep.error();
    EXPECT_TRUE(rep.policy().nodes().empty());
    EXPECT_EQ(rep.request().client_id(), peer.client.id());
  };
  expectRejected(sceneRequest("rrt_star"), "invalid request: planner 'rrt_star' is not known (known: ");
  ece::msg::PlanRequest m = sceneRequest();
  m.particles(0);
  expectRejected(m, "invalid request: parameters: particles = 0 must be in [1, 1e+06]");
  ASSERT_TRUE(peer.waitHealth(kRequestSource, "particles = 0")) << service->output();
  m = sceneRequest();
  m.start(ece::convert::toConfigurationMsg(Eigen::Vector2d(std::numeric_limits<double>::quiet_NaN(), 4.0)));
  expectRejected(m, "invalid request: start.q[0] is NaN");
  m = sceneRequest();
  m.goal(ece::convert::toConfigurationMsg(Eigen::Vector2d(6.5, 99.0)));
  expectRejected(m, "invalid request: q_goal[1] = 99 is outside the joint limits");
  m = sceneRequest();
  m.robot_urdf("<robot name='r'><link name='a'/><joint name='j' type='revolute'><parent link='a'/>");
  expectRejected(m, "invalid request: robot_urdf does not load: ");
  m = sceneRequest();
  m.scene("atlantis");
  expectRejected(m, "invalid request: scene 'atlantis' is not known (known: ");
  m = sceneRequest();
  m.parameters().push_back([] {
    ece::msg::Parameter p;
    p.name("beta");
    p.value(0.2);
    return p;
  }());
  expectRejected(m, "invalid request: parameters[0].name 'beta' is not a known parameter");
  expectRejected(unsolvableRequest(0.3), "no solution: time limit reached without a solution (cerrt, ");

  // A sample that does not decode gets no reply, but is reported on ece/health.
  auto raw = peer.participant->createWriter(std::string(ece::bus::topics::kPlanRequest.name),
                                            std::string(ece::bus::topics::kPlanRequest.type),
                                            ece::bus::qosFor(ece::bus::topics::kPlanRequest.qos));
  const std::vector<std::uint8_t> garbage = {0x00, 0x01, 0x00, 0x00, 0xff, 0xff, 0xff, 0x7f, 0x42};
  // A fresh writer: a volatile sample written before the service's reader matched it is lost.
  // The wait also starts a new health window of the source (the rejections above used its
  // burst of 5), so this report is published on its own, not only counted in a summary.
  ASSERT_TRUE(ece::bus::waitUntil([&] { return raw->matchedReaders() > 0; }, std::chrono::seconds(5)));
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  ASSERT_TRUE(raw->write(garbage.data(), garbage.size()));
  const auto h = peer.waitHealth(kRequestSource, "ece/plan/request: ");
  ASSERT_TRUE(h) << service->output();
  EXPECT_EQ(h->level(), ece::msg::HEALTH_ERROR);
  EXPECT_EQ(h->process(), "motion_planner");
  // A request writer without a reply reader makes the server wait for it before replying.
  raw.reset();

  // Still serving: a scene request, and an explicit one (URDF text + surfaces over the wire).
  EXPECT_TRUE(peer.call(sceneRequest()).success());
  mp::PlanRequest explicit_request = ece::planning::loadScene(kScenes + "/grasping-pomdp").value().request;
  explicit_request.planner = "ceet_b";
  explicit_request.time_limit_s = 15;
  const ece::msg::PlanRequest wire = ece::convert::toMsg(explicit_request);
  ASSERT_FALSE(wire.robot_urdf().empty());
  const ece::msg::PlanResult rep = peer.call(wire);
  EXPECT_TRUE(rep.success()) << rep.error();
  EXPECT_TRUE(service->running()) << service->output();
}

TEST(MotionPlannerService, SigtermDuringAPlanExitsZeroPromptly) {
  const int domain = ECE_DOMAIN_BASE + 2;
  auto service = startService(domain, "sigterm");
  Peer peer(domain);
  peer.connect(*service);
  // A 60 s plan that cannot succeed is running when the signal arrives.
  EXPECT_FALSE(peer.client.call(unsolvableRequest(60), 500ms).has_value());
  const auto t0 = std::chrono::steady_clock::now();
  service->signal(SIGTERM);
  ASSERT_TRUE(service->waitExit(3s)) << "still running 3 s after SIGTERM\n" << service->output();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(service->exitCode(), 0) << service->output();
  EXPECT_LT(s, 3.0);
  EXPECT_NE(service->output().find("cancelled"), std::string::npos) << service->output();
}

// A configuration problem: exit code 2 and a message naming the key, before serving.
void expectConfigRejected(const std::string& name, const std::vector<std::string>& args, const std::string& must_name) {
  auto service = startService(ECE_DOMAIN_BASE + 3, name, args);
  ASSERT_TRUE(service->waitExit(10s)) << service->output();
  EXPECT_EQ(service->exitCode(), 2) << service->output();
  EXPECT_NE(service->output().find(must_name), std::string::npos) << service->output();
  EXPECT_NE(service->output().find("bad configuration"), std::string::npos) << service->output();
}

TEST(MotionPlannerService, BadConfigExitsTwoNamingTheKey) {
  const std::string dir = tempDir("bad_config");
  std::ofstream(dir + "/typo.yaml") << "max_particels: 10\n";
  expectConfigRejected("unknown_key", {"--config", dir + "/typo.yaml"}, "unknown key 'max_particels'");
  expectConfigRejected("zero_particles", {"--set", "max_particles=0"}, "max_particles: must be >= 1");
  expectConfigRejected("wrong_type", {"--set", "max_time_limit_s=long"},
                       "max_time_limit_s: expected a number, got 'long'");
  expectConfigRejected("negative_limit", {"--set", "max_time_limit_s=-1"}, "max_time_limit_s: must be in (0, 1e6]");
  expectConfigRejected("zero_joints", {"--set", "max_joints=0"}, "max_joints: must be in [1, 100000]");
  expectConfigRejected("huge_reply", {"--set", "max_reply_bytes=1e12"}, "max_reply_bytes: expected an integer");
  expectConfigRejected("zero_tree", {"--set", "max_tree_values=0"}, "max_tree_values: must be in [1, 68719476736]");
  std::ofstream(dir + "/scenes.yaml") << "scenes_dir: no_such_folder\n";
  expectConfigRejected("missing_scenes", {"--config", dir + "/scenes.yaml"},
                       "scenes_dir: " + dir + "/no_such_folder is not a directory");
  expectConfigRejected("missing_scenes_flag", {"--scenes-dir", "/nonexistent/scenes"},
                       "--scenes-dir: /nonexistent/scenes is not a directory");
}

TEST(MotionPlannerService, ConfigLimitsAndScenesDirApply) {
  const int domain = ECE_DOMAIN_BASE + 4;
  const std::string scenes = tempDir("scenes");
  fs::copy(kScenes + "/grasping-pomdp", scenes + "/corner", fs::copy_options::recursive);
  auto service = startService(domain, "limits",
                              {"--scenes-dir", scenes, "--set", "max_particles=20", "--set", "max_time_limit_s=0.3"});
  Peer peer(domain);
  peer.connect(*service);

  ece::msg::PlanRequest m = sceneRequest();
  m.particles(21);
  ece::msg::PlanResult rep = peer.call(m);
  EXPECT_FALSE(rep.success());
  EXPECT_EQ(rep.error(), "invalid request: particles = 21 exceeds max_particles = 20");

  rep = peer.call(sceneRequest());  // only the copied scene is known here
  EXPECT_FALSE(rep.success());
  EXPECT_EQ(rep.error(), "invalid request: scene 'grasping-pomdp' is not known (known: corner)");

  m = sceneRequest("rrt_connect");  // milliseconds, well inside the 0.3 s limit
  m.scene("corner");
  rep = peer.call(m);
  EXPECT_TRUE(rep.success()) << rep.error();

  // A 100 s request is clamped to 0.3 s.
  m = unsolvableRequest(100);
  m.scene("corner");
  const auto t0 = std::chrono::steady_clock::now();
  rep = peer.call(m);
  EXPECT_FALSE(rep.success());
  EXPECT_NE(rep.error().find("no solution: time limit reached"), std::string::npos) << rep.error();
  EXPECT_LT(rep.planning_time(), 2.0);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10.0);

  // Any finite positive time limit is clamped, 1e308 too (README); NaN, inf and <= 0 are not.
  m = unsolvableRequest(1e308);
  m.scene("corner");
  rep = peer.call(m);
  EXPECT_NE(rep.error().find("no solution: time limit reached"), std::string::npos) << rep.error();
  EXPECT_LT(rep.planning_time(), 2.0);
  for (const auto& [limit, error] : std::vector<std::pair<double, std::string>>{
           {std::numeric_limits<double>::infinity(), "invalid request: time_limit is not finite (inf)"},
           {std::numeric_limits<double>::quiet_NaN(), "invalid request: time_limit is NaN"},
           {0.0, "invalid request: time_limit_s = 0 must be positive"},
           {-1.0, "invalid request: time_limit_s = -1 must be positive"}}) {
    m.time_limit(limit);
    EXPECT_EQ(peer.call(m).error(), error);
  }
}

using ece::test::residentBytes;

// The hostile robots of issue 12: a 3000-joint chain (~0.8 MB of URDF; before the limits it
// planned in 1 s and answered with a 72 MB covariance per node, which resends and the
// keep-all reply history grew to 11 GB) and a 1000-joint one are rejected naming the limit,
// resends included, without the process growing, and the service keeps serving.
TEST(MotionPlannerService, HostileRobotsAreRejectedWithinAMemoryBound) {
  const int domain = ECE_DOMAIN_BASE + 5;
  auto service = startService(domain, "hostile_robots");
  Peer peer(domain);
  peer.connect(*service);
  ASSERT_TRUE(peer.call(sceneRequest()).success());  // allocator and DDS warm
  const long rss0 = residentBytes(service->pid());
  ASSERT_GT(rss0, 0);

  long rss_max = rss0;
  for (const auto& [joints, error] : std::vector<std::pair<int, std::string>>{
           {3000, "bytes, more than max_urdf_bytes = 262144"},
           {1000, "robot_urdf does not load: robot has 1000 joints, more than max_joints = 64"},
           {65, "robot_urdf does not load: robot has 65 joints, more than max_joints = 64"}}) {
    ece::msg::PlanRequest m = sceneRequest();
    m.robot_urdf(mp::test::chainUrdf(joints));
    m.tool_frame("l" + std::to_string(joints));
    m.start(ece::convert::toConfigurationMsg(Eigen::VectorXd::Zero(joints)));
    m.goal(ece::convert::toConfigurationMsg(Eigen::VectorXd::Constant(joints, 0.5)));
    // Health is rate-limited per source (5 a second): a new window for the last case, so
    // its reports are published on their own.
    if (joints == 65) std::this_thread::sleep_for(std::chrono::milliseconds(1200));
    for (int resend = 0; resend < 5; ++resend) {
      const ece::msg::PlanResult rep = peer.call(m);
      EXPECT_FALSE(rep.success()) << joints;
      EXPECT_NE(rep.error().find(error), std::string::npos) << rep.error();
      EXPECT_TRUE(rep.policy().nodes().empty());
      rss_max = std::max(rss_max, residentBytes(service->pid()));
    }
  }
  ASSERT_TRUE(peer.waitHealth(kRequestSource, "more than max_joints = 64")) << service->output();
  EXPECT_TRUE(peer.call(sceneRequest()).success());
  EXPECT_TRUE(service->running()) << service->output();
  const long growth = std::max(rss_max, residentBytes(service->pid())) - rss0;
  std::cout << "motion_planner RSS " << rss0 / 1024 << " kB before, growth " << growth / 1024
            << " kB over 15 hostile requests\n";
  EXPECT_LT(growth, 100L << 20) << "RSS grew by " << growth / (1 << 20) << " MB";
}

// The reply limits apply after planning and before serializing; the belief limit before
// planning.
TEST(MotionPlannerService, ReplyAndBeliefLimitsApply) {
  {
    const int domain = ECE_DOMAIN_BASE + 6;
    auto service =
        startService(domain, "reply_limits", {"--set", "max_belief_values=39", "--set", "max_policy_nodes=1"});
    Peer peer(domain);
    peer.connect(*service);
    ece::msg::PlanRequest m = sceneRequest();  // 20 particles x 2 joints
    EXPECT_EQ(peer.call(m).error(), "invalid request: particles x dof = 20 x 2 = 40, more than max_belief_values = 39");
    m.particles(19);
    const ece::msg::PlanResult rep = peer.call(m);
    EXPECT_FALSE(rep.success());
    EXPECT_TRUE(std::regex_match(rep.error(),
                                 std::regex("plan too large: policy has [0-9]+ nodes, more than max_policy_nodes = 1")))
        << rep.error();
    EXPECT_GT(rep.tree_nodes(), 0u);
    EXPECT_TRUE(rep.policy().nodes().empty());
    ASSERT_TRUE(peer.waitHealth(kRequestSource, "plan too large")) << service->output();
  }
  const int domain = ECE_DOMAIN_BASE + 7;
  auto service = startService(domain, "reply_bytes", {"--set", "max_reply_bytes=2000"});
  Peer peer(domain);
  peer.connect(*service);
  const ece::msg::PlanResult rep = peer.call(sceneRequest());
  EXPECT_FALSE(rep.success());
  EXPECT_TRUE(std::regex_match(
      rep.error(),
      std::regex(
          "plan too large: reply would be [0-9]+ bytes \\([0-9]+ policy nodes\\), more than max_reply_bytes = 2000")))
      << rep.error();
  EXPECT_TRUE(service->running());
}

}  // namespace
