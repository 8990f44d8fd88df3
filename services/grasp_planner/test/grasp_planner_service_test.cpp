// Integration: a real grasp_planner process of one DDS vendor (ECE_SERVICE_BIN) against a
// test client linked with the other vendor's bus. Each test picks its own ECE domain
// (ECE_DOMAIN_BASE + n, within 60-79) and reaps every process it starts by PID.
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "services/grasp_planner/bin_picking.hpp"
#include "services/grasp_planner/test/test_graphs.hpp"
#include "services/grasp_planner/wire.hpp"
#include "tests/support/service_process.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <thread>

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using ece::test::ChildProcess;
using GraspClient = ece::bus::Client<ece::msg::GraspRequest, ece::msg::GraspPlan>;

std::string tempDir(const std::string& name) { return ece::test::freshTempDir("grasp_planner", name); }

std::unique_ptr<ChildProcess> startService(int domain, const std::string& name, std::vector<std::string> args = {}) {
  return ece::test::startService("grasp_planner", domain, name, std::move(args));
}

ece::grasp::PlannerConfig plannerConfig() {
  const std::string dir = ece::grasp::test::configDir();
  auto c = ece::grasp::loadPlannerConfig(dir + "/grasp_model.yaml", dir + "/hardware.yaml");
  EXPECT_TRUE(c) << c.error();
  return *c;
}

ece::msg::GraspRequest defaultRequest() { return ece::grasp::toMsg(ece::grasp::GraspRequest{}); }

// The client side of one test: participant of the client vendor, graph publisher, grasp
// client, health listener, all on `domain`.
struct Peer {
  explicit Peer(int domain)
      : participant(
            ece::bus::createParticipant({.domain_id = domain, .name = "grasp_planner_test", .profile_file = ""})),
        graphs(*participant, ece::bus::topics::kEceGraph),
        client(*participant, ece::bus::topics::kGraspRequest, ece::bus::topics::kGraspReply, "grasp_test"),
        health(*participant, ece::bus::topics::kHealth) {}

  // Matched both ways is not yet "replies reach us": the server's reply writer may match
  // our reader a moment after we see it, and a reply written before that is lost
  // (volatile). So ask until one reply comes back; any answer will do.
  void connect(ChildProcess& service) {
    ASSERT_TRUE(client.waitForServer(20s)) << service.output();
    ASSERT_TRUE(graphs.waitForSubscribers(1, 20s)) << service.output();
    ece::msg::GraspRequest ping = defaultRequest();
    ping.object_type("connection_check");
    ASSERT_TRUE(ece::test::answersPing(client, ping)) << service.output();
  }
  ece::msg::GraspPlan call(const ece::msg::GraspRequest& req) {
    std::string error;
    auto rep = client.call(req, 10s, &error);
    EXPECT_TRUE(rep.has_value()) << error;
    return rep.value_or(ece::msg::GraspPlan{});
  }
  // Asks until the reply is no longer "no (valid) graph yet": the graph travels on its
  // own topic, so a request right after publishing may overtake it.
  ece::msg::GraspPlan callOnceGraphArrived(const ece::msg::GraspRequest& req, const std::string& still_waiting) {
    const auto deadline = std::chrono::steady_clock::now() + 15s;
    ece::msg::GraspPlan rep;
    do {
      rep = call(req);
      if (rep.success() || rep.error().find(still_waiting) == std::string::npos) return rep;
      std::this_thread::sleep_for(20ms);
    } while (std::chrono::steady_clock::now() < deadline);
    return rep;
  }
  std::optional<ece::msg::Health> waitHealth(const std::string& source, const std::string& needle) {
    return ece::test::waitHealth(health, source, needle, 15s);
  }

  std::shared_ptr<ece::bus::Participant> participant;
  ece::bus::Publisher<ece::msg::EceGraph> graphs;
  GraspClient client;
  ece::bus::Subscriber<ece::msg::Health> health;
};

ece::msg::EceGraph binGraphMsg() { return ece::convert::toMsg(ece::grasp::makeBinPickingGraph(10)); }

TEST(GraspPlannerService, CrossVendorPlansTheBinGraph) {
  const int domain = ECE_DOMAIN_BASE + 0;
  auto service = startService(domain, "plan");
  Peer peer(domain);
  ASSERT_EQ(std::string(peer.participant->vendor()), ECE_CLIENT_VENDOR);
  ece::bus::Subscriber<ece::msg::Heartbeat> heartbeats(*peer.participant, ece::bus::topics::kHeartbeat);
  peer.connect(*service);

  const ece::EceGraph graph = ece::grasp::makeBinPickingGraph(10);
  ASSERT_TRUE(peer.graphs.publish(ece::convert::toMsg(graph)));
  const ece::msg::GraspPlan rep = peer.callOnceGraphArrived(defaultRequest(), "no ECE graph");
  ASSERT_TRUE(rep.success()) << rep.error() << "\n" << service->output();
  EXPECT_EQ(rep.error(), "");
  EXPECT_EQ(rep.request().client_id(), peer.client.id());

  // The same plan the domain library makes in-process.
  const ece::grasp::GraspPlanner planner(plannerConfig());
  const ece::grasp::GraspPlanResult expected = planner.plan(graph, ece::grasp::GraspRequest{});
  ASSERT_TRUE(expected.success) << expected.error;
  auto got = ece::grasp::fromMsg(rep, &graph);
  ASSERT_TRUE(got) << got.error();
  EXPECT_EQ(got->strategy.describe(), expected.strategy.describe());
  EXPECT_EQ(got->strategy.kind, expected.strategy.kind);
  EXPECT_EQ(got->strategy.probability, expected.strategy.probability);
  EXPECT_EQ(got->strategy.hand_yaw_deg, expected.strategy.hand_yaw_deg);
  ASSERT_FALSE(rep.automaton_xml().empty());
  EXPECT_EQ(rep.automaton_xml(), ece::toXml(expected.automaton));
  EXPECT_TRUE(ece::fromXml(rep.automaton_xml()));
  EXPECT_EQ(ece::toXml(got->automaton), rep.automaton_xml());

  ece::test::expectHeartbeatFromOtherVendor(heartbeats, "grasp_planner", peer.participant->vendor());
}

TEST(GraspPlannerService, BadInputGetsReasonsAndServiceKeepsServing) {
  const int domain = ECE_DOMAIN_BASE + 1;
  auto service = startService(domain, "bad_input");
  Peer peer(domain);
  peer.connect(*service);
  const std::string graph_source = "input:ece/ece_graph";

  // No graph yet.
  ece::msg::GraspPlan rep = peer.call(defaultRequest());
  EXPECT_FALSE(rep.success());
  EXPECT_NE(rep.error().find("no ECE graph received yet on ece/ece_graph"), std::string::npos) << rep.error();

  // A graph with a dangling edge is rejected, reported, and named in the reply.
  ece::msg::EceGraph dangling = binGraphMsg();
  dangling.edges()[0].to_node(99);
  ASSERT_TRUE(peer.graphs.publish(dangling));
  const std::string dangling_reason = "edges[0].to_node = 99 refers to a missing node";
  auto h = peer.waitHealth(graph_source, dangling_reason);
  ASSERT_TRUE(h) << service->output();
  EXPECT_EQ(h->level(), ece::msg::HEALTH_ERROR);
  EXPECT_EQ(h->process(), "grasp_planner");
  rep = peer.call(defaultRequest());
  EXPECT_FALSE(rep.success());
  EXPECT_NE(rep.error().find("the last one was rejected: " + dangling_reason), std::string::npos) << rep.error();

  // A valid graph, then bad requests: each fails with its reason.
  ASSERT_TRUE(peer.graphs.publish(binGraphMsg()));
  rep = peer.callOnceGraphArrived(defaultRequest(), "no valid ECE graph");
  ASSERT_TRUE(rep.success()) << rep.error();

  ece::msg::GraspRequest banana = defaultRequest();
  banana.object_type("banana");
  rep = peer.call(banana);
  EXPECT_FALSE(rep.success());
  EXPECT_NE(rep.error().find("object_type \"banana\""), std::string::npos) << rep.error();
  EXPECT_TRUE(rep.automaton_xml().empty());

  ece::msg::GraspRequest bad_field = defaultRequest();
  bad_field.min_probability(std::numeric_limits<double>::quiet_NaN());
  rep = peer.call(bad_field);
  EXPECT_FALSE(rep.success());
  EXPECT_NE(rep.error().find("invalid request: min_probability"), std::string::npos) << rep.error();

  ece::msg::GraspRequest hand = defaultRequest();
  hand.end_effector("");
  rep = peer.call(hand);
  EXPECT_FALSE(rep.success());
  EXPECT_EQ(rep.error(), "invalid request: end_effector is empty");

  ece::msg::GraspRequest lost = defaultRequest();  // a planner failure, not a field error
  lost.start_node("Q7");
  rep = peer.call(lost);
  EXPECT_FALSE(rep.success());
  EXPECT_NE(rep.error().find("start_node \"Q7\" is not a node of the graph"), std::string::npos) << rep.error();

  // A NaN pose later on: reported, the previous graph kept and used.
  ece::msg::EceGraph nan_pose = binGraphMsg();
  nan_pose.nodes()[3].frame().position().x(std::numeric_limits<double>::quiet_NaN());
  ASSERT_TRUE(peer.graphs.publish(nan_pose));
  ASSERT_TRUE(peer.waitHealth(graph_source, "nodes[3].frame.position.x is NaN (keeping the previous graph)"))
      << service->output();
  rep = peer.call(defaultRequest());
  EXPECT_TRUE(rep.success()) << rep.error();

  ASSERT_TRUE(peer.graphs.publish(dangling));
  ASSERT_TRUE(peer.waitHealth(graph_source, dangling_reason));
  rep = peer.call(defaultRequest());
  EXPECT_TRUE(rep.success()) << rep.error();
  EXPECT_FALSE(rep.automaton_xml().empty());
  EXPECT_TRUE(service->running()) << service->output();
}

TEST(GraspPlannerService, SigtermExitsZeroWithinTwoSeconds) {
  const int domain = ECE_DOMAIN_BASE + 2;
  auto service = startService(domain, "sigterm");
  Peer peer(domain);
  peer.connect(*service);
  ASSERT_TRUE(peer.graphs.publish(binGraphMsg()));
  ASSERT_TRUE(peer.callOnceGraphArrived(defaultRequest(), "no ECE graph").success());
  const auto t0 = std::chrono::steady_clock::now();
  service->signal(SIGTERM);
  ASSERT_TRUE(service->waitExit(2s)) << "still running 2 s after SIGTERM\n" << service->output();
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(service->exitCode(), 0) << service->output();
  EXPECT_LT(s, 2.0);
}

// A config file problem: exit code 2 and a message naming the key, before serving.
void expectConfigRejected(const std::string& name, const std::string& yaml, const std::string& must_name) {
  const std::string dir = tempDir(name);
  const std::string path = dir + "/grasp_planner.yaml";
  std::ofstream(path) << yaml;
  auto service = startService(ECE_DOMAIN_BASE + 3, name, {"--config", path});
  ASSERT_TRUE(service->waitExit(10s)) << service->output();
  EXPECT_EQ(service->exitCode(), 2) << service->output();
  EXPECT_NE(service->output().find(must_name), std::string::npos) << service->output();
  EXPECT_NE(service->output().find("bad configuration"), std::string::npos) << service->output();
}

TEST(GraspPlannerService, BadConfigExitsTwoNamingTheKey) {
  expectConfigRejected("unknown_key", "grasp_modle: model.yaml\n", "unknown key 'grasp_modle'");
  expectConfigRejected("wrong_type_int", "max_graph_nodes: lots\n", "max_graph_nodes: expected an integer, got 'lots'");
  expectConfigRejected("wrong_type_path", "grasp_model: [a, b]\n", "grasp_model: expected a string");
  expectConfigRejected("bad_limit", "max_graph_nodes: 0\n", "max_graph_nodes: must be >= 1");
  expectConfigRejected("missing_model", "grasp_model: /nonexistent/model.yaml\n", "/nonexistent/model.yaml");
}

TEST(GraspPlannerService, RelativeConfigPathsResolveAgainstTheConfigFile) {
  const int domain = ECE_DOMAIN_BASE + 6;
  const std::string dir = tempDir("relative_config");
  fs::create_directories(dir + "/models");
  fs::copy_file(ece::grasp::test::configDir() + "/grasp_model.yaml", dir + "/models/model.yaml");
  fs::copy_file(ece::grasp::test::configDir() + "/hardware.yaml", dir + "/models/hw.yaml");
  std::ofstream(dir + "/grasp_planner.yaml") << "grasp_model: models/model.yaml\nhardware: models/hw.yaml\n";
  auto service = startService(domain, "relative_config", {"--config", dir + "/grasp_planner.yaml"});
  Peer peer(domain);
  peer.connect(*service);
  ASSERT_TRUE(peer.graphs.publish(binGraphMsg()));
  EXPECT_TRUE(peer.callOnceGraphArrived(defaultRequest(), "no ECE graph").success()) << service->output();
  EXPECT_NE(service->output().find(dir + "/models/model.yaml"), std::string::npos) << service->output();
}

TEST(GraspPlannerService, OversizedGraphIsRejectedBeforeValidation) {
  const int domain = ECE_DOMAIN_BASE + 5;
  auto service = startService(domain, "oversized", {"--set", "max_graph_nodes=5"});
  Peer peer(domain);
  peer.connect(*service);
  ASSERT_TRUE(peer.graphs.publish(binGraphMsg()));  // 10 nodes
  ASSERT_TRUE(peer.waitHealth("input:ece/ece_graph", "nodes has 10 entries, more than max_graph_nodes = 5"))
      << service->output();
  const ece::msg::GraspPlan rep = peer.call(defaultRequest());
  EXPECT_FALSE(rep.success());
  EXPECT_NE(rep.error().find("max_graph_nodes = 5"), std::string::npos) << rep.error();
}

TEST(GraspPlannerService, PddlFlagWritesDomainAndProblemPerGraph) {
  const int domain = ECE_DOMAIN_BASE + 4;
  const std::string out = tempDir("pddl_out");
  auto service = startService(domain, "pddl", {"--pddl", out});
  Peer peer(domain);
  peer.connect(*service);
  ASSERT_TRUE(peer.graphs.publish(binGraphMsg()));
  ASSERT_TRUE(peer.callOnceGraphArrived(defaultRequest(), "no ECE graph").success());
  ASSERT_TRUE(fs::exists(out + "/domain.pddl")) << service->output();
  const std::string problem = out + "/problem_1_tennis_ball_60g.pddl";
  ASSERT_TRUE(fs::exists(problem)) << service->output();
  std::ifstream in(problem);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("(define (problem"), std::string::npos) << text.substr(0, 200);
}

// check_motion end to end: without a motion planner only the geometric checks apply (and
// Health says so); with a real motion_planner process (the client's vendor, so three
// processes and both vendors talk) the reply carries the approach and slide plans.
TEST(GraspPlannerService, CheckMotionUsesTheMotionPlannerProcess) {
  const int domain = ECE_DOMAIN_BASE + 7;
  auto service = startService(domain, "check_motion");
  Peer peer(domain);
  peer.connect(*service);
  // A pile of 25 beside a wall: the wall grasp (0.95) beats the pile alone (h(25) = 0.68,
  // Table 6.2's fit), with or without check_motion. (It used to be the pile alone, as
  // likely then and shorter, dropped by check_motion because its slide runs into the wall;
  // a pile of 100 ties them now, and the margin to walls ranks that slide last.)
  const auto ecUsed = [](const ece::msg::GraspPlan& p) {
    return p.strategy().steps().empty() ? std::string() : p.strategy().steps().back().to_node();
  };
  const ece::EceGraph graph = ece::grasp::test::tableScene(25, ece::grasp::test::WallSetup::kBeside);
  ASSERT_TRUE(peer.graphs.publish(ece::convert::toMsg(graph)));
  ece::msg::GraspPlan unchecked = peer.callOnceGraphArrived(defaultRequest(), "no ECE graph");
  ASSERT_TRUE(unchecked.success()) << unchecked.error();
  EXPECT_EQ(ecUsed(unchecked), "W");

  ece::msg::GraspRequest req = defaultRequest();
  req.check_motion(true);
  ece::msg::GraspPlan geometric = peer.call(req);
  ASSERT_TRUE(geometric.success()) << geometric.error() << "\n" << service->output();
  EXPECT_EQ(ecUsed(geometric), "W");
  EXPECT_TRUE(geometric.trajectories().empty());
  EXPECT_TRUE(peer.waitHealth("motion_check", "geometric checks only")) << service->output();

  ChildProcess motion_planner(ECE_MOTION_PLANNER_BIN, {"--domain", std::to_string(domain)}, {},
                              ece::test::freshTempDir("grasp_planner", "check_motion_mp") + "/service.log");
  ASSERT_TRUE(motion_planner.started());
  // Ask until the grasp planner has found the motion planner (it looks for server_wait_s).
  ece::msg::GraspPlan planned;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  do {
    planned = peer.call(req);
  } while (planned.success() && planned.trajectories().empty() && std::chrono::steady_clock::now() < deadline);
  ASSERT_TRUE(planned.success()) << planned.error() << "\n" << service->output() << "\n" << motion_planner.output();
  EXPECT_EQ(ecUsed(planned), "W");
  ASSERT_EQ(planned.trajectories().size(), 2u) << service->output() << "\n" << motion_planner.output();
  for (const ece::msg::Policy& p : planned.trajectories()) {
    EXPECT_EQ(p.planner(), "rrt_connect");
    EXPECT_EQ(p.joint_names(), (std::vector<std::string>{"x", "y", "z"}));
    EXPECT_GE(p.nodes().size(), 2u);
  }
  // The approach ends above the table, the slide moves the hand towards the wall (+x).
  const auto endOf = [](const ece::msg::Policy& p) { return p.nodes().back().belief().mean().q(); };
  const auto startOf = [](const ece::msg::Policy& p) { return p.nodes()[p.root()].belief().mean().q(); };
  EXPECT_LT(endOf(planned.trajectories()[0])[2], startOf(planned.trajectories()[0])[2] - 0.05);
  EXPECT_GT(endOf(planned.trajectories()[1])[0], startOf(planned.trajectories()[1])[0] + 0.05);
}

// Which planners exist is the motion planner's answer, not the grasp planner's config: a
// planner name the motion planner does not know comes back in its reply, passed on.
TEST(GraspPlannerService, UnknownMotionPlannerIsReportedByTheMotionPlanner) {
  const int domain = ECE_DOMAIN_BASE + 8;
  const std::string dir = tempDir("unknown_motion_planner");
  std::ofstream(dir + "/hardware.yaml") << "motion_check: {planner: astar}\n";
  std::ofstream(dir + "/grasp_planner.yaml") << "hardware: hardware.yaml\n";
  auto service = startService(domain, "unknown_motion_planner", {"--config", dir + "/grasp_planner.yaml"});
  ChildProcess motion_planner(ECE_MOTION_PLANNER_BIN, {"--domain", std::to_string(domain)}, {},
                              ece::test::freshTempDir("grasp_planner", "unknown_motion_planner_mp") + "/service.log");
  ASSERT_TRUE(motion_planner.started());
  Peer peer(domain);
  ASSERT_TRUE(
      peer.graphs.publish(ece::convert::toMsg(ece::grasp::test::tableScene(25, ece::grasp::test::WallSetup::kBeside))));
  ece::msg::GraspRequest req = defaultRequest();
  req.check_motion(true);
  // Only the wall grasp (0.95; the pile alone has 0.68): the error is its approach's.
  req.min_probability(0.9);
  peer.callOnceGraphArrived(req, "no ECE graph");
  ece::msg::GraspPlan rep;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  do {
    rep = peer.call(req);
  } while (rep.error().find("is not known") == std::string::npos && std::chrono::steady_clock::now() < deadline);
  EXPECT_FALSE(rep.success());
  EXPECT_NE(rep.error().find("motion infeasible: approach: invalid request: planner 'astar' is not known (known: "),
            std::string::npos)
      << rep.error() << "\n"
      << service->output();
}

// ---- hostile input (issue 12): domains ECE_HOSTILE_DOMAIN_BASE + 0..3 -----------------

// A graph the grasp planner must refuse on receipt: Health names the reason, and so does
// the reply of a request made while no valid graph exists.
void expectGraphRefused(Peer& peer, ChildProcess& service, const ece::msg::EceGraph& msg, const std::string& reason) {
  SCOPED_TRACE(reason);
  ASSERT_TRUE(peer.graphs.publish(msg));
  ASSERT_TRUE(peer.waitHealth("input:ece/ece_graph", reason)) << service.output();
  const ece::msg::GraspPlan rep = peer.call(defaultRequest());
  EXPECT_FALSE(rep.success());
  EXPECT_NE(rep.error().find("the last one was rejected: " + reason), std::string::npos) << rep.error();
}

TEST(GraspPlannerService, HostileGraphsAreRefusedNamingTheProblem) {
  const int domain = ECE_HOSTILE_DOMAIN_BASE + 0;
  auto service = startService(domain, "hostile_graphs");
  Peer peer(domain);
  peer.connect(*service);

  ece::msg::EceGraph camera = binGraphMsg();
  camera.header().frame_id("camera_depth_optical_frame");
  expectGraphRefused(peer, *service, camera,
                     "frame_id is \"camera_depth_optical_frame\", but the grasp planner plans in \"world\"");

  ece::msg::EceGraph no_yaw = binGraphMsg();
  no_yaw.nodes()[9].orientations_deg().clear();  // the pile P
  expectGraphRefused(peer, *service, no_yaw, "nodes[9].orientations_deg is empty (node \"P\"");

  ece::msg::EceGraph huge = binGraphMsg();
  huge.nodes()[9].pile_cardinality(2147483647);
  expectGraphRefused(peer, *service, huge,
                     "nodes[9].pile_cardinality = 2147483647 is more than max_pile_cardinality = 1000");

  ece::msg::EceGraph copies = binGraphMsg();
  const std::size_t n = copies.edges().size();
  for (int k = 0; k < 49; ++k) {
    for (std::size_t e = 0; e < n; ++e) copies.edges().push_back(copies.edges()[e]);
  }
  expectGraphRefused(peer, *service, copies,
                     "edges[" + std::to_string(n) + "] duplicates edges[0] (" +
                         binGraphMsg().nodes()[binGraphMsg().edges()[0].from_node()].id() + " -> " +
                         binGraphMsg().nodes()[binGraphMsg().edges()[0].to_node()].id() + ")");
  EXPECT_TRUE(service->running()) << service->output();
}

TEST(GraspPlannerService, DenseGraphAtTheLimitsIsAnsweredWithinTwoSeconds) {
  const int domain = ECE_HOSTILE_DOMAIN_BASE + 1;
  auto service = startService(domain, "dense_graph");
  Peer peer(domain);
  peer.connect(*service);
  const ece::EceGraph dense = ece::grasp::makeDenseGraph(1000, 99000);
  ASSERT_EQ(dense.edges.size(), 99000u);
  ASSERT_TRUE(peer.graphs.publish(ece::convert::toMsg(dense)));
  peer.callOnceGraphArrived(defaultRequest(), "no ECE graph");
  const long rss0 = ece::test::residentBytes(service->pid());
  long rss_max = rss0;
  for (const bool check_motion : {false, true}) {
    SCOPED_TRACE(check_motion ? "check_motion" : "symbolic");
    ece::msg::GraspRequest req = defaultRequest();
    req.check_motion(check_motion);
    const auto t0 = std::chrono::steady_clock::now();
    const ece::msg::GraspPlan rep = peer.call(req);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_LT(s, 2.0) << rep.error() << "\n" << service->output();
    // Answered, or refused with the budget named; never "no ECE graph".
    EXPECT_TRUE(rep.success() || rep.error().find("search budget exhausted") != std::string::npos)
        << rep.error() << "\n"
        << service->output();
    rss_max = std::max(rss_max, ece::test::residentBytes(service->pid()));
  }
  // The README's bound: a request at the graph limits costs well under 200 MB (measured
  // about 60 MB; one search state per node, not per (node, push)).
  EXPECT_LT(rss_max - rss0, 200L << 20) << "RSS " << rss0 << " -> " << rss_max;
}

// A motion_planner process that the grasp planner has matched and used once, then stopped
// (SIGSTOP): on the bus, but it never answers. Like one busy with another client's plan,
// or killed a moment ago (discovery keeps it for its lease time).
std::unique_ptr<ChildProcess> startStoppedMotionPlanner(int domain, const std::string& name, Peer& peer,
                                                        ChildProcess& service) {
  auto motion_planner = std::make_unique<ChildProcess>(
      ECE_MOTION_PLANNER_BIN, std::vector<std::string>{"--domain", std::to_string(domain)}, std::vector<std::string>{},
      ece::test::freshTempDir("grasp_planner", name + "_mp") + "/service.log");
  EXPECT_TRUE(motion_planner->started());
  ece::msg::GraspRequest req = defaultRequest();
  req.check_motion(true);
  ece::msg::GraspPlan planned;
  const auto deadline = std::chrono::steady_clock::now() + 30s;
  do {
    planned = peer.call(req);
  } while (planned.trajectories().empty() && std::chrono::steady_clock::now() < deadline);
  EXPECT_FALSE(planned.trajectories().empty()) << planned.error() << "\n"
                                               << service.output() << "\n"
                                               << motion_planner->output();
  motion_planner->signal(SIGSTOP);
  // kill() returns before every thread has stopped; a reply sent meanwhile would spoil the test.
  const auto stopped = [pid = motion_planner->pid()] {
    std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
    const std::string text((std::istreambuf_iterator<char>(stat)), std::istreambuf_iterator<char>());
    const auto close = text.rfind(')');
    return close != std::string::npos && close + 2 < text.size() && text[close + 2] == 'T';
  };
  for (int i = 0; i < 100 && !stopped(); ++i) std::this_thread::sleep_for(10ms);
  EXPECT_TRUE(stopped());
  std::this_thread::sleep_for(200ms);
  return motion_planner;
}

// Lets a stopped motion planner run again so that its SIGTERM (ChildProcess) ends it.
void resume(ChildProcess& p) { p.signal(SIGCONT); }

TEST(GraspPlannerService, MotionPlannerThatDoesNotAnswerIsReportedAsSuch) {
  const int domain = ECE_HOSTILE_DOMAIN_BASE + 2;
  auto service = startService(domain, "motion_no_answer", {"--set", "motion_reply_timeout_s=1"});
  Peer peer(domain);
  peer.connect(*service);
  ASSERT_TRUE(
      peer.graphs.publish(ece::convert::toMsg(ece::grasp::test::tableScene(25, ece::grasp::test::WallSetup::kBeside))));
  peer.callOnceGraphArrived(defaultRequest(), "no ECE graph");
  auto motion_planner = startStoppedMotionPlanner(domain, "motion_no_answer", peer, *service);

  ece::msg::GraspRequest req = defaultRequest();
  req.check_motion(true);
  const auto t0 = std::chrono::steady_clock::now();
  const ece::msg::GraspPlan rep = peer.call(req);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_FALSE(rep.success());
  // The pile-alone grasp is infeasible (it slides into the wall); the wall grasp got no answer.
  EXPECT_EQ(rep.error().rfind("the motion planner did not answer for wall grasp of P with W (approach: no reply within "
                              "1000 ms on 'ece/plan/reply')",
                              0),
            0u)
      << rep.error() << "\n"
      << service->output();
  EXPECT_EQ(rep.error().find("every strategy above min_probability is infeasible"), std::string::npos) << rep.error();
  EXPECT_LT(s, 4.0);  // one timeout per request, not one per candidate and phase
  EXPECT_TRUE(peer.waitHealth("motion_planner", "the motion planner did not answer for")) << service->output();
  resume(*motion_planner);
}

TEST(GraspPlannerService, SigtermDuringALongRequestExitsWithinTwoSeconds) {
  const int domain = ECE_HOSTILE_DOMAIN_BASE + 3;
  auto service = startService(domain, "sigterm_long", {"--set", "motion_reply_timeout_s=60"});
  Peer peer(domain);
  peer.connect(*service);
  ASSERT_TRUE(
      peer.graphs.publish(ece::convert::toMsg(ece::grasp::test::tableScene(25, ece::grasp::test::WallSetup::kBeside))));
  peer.callOnceGraphArrived(defaultRequest(), "no ECE graph");
  auto motion_planner = startStoppedMotionPlanner(domain, "sigterm_long", peer, *service);

  // The request waits (up to 60 s) for the stopped motion planner; SIGTERM must not.
  ece::msg::GraspRequest req = defaultRequest();
  req.check_motion(true);
  std::thread pending([&peer, req] { peer.client.call(req, 5s); });
  std::this_thread::sleep_for(1s);
  const auto t0 = std::chrono::steady_clock::now();
  service->signal(SIGTERM);
  const bool exited = service->waitExit(2s);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  pending.join();
  resume(*motion_planner);
  ASSERT_TRUE(exited) << "still running 2 s after SIGTERM\n" << service->output();
  EXPECT_EQ(service->exitCode(), 0) << service->output();
  EXPECT_LT(s, 2.0);
  EXPECT_NE(service->output().find("cancelled"), std::string::npos) << service->output();
}

}  // namespace
