// Integration: a real task_manager process of one DDS vendor (ECE_SERVICE_BIN) against test
// peers linked with the other vendor's bus: an order client and status listener, and small
// fakes of perception (graphs), the grasp planner, the contingency executor and the hand's
// HeldObjects. Domains ECE_TASK_DOMAIN_BASE + 0..4 (220-224 for the Fast DDS client,
// 225-229 for Cyclone DDS); every process started is reaped by PID.
#include "common/bus/bus.hpp"
#include "common/convert/convert.hpp"
#include "services/task_manager/test/fake_world.hpp"
#include "services/task_manager/wire.hpp"
#include "tests/support/service_process.hpp"
#include "tests/support/task_client.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <mutex>
#include <thread>

namespace {

using namespace std::chrono_literals;
using ece::test::ChildProcess;
namespace bus = ece::bus;

std::unique_ptr<ChildProcess> startService(int domain, const std::string& name, std::vector<std::string> args = {}) {
  return ece::test::startService("task_manager", domain, name, std::move(args));
}

ece::msg::TaskOrder orderMsg(const std::string& id, const std::string& type, std::uint32_t count) {
  return ece::task::toMsg(ece::task::Order{id, type, count, "bin", "tote"});
}

// A bin graph as perception would publish it: a surface and one pile.
ece::msg::EceGraph binGraph(std::uint32_t in_bin, const std::string& type = "tennis_ball_60g") {
  ece::EceGraph g;
  g.stamp_ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  ece::EceNode s;
  s.id = "S";
  s.orientations_deg = {0};
  g.nodes.push_back(s);
  if (in_bin > 0) {
    ece::EceNode p;
    p.id = "P";
    p.kind = ece::EcKind::kPile;
    p.object_type = type;
    p.pile_cardinality = static_cast<int>(in_bin);
    p.orientations_deg = {0};
    g.nodes.push_back(p);
  }
  return ece::convert::toMsg(g);
}

using Client = ece::test::TaskClient;
using ece::test::ended;

TEST(TaskManagerService, BadOrdersAreRefusedOnTheStatusTopic) {
  const int domain = ECE_TASK_DOMAIN_BASE + 0;
  auto service = startService(domain, "refused");
  Client client(domain);
  ASSERT_EQ(std::string(client.participant->vendor()), ECE_CLIENT_VENDOR);
  bus::Subscriber<ece::msg::Heartbeat> heartbeats(*client.participant, bus::topics::kHeartbeat);
  bus::Publisher<ece::msg::EceGraph> graphs(*client.participant, bus::topics::kEceGraph);
  ASSERT_TRUE(client.connect()) << service->output();
  ece::test::expectHeartbeatFromOtherVendor(heartbeats, "task_manager", ECE_CLIENT_VENDOR);

  // The bin holds 7 tennis balls (state topic: the late-joining reader still gets it).
  ASSERT_TRUE(graphs.waitForSubscribers(1, 20s)) << service->output();
  ASSERT_TRUE(graphs.publish(binGraph(7)));
  std::this_thread::sleep_for(500ms);

  const auto refusal = [&](const ece::msg::TaskOrder& order, const std::string& reason) {
    auto s = client.send(order, ended, 20s);
    ASSERT_TRUE(s) << order.order_id() << "\n" << service->output();
    EXPECT_EQ(s->state(), ece::msg::TASK_FAILED);
    EXPECT_EQ(s->picked(), 0u);
    EXPECT_EQ(s->attempts(), 0u);
    EXPECT_EQ(s->detail(), "refused: " + reason) << order.order_id();
  };
  refusal(orderMsg("bad-type", "banana", 1),
          "object_type \"banana\" is not in the object catalog (known: " +
              std::string("tennis_ball_60g, tennis_ball_180g, cylinder, cube, apple, "
                          "lime_net_bag, ticket)"));
  refusal(orderMsg("bad-count", "tennis_ball_60g", 0), "count is 0: an order picks at least one object");
  refusal(orderMsg("too-many", "tennis_ball_60g", 9),
          "count 9 is more than the bin holds: the latest ECE graph shows 7 tennis_ball_60g");
  ece::msg::TaskOrder shelf = orderMsg("bad-source", "tennis_ball_60g", 1);
  shelf.source("shelf");
  refusal(shelf, "source \"shelf\" is not a place this task manager picks from (\"bin\")");
  refusal(orderMsg("", "tennis_ball_60g", 1), "order_id is empty");
  EXPECT_TRUE(ece::test::waitHealth(client.health, "input:ece/task/order", "refused: count 9", 10s))
      << service->output();
  // Still alive and well after all of it: SIGTERM ends it with 0.
  EXPECT_TRUE(service->running());
  service->signal(SIGTERM);
  ASSERT_TRUE(service->waitExit(5s)) << service->output();
  EXPECT_EQ(service->exitCode(), 0) << service->output();
}

// Fakes of the peers a full order needs, all in this (client-vendor) process.
struct FakePeers {
  explicit FakePeers(bus::Participant& p, std::uint32_t in_bin)
      : bin(in_bin),
        graphs(p, bus::topics::kEceGraph),
        held(p, bus::topics::kHeldObjects),
        planner(p, bus::topics::kGraspRequest, bus::topics::kGraspReply,
                [this](const ece::msg::GraspRequest& r) { return plan(r); }),
        executor(p, bus::topics::kExecuteRequest, bus::topics::kExecuteReply,
                 [this](const ece::msg::ExecuteRequest& r) { return execute(r); }) {
    camera = std::thread([this] {
      while (!stop) {
        graphs.publish(binGraph(bin.load()));
        publishHeld();
        std::this_thread::sleep_for(100ms);
      }
    });
  }
  ~FakePeers() {
    stop = true;
    camera.join();
  }

  ece::msg::GraspPlan plan(const ece::msg::GraspRequest& r) {
    ece::msg::GraspPlan p;
    if (r.object_type() != "tennis_ball_60g" || r.end_effector() != "rbo_hand2") {
      p.error("unexpected request for " + r.object_type() + " with " + r.end_effector());
      return p;
    }
    p.success(true);
    p.automaton(ece::convert::toMsg(ece::task::test::FakeWorld::graspAutomaton()));
    p.strategy().probability(0.9);
    return p;
  }
  ece::msg::ExecuteResult execute(const ece::msg::ExecuteRequest& r) {
    std::this_thread::sleep_for(100ms);
    ece::msg::ExecuteResult out;
    out.plan_id(r.plan_id());
    {
      std::lock_guard lock(mutex);
      runs.push_back(r.automaton().name());
      if (r.automaton().name() == "drop_off_bin") {
        bin += hand;
        hand = 0;
      } else if (r.automaton().name() == "drop_off_tote") {
        tote += hand;
        hand = 0;
      } else {
        const std::uint32_t take = grasps.empty() ? 1 : grasps.front();
        if (!grasps.empty()) grasps.erase(grasps.begin());
        hand = std::min(take, bin.load());
        bin -= hand;
      }
    }
    publishHeld();
    out.success(true);
    out.final_mode("finished");
    return out;
  }
  // What the hand holds, published on change (and repeated, as a robot driver may).
  void publishHeld() {
    ece::msg::HeldObjects h;
    std::lock_guard lock(mutex);
    h.object_type(hand > 0 ? "tennis_ball_60g" : "");
    h.count(hand);
    held.publish(h);
  }

  std::mutex mutex;
  std::atomic<std::uint32_t> bin;
  std::uint32_t hand = 0;
  std::uint32_t tote = 0;
  std::vector<std::uint32_t> grasps;  // objects each grasp takes
  std::vector<std::string> runs;
  std::atomic<bool> stop{false};
  bus::Publisher<ece::msg::EceGraph> graphs;
  bus::Publisher<ece::msg::HeldObjects> held;
  bus::Server<ece::msg::GraspRequest, ece::msg::GraspPlan> planner;
  bus::Server<ece::msg::ExecuteRequest, ece::msg::ExecuteResult> executor;
  std::thread camera;
};

TEST(TaskManagerService, AFullOrderAgainstFakePeersDropsBackTooManyAndCompletes) {
  const int domain = ECE_TASK_DOMAIN_BASE + 1;
  auto service = startService(
      domain, "full",
      {"--set", "timeouts.held_settle_s=0.3", "--set", "scene_settle_s=0.2", "--set", "timeouts.detect_s=10"});
  Client client(domain);
  FakePeers peers(*client.participant, 7);
  peers.grasps = {3, 1};  // 3 > 2 needed: back into the bin; then 1, then the default 1
  ASSERT_TRUE(client.connect()) << service->output();

  auto end = client.send(orderMsg("o-full", "tennis_ball_60g", 2), ended, 90s);
  ASSERT_TRUE(end) << service->output();
  EXPECT_EQ(end->state(), ece::msg::TASK_DONE) << end->detail() << "\n" << service->output();
  EXPECT_EQ(end->picked(), 2u);
  EXPECT_EQ(end->attempts(), 3u);
  EXPECT_EQ(end->detail(), "done: picked 2 tennis_ball_60g in 3 grasp attempts");
  {
    std::lock_guard lock(peers.mutex);
    EXPECT_EQ(peers.runs, (std::vector<std::string>{"grasp_wall_P", "drop_off_bin", "grasp_wall_P", "drop_off_tote",
                                                    "grasp_wall_P", "drop_off_tote"}));
    EXPECT_EQ(peers.tote, 2u);
  }
  EXPECT_EQ(peers.bin.load(), 5u);
  bool dropped_back = false;
  for (const auto& s : client.of("o-full")) {
    dropped_back |=
        s.detail().find("the hand holds 3, the order needs 2: dropping them back into the bin") != std::string::npos;
  }
  EXPECT_TRUE(dropped_back);
}

TEST(TaskManagerService, NoPeersFailsTheOrderWithTheReasonAndABadConfigExitsTwo) {
  const int domain = ECE_TASK_DOMAIN_BASE + 2;
  auto service = startService(domain, "nopeers", {"--set", "timeouts.plan_s=1"});
  Client client(domain);
  bus::Publisher<ece::msg::EceGraph> graphs(*client.participant, bus::topics::kEceGraph);
  ASSERT_TRUE(client.connect()) << service->output();
  ASSERT_TRUE(graphs.waitForSubscribers(1, 20s));
  ASSERT_TRUE(graphs.publish(binGraph(3)));
  std::this_thread::sleep_for(500ms);
  auto end = client.send(orderMsg("o-alone", "tennis_ball_60g", 1), ended, 30s);
  ASSERT_TRUE(end) << service->output();
  EXPECT_EQ(end->state(), ece::msg::TASK_FAILED);
  EXPECT_EQ(end->detail(), "the grasp planner did not answer: no reply within 1000 ms on 'ece/grasp/reply'");

  auto bad = startService(domain + 1, "badconfig", {"--set", "max_attempts=0"});
  ASSERT_TRUE(bad->waitExit(20s)) << bad->output();
  EXPECT_EQ(bad->exitCode(), 2);
  EXPECT_NE(bad->output().find("max_attempts must be in [1, 100000]"), std::string::npos) << bad->output();
}

}  // namespace
