#pragma once
// Rate limit of health reports, per source: a flood of rejected input (a sensor sending
// garbage at 1 kHz) must not become a flood on ece/health or in the log. In each window
// the first `burst` reports of a source pass; the rest are counted and, when the window
// ends, summed up in one report that keeps the first suppressed message and the worst
// level, so a source costs at most burst + 1 reports per window:
//   "812 more reports from input:ece/points in the last 1.0 s (rate-limited); first: ..."
// Domain code without DDS or clocks of its own: the caller passes the time.
#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ece::service {

enum class HealthLevel { kOk, kWarn, kError };

struct HealthReport {
  HealthLevel level = HealthLevel::kOk;
  std::string source;
  std::string message;
};

class HealthThrottle {
 public:
  using Clock = std::chrono::steady_clock;
  explicit HealthThrottle(std::chrono::milliseconds window = std::chrono::seconds(1), int burst = 5);

  // True when the report is to be published now; false when it was folded into its
  // source's summary.
  bool admit(const HealthReport& report, Clock::time_point now);
  // Summaries of the windows that ended by `now` (all of them with Clock::time_point::max()).
  std::vector<HealthReport> due(Clock::time_point now);

 private:
  struct Window {
    Clock::time_point start;
    int passed = 0;
    long suppressed = 0;
    HealthLevel worst = HealthLevel::kOk;
    std::string first;
  };
  std::chrono::milliseconds window_;
  int burst_;
  std::map<std::string, Window> windows_;
};

}  // namespace ece::service
