// Health reports are rate-limited per source: a flood costs a burst and one summary per
// window, the summary counts what it hid and keeps the first hidden reason and the worst level.
#include "common/service/health_throttle.hpp"

#include <gtest/gtest.h>

namespace {

using ece::service::HealthLevel;
using ece::service::HealthReport;
using ece::service::HealthThrottle;
using namespace std::chrono_literals;

TEST(HealthThrottle, AFloodCostsABurstAndOneSummaryPerWindow) {
  HealthThrottle throttle(1000ms, 5);
  const auto t0 = HealthThrottle::Clock::now();
  int passed = 0;
  std::vector<HealthReport> summaries;
  // 4430 rejected frames over 2.2 s, as in issue 12.
  for (int i = 0; i < 4430; ++i) {
    const auto now = t0 + std::chrono::microseconds(i * 500);
    const HealthLevel level = i == 100 ? HealthLevel::kError : HealthLevel::kWarn;
    if (throttle.admit({level, "input:ece/points", "frame " + std::to_string(i)}, now)) ++passed;
    for (auto& s : throttle.due(now)) summaries.push_back(s);
  }
  for (auto& s : throttle.due(HealthThrottle::Clock::time_point::max())) summaries.push_back(s);
  EXPECT_EQ(passed, 15);            // 5 in each of the windows starting at 0, 1 and 2 s
  ASSERT_EQ(summaries.size(), 3u);  // windows ending at 1 s, 2 s, and the final flush
  long hidden = 0;
  for (const auto& s : summaries) {
    EXPECT_EQ(s.source, "input:ece/points");
    hidden += std::stol(s.message.substr(0, s.message.find(' ')));
  }
  EXPECT_EQ(hidden + passed, 4430);
  EXPECT_NE(
      summaries[0].message.find("more reports from input:ece/points in the last 1.0 s (rate-limited); first: frame 5"),
      std::string::npos)
      << summaries[0].message;
  EXPECT_EQ(summaries[0].level, HealthLevel::kError);  // the worst level of the hidden ones
  EXPECT_EQ(summaries[1].level, HealthLevel::kWarn);
}

TEST(HealthThrottle, SourcesAreLimitedSeparatelyAndAQuietSourcePassesAgain) {
  HealthThrottle throttle(1000ms, 2);
  const auto t0 = HealthThrottle::Clock::now();
  EXPECT_TRUE(throttle.admit({HealthLevel::kWarn, "a", "1"}, t0));
  EXPECT_TRUE(throttle.admit({HealthLevel::kWarn, "a", "2"}, t0));
  EXPECT_FALSE(throttle.admit({HealthLevel::kWarn, "a", "3"}, t0));
  EXPECT_TRUE(throttle.admit({HealthLevel::kWarn, "b", "1"}, t0));  // another source is not throttled
  EXPECT_TRUE(throttle.due(t0 + 999ms).empty());
  const auto summaries = throttle.due(t0 + 1000ms);
  ASSERT_EQ(summaries.size(), 1u);
  EXPECT_EQ(summaries[0].source, "a");
  EXPECT_EQ(summaries[0].message.substr(0, 31), "1 more report from a in the las");
  // The next window of "a" has its burst again.
  EXPECT_TRUE(throttle.admit({HealthLevel::kWarn, "a", "4"}, t0 + 1100ms));
  EXPECT_TRUE(throttle.admit({HealthLevel::kWarn, "a", "5"}, t0 + 1200ms));
  EXPECT_FALSE(throttle.admit({HealthLevel::kWarn, "a", "6"}, t0 + 1300ms));
  const auto next = throttle.due(t0 + 2000ms);
  ASSERT_EQ(next.size(), 1u);
  EXPECT_NE(next[0].message.find("first: 6"), std::string::npos);
  // A quiet window ends the source's entry (b's too): nothing more to say.
  EXPECT_TRUE(throttle.due(t0 + 3000ms).empty());
}

}  // namespace
