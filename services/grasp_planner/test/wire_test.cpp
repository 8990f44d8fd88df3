// Grasp request / strategy / plan conversions, on the planner's own output for the
// bin-picking graph of Fig. 6.14.
#include "services/grasp_planner/wire.hpp"
#include "services/grasp_planner/bin_picking.hpp"
#include "services/grasp_planner/test/test_graphs.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>

namespace ece::grasp {

using convert::fromMsg;
using convert::toMsg;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

grasp::PlannerConfig plannerConfig() {
  const std::string dir = ece::grasp::test::configDir();
  ece::Result<grasp::PlannerConfig> c = grasp::loadPlannerConfig(dir + "/grasp_model.yaml", dir + "/hardware.yaml");
  EXPECT_TRUE(c) << c.error();
  return c ? *c : grasp::PlannerConfig{};
}

void expectStrategyEq(const grasp::GraspStrategy& a, const grasp::GraspStrategy& b) {
  EXPECT_EQ(a.kind, b.kind);
  EXPECT_EQ(a.target_node, b.target_node);
  EXPECT_EQ(a.ec_node, b.ec_node);
  EXPECT_EQ(a.surface_node, b.surface_node);
  EXPECT_EQ(a.describe(), b.describe());
  EXPECT_EQ(a.probability, b.probability);
  EXPECT_EQ(a.hand_yaw_deg, b.hand_yaw_deg);
}

TEST(ConvertGrasp, EnumsEveryValueAndUnknown) {
  for (auto m : {grasp::SelectionMode::kBest, grasp::SelectionMode::kRandom, grasp::SelectionMode::kSample}) {
    EXPECT_EQ(*fromMsg(toMsg(m)), m);
  }
  for (auto a : {grasp::StepAction::kMoveHand, grasp::StepAction::kConnectPile, grasp::StepAction::kGraspObject}) {
    EXPECT_EQ(*fromMsg(toMsg(a)), a);
  }
  EXPECT_EQ(toMsg(grasp::SelectionMode::kSample), ece::msg::SELECT_SAMPLE);
  EXPECT_EQ(toMsg(grasp::StepAction::kConnectPile), ece::msg::STEP_CONNECT_PILE);
  EXPECT_EQ(fromMsg(static_cast<ece::msg::SelectionMode>(3)).error(), "mode = 3 is not a known SelectionMode (0..2)");
  EXPECT_EQ(fromMsg(static_cast<ece::msg::StepAction>(7), "steps[0].action").error(),
            "steps[0].action = 7 is not a known StepAction (0..2)");
}

TEST(ConvertGrasp, RequestRoundTripsRandom) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 100; ++i) {
    grasp::GraspRequest r;
    r.object_type = "type" + std::to_string(i);
    r.end_effector = i % 2 ? "shovel" : "rbo_hand2";
    r.mode = static_cast<grasp::SelectionMode>(i % 3);
    r.min_probability = u(rng);
    r.start_node = i % 4 ? "" : "S";
    r.check_motion = i % 5 == 0;
    r.alpha_deg = 90 * u(rng) - 45;
    r.beta_deg = 90 * u(rng) - 45;
    r.seed = rng();
    auto back = fromMsg(toMsg(r));
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->object_type, r.object_type);
    EXPECT_EQ(back->end_effector, r.end_effector);
    EXPECT_EQ(back->mode, r.mode);
    EXPECT_EQ(back->min_probability, r.min_probability);
    EXPECT_EQ(back->start_node, r.start_node);
    EXPECT_EQ(back->check_motion, r.check_motion);
    EXPECT_EQ(back->alpha_deg, r.alpha_deg);
    EXPECT_EQ(back->beta_deg, r.beta_deg);
    EXPECT_EQ(back->seed, r.seed);
  }
}

TEST(ConvertGrasp, RequestRejectsBadFields) {
  const ece::msg::GraspRequest good = toMsg(grasp::GraspRequest{});
  ASSERT_TRUE(fromMsg(good));
  auto m = good;
  m.object_type("");
  EXPECT_EQ(fromMsg(m).error(), "object_type is empty");
  m = good;
  m.end_effector("");
  EXPECT_EQ(fromMsg(m).error(), "end_effector is empty");
  m = good;
  m.mode(static_cast<ece::msg::SelectionMode>(5));
  EXPECT_EQ(fromMsg(m).error(), "mode = 5 is not a known SelectionMode (0..2)");
  m = good;
  m.min_probability(1.5);
  EXPECT_EQ(fromMsg(m).error().rfind("min_probability = 1.5", 0), 0u) << fromMsg(m).error();
  m.min_probability(kNaN);
  EXPECT_NE(fromMsg(m).error().find("min_probability"), std::string::npos);
  m = good;
  m.beta_deg(kNaN);
  EXPECT_EQ(fromMsg(m).error(), "beta_deg is not finite");
}

TEST(ConvertGrasp, StrategiesOfTheBinGraphRoundTrip) {
  const grasp::GraspPlanner planner(plannerConfig());
  const EceGraph graph = grasp::makeBinPickingGraph(10);
  const auto all = planner.enumerate(graph, grasp::GraspRequest{});
  ASSERT_TRUE(all) << all.error();
  for (const grasp::GraspStrategy& s : *all) {
    SCOPED_TRACE(s.describe());
    const ece::msg::GraspStrategy m = toMsg(s);
    ASSERT_EQ(m.steps().size(), s.steps.size());
    EXPECT_EQ(m.steps().back().action(), ece::msg::STEP_GRASP_OBJECT);
    auto with_graph = fromMsg(m, &graph);
    ASSERT_TRUE(with_graph) << with_graph.error();
    expectStrategyEq(s, *with_graph);
    auto alone = fromMsg(m);  // no graph: ids only
    ASSERT_TRUE(alone) << alone.error();
    EXPECT_EQ(alone->target_node, s.target_node);
    EXPECT_EQ(alone->ec_node, s.ec_node);
    EXPECT_EQ(alone->describe(), s.describe());
  }
}

TEST(ConvertGrasp, StrategyRejectsBadFields) {
  const grasp::GraspPlanner planner(plannerConfig());
  const EceGraph graph = grasp::makeBinPickingGraph(10);
  const grasp::GraspPlanResult r = planner.plan(graph, grasp::GraspRequest{});
  ASSERT_TRUE(r.success) << r.error;
  const ece::msg::GraspStrategy good = toMsg(r.strategy);
  const std::size_t last = good.steps().size() - 1;
  auto m = good;
  m.steps()[0].to_node("nowhere");
  EXPECT_EQ(fromMsg(m, &graph).error(), "strategy.steps[0].to_node \"nowhere\" is not a node of the graph");
  EXPECT_TRUE(fromMsg(m));  // without a graph ids cannot be checked
  m = good;
  m.steps()[last].action(ece::msg::STEP_MOVE_HAND);
  EXPECT_NE(fromMsg(m).error().find("ends with its only GraspObject"), std::string::npos) << fromMsg(m).error();
  m = good;
  m.probability(1.2);
  EXPECT_EQ(fromMsg(m).error().rfind("strategy.probability = 1.2", 0), 0u) << fromMsg(m).error();
  m = good;
  m.hand_yaw_deg(400);
  EXPECT_EQ(fromMsg(m).error(), "strategy.hand_yaw_deg = 400 is not in [0, 360)");
  m = good;
  m.steps().clear();
  EXPECT_EQ(fromMsg(m).error(), "strategy.steps is empty");
  m = good;
  m.steps()[last].from_node("");
  EXPECT_EQ(fromMsg(m).error(), "strategy.steps[" + std::to_string(last) + "].from_node is empty for GraspObject");
}

TEST(ConvertGrasp, PlanCarriesStrategyAutomatonAndXml) {
  const grasp::GraspPlanner planner(plannerConfig());
  const EceGraph graph = grasp::makeBinPickingGraph(10);
  const grasp::GraspPlanResult r = planner.plan(graph, grasp::GraspRequest{});
  ASSERT_TRUE(r.success) << r.error;
  const ece::msg::GraspPlan m = toMsg(r);
  EXPECT_TRUE(m.success());
  EXPECT_EQ(m.error(), "");
  EXPECT_EQ(m.automaton_xml(), ece::toXml(r.automaton));
  EXPECT_EQ(m.automaton().modes().size(), r.automaton.modes.size());
  auto back = fromMsg(m, &graph);
  ASSERT_TRUE(back) << back.error();
  EXPECT_TRUE(back->success);
  expectStrategyEq(r.strategy, back->strategy);
  EXPECT_EQ(ece::toXml(back->automaton), m.automaton_xml());

  auto broken = m;
  broken.automaton().switches()[0].source("nowhere");
  EXPECT_EQ(fromMsg(broken).error(), "automaton.switches[0].source \"nowhere\" is not a mode");
  broken = m;
  broken.automaton_xml("<HybridAutomaton");
  EXPECT_EQ(fromMsg(broken).error().rfind("automaton_xml: ", 0), 0u) << fromMsg(broken).error();
}

TEST(ConvertGrasp, FailedPlan) {
  grasp::GraspPlanResult r;
  r.success = false;
  r.error = "invalid request: object_type \"banana\" is not in the grasp model";
  const ece::msg::GraspPlan m = toMsg(r);
  EXPECT_FALSE(m.success());
  EXPECT_EQ(m.error(), r.error);
  EXPECT_TRUE(m.automaton_xml().empty());
  auto back = fromMsg(m);
  ASSERT_TRUE(back) << back.error();
  EXPECT_FALSE(back->success);
  EXPECT_EQ(back->error, r.error);
  ece::msg::GraspPlan silent;
  silent.success(false);
  EXPECT_EQ(fromMsg(silent).error(), "error is empty although success is false");
}

}  // namespace
}  // namespace ece::grasp
