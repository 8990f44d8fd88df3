#pragma once
// A time in ns since the Unix epoch as ISO 8601 UTC text, for logs and metadata:
//
//   formatUtc(t)        // "2026-12-24T17:33:07Z"
//   formatUtc(t, true)  // "2026-12-24T17:33:07.123Z"
// A time before the epoch prints as the epoch.
#include <cstdint>
#include <cstdio>
#include <ctime>
#include <string>

namespace ece {

inline std::string formatUtc(std::int64_t ns, bool milliseconds = false) {
  if (ns < 0) ns = 0;
  const std::time_t secs = static_cast<std::time_t>(ns / 1'000'000'000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  char buf[40];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%S", &tm);
  if (!milliseconds) return std::string(buf) + "Z";
  char ms[8];
  std::snprintf(ms, sizeof ms, ".%03dZ", static_cast<int>((ns / 1'000'000) % 1000));
  return buf + std::string(ms);
}

}  // namespace ece
