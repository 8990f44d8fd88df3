#pragma once
// An in-process bin-picking world for the task manager's unit tests, on a simulated clock:
// a camera + perception that publish an ECE graph of the bin every frame (stamped with the
// frame's time, delivered after a latency), a grasp planner, an executor that moves objects
// between bin, hand and tote as scripted, and the hand's HeldObjects. Time only moves when
// the task manager sleeps or a call takes time, so whole orders run in microseconds.
#include "services/task_manager/task_manager.hpp"

#include <deque>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace ece::task::test {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kS = 1'000'000'000;

// What one grasp execution does.
struct GraspOutcome {
  std::uint32_t held = 1;      // objects the hand takes out of the bin
  std::string held_type = "";  // "" = the order's type
  bool success = true;
  std::string error = "";
  std::string final_mode = "finished";
  bool silent = false;  // no reply at all
};

class FakeWorld : public Clock,
                  public GraphSource,
                  public GraspPlannerClient,
                  public ExecutorClient,
                  public StatusSink {
 public:
  explicit FakeWorld(std::uint32_t in_bin, std::string type = "tennis_ball_60g") : type_(std::move(type)) {
    bin_.emplace_back(0, in_bin);  // filled long before the test starts
  }

  // --- the script
  std::deque<GraspOutcome> grasps;        // popped per grasp execution (default: hold 1)
  std::deque<std::string> plan_failures;  // the planner answers these errors first
  bool planner_silent = false;
  bool executor_silent_on_drop_off = false;
  bool drop_off_fails = false;
  bool retreat_fails = false;
  bool held_silent = false;           // never publishes HeldObjects
  bool camera_on = true;              // false: no graphs at all
  std::int64_t camera_stops_at = -1;  // frames after this time are never published
  std::int64_t frame_period_ns = 100 * kMs;
  std::int64_t perception_latency_ns = 150 * kMs;
  std::int64_t plan_duration_ns = 20 * kMs;
  std::int64_t grasp_duration_ns = 8 * kS;
  std::int64_t drop_off_duration_ns = 4 * kS;
  std::function<void()> during_plan;  // runs inside each plan() call (e.g. offer another order)

  // --- what happened
  std::vector<TaskStatus> statuses;
  std::vector<std::string> problems;
  std::vector<ExecuteCall> executed;
  std::vector<GraspQuery> queries;
  std::vector<std::int64_t> plan_times, execution_ends;
  std::vector<std::int64_t> graph_stamps_at_plan;  // the graph the task manager could have seen
  std::uint32_t tote = 0;
  std::uint32_t hand = 0;
  std::string hand_type;

  std::uint32_t inBin() const { return bin_.back().second; }
  void setBin(std::uint32_t n) { bin_.emplace_back(now_, n); }

  // --- Clock
  std::int64_t nowNs() const override { return now_; }
  void sleepForNs(std::int64_t ns) override { now_ += std::max<std::int64_t>(ns, 1); }

  // --- GraphSource: the newest frame whose latency has passed, as perception saw the bin then.
  std::optional<GraphSample> latest() override {
    if (!camera_on) return std::nullopt;
    std::int64_t frame = ((now_ - perception_latency_ns) / frame_period_ns) * frame_period_ns;
    if (camera_stops_at >= 0) frame = std::min(frame, (camera_stops_at / frame_period_ns) * frame_period_ns);
    if (frame < 0) return std::nullopt;
    auto g = std::make_shared<EceGraph>();
    g->stamp_ns = frame;
    EceNode surface;
    surface.id = "S";
    g->nodes.push_back(surface);
    if (const std::uint32_t n = binAt(frame); n > 0) {
      EceNode pile;
      pile.id = "P";
      pile.kind = EcKind::kPile;
      pile.object_type = type_;
      pile.pile_cardinality = static_cast<int>(n);
      g->nodes.push_back(pile);
    }
    return GraphSample{g, frame + perception_latency_ns};
  }

  // --- GraspPlannerClient
  Result<GraspPlanReply> plan(const GraspQuery& q, std::int64_t timeout_ns) override {
    queries.push_back(q);
    plan_times.push_back(now_);
    if (auto g = latest()) graph_stamps_at_plan.push_back(g->graph->stamp_ns);
    if (during_plan) during_plan();
    if (planner_silent) {
      now_ += timeout_ns;
      return Result<GraspPlanReply>::fail("no reply within " + std::to_string(timeout_ns / kMs) +
                                          " ms on 'ece/grasp/reply'");
    }
    now_ += plan_duration_ns;
    GraspPlanReply r;
    if (!plan_failures.empty()) {
      r.error = plan_failures.front();
      plan_failures.pop_front();
      return Result<GraspPlanReply>::ok(r);
    }
    r.success = true;
    r.strategy = "MoveHand(free,S) MoveHand(S,W0) GraspObject(P,W0)";
    r.probability = 0.95;
    r.automaton = graspAutomaton();
    return Result<GraspPlanReply>::ok(r);
  }

  // A valid stand-in for the grasp planner's automaton (the task manager only passes it on).
  static HybridAutomaton graspAutomaton() {
    DropOffParams p;
    HybridAutomaton ha = buildDropOffAutomaton(p, DropOffPlace{"x", Eigen::Matrix4d::Identity()});
    ha.name = "grasp_wall_P";
    return ha;
  }

  // --- ExecutorClient
  Result<ExecuteOutcome> execute(const ExecuteCall& call, std::int64_t timeout_ns) override {
    executed.push_back(call);
    const bool drop = call.automaton.name.rfind("drop_off_", 0) == 0;
    ExecuteOutcome out;
    if (call.automaton.name == "retreat") {
      now_ += drop_off_duration_ns;
      out.success = !retreat_fails;
      out.final_mode = retreat_fails ? "safety_stop" : "finished";
      if (retreat_fails) out.error = "safety switch home_force_limit fired";
    } else if (drop) {
      if (executor_silent_on_drop_off) return silent(timeout_ns);
      now_ += drop_off_duration_ns;
      if (drop_off_fails) {
        out.error = "safety switch open_hand_force_limit fired";
        out.final_mode = "safety_stop";
      } else {
        if (call.automaton.name == "drop_off_tote") {
          tote += hand;
        } else {
          setBin(inBin() + hand);
        }
        setHand(0, "");
        out.success = true;
        out.final_mode = "finished";
      }
    } else {
      GraspOutcome g;
      if (!grasps.empty()) {
        g = grasps.front();
        grasps.pop_front();
      }
      if (g.silent) return silent(timeout_ns);
      now_ += grasp_duration_ns;
      const std::uint32_t taken = std::min(g.held, inBin());
      setBin(inBin() - taken);
      if (taken > 0) setHand(taken, g.held_type.empty() ? type_ : g.held_type);
      out.success = g.success;
      out.error = g.error;
      out.final_mode = g.final_mode;
    }
    execution_ends.push_back(now_);
    return Result<ExecuteOutcome>::ok(out);
  }

  // --- HeldObjectsSource: published on change, received 50 ms later.
  std::optional<HeldSample> heldLatest() {
    if (held_silent || now_ < held_changed_ + 50 * kMs) {
      if (held_silent || !held_prev_) return std::nullopt;
      return held_prev_;
    }
    return HeldSample{hand_type, hand, held_changed_ + 50 * kMs};
  }

  // --- StatusSink
  void status(const TaskStatus& s) override {
    std::lock_guard lock(mutex_);
    statuses.push_back(s);
  }
  void problem(const std::string& source, const std::string& message, bool) override {
    std::lock_guard lock(mutex_);
    problems.push_back(source + ": " + message);
  }

  Collaborators collaborators() {
    Collaborators c;
    c.graphs = this;
    c.planner = this;
    c.executor = this;
    c.held = &held_adapter_;
    c.clock = this;
    c.sink = this;
    return c;
  }

  // The statuses of one order, in order.
  std::vector<TaskStatus> of(const std::string& order_id) const {
    std::vector<TaskStatus> out;
    for (const TaskStatus& s : statuses) {
      if (s.order_id == order_id) out.push_back(s);
    }
    return out;
  }

 private:
  struct HeldAdapter : HeldObjectsSource {
    FakeWorld* w;
    explicit HeldAdapter(FakeWorld* world) : w(world) {}
    std::optional<HeldSample> latest() override { return w->heldLatest(); }
  };

  Result<ExecuteOutcome> silent(std::int64_t timeout_ns) {
    now_ += timeout_ns;
    return Result<ExecuteOutcome>::fail("no reply within " + std::to_string(timeout_ns / kMs) +
                                        " ms on 'ece/execute/reply'");
  }
  void setHand(std::uint32_t n, const std::string& type) {
    held_prev_ = HeldSample{hand_type, hand, held_changed_ + 50 * kMs};
    hand = n;
    hand_type = type;
    held_changed_ = now_;
  }
  std::uint32_t binAt(std::int64_t t) const {
    std::uint32_t n = 0;
    for (const auto& [when, count] : bin_) {
      if (when <= t) n = count;
    }
    return n;
  }

  std::string type_;
  std::int64_t now_ = 1000 * kS;  // not 0: stamps of 0 mean "unset" elsewhere
  std::vector<std::pair<std::int64_t, std::uint32_t>> bin_;
  std::int64_t held_changed_ = 0;
  std::optional<HeldSample> held_prev_ = HeldSample{"", 0, 0};
  HeldAdapter held_adapter_{this};
  std::mutex mutex_;
};

}  // namespace ece::task::test
