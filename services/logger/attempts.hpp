#pragma once
// Grasp attempts labelled automatically, as the Soma system's task manager did (thesis
// Sec. 7.2.1: "the manager estimated the mass held by the robot after lifting the closed hand
// and logged the estimated number of grasped objects"). Here the hand's count is what
// ece/held_objects reports (the simulator knows it; on hardware a scale or a camera at the
// drop-off), and an attempt is one run of the contingency executor on ece/execution_events.
//
//   GraspAttempts attempts;
//   attempts.onExecutionEvent(json_of_the_event, now_ns);  // idl::decode of ece::msg::ExecutionEvent
//   attempts.onHeldObjects(json_of_held_objects, now_ns);
//   attempts.onTaskStatus(json_of_task_status);
//   for (const Attempt& a : attempts.due(now_ns)) write_metadata("grasp_attempt", a.record());
//   for (const Attempt& a : attempts.finish(now_ns)) ...;  // at close: the open ones too
//
// The rule (a decision; the thesis does not spell one out):
// - An attempt starts with EXEC_STARTED of a plan_id and ends with its EXEC_SUCCEEDED or
//   EXEC_FAILED (a safety stop is noted; the run's end follows it). A run that starts while
//   the task manager's last ece/task/status is TASK_DROP_OFF is its own motion (the drop-off,
//   the retreat), not a grasp, and is not labelled; without a task manager every run counts.
//   While it is TASK_EXECUTE, its order_id and attempt number go into the record.
// - objects_grasped = the largest count ece/held_objects reported from the start until
//   settle_ns after the end: the hand only gains objects while it grasps and lifts, and
//   loses them at the drop-off, which comes after. 0 when it reported none (the simulator
//   publishes on change only, so an empty hand that stays empty says nothing).
// - The record is due settle_ns after the end, or at once when the next attempt starts.
// A run that never ends (the executor died) is closed by finish() with result "unfinished".
#include <nlohmann/json.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace ece::logger {

struct Attempt {
  std::string plan_id;
  std::int64_t start_ns = 0;
  std::int64_t end_ns = 0;  // 0: not ended
  std::string result;       // "succeeded", "failed", "unfinished"
  std::string final_mode;   // the mode of the last event
  std::string detail;       // the last event's detail (why it failed)
  bool safety_stop = false;
  std::uint32_t objects_grasped = 0;
  std::string object_type;  // of the largest count; "" when none was held
  std::uint32_t index = 0;  // 1, 2, ... in the run
  std::string order_id;     // the task manager's order and attempt, when it runs one
  std::uint32_t task_attempt = 0;

  // The MCAP Metadata record "grasp_attempt" (every value a string).
  std::map<std::string, std::string> record() const;
};

class GraspAttempts {
 public:
  explicit GraspAttempts(std::int64_t settle_ns = 2'000'000'000) : settle_ns_(settle_ns) {}

  // One decoded ece::msg::ExecutionEvent; events without a plan_id are ignored.
  void onExecutionEvent(const nlohmann::json& event, std::int64_t now_ns);
  // One decoded ece::msg::HeldObjects.
  void onHeldObjects(const nlohmann::json& held, std::int64_t now_ns);
  // One decoded ece::msg::TaskStatus: what the task manager does now.
  void onTaskStatus(const nlohmann::json& status);
  // Attempts whose record is due (ended and settled, or superseded by a newer start).
  std::vector<Attempt> due(std::int64_t now_ns);
  // Every attempt not yet returned, the open ones as "unfinished".
  std::vector<Attempt> finish(std::int64_t now_ns);

  // Not yet returned: started, or ended and settling (at most a few: a start moves the
  // others to ready_).
  std::size_t pending() const { return open_.size() + ready_.size(); }

 private:
  std::int64_t settle_ns_;
  std::vector<Attempt> open_;   // started, not yet returned (in start order)
  std::vector<Attempt> ready_;  // superseded by a newer start
  std::uint32_t next_index_ = 1;
  std::string task_state_;  // of the last task status ("" without a task manager)
  std::string task_order_;
  std::uint32_t task_attempt_ = 0;
};

}  // namespace ece::logger
