#pragma once
// Named QoS profiles (DESIGN.md): every endpoint is created from one of these, with every
// policy set explicitly, because the two vendors' defaults differ (Fast DDS writers default
// to TRANSIENT_LOCAL, both vendors' readers to BEST_EFFORT).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace ece::bus {

enum class QosProfile : std::uint8_t {
  kSensor,   // best effort, volatile, keep last 1: the newest sample is all that matters
  kState,    // reliable, transient local, keep last 1: late joiners get the latest value
  kCommand,  // reliable, volatile, keep all: requests, replies, commands
  kEvent,    // reliable, transient local, keep last 1000: events a late logger still sees
};

enum class Reliability : std::uint8_t { kBestEffort, kReliable };
enum class Durability : std::uint8_t { kVolatile, kTransientLocal };
enum class History : std::uint8_t { kKeepLast, kKeepAll };

struct Qos {
  Reliability reliability = Reliability::kReliable;
  Durability durability = Durability::kVolatile;
  History history = History::kKeepLast;
  std::int32_t depth = 1;  // for KeepLast
};

// Events are "keep all" in spirit; a bound of 1000 keeps a durable writer's memory finite.
inline constexpr std::int32_t kEventDepth = 1000;
// Fast DDS heartbeat period used by reliable writers (its default of 3 s makes recovery slow).
inline constexpr std::int32_t kHeartbeatPeriodMs = 100;

Qos qosFor(QosProfile profile);
const char* toString(QosProfile profile);
std::optional<QosProfile> qosProfileFromString(std::string_view name);

}  // namespace ece::bus
