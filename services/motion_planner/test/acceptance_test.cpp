// The sequential acceptance test's error rates and cost, by simulation of plans with a known
// success rate (Bernoulli replays).
#include "services/motion_planner/acceptance.hpp"

#include <gtest/gtest.h>

#include <random>

namespace mp = ece::motion_planner;
using Decision = mp::SequentialAcceptance::Decision;

namespace {

struct Outcome {
  double accepted = 0.0;  // fraction of tests that accepted
  double mean_runs = 0.0;
};

Outcome runTests(double p_true, int tests, int max_runs = 600) {
  std::mt19937_64 rng(12345);
  std::bernoulli_distribution replay(p_true);
  int accepted = 0;
  long runs = 0;
  for (int t = 0; t < tests; ++t) {
    mp::SequentialAcceptance test(0.95, 0.98, 0.05, max_runs);
    while (test.decision() == Decision::kUndecided) test.add(replay(rng));
    accepted += test.decision() == Decision::kAccept;
    runs += test.runs();
  }
  return {static_cast<double>(accepted) / tests, static_cast<double>(runs) / tests};
}

}  // namespace

TEST(SequentialAcceptance, APlanAtTheTargetIsAcceptedAtMostAtTheErrorRate) {
  // Wald's bound: P(accept | p = p0) <= error / (1 - error) ~ 0.053; the truncation only lowers it.
  const Outcome at_target = runTests(0.95, 4000);
  EXPECT_LE(at_target.accepted, 0.06);
  // A plan well below the target is almost never returned, and found out quickly.
  const Outcome weak = runTests(0.85, 2000);
  EXPECT_LE(weak.accepted, 0.001);
  EXPECT_LT(weak.mean_runs, 40);
}

TEST(SequentialAcceptance, AGoodPlanIsAcceptedAndCostsFewerReplaysThanTwoBatches) {
  const Outcome good = runTests(0.98, 2000);
  EXPECT_GE(good.accepted, 0.90);
  const Outcome perfect = runTests(1.0, 100);
  EXPECT_EQ(perfect.accepted, 1.0);
  // ln(19) / ln(0.98 / 0.95) = 94.7: a plan that never fails is accepted after 95 replays
  // (the batch test it replaces replayed it 200 times).
  EXPECT_EQ(perfect.mean_runs, 95);
}

TEST(SequentialAcceptance, StopsAtTheCapUndecidedAsARejection) {
  mp::SequentialAcceptance test(0.95, 0.98, 0.05, 10);
  for (int i = 0; i < 10; ++i) test.add(true);
  EXPECT_EQ(test.decision(), Decision::kReject);
  EXPECT_EQ(test.runs(), 10);
  test.add(true);  // decided: ignored
  EXPECT_EQ(test.runs(), 10);
  EXPECT_EQ(test.summary(), "rejected after 10 replays, 10 successes");
}

TEST(SequentialAcceptance, OneFailureRejectsWhenTheGoodRateIsOne) {
  mp::SequentialAcceptance test(0.95, 1.0, 0.05, 300);
  test.add(true);
  test.add(false);
  EXPECT_EQ(test.decision(), Decision::kReject);
}
