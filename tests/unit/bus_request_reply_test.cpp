// Request/reply semantics on one vendor, in one process: every call gets its own reply,
// a slow handler runs once although the client resends, and a missing server is a timeout
// that names the reply topic. Built once per vendor (ECE_TEST_DOMAIN differs).
#include "common/bus/bus.hpp"
#include "tests/support/child_process.hpp"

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
  EXPECT_NE(err.find("no reply within 700 ms on 'ece/plan/reply'"), std::string::npos) << err;
  EXPECT_GE(waited, 690ms);
  EXPECT_LT(waited, 1500ms);
}

TEST(BusRequestReply, CancelEndsACallAndTheWaitForAServer) {
  auto pc = participant("client");
  PlanClient client(*pc, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply);
  const auto t0 = std::chrono::steady_clock::now();
  const auto cancel = [&] { return std::chrono::steady_clock::now() - t0 > 200ms; };
  EXPECT_FALSE(client.waitForServer(10s, cancel));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, 1s);
  const auto t1 = std::chrono::steady_clock::now();
  std::string err;
  EXPECT_FALSE(
      client.call(ece::msg::PlanRequest(), 10s, &err, [&] { return std::chrono::steady_clock::now() - t1 > 300ms; }));
  EXPECT_EQ(err, "cancelled");
  EXPECT_LT(std::chrono::steady_clock::now() - t1, 1s);
}

TEST(BusRequestReply, ResendsOfALargeReplyRepeatOneCopyAtALimitedRate) {
  constexpr std::size_t kReplyBytes = 16u << 20;
  auto ps = participant("server");
  auto pc = participant("client");
  std::atomic<int> runs{0};
  PlanServer server(*ps, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply,
                    [&](const ece::msg::PlanRequest&) {
                      ++runs;
                      ece::msg::PlanResult r;
                      r.error(std::string(kReplyBytes, 'x'));
                      return r;
                    });
  // A raw client: the same request id sent 40 times, as a client that never sees its reply
  // would resend it.
  ece::bus::Publisher<ece::msg::PlanRequest> requests(*pc, ece::bus::topics::kPlanRequest);
  std::atomic<int> replies{0};
  ece::bus::Subscriber<ece::msg::PlanResult> reply_reader(*pc, ece::bus::topics::kPlanReply,
                                                          [&](ece::msg::PlanResult&&) { ++replies; });
  ASSERT_TRUE(requests.waitForSubscribers(1, 5s));
  ASSERT_TRUE(reply_reader.waitForPublishers(1, 5s));
  ece::msg::PlanRequest req;
  req.request().client_id("resender");
  req.request().sequence_number(1);
  const long rss_before = ece::test::residentBytes();
  for (int i = 0; i < 40; ++i) {
    requests.publish(req);
    std::this_thread::sleep_for(25ms);  // 1 s of resends
  }
  ASSERT_TRUE(ece::bus::waitUntil([&] { return replies.load() >= 1; }, 10s));
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(runs.load(), 1);
  // One answer plus at most one repeat per 500 ms of resends, not one per resend.
  EXPECT_LE(server.repeated(), 3u);
  EXPECT_LE(replies.load(), 4);
  // The cache holds the reply once.
  EXPECT_LT(server.cachedBytes(), kReplyBytes + 4096);
  // Unbounded repeats would queue 40 copies (640 MB) in the writer's keep-all history.
  const long rss_after = ece::test::residentBytes();
  EXPECT_LT(rss_after, rss_before + (320L << 20)) << "RSS " << rss_before << " -> " << rss_after;
}

TEST(BusRequestReply, AReplyAboveMaxReplyBytesBecomesAFailureNamingTheLimit) {
  auto ps = participant("server");
  auto pc = participant("client");
  ece::bus::ServerOptions options;
  options.max_reply_bytes = 1u << 20;
  PlanServer server(
      *ps, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply,
      [](const ece::msg::PlanRequest&) {
        ece::msg::PlanResult r;
        r.success(true);
        r.error(std::string(2u << 20, 'x'));
        return r;
      },
      {}, options);
  PlanClient client(*pc, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply, "big");
  ASSERT_TRUE(client.waitForServer(5s));
  std::string err;
  auto rep = client.call(ece::msg::PlanRequest(), 10s, &err);
  ASSERT_TRUE(rep) << err;
  EXPECT_FALSE(rep->success());
  EXPECT_NE(rep->error().find("exceeds the server's max_reply_bytes = 1048576"), std::string::npos) << rep->error();
  EXPECT_EQ(rep->request().client_id(), client.id());
}

TEST(BusRequestReply, TheReplyCacheIsBoundedByBytes) {
  auto ps = participant("server");
  auto pc = participant("client");
  ece::bus::ServerOptions options;
  options.cache_bytes = 3u << 20;
  std::atomic<int> runs{0};
  PlanServer server(
      *ps, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply,
      [&](const ece::msg::PlanRequest&) {
        ++runs;
        ece::msg::PlanResult r;
        r.error(std::string(1u << 20, 'x'));
        return r;
      },
      {}, options);
  PlanClient client(*pc, ece::bus::topics::kPlanRequest, ece::bus::topics::kPlanReply, "many");
  ASSERT_TRUE(client.waitForServer(5s));
  for (int i = 0; i < 10; ++i) {
    std::string err;
    ASSERT_TRUE(client.call(ece::msg::PlanRequest(), 10s, &err)) << err;
  }
  EXPECT_EQ(runs.load(), 10);
  EXPECT_LE(server.cachedBytes(), options.cache_bytes);
  EXPECT_GE(server.cachedBytes(), 2u << 20);  // the newest replies are kept
}

}  // namespace
