#include "services/task_manager/wire.hpp"
#include "services/task_manager/test/fake_world.hpp"

#include <gtest/gtest.h>

namespace ece::task {
namespace {

TEST(TaskWire, StatusAndOrder) {
  TaskStatus s;
  s.order_id = "o1";
  s.state = TaskState::kDropOff;
  s.count = 4;
  s.picked = 2;
  s.attempts = 3;
  s.detail = "attempt 3: carrying 2 apple to the tote";
  const ece::msg::TaskStatus m = toMsg(s);
  EXPECT_EQ(m.order_id(), "o1");
  EXPECT_EQ(m.state(), ece::msg::TASK_DROP_OFF);
  EXPECT_EQ(m.picked(), 2u);
  EXPECT_EQ(m.attempts(), 3u);
  EXPECT_EQ(m.detail(), s.detail);
  for (TaskState st : {TaskState::kIdle, TaskState::kDetect, TaskState::kPlan, TaskState::kExecute, TaskState::kDone,
                       TaskState::kFailed}) {
    EXPECT_EQ(static_cast<int>(toMsg(st)), static_cast<int>(st));  // same order as the IDL enum
  }
  Order o{"x", "cylinder", 3, "bin", "tote"};
  const Order back = fromMsg(toMsg(o));
  EXPECT_EQ(back.order_id, "x");
  EXPECT_EQ(back.object_type, "cylinder");
  EXPECT_EQ(back.count, 3u);
}

TEST(TaskWire, GraspPlanReplies) {
  ece::msg::GraspPlan ok;
  ok.success(true);
  ok.automaton(ece::convert::toMsg(test::FakeWorld::graspAutomaton()));
  ece::msg::StrategyStep a, b;
  a.action(ece::msg::STEP_MOVE_HAND);
  a.to_node("S");
  b.action(ece::msg::STEP_GRASP_OBJECT);
  b.from_node("W0");
  b.to_node("P");
  ok.strategy().steps({a, b});
  ok.strategy().probability(0.9);
  GraspPlanReply r = fromMsg(ok);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.strategy, "MoveHand(free,S) GraspObject(W0,P)");
  EXPECT_EQ(r.automaton.name, "grasp_wall_P");

  ece::msg::GraspPlan broken = ok;
  broken.automaton().initial_mode("nowhere");
  r = fromMsg(broken);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.error.rfind("invalid GraspPlan: automaton: ", 0), 0u) << r.error;

  ece::msg::GraspPlan failed;
  failed.error("no graspable node");
  r = fromMsg(failed);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.error, "no graspable node");
}

TEST(TaskWire, ExecuteAndHeld) {
  ExecuteCall call;
  call.plan_id = "o1/2";
  call.automaton = test::FakeWorld::graspAutomaton();
  call.time_limit_s = 30;
  const ece::msg::ExecuteRequest m = toMsg(call);
  EXPECT_EQ(m.plan_id(), "o1/2");
  EXPECT_EQ(m.time_limit_s(), 30);
  EXPECT_TRUE(m.approach().nodes().empty());
  auto ha = ece::convert::fromMsg(m.automaton());
  ASSERT_TRUE(ha) << ha.error();
  EXPECT_EQ(toXml(*ha), toXml(call.automaton));

  ece::msg::ExecuteResult res;
  res.final_mode("slide");
  const ExecuteOutcome o = fromMsg(res);
  EXPECT_FALSE(o.success);
  EXPECT_EQ(o.error, "the executor failed without a reason");
  ece::msg::HeldObjects h;
  h.object_type("apple");
  h.count(2);
  const HeldSample s = fromMsg(h, 42);
  EXPECT_EQ(s.count, 2u);
  EXPECT_EQ(s.received_ns, 42);

  GraspQuery q;
  q.object_type = "apple";
  q.mode = "sample";
  q.seed = 9;
  const ece::msg::GraspRequest g = toMsg(q);
  EXPECT_EQ(g.mode(), ece::msg::SELECT_SAMPLE);
  EXPECT_EQ(g.seed(), 9u);
  EXPECT_EQ(g.start_node(), "");
}

}  // namespace
}  // namespace ece::task
