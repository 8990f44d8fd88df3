// Whole orders against the in-process world of fake_world.hpp, on a simulated clock.
#include "services/task_manager/task_manager.hpp"
#include "common/core/object_catalog.hpp"
#include "services/task_manager/test/fake_world.hpp"

#include <gtest/gtest.h>

#include <algorithm>

namespace ece::task {
namespace {

using test::FakeWorld;
using test::GraspOutcome;
using test::kMs;
using test::kS;

Order order(std::uint32_t count, const std::string& id = "o1", const std::string& type = "tennis_ball_60g") {
  Order o;
  o.order_id = id;
  o.object_type = type;
  o.count = count;
  o.source = "bin";
  o.destination = "tote";
  return o;
}

// Offers the order and runs it to its end.
TaskStatus runOrder(FakeWorld& w, const Order& o, const TaskConfig& cfg = {}) {
  TaskManager tm(cfg, w.collaborators());
  EXPECT_TRUE(tm.offer(o)) << "refused";
  auto end = tm.runPending();
  EXPECT_TRUE(end.has_value());
  return end ? *end : TaskStatus{};
}

bool anyDetailHas(const std::vector<TaskStatus>& v, const std::string& needle) {
  return std::any_of(v.begin(), v.end(),
                     [&](const TaskStatus& s) { return s.detail.find(needle) != std::string::npos; });
}

std::vector<std::string> automata(const FakeWorld& w) {
  std::vector<std::string> out;
  for (const ExecuteCall& c : w.executed) out.push_back(c.automaton.name);
  return out;
}

TEST(TaskManager, AFullOrderOfFourCompletes) {
  FakeWorld w(7);
  w.grasps = {{.held = 1}, {.held = 2}, {.held = 1}};
  const TaskStatus end = runOrder(w, order(4));
  EXPECT_EQ(end.state, TaskState::kDone) << end.detail;
  EXPECT_EQ(end.picked, 4u);
  EXPECT_EQ(end.attempts, 3u);
  EXPECT_EQ(end.detail, "done: picked 4 tennis_ball_60g in 3 grasp attempts");
  EXPECT_EQ(w.tote, 4u);
  EXPECT_EQ(w.inBin(), 3u);
  EXPECT_EQ(automata(w), (std::vector<std::string>{"grasp_wall_P", "drop_off_tote", "grasp_wall_P", "drop_off_tote",
                                                   "grasp_wall_P", "drop_off_tote"}));
  EXPECT_EQ(w.executed[0].plan_id, "o1/1");
  EXPECT_EQ(w.executed[1].plan_id, "o1/1/drop_off_tote");
  // The published end is the last status, and every state of Fig. 7.2 was passed through.
  const auto s = w.of("o1");
  ASSERT_FALSE(s.empty());
  EXPECT_EQ(s.back().state, TaskState::kDone);
  for (TaskState st : {TaskState::kDetect, TaskState::kPlan, TaskState::kExecute, TaskState::kDropOff}) {
    EXPECT_TRUE(std::any_of(s.begin(), s.end(), [&](const TaskStatus& x) { return x.state == st; })) << toString(st);
  }
  // picked only grows, attempts only grow; each status carries the ordered count.
  for (std::size_t i = 1; i < s.size(); ++i) {
    EXPECT_GE(s[i].picked, s[i - 1].picked);
    EXPECT_GE(s[i].attempts, s[i - 1].attempts);
    EXPECT_EQ(s[i].count, 4u);
  }
  EXPECT_TRUE(anyDetailHas(s, "attempt 2: delivered 2 tennis_ball_60g"));
  // Every plan after a motion was made on a look at the scene after that motion.
  ASSERT_EQ(w.plan_times.size(), 3u);
  ASSERT_EQ(w.graph_stamps_at_plan.size(), 3u);
  for (std::size_t i = 1; i < w.plan_times.size(); ++i) {
    const std::int64_t last_motion_end = w.execution_ends[2 * i - 1];
    EXPECT_GT(w.graph_stamps_at_plan[i], last_motion_end + 500 * kMs) << "plan " << i;
  }
}

TEST(TaskManager, TooManyHeldAreDroppedBackAndTheOrderStillEndsWithTheRightCount) {
  FakeWorld w(7);
  // 3 delivered (3 <= 4), then 3 held when 1 is needed: back into the bin (Sec. 6.2.3), then 1.
  w.grasps = {{.held = 3}, {.held = 3}, {.held = 1}};
  const TaskStatus end = runOrder(w, order(4));
  EXPECT_EQ(end.state, TaskState::kDone) << end.detail;
  EXPECT_EQ(end.picked, 4u);
  EXPECT_EQ(end.attempts, 3u);
  EXPECT_EQ(w.tote, 4u);
  EXPECT_EQ(w.inBin(), 3u);
  EXPECT_EQ(automata(w), (std::vector<std::string>{"grasp_wall_P", "drop_off_tote", "grasp_wall_P", "drop_off_bin",
                                                   "grasp_wall_P", "drop_off_tote"}));
  const auto s = w.of("o1");
  EXPECT_TRUE(anyDetailHas(s, "attempt 2: the hand holds 3, the order needs 1: dropping them back into the bin"));
  EXPECT_TRUE(anyDetailHas(s, "attempt 2 failed: the hand holds 3, the order needs 1 (dropped back into the bin)"));
}

TEST(TaskManager, AFailedGraspIsRetriedWithTheReasonInTheStatus) {
  FakeWorld w(7);
  w.grasps = {{.held = 0, .success = false, .error = "slide: no contact within 0.3 m", .final_mode = "slide"},
              {.held = 0},
              {.held = 2},
              {.held = 2}};
  const TaskStatus end = runOrder(w, order(4));
  EXPECT_EQ(end.state, TaskState::kDone) << end.detail;
  EXPECT_EQ(end.attempts, 4u);
  const auto s = w.of("o1");
  EXPECT_TRUE(anyDetailHas(s,
                           "attempt 1 failed: execution failed in mode \"slide\": slide: no contact within "
                           "0.3 m; waiting for a new ECE graph"));
  EXPECT_TRUE(anyDetailHas(s, "attempt 2 failed: the grasp held nothing"));
  // After each empty grasp the arm leaves the bin before the next grasp's home move.
  EXPECT_EQ(automata(w), (std::vector<std::string>{"grasp_wall_P", "retreat", "grasp_wall_P", "retreat", "grasp_wall_P",
                                                   "drop_off_tote", "grasp_wall_P", "drop_off_tote"}));
  EXPECT_TRUE(anyDetailHas(s, "attempt 2 failed: the grasp held nothing; the arm leaves the bin"));
  EXPECT_TRUE(std::any_of(s.begin(), s.end(), [](const TaskStatus& x) {
    return x.state == TaskState::kDetect && x.attempts == 1 && x.detail.find("attempt 1 failed") != std::string::npos;
  }));
}

TEST(TaskManager, AFailedExecutionThatStillHoldsTheRightCountDelivers) {
  FakeWorld w(7);
  w.grasps = {{.held = 1, .success = false, .error = "time limit", .final_mode = "lift"}};
  const TaskStatus end = runOrder(w, order(1));
  EXPECT_EQ(end.state, TaskState::kDone) << end.detail;
  EXPECT_EQ(w.tote, 1u);
}

TEST(TaskManager, AWrongObjectTypeInTheHandGoesBackIntoTheBin) {
  FakeWorld w(7);
  w.grasps = {{.held = 1, .held_type = "apple"}, {.held = 1}};
  const TaskStatus end = runOrder(w, order(1));
  EXPECT_EQ(end.state, TaskState::kDone) << end.detail;
  EXPECT_EQ(end.attempts, 2u);
  EXPECT_TRUE(anyDetailHas(w.of("o1"), "the hand holds 1 apple, not tennis_ball_60g"));
  EXPECT_EQ(automata(w)[1], "drop_off_bin");
}

TEST(TaskManager, MaxAttemptsEndsInFailedWithTheLastReason) {
  FakeWorld w(7);
  for (int i = 0; i < 10; ++i) w.grasps.push_back({.held = 0});
  w.grasps[2] = {.held = 0, .success = false, .error = "guarded_descent: no support contact", .final_mode = "descend"};
  TaskConfig cfg;
  cfg.max_attempts = 3;
  const TaskStatus end = runOrder(w, order(2), cfg);
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_EQ(end.attempts, 3u);
  EXPECT_EQ(end.picked, 0u);
  EXPECT_EQ(end.detail,
            "max_attempts = 3 reached; last failure: execution failed in mode \"descend\": guarded_descent: no "
            "support contact");
  EXPECT_EQ(w.of("o1").back().state, TaskState::kFailed);
  EXPECT_TRUE(std::any_of(w.problems.begin(), w.problems.end(),
                          [](const std::string& p) { return p.find("order \"o1\" failed") != std::string::npos; }));
}

TEST(TaskManager, APlannerFailureIsRetriedOnANewerGraphAndBoundedInARow) {
  {
    FakeWorld w(7);
    w.plan_failures = {"no strategy reaches min_probability 0.500", "no strategy reaches min_probability 0.500"};
    const TaskStatus end = runOrder(w, order(1));
    EXPECT_EQ(end.state, TaskState::kDone) << end.detail;
    EXPECT_EQ(end.attempts, 1u);  // planning failures are not grasp attempts
    ASSERT_EQ(w.graph_stamps_at_plan.size(), 3u);
    EXPECT_LT(w.graph_stamps_at_plan[0], w.graph_stamps_at_plan[1]);  // not the same graph again
    EXPECT_LT(w.graph_stamps_at_plan[1], w.graph_stamps_at_plan[2]);
    EXPECT_TRUE(anyDetailHas(w.of("o1"), "attempt 1: planning failed: no strategy reaches min_probability 0.500"));
  }
  {
    FakeWorld w(7);
    w.plan_failures = {"a", "b", "c", "d"};
    TaskConfig cfg;
    cfg.max_plan_failures = 3;
    const TaskStatus end = runOrder(w, order(1), cfg);
    EXPECT_EQ(end.state, TaskState::kFailed);
    EXPECT_EQ(end.detail, "planning failed 3 times in a row (max_plan_failures); last: c");
    EXPECT_TRUE(w.executed.empty());
  }
}

TEST(TaskManager, ASafetyStopEndsTheOrder) {
  FakeWorld w(7);
  w.grasps = {
      {.held = 0, .success = false, .error = "safety switch slide_force_limit fired", .final_mode = "safety_stop"}};
  const TaskStatus end = runOrder(w, order(2));
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_NE(end.detail.find("safety stop in attempt 1"), std::string::npos) << end.detail;
  EXPECT_NE(end.detail.find("slide_force_limit"), std::string::npos) << end.detail;
  TaskConfig lenient;
  lenient.safety_stop_fails_order = false;
  FakeWorld w2(7);
  w2.grasps = {{.held = 0, .success = false, .error = "safety", .final_mode = "safety_stop"}, {.held = 2}};
  EXPECT_EQ(runOrder(w2, order(2), lenient).state, TaskState::kDone);
}

TEST(TaskManager, AnEmptiedBinEndsTheOrder) {
  FakeWorld w(2);
  w.grasps = {{.held = 2}};
  // 2 in the bin satisfy an order of 2; the world then "loses" the rest (perception sees none).
  TaskConfig cfg;
  const TaskStatus ok = runOrder(w, order(2), cfg);
  EXPECT_EQ(ok.state, TaskState::kDone);
  FakeWorld w2(2);
  w2.grasps = {{.held = 1}};
  w2.during_plan = [&w2] {
    if (w2.queries.size() == 1) w2.setBin(1);  // one rolled out of reach: the bin holds 1 more after the grasp
  };
  const TaskStatus end = runOrder(w2, order(2));
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_EQ(end.picked, 1u);
  EXPECT_NE(end.detail.find("the bin holds no more tennis_ball_60g"), std::string::npos) << end.detail;
}

// ------------------------------------------------------------------------ timeouts

TEST(TaskManager, DetectTimesOutWithoutAGraph) {
  FakeWorld w(7);
  w.camera_on = false;
  TaskConfig cfg;
  cfg.timeouts.detect_s = 10;
  const std::int64_t t0 = w.nowNs();
  TaskManager tm(cfg, w.collaborators());
  ASSERT_TRUE(tm.offer(order(1)));  // no graph yet: the bin's content is checked at the first look
  const TaskStatus end = *tm.runPending();
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_EQ(end.detail,
            "no ECE graph newer than the last scene change within timeouts.detect_s = 10 s (is perception "
            "running?)");
  EXPECT_GE(w.nowNs() - t0, 10 * kS);
  EXPECT_LT(w.nowNs() - t0, 11 * kS);
}

TEST(TaskManager, DetectTimesOutWhenPerceptionStopsAfterAMotion) {
  FakeWorld w(7);
  w.camera_stops_at = 1001 * kS;  // a graph for the first look, none after the first grasp
  w.grasps = {{.held = 1}};
  const TaskStatus end = runOrder(w, order(2));
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_EQ(end.picked, 1u);
  EXPECT_NE(end.detail.find("no ECE graph newer than the last scene change"), std::string::npos) << end.detail;
}

TEST(TaskManager, PlanTimesOut) {
  FakeWorld w(7);
  w.planner_silent = true;
  TaskConfig cfg;
  cfg.timeouts.plan_s = 15;
  const TaskStatus end = runOrder(w, order(1), cfg);
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_EQ(end.detail, "the grasp planner did not answer: no reply within 15000 ms on 'ece/grasp/reply'");
  EXPECT_TRUE(w.executed.empty());
}

TEST(TaskManager, ExecuteTimesOut) {
  FakeWorld w(7);
  w.grasps = {{.silent = true}};
  TaskConfig cfg;
  cfg.timeouts.execute_s = 42;
  const TaskStatus end = runOrder(w, order(1), cfg);
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_EQ(end.attempts, 1u);
  EXPECT_EQ(end.detail,
            "the contingency executor did not answer: no reply within 42000 ms on 'ece/execute/reply'");
}

TEST(TaskManager, HeldObjectsTimeOut) {
  FakeWorld w(7);
  w.held_silent = true;
  TaskConfig cfg;
  cfg.timeouts.held_s = 3;
  const TaskStatus end = runOrder(w, order(1), cfg);
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_EQ(end.detail,
            "no HeldObjects on ece/held_objects within timeouts.held_s = 3 s: cannot tell what the hand holds");
}

TEST(TaskManager, DropOffTimesOutOrFails) {
  {
    FakeWorld w(7);
    w.executor_silent_on_drop_off = true;
    TaskConfig cfg;
    cfg.timeouts.drop_off_s = 20;
    const TaskStatus end = runOrder(w, order(1), cfg);
    EXPECT_EQ(end.state, TaskState::kFailed);
    EXPECT_EQ(end.detail,
              "delivering to the tote failed: the contingency executor did not answer: no reply within 20000 ms "
              "on 'ece/execute/reply'");
  }
  {
    FakeWorld w(7);
    w.drop_off_fails = true;
    w.grasps = {{.held = 3}};
    const TaskStatus end = runOrder(w, order(1));
    EXPECT_EQ(end.state, TaskState::kFailed);
    EXPECT_EQ(end.detail,
              "dropping back into the bin failed: the drop-off over the bin failed in mode \"safety_stop\": "
              "safety switch open_hand_force_limit fired");
  }
}

TEST(TaskManager, AFailedRetreatEndsTheOrderWithItsReason) {
  FakeWorld w(7);
  w.grasps = {{.held = 0}};
  w.retreat_fails = true;
  const TaskStatus end = runOrder(w, order(1));
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_EQ(end.detail,
            "leaving the bin after attempt 1 failed: the retreat failed in mode \"safety_stop\": safety switch "
            "home_force_limit fired");
  EXPECT_EQ(automata(w), (std::vector<std::string>{"grasp_wall_P", "retreat"}));
}

TEST(TaskManager, TheWholeOrderTimesOut) {
  FakeWorld w(7);
  for (int i = 0; i < 10; ++i) w.grasps.push_back({.held = 0});
  TaskConfig cfg;
  cfg.timeouts.order_s = 30;  // three 8 s grasps and their looks
  const TaskStatus end = runOrder(w, order(1), cfg);
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_EQ(end.detail, "timeouts.order_s = 30 s passed; last failure: the grasp held nothing");
  EXPECT_LE(end.attempts, 4u);
}

TEST(TaskManager, ShutdownCancelsARunningOrder) {
  FakeWorld w(7);
  bool stop = false;
  auto c = w.collaborators();
  c.cancel = [&stop] { return stop; };
  w.during_plan = [&stop] { stop = true; };
  TaskManager tm(TaskConfig{}, c);
  ASSERT_TRUE(tm.offer(order(1)));
  const TaskStatus end = *tm.runPending();
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_EQ(end.detail, "cancelled: the task manager is shutting down");
}

// ------------------------------------------------------------------------ bad orders

TEST(TaskManager, BadOrdersAreRefusedWithTheReason) {
  FakeWorld w(7);
  TaskManager tm(TaskConfig{}, w.collaborators());
  const auto refused = [&](Order o, const std::string& reason) {
    const std::size_t before = w.statuses.size();
    const Status s = tm.offer(o);
    EXPECT_FALSE(s) << o.order_id;
    EXPECT_EQ(s.error(), reason);
    ASSERT_EQ(w.statuses.size(), before + 1) << o.order_id;
    const TaskStatus& st = w.statuses.back();
    EXPECT_EQ(st.order_id, o.order_id);
    EXPECT_EQ(st.state, TaskState::kFailed);
    EXPECT_EQ(st.attempts, 0u);
    EXPECT_EQ(st.detail, "refused: " + reason);
    EXPECT_FALSE(tm.busy());
  };
  refused(order(1, "a", "banana"),
          "object_type \"banana\" is not in the object catalog (known: " + objectTypeNames() + ")");
  refused(order(1, "b", ""), "object_type is empty (known: " + objectTypeNames() + ")");
  refused(order(0, "c"), "count is 0: an order picks at least one object");
  refused(order(9, "d"), "count 9 is more than the bin holds: the latest ECE graph shows 7 tennis_ball_60g");
  refused(order(1, "e", "apple"), "count 1 is more than the bin holds: the latest ECE graph shows 0 apple");
  refused(order(1, ""), "order_id is empty");
  refused(order(1, std::string(200, 'x')), "order_id has 200 characters, more than max_order_id_chars = 128");
  Order shelf = order(1, "f");
  shelf.source = "shelf";
  refused(shelf, "source \"shelf\" is not a place this task manager picks from (\"bin\")");
  Order bag = order(1, "g");
  bag.destination = "bag";
  refused(bag, "destination \"bag\" is not a place this task manager delivers to (\"tote\")");
  // The long hostile name is cut short in the reason.
  EXPECT_FALSE(tm.offer(order(1, "h", std::string(5000, 'z'))).error().find(std::string(100, 'z')) !=
               std::string::npos);
  EXPECT_EQ(w.problems.size(), 10u);
  EXPECT_TRUE(w.executed.empty());
  // Empty source and destination mean the configured ones.
  Order plain = order(1, "ok");
  plain.source.clear();
  plain.destination.clear();
  EXPECT_TRUE(tm.offer(plain));
  EXPECT_EQ(tm.runPending()->state, TaskState::kDone);
}

TEST(TaskManager, MoreThanTheBinHoldsIsRefusedAtTheFirstLookWhenNoGraphWasThereBefore) {
  FakeWorld w(3);
  w.camera_on = false;
  TaskManager tm(TaskConfig{}, w.collaborators());
  ASSERT_TRUE(tm.offer(order(4)));
  w.camera_on = true;
  const TaskStatus end = *tm.runPending();
  EXPECT_EQ(end.state, TaskState::kFailed);
  EXPECT_EQ(end.detail, "refused: count 4 is more than the bin holds: the ECE graph shows 3 tennis_ball_60g");
  EXPECT_TRUE(w.executed.empty());
}

TEST(TaskManager, AnOrderWhileAnotherRunsIsRefusedAndTheRunningStatusRepublished) {
  FakeWorld w(7);
  TaskManager tm(TaskConfig{}, w.collaborators());
  Status second = Status::ok();
  Status repeat = Status::fail("unset");
  std::size_t statuses_before = 0;
  w.during_plan = [&] {
    if (w.queries.size() != 1) return;
    statuses_before = w.statuses.size();
    second = tm.offer(order(1, "o2"));
    repeat = tm.offer(order(1, "o1"));  // the running order's id again
  };
  ASSERT_TRUE(tm.offer(order(1, "o1")));
  EXPECT_FALSE(tm.offer(order(1, "o3")));  // pending counts as busy too
  const TaskStatus end = *tm.runPending();
  EXPECT_EQ(end.state, TaskState::kDone);
  EXPECT_EQ(second.error(), "order \"o1\" is running: one order at a time (send this one when that one has ended)");
  EXPECT_TRUE(repeat);  // ignored, not refused
  // The refusal, then o1's running status again (the topic keeps one sample for late joiners).
  ASSERT_GE(w.statuses.size(), statuses_before + 2);
  EXPECT_EQ(w.statuses[statuses_before].order_id, "o2");
  EXPECT_EQ(w.statuses[statuses_before].state, TaskState::kFailed);
  EXPECT_EQ(w.statuses[statuses_before + 1].order_id, "o1");
  EXPECT_EQ(w.statuses[statuses_before + 1].state, TaskState::kPlan);
  for (const TaskStatus& s : w.of("o1")) EXPECT_NE(s.state, TaskState::kFailed);
  // Once it has ended, the next order runs.
  EXPECT_FALSE(tm.busy());
  ASSERT_TRUE(tm.offer(order(1, "o4")));
  EXPECT_EQ(tm.runPending()->state, TaskState::kDone);
}

TEST(TaskManager, ObjectsInGraphSumsPilesAndObjectsOfTheType) {
  EceGraph g;
  EceNode a;
  a.id = "P0";
  a.kind = EcKind::kPile;
  a.object_type = "apple";
  a.pile_cardinality = 5;
  EceNode b = a;
  b.id = "O1";
  b.kind = EcKind::kObject;
  b.pile_cardinality = 1;
  EceNode c = a;
  c.id = "P2";
  c.object_type = "cylinder";
  EceNode wall;
  wall.id = "W";
  wall.kind = EcKind::kWall;
  wall.object_type = "apple";
  wall.pile_cardinality = 9;  // not a pile: does not count
  g.nodes = {a, b, c, wall};
  EXPECT_EQ(objectsInGraph(g, "apple"), 6u);
  EXPECT_EQ(objectsInGraph(g, "cylinder"), 5u);
  EXPECT_EQ(objectsInGraph(g, "cube"), 0u);
}

}  // namespace
}  // namespace ece::task
