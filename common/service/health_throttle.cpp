#include "common/service/health_throttle.hpp"

#include <algorithm>
#include <cstdio>

namespace ece::service {

HealthThrottle::HealthThrottle(std::chrono::milliseconds window, int burst)
    : window_(window), burst_(std::max(burst, 1)) {}

bool HealthThrottle::admit(const HealthReport& report, Clock::time_point now) {
  auto [it, fresh] = windows_.try_emplace(report.source);
  Window& w = it->second;
  if (fresh) w.start = now;
  if (w.passed < burst_) {
    ++w.passed;
    return true;
  }
  if (w.suppressed++ == 0) w.first = report.message;
  w.worst = std::max(w.worst, report.level);
  return false;
}

std::vector<HealthReport> HealthThrottle::due(Clock::time_point now) {
  std::vector<HealthReport> out;
  for (auto it = windows_.begin(); it != windows_.end();) {
    Window& w = it->second;
    const bool ended = now == Clock::time_point::max() || now - w.start >= window_;
    if (!ended) {
      ++it;
      continue;
    }
    if (w.suppressed == 0) {
      it = windows_.erase(it);  // a quiet window: the next report passes at once
      continue;
    }
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%.1f", std::chrono::duration<double>(window_).count());
    out.push_back({w.worst, it->first,
                   std::to_string(w.suppressed) + " more report" + (w.suppressed == 1 ? "" : "s") + " from " +
                       it->first + " in the last " + seconds + " s (rate-limited); first: " + w.first});
    // Still flooding: a new window with a fresh burst, so a sustained flood costs at most
    // burst + 1 reports per window and its current reasons keep showing.
    w = Window{now, 0, 0, HealthLevel::kOk, {}};
    ++it;
  }
  return out;
}

}  // namespace ece::service
