// Request/reply semantics on one vendor, in one process: every call gets its own reply,
// a slow handler runs once although the client resends, and a missing server is a timeout
// that names the reply topic. Built once per vendor (ECE_TEST_DOMAIN differs).
#include "common/bus/bus.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <thread>
#include <vector>

namespace {

using namespace std::chrono_literals;
using PlanServer = ece::bus::Server<ece::msg::PlanRequest, ece::msg::PlanResult>;
using PlanClient = ece::bus::Client<ece::msg::PlanRequest, ece::msg::PlanResult>;

std::shared_ptr<ece::bus::Participant> participant(const std::string& name) {
  ece::bus::ParticipantOptions o;
  o.domain_id = ECE_TEST_DOMAIN;
  o.name = name;
  return ece::bus::createParticipant(o);
}

TEST(BusRequestReply, SlowHandlerRunsOnceAlthoughTheClientResends) {
  auto ps = participant("server");
  auto pc = participant("client");
  std::atomic<int> runs{0};
  PlanServer server(*ps, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply,
                    [&](const ece::msg::PlanRequest& req) {
                      ++runs;
                      std::this_thread::sleep_for(900ms);  // longer than the first resends (200, 600 ms)
                      ece::msg::PlanResult r;
                      r.success(true);
                      r.policy().planner(req.planner());
                      return r;
                    });
  PlanClient client(*pc, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply, "slow");
  ASSERT_TRUE(client.waitForServer(5s));
  ece::msg::PlanRequest req;
  req.planner("cerrt");
  std::string err;
  auto rep = client.call(req, 10s, &err);
  ASSERT_TRUE(rep) << err;
  EXPECT_EQ(rep->policy().planner(), "cerrt");
  EXPECT_EQ(rep->request().client_id(), client.id());
  // The resends that queued up while the handler ran are answered from the cache.
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(runs.load(), 1);
  EXPECT_EQ(server.served(), 1u);

  // The next call is a new request and runs the handler again.
  req.planner("cet");
  rep = client.call(req, 10s, &err);
  ASSERT_TRUE(rep) << err;
  EXPECT_EQ(rep->policy().planner(), "cet");
  EXPECT_EQ(runs.load(), 2);
}

TEST(BusRequestReply, ConcurrentClientsEachGetTheirOwnReply) {
  auto ps = participant("server");
  PlanServer server(*ps, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply,
                    [](const ece::msg::PlanRequest& req) {
                      ece::msg::PlanResult r;
                      r.success(true);
                      r.tree_nodes(req.particles() * 3);
                      return r;
                    });
  constexpr int kClients = 4, kCalls = 10;
  std::atomic<int> correct{0};
  std::vector<std::thread> threads;
  for (int c = 0; c < kClients; ++c) {
    threads.emplace_back([&, c] {
      auto pc = participant("client" + std::to_string(c));
      PlanClient client(*pc, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply);
      if (!client.waitForServer(5s)) return;
      for (int i = 0; i < kCalls; ++i) {
        ece::msg::PlanRequest req;
        req.particles(static_cast<std::uint32_t>(c * 100 + i));
        auto rep = client.call(req, 10s);
        if (rep && rep->tree_nodes() == 3u * static_cast<std::uint32_t>(c * 100 + i)) ++correct;
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(correct.load(), kClients * kCalls);
  EXPECT_EQ(server.served(), static_cast<std::uint64_t>(kClients * kCalls));
}

TEST(BusRequestReply, NoServerIsATimeoutThatNamesTheCause) {
  auto pc = participant("client");
  PlanClient client(*pc, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply);
  EXPECT_FALSE(client.waitForServer(300ms));
  std::string err;
  const auto t0 = std::chrono::steady_clock::now();
  auto rep = client.call(ece::msg::PlanRequest(), 700ms, &err);
  const auto waited = std::chrono::steady_clock::now() - t0;
  EXPECT_FALSE(rep);
  EXPECT_NE(err.find("no reply"), std::string::npos) << err;
  EXPECT_GE(waited, 690ms);
  EXPECT_LT(waited, 1500ms);
}

}  // namespace
