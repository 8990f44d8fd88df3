// The executor's wire adapter: requests decode (the Soma fixture automaton included) or are
// refused naming the field; sensor messages decode by joint name; commands, events and
// results carry what the domain says.
#include "services/contingency_executor/wire.hpp"

#include "common/convert/convert.hpp"
#include "common/core/file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace {

using namespace ece;
using namespace ece::executor;

HybridAutomaton fixture() {
  auto xml =
      readFile(std::string(ECE_SOURCE_DIR) + "/common/hybrid_automaton/test/data/soma_writeback_corner_grasp.xml");
  return fromXml(xml.value()).value();
}

ece::msg::ExecuteRequest request() {
  ece::msg::ExecuteRequest m;
  m.request().client_id("tm");
  m.request().sequence_number(7);
  m.automaton(ece::convert::toMsg(fixture()));
  m.time_limit_s(30);
  return m;
}

ece::msg::Policy chain() {
  ece::msg::Policy p;
  p.joint_names({"x", "y"});
  p.nodes().resize(2);
  p.nodes()[1].id(1);
  ece::msg::PolicyEdge e;
  e.from_node(0);
  e.to_node(1);
  e.action(ece::msg::ACTION_GUARDED_MOVE);
  e.target().q({0.1, 0.2});
  ece::msg::Contact c;
  c.robot_link("tool");
  c.surface("floor");
  c.normal().z(1);
  e.expected_contact().contacts().push_back(c);
  p.edges().push_back(e);
  return p;
}

TEST(ExecutorWire, DecodesTheSomaFixture) {
  auto plan = fromMsg(request());
  ASSERT_TRUE(plan) << plan.error();
  EXPECT_EQ(plan->plan_id, "tm#7");  // an empty plan_id names the run by its request id
  EXPECT_EQ(plan->automaton.initial_mode, "approach");
  EXPECT_TRUE(plan->automaton.findMode("safety_stop")->is_safe);
  EXPECT_TRUE(plan->approach.empty());
  EXPECT_EQ(plan->time_limit_s, 30);
}

TEST(ExecutorWire, DecodesAPolicy) {
  ece::msg::ExecuteRequest m = request();
  m.plan_id("grasp-1");
  m.approach(chain());
  auto plan = fromMsg(m);
  ASSERT_TRUE(plan) << plan.error();
  EXPECT_EQ(plan->plan_id, "grasp-1");
  ASSERT_EQ(plan->approach.node_count, 2);
  ASSERT_EQ(plan->approach.edges.size(), 1u);
  EXPECT_EQ(plan->approach.edges[0].action, ece::policy::ActionType::kGuardedMove);
  EXPECT_EQ(plan->approach.edges[0].target, Eigen::Vector2d(0.1, 0.2));
  EXPECT_EQ(describe(plan->approach.edges[0].expected), "{tool/floor}");
}

TEST(ExecutorWire, RefusesBadRequestsNamingTheField) {
  auto error = [](const ece::msg::ExecuteRequest& m) {
    auto p = fromMsg(m);
    EXPECT_FALSE(p);
    return p ? std::string() : p.error();
  };
  ece::msg::ExecuteRequest m = request();
  m.time_limit_s(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(error(m), "time_limit_s = nan must be finite and >= 0 (0: the default)");
  m = request();
  m.automaton().initial_mode("nowhere");
  EXPECT_NE(error(m).find("automaton: "), std::string::npos);
  m = request();
  m.automaton().modes()[1].controllers()[0].goal().data({1.0});  // 4x4 with one value
  EXPECT_NE(error(m).find("automaton: modes[1].controllers[0].goal"), std::string::npos) << error(m);
  m = request();
  EXPECT_EQ(fromMsg(m, {.max_modes = 3}).error(), "automaton.modes has 7 entries, more than max_modes = 3");

  m = request();
  m.approach(chain());
  m.approach().nodes()[1].id(5);
  EXPECT_EQ(error(m), "approach.nodes[1].id = 5 is not its index (node ids are indices into approach.nodes)");
  m.approach(chain());
  m.approach().edges()[0].action(static_cast<ece::msg::ActionType>(9));
  EXPECT_EQ(error(m), "approach.edges[0].action = 9 is not an ActionType");
  m.approach(chain());
  m.approach().edges()[0].expected_contact().contacts()[0].surface("");
  EXPECT_EQ(error(m), "approach.edges[0].expected_contact.contacts[0].surface is empty");
  m.approach(chain());
  m.approach().edges()[0].expected_contact().contacts()[0].normal().x(std::nan(""));
  EXPECT_NE(error(m).find("approach.edges[0].expected_contact.contacts[0].normal"), std::string::npos);
  m.approach(chain());
  m.approach().nodes().clear();
  EXPECT_EQ(error(m), "approach.edges has entries but approach.nodes is empty");
}

TEST(ExecutorWire, JointStatesDecodeByName) {
  const std::vector<std::string> model{"a", "b", "c"};
  ece::msg::JointState m;
  m.name({"c", "extra", "a", "b"});
  m.position({3, 9, 1, 2});
  m.velocity({0.3, 0, 0.1, 0.2});
  auto s = fromMsg(m, model);
  ASSERT_TRUE(s) << s.error();
  EXPECT_EQ(s->q, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(s->qdot, Eigen::Vector3d(0.1, 0.2, 0.3));
  m.velocity({});
  EXPECT_EQ(fromMsg(m, model)->qdot.size(), 0);  // none on the wire: the link estimates them

  m.velocity({1, 2});
  EXPECT_EQ(fromMsg(m, model).error(), "velocity has 2 values for 4 names (or none)");
  m.velocity({});
  m.name({"a", "b"});
  m.position({1, 2});
  EXPECT_EQ(fromMsg(m, model).error(), "name lacks joint \"c\" of the robot model");
  m.name({"a", "b", "c", "a"});
  m.position({1, 2, 3, 4});
  EXPECT_EQ(fromMsg(m, model).error(), "name[3] = \"a\" is listed twice");
  m.name({"a", "b", "c"});
  m.position({1, std::nan(""), 3});
  EXPECT_EQ(fromMsg(m, model).error(), "position[1] is not finite");
  m.position({1, 2});
  EXPECT_EQ(fromMsg(m, model).error(), "position has 2 values for 3 names");
}

TEST(ExecutorWire, WrenchMustBeOnTheHand) {
  ece::msg::WrenchStamped m;
  m.header().frame_id("EE");
  m.wrench().force().z(4);
  m.wrench().torque().x(0.5);
  auto w = fromMsg(m);
  ASSERT_TRUE(w) << w.error();
  EXPECT_EQ((*w)[2], 4);
  EXPECT_EQ((*w)[3], 0.5);
  m.header().frame_id("world");
  EXPECT_EQ(
      fromMsg(m).error(),
      "header.frame_id is \"world\", not \"EE\" (the wrench on the hand in the TCP frame, README \"Robot interface\")");
  m.header().frame_id("EE");
  m.wrench().force().x(std::numeric_limits<double>::infinity());
  EXPECT_NE(fromMsg(m).error().find("wrench.force"), std::string::npos);
}

TEST(ExecutorWire, CommandsEventsAndResults) {
  RobotCommand c;
  c.type = RobotCommand::Type::kCartesianPose;
  c.X_W_EE = Eigen::Translation3d(0.1, 0.2, 0.3) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  c.max_force_n = 20;
  ece::msg::RobotCommand m = toMsg(c);
  EXPECT_EQ(m.type(), ece::msg::CMD_CARTESIAN_POSE);
  EXPECT_EQ(m.header().frame_id(), "world");
  EXPECT_DOUBLE_EQ(m.pose().position().y(), 0.2);
  EXPECT_NEAR(m.pose().orientation().z(), std::sqrt(0.5), 1e-12);
  EXPECT_EQ(m.max_force(), 20);
  RobotCommand hand;
  hand.type = RobotCommand::Type::kHand;
  hand.positions = Eigen::VectorXd::Constant(1, 1.0);
  EXPECT_EQ(toMsg(hand).positions(), std::vector<double>{1.0});
  EXPECT_EQ(toMsg(RobotCommand{}).type(), ece::msg::CMD_STOP);
  EXPECT_EQ(toMsg(RobotCommand{}).pose().orientation().w(), 1.0);

  ExecutionEventRecord e;
  e.type = ExecutionEventRecord::Type::kSafetyStop;
  e.mode = "safety_stop";
  e.switch_name = "slide_force_limit";
  e.contacts = {{"tool", "wall", Eigen::Vector3d::UnitX()}};
  const ece::msg::ExecutionEvent em = toMsg(e, "p");
  EXPECT_EQ(em.type(), ece::msg::EXEC_SAFETY_STOP);
  EXPECT_EQ(em.plan_id(), "p");
  EXPECT_EQ(em.switch_name(), "slide_force_limit");
  ASSERT_EQ(em.contact_state().contacts().size(), 1u);
  EXPECT_EQ(em.contact_state().contacts()[0].surface(), "wall");

  RunResult r{true, "finished", "", {"approach", "finished"}, 4.5};
  const ece::msg::ExecuteResult rm = toMsg(r, "p");
  EXPECT_TRUE(rm.success());
  EXPECT_EQ(rm.final_mode(), "finished");
  EXPECT_EQ(rm.modes().size(), 2u);
  EXPECT_EQ(rm.duration_s(), 4.5);
  EXPECT_EQ(failedResultMsg("p", "why").error(), "why");
}

}  // namespace
