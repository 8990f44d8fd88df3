#include "common/bus/bus.hpp"

#include "common/core/paths.hpp"
#include "common/idl/dynamic.hpp"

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
  const auto ns =
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count();
  ece::msg::Time t;
  t.sec(static_cast<std::int32_t>(ns / 1000000000));
  t.nanosec(static_cast<std::uint32_t>(ns % 1000000000));
  return t;
}

std::string checkWire(std::string_view type_name, const std::uint8_t* data, std::size_t size) {
  // Loaded once; without the IDL files (a broken install) every sample is refused with the
  // reason rather than decoded unchecked.
  static const auto registry = []() -> std::pair<std::unique_ptr<ece::idl::TypeRegistry>, std::string> {
    try {
      return {std::make_unique<ece::idl::TypeRegistry>(ece::idl::TypeRegistry::fromDirectory(ece::dataPath("idl"))),
              ""};
    } catch (const std::exception& e) {
      return {nullptr, std::string("cannot load the IDL to check samples: ") + e.what()};
    }
  }();
  if (!registry.first) return registry.second;
  const auto* type = registry.first->find(std::string(type_name));
  if (!type) return "type '" + std::string(type_name) + "' is not in the IDL";
  return ece::idl::validate(*type, data, size);
}

std::string uniqueClientId(const std::string& name) {
  std::random_device rd;
  return name + "-" + std::to_string(::getpid()) + "-" + std::to_string(rd() & 0xffffff);
}

}  // namespace ece::bus
