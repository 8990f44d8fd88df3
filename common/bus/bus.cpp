#include "common/bus/bus.hpp"

#include <unistd.h>

#include <random>

namespace ece::bus {

bool waitUntil(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!pred()) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

ece::msg::Time timeNow() {
  const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                      std::chrono::system_clock::now().time_since_epoch()).count();
  ece::msg::Time t;
  t.sec(static_cast<std::int32_t>(ns / 1000000000));
  t.nanosec(static_cast<std::uint32_t>(ns % 1000000000));
  return t;
}

std::string uniqueClientId(const std::string& name) {
  std::random_device rd;
  return name + "-" + std::to_string(::getpid()) + "-" + std::to_string(rd() & 0xffffff);
}

}  // namespace ece::bus
