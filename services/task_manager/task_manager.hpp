#pragma once
// The task manager's state machine (thesis Sec. 7.2.1, Fig. 7.2: idle -> detect -> plan ->
// execute -> drop off -> idle) running bin-picking orders with the protocol of Sec. 6.2.3:
// a grasp that holds more objects than the order still needs drops all of them back into
// the bin and tries again. Plain C++, no DDS: the process (main.cpp) implements the
// collaborators below over the bus; the tests implement them in-process with a simulated
// clock.
//
//   TaskManager tm(config, {&graphs, &planner, &executor, &held, &clock, &sink});
//   tm.offer(order);        // any thread: refused at once (TASK_FAILED + reason), or pending
//   tm.runPending();        // the order's thread: runs it to TASK_DONE / TASK_FAILED
//
// Every status change goes to StatusSink::status().

#include "common/core/result.hpp"
#include "common/ece_graph/ece_graph.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"
#include "services/task_manager/task_config.hpp"

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace ece::task {

enum class TaskState { kIdle, kDetect, kPlan, kExecute, kDropOff, kDone, kFailed };
const char* toString(TaskState state);  // "TASK_IDLE", ... (the wire's names)

struct Order {
  std::string order_id;
  std::string object_type;
  std::uint32_t count = 0;
  std::string source;       // "" = the configured bin
  std::string destination;  // "" = the configured tote
};

struct TaskStatus {
  std::string order_id;
  TaskState state = TaskState::kIdle;
  std::uint32_t count = 0;  // ordered
  std::uint32_t picked = 0;
  std::uint32_t attempts = 0;  // grasp executions (Table 6.3's R counts these)
  std::string detail;          // progress text, or the reason of the last failure
};

// --- collaborators --------------------------------------------------------------------

// Wall-clock time in ns since the epoch: ECE graph stamps are on this clock.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t nowNs() const = 0;
  virtual void sleepForNs(std::int64_t ns) = 0;
};

struct GraphSample {
  std::shared_ptr<const EceGraph> graph;  // validated
  std::int64_t received_ns = 0;           // when the task manager got it (Clock time)
};
class GraphSource {
 public:
  virtual ~GraphSource() = default;
  // The latest valid ECE graph from perception; nullopt before the first.
  virtual std::optional<GraphSample> latest() = 0;
};

struct GraspQuery {
  std::string object_type;
  std::string end_effector;
  std::string mode = "best";  // best | random | sample (GraspRequest.mode)
  double min_probability = 0.0;
  bool check_motion = false;
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  std::uint64_t seed = 0;
};
struct GraspPlanReply {
  bool success = false;
  std::string error;     // the planner's reason when !success
  std::string strategy;  // e.g. "MoveHand(S) MoveHand(S, C2) GraspObject(P, C2)"
  double probability = 0.0;
  HybridAutomaton automaton;  // valid (ece::validate) when success
};
class GraspPlannerClient {
 public:
  virtual ~GraspPlannerClient() = default;
  // The planner's reply (which may be a failure), or an error when no reply came within
  // the timeout ("no reply within 15000 ms on 'ece/grasp/reply'").
  virtual Result<GraspPlanReply> plan(const GraspQuery& query, std::int64_t timeout_ns) = 0;
};

struct ExecuteCall {
  std::string plan_id;  // "<order_id>/<n>"
  HybridAutomaton automaton;
  double time_limit_s = 0.0;  // 0: the executor's default
};
struct ExecuteOutcome {
  bool success = false;
  std::string error;
  std::string final_mode;
  std::vector<std::string> modes;
  double duration_s = 0.0;
};
class ExecutorClient {
 public:
  virtual ~ExecutorClient() = default;
  // The executor's result, or an error when none came within the timeout.
  virtual Result<ExecuteOutcome> execute(const ExecuteCall& call, std::int64_t timeout_ns) = 0;
};

struct HeldSample {
  std::string object_type;  // "" when empty
  std::uint32_t count = 0;
  std::int64_t received_ns = 0;  // Clock time of receipt
};
class HeldObjectsSource {
 public:
  virtual ~HeldObjectsSource() = default;
  // The latest HeldObjects from the robot side; nullopt before the first.
  virtual std::optional<HeldSample> latest() = 0;
};

class StatusSink {
 public:
  virtual ~StatusSink() = default;
  virtual void status(const TaskStatus& status) = 0;
  // Refused orders and failures, for ece/health: `source` such as "input:ece/task/order".
  virtual void problem(const std::string& source, const std::string& message, bool error) = 0;
};

struct Collaborators {
  GraphSource* graphs = nullptr;
  GraspPlannerClient* planner = nullptr;
  ExecutorClient* executor = nullptr;
  HeldObjectsSource* held = nullptr;
  Clock* clock = nullptr;
  StatusSink* sink = nullptr;
  std::function<bool()> cancel;  // polled; true ends a running order (shutdown)
};

// The objects of `object_type` the graph shows: the sum of the cardinalities of its pile
// and object nodes of that type.
std::uint32_t objectsInGraph(const EceGraph& graph, const std::string& object_type);

class TaskManager {
 public:
  // `config` must pass validate(); every collaborator must be set and outlive the manager.
  TaskManager(TaskConfig config, Collaborators collaborators);

  // Thread-safe. Checks the order (object type in the catalog, count >= 1, known source and
  // destination, no more than the latest graph shows) and that no other order is pending or
  // running: a refused order gets a TASK_FAILED status naming the reason, and the reason is
  // returned. A repeat of the running order's id is ignored (a warning), not refused: its
  // status must stay the running one's.
  Status offer(const Order& order);

  // Runs the pending order to its end on the calling thread, waiting up to `wait` (real
  // time) for one to be offered; nullopt when none was.
  std::optional<TaskStatus> runPending(std::chrono::milliseconds wait = std::chrono::milliseconds(0));

  bool busy() const;
  // The latest status published (the running order's, or the last one's).
  TaskStatus current() const;

 private:
  TaskStatus runOrder(const Order& order);
  void publish(const TaskStatus& status);
  Status check(const Order& order) const;

  TaskConfig config_;
  Collaborators c_;
  std::mutex publish_mutex_;  // keeps a refusal and the re-published running status together
  mutable std::mutex mutex_;  // guards pending_, running_, active_id_, current_
  std::condition_variable pending_cv_;
  std::optional<Order> pending_;
  bool running_ = false;
  std::string active_id_;
  TaskStatus current_;
  std::int64_t scene_changed_ns_ = 0;  // end of our last execution: older graphs are stale
};

}  // namespace ece::task
