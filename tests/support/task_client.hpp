#pragma once
// The order side of a task manager, for process tests: orders out, statuses and health in.
// Header-only: the test links the bus of the vendor it wants to be.
#include "common/bus/bus.hpp"

#include <chrono>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace ece::test {

inline bool ended(const msg::TaskStatus& s) { return s.state() == msg::TASK_DONE || s.state() == msg::TASK_FAILED; }

struct TaskClient {
  explicit TaskClient(int domain, const std::string& name = "task_manager_test")
      : participant(bus::createParticipant({.domain_id = domain, .name = name, .profile_file = ""})),
        orders(*participant, bus::topics::kTaskOrder),
        statuses(*participant, bus::topics::kTaskStatus,
                 [this](msg::TaskStatus&& s) {
                   std::lock_guard lock(mutex);
                   seen.push_back(std::move(s));
                   cv.notify_all();
                 }),
        health(*participant, bus::topics::kHealth) {}

  // The task manager is up when its idle status (transient local) has reached us and it
  // reads our orders.
  bool connect(std::chrono::seconds timeout = std::chrono::seconds(20)) {
    return orders.waitForSubscribers(1, timeout) && waitFor([](const msg::TaskStatus&) { return true; }, timeout);
  }
  // Publishes the order (again every second: a reader that matched us late misses a volatile
  // sample) until a status of that order satisfies `pred`. A repeat of a running order's id
  // is ignored by the task manager.
  std::optional<msg::TaskStatus> send(const msg::TaskOrder& order, const std::function<bool(const msg::TaskStatus&)>& pred,
                                      std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    bool answered = false;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!answered) orders.publish(order);
      const auto id_match = [&](const msg::TaskStatus& s) { return s.order_id() == order.order_id(); };
      if (!answered) answered = waitFor(id_match, std::chrono::seconds(1)).has_value();
      if (auto s = waitFor([&](const msg::TaskStatus& x) { return id_match(x) && pred(x); }, std::chrono::seconds(1)))
        return s;
    }
    return std::nullopt;
  }
  std::optional<msg::TaskStatus> waitFor(const std::function<bool(const msg::TaskStatus&)>& pred,
                                         std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex);
    std::optional<msg::TaskStatus> found;
    cv.wait_for(lock, timeout, [&] {
      for (const auto& s : seen) {
        if (pred(s)) return found = s, true;
      }
      return false;
    });
    return found;
  }
  std::vector<msg::TaskStatus> of(const std::string& id) {
    std::lock_guard lock(mutex);
    std::vector<msg::TaskStatus> out;
    for (const auto& s : seen) {
      if (s.order_id() == id) out.push_back(s);
    }
    return out;
  }

  std::shared_ptr<bus::Participant> participant;
  bus::Publisher<msg::TaskOrder> orders;
  std::mutex mutex;
  std::condition_variable cv;
  std::vector<msg::TaskStatus> seen;
  bus::Subscriber<msg::TaskStatus> statuses;
  bus::Subscriber<msg::Health> health;
};

}  // namespace ece::test
