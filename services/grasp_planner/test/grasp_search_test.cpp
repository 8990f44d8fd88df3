#include "services/grasp_planner/bin_picking.hpp"
#include "services/grasp_planner/grasp_planner.hpp"
#include "services/grasp_planner/test/test_graphs.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

namespace ece::grasp {
namespace {

using test::connect;
using test::tableScene;
using test::WallSetup;

class Search : public ::testing::Test {
 protected:
  GraspPlanner planner{test::defaultConfig()};
  GraspRequest request;
};

TEST_F(Search, PileOfFiveBesideAWallBeatsTheSamePileInTheOpen) {
  const GraspPlanResult open = planner.plan(tableScene(5, WallSetup::kNone), request);
  const GraspPlanResult wall = planner.plan(tableScene(5, WallSetup::kBeside), request);
  ASSERT_TRUE(open.success) << open.error;
  ASSERT_TRUE(wall.success) << wall.error;
  EXPECT_EQ(open.strategy.kind, StrategyKind::kPileAlone);
  EXPECT_EQ(wall.strategy.kind, StrategyKind::kWall);
  EXPECT_EQ(wall.strategy.ec_node, "W");
  EXPECT_EQ(wall.strategy.target_node, "P");
  EXPECT_GT(wall.strategy.probability, open.strategy.probability + 0.5);
  EXPECT_NEAR(open.strategy.probability, 0.1085, 1e-3);  // h_60(5): the Table 6.2 fit, light balls
  EXPECT_NEAR(wall.strategy.probability, 0.95, 1e-9);    // g_60(180), Fig. 6.10
  // Free -> S -> W, grasp with the pile next to it: three steps, no push needed.
  EXPECT_EQ(wall.strategy.describe(), "MoveHand(free,S) MoveHand(S,W) GraspObject(P,W)");
  EXPECT_FALSE(wall.strategy.usesConnectPile());
}

// Table 6.2 fitted: 25 light balls alone get h = 0.68, so pushing them to a wall (0.95)
// pays; only a pile past the wall's 0.95 needs none (it used to be 25: "100 above twenty").
TEST_F(Search, PileOfTwentyFiveIsPushedToAWall) {
  const GraspPlanResult r = planner.plan(tableScene(25, WallSetup::kReachable), request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.strategy.describe(), "MoveHand(free,S) MoveHand(S,P) ConnectPile(P,W) GraspObject(P,W)");
  EXPECT_NEAR(r.strategy.probability, 0.95, 1e-12);
}

TEST_F(Search, HugePileInTheOpenNeedsNoWall) {
  const GraspPlanResult r = planner.plan(tableScene(100, WallSetup::kReachable), request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.strategy.kind, StrategyKind::kPileAlone);
  EXPECT_NEAR(r.strategy.probability, 0.961, 1e-3);  // h_60(100) > g_60(180) = 0.95
  EXPECT_FALSE(r.strategy.usesConnectPile());
  EXPECT_EQ(r.strategy.describe(), "MoveHand(free,S) MoveHand(S,P) GraspObject(P,P)");
  // The pushed alternative exists and ties on probability; it loses on steps.
  bool saw_push = false;
  for (const GraspStrategy& c : r.candidates) {
    if (c.usesConnectPile()) {
      saw_push = true;
      EXPECT_DOUBLE_EQ(c.probability, r.strategy.probability);  // max(g, h) = h
      EXPECT_GT(c.stepCount(), r.strategy.stepCount());
    }
  }
  EXPECT_TRUE(saw_push);
}

TEST_F(Search, ConnectPileIsChosenWhenItRaisesProbability) {
  const GraspPlanResult r = planner.plan(tableScene(5, WallSetup::kReachable), request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_TRUE(r.strategy.usesConnectPile());
  EXPECT_EQ(r.strategy.kind, StrategyKind::kWall);
  EXPECT_NEAR(r.strategy.probability, 0.95, 1e-9);
  EXPECT_EQ(r.strategy.describe(), "MoveHand(free,S) MoveHand(S,P) ConnectPile(P,W) GraspObject(P,W)");
  // Without the wall the same pile only gets h(5).
  EXPECT_GT(r.strategy.probability, planner.plan(tableScene(5, WallSetup::kNone), request).strategy.probability);
}

TEST_F(Search, CornerBeatsWallAndFewerStepsBreakTies) {
  EceGraph g = tableScene(5, WallSetup::kBeside);
  EceNode c = test::makeNode("C", EcKind::kCorner, {0.1, 0.1, 0.05}, {0.05, 0.05, 0.05});
  c.corner_angle_deg = 90.0;
  g.nodes.push_back(c);
  connect(g, "W", "C");  // reachable only through the wall: one step more
  connect(g, "P", "C");
  const GraspPlanResult r = planner.plan(g, request);
  ASSERT_TRUE(r.success) << r.error;
  // g_60(90) = 0.975 against g_60(180) = 0.95: more than probability_tolerance apart, so
  // the corner wins although it takes a step more.
  EXPECT_EQ(r.strategy.kind, StrategyKind::kCorner);
  EXPECT_DOUBLE_EQ(r.strategy.probability, 0.975);
  EXPECT_EQ(r.strategy.describe(), "MoveHand(free,S) MoveHand(S,P) MoveHand(P,C) GraspObject(P,C)");
  // No later candidate beats an earlier one by the tolerance, and at equal probability a
  // longer path never comes first.
  const double tol = planner.config().model.probability_tolerance;
  for (std::size_t i = 0; i < r.candidates.size(); ++i) {
    for (std::size_t j = i + 1; j < r.candidates.size(); ++j) {
      const GraspStrategy& a = r.candidates[i];
      const GraspStrategy& b = r.candidates[j];
      EXPECT_LT(b.probability, a.probability + tol) << a.describe() << " before " << b.describe();
      if (a.probability == b.probability) {
        EXPECT_LE(a.stepCount(), b.stepCount());
      }
    }
  }
}

TEST_F(Search, ObjectTypeAndEndEffectorScaleTheProbability) {
  request.object_type = "cube";
  const GraspPlanResult cube = planner.plan(tableScene(5, WallSetup::kBeside, "cube"), request);
  ASSERT_TRUE(cube.success) << cube.error;
  // The 65 g cube 5 / 120 of the way to the heavy curve, times the cube's 0.5 (Fig. 6.11).
  EXPECT_NEAR(cube.strategy.probability, (0.95 + (0.85 - 0.95) * 5.0 / 120.0) * 0.5, 1e-9);
  request.object_type = "tennis_ball_60g";
  request.end_effector = "shovel";
  const GraspPlanResult shovel = planner.plan(tableScene(5, WallSetup::kBeside), request);
  ASSERT_TRUE(shovel.success) << shovel.error;
  EXPECT_NEAR(shovel.strategy.probability, 0.85, 1e-3);  // Fig. 6.10: the shovel's 85 %
}

TEST_F(Search, SingleObjectUsesSurfaceGraspOrWall) {
  const GraspPlanResult open = planner.plan(tableScene(1, WallSetup::kNone), request);
  ASSERT_TRUE(open.success) << open.error;
  EXPECT_EQ(open.strategy.kind, StrategyKind::kSurface);
  EXPECT_EQ(open.strategy.describe(), "MoveHand(free,S) GraspObject(P,S)");
  EXPECT_DOUBLE_EQ(open.strategy.probability, 0.8);
  // Beside a wall too: the thesis has wall data from piles of 5 up (Fig. 6.12), so a
  // single object gets no wall credit and the surface grasp stays the best.
  const GraspPlanResult wall = planner.plan(tableScene(1, WallSetup::kBeside), request);
  ASSERT_TRUE(wall.success) << wall.error;
  EXPECT_EQ(wall.strategy.kind, StrategyKind::kSurface);
  EXPECT_EQ(planner.plan(tableScene(5, WallSetup::kBeside), request).strategy.kind, StrategyKind::kWall);
}

TEST_F(Search, EdgeGraspForFlatObjects) {
  request.object_type = "ticket";
  EceGraph g = tableScene(1, WallSetup::kNone, "ticket");
  g.nodes.push_back(test::makeNode("E", EcKind::kEdge, {0.5, 0, 0}, {0.02, 0.5, 0.02}));
  connect(g, "S", "E");
  connect(g, "P", "E");
  const std::vector<GraspStrategy> all = planner.enumerate(g, request).value();
  bool edge = false;
  for (const GraspStrategy& s : all) edge |= s.kind == StrategyKind::kEdge;
  EXPECT_TRUE(edge);
  // A round object is never edge-grasped.
  request.object_type = "tennis_ball_60g";
  g.nodes[1].object_type = "tennis_ball_60g";
  const std::vector<GraspStrategy> round = planner.enumerate(g, request).value();
  for (const GraspStrategy& s : round) EXPECT_NE(s.kind, StrategyKind::kEdge);
}

TEST_F(Search, StartNodeShortensThePlan) {
  request.start_node = "P";
  const GraspPlanResult r = planner.plan(tableScene(25, WallSetup::kNone), request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.strategy.describe(), "GraspObject(P,P)");
}

TEST_F(Search, MinProbabilityThresholdFailsWithTheBest) {
  request.min_probability = 0.5;
  const GraspPlanResult r = planner.plan(tableScene(5, WallSetup::kNone), request);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.error, "no strategy reaches min_probability 0.500 (best: pile grasp of P with P, p = 0.109)");
  request.min_probability = 0.1;
  EXPECT_TRUE(planner.plan(tableScene(5, WallSetup::kNone), request).success);
}

TEST_F(Search, RandomAndSampleModesAreSeededAndRespectTheThreshold) {
  EceGraph g = tableScene(5, WallSetup::kBeside);  // pile alone 0.109, wall 0.95
  std::map<StrategyKind, int> random_counts;
  std::map<StrategyKind, int> sample_counts;
  for (std::uint64_t seed = 0; seed < 400; ++seed) {
    request.seed = seed;
    request.mode = SelectionMode::kRandom;
    const GraspPlanResult a = planner.plan(g, request);
    ASSERT_TRUE(a.success);
    ++random_counts[a.strategy.kind];
    request.mode = SelectionMode::kSample;
    const GraspPlanResult b = planner.plan(g, request);
    ASSERT_TRUE(b.success);
    ++sample_counts[b.strategy.kind];
  }
  // Uniform: about half each. Proportional: wall about 0.95 / (0.95 + 0.109) = 90 %.
  EXPECT_NEAR(random_counts[StrategyKind::kWall] / 400.0, 0.5, 0.1);
  EXPECT_NEAR(sample_counts[StrategyKind::kWall] / 400.0, 0.95 / (0.95 + 0.1085), 0.05);
  // Same seed, same answer.
  request.seed = 7;
  EXPECT_EQ(planner.plan(g, request).strategy.describe(), planner.plan(g, request).strategy.describe());
  // Threshold removes the weak option from both random modes.
  request.min_probability = 0.5;
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    request.seed = seed;
    request.mode = SelectionMode::kRandom;
    EXPECT_EQ(planner.plan(g, request).strategy.kind, StrategyKind::kWall);
  }
  EXPECT_EQ(selectionModeFromString("sample"), SelectionMode::kSample);
  EXPECT_FALSE(selectionModeFromString("greedy").has_value());
}

TEST_F(Search, GeometricFilterDropsSurfaceGraspNearAWall) {
  // A single object 3 cm from a wall it does not use: the surface grasp is filtered
  // (Sec. 7.2.3), the wall grasp survives.
  EceGraph g;
  g.nodes.push_back(test::makeNode("S", EcKind::kSurface, {0, 0, 0}, {0.5, 0.5, 0.02}));
  g.nodes.push_back(test::makePile("O", 1, {0, 0, 0.03}));
  g.nodes.back().hand_region.half_extents_m = {0.03, 0.03, 0.03};
  g.nodes.push_back(test::makeWall("W", 0.06));
  connect(g, "S", "O");
  connect(g, "S", "W");
  request.check_motion = true;
  request.min_probability = 0.0;
  GraspPlanResult r = planner.plan(g, request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.strategy.kind, StrategyKind::kWall);  // ConnectPile pushes it to the wall
  ASSERT_EQ(r.rejected.size(), 1u);
  EXPECT_EQ(r.rejected[0],
            "MoveHand(free,S) GraspObject(O,S): surface grasp of O is within 0.05 m of wall W (gap 0.03 m)");
  // Without the check the surface grasp is a candidate.
  request.check_motion = false;
  r = planner.plan(g, request);
  ASSERT_TRUE(r.success);
  EXPECT_TRUE(r.rejected.empty());
  bool has_surface = false;
  for (const GraspStrategy& c : r.candidates) has_surface |= c.kind == StrategyKind::kSurface;
  EXPECT_TRUE(has_surface);
}

TEST_F(Search, MotionCheckerDropsInfeasibleStrategiesWithTheReason) {
  request.check_motion = true;
  planner.setMotionChecker([](const EceGraph&, const GraspStrategy& s, const GraspRequest&) {
    return s.kind == StrategyKind::kWall ? MotionVerdict::infeasible("slide collides with the bin rim")
                                         : MotionVerdict::feasible();
  });
  const GraspPlanResult r = planner.plan(tableScene(5, WallSetup::kBeside), request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.strategy.kind, StrategyKind::kPileAlone);
  ASSERT_FALSE(r.rejected.empty());
  EXPECT_NE(r.rejected[0].find("motion infeasible: slide collides with the bin rim"), std::string::npos);
  planner.setMotionChecker(
      [](const EceGraph&, const GraspStrategy&, const GraspRequest&) { return MotionVerdict::infeasible("no IK"); });
  const GraspPlanResult none = planner.plan(tableScene(5, WallSetup::kBeside), request);
  EXPECT_FALSE(none.success);
  EXPECT_NE(none.error.find("every strategy above min_probability is infeasible"), std::string::npos) << none.error;
}

TEST_F(Search, BinPickingGraphOfFig614) {
  const EceGraph g = makeBinPickingGraph(10);
  EXPECT_TRUE(validate(g)) << validate(g).error();
  EXPECT_EQ(g.nodes.size(), 10u);  // S, W0-3, C0-3, P
  const auto P = *g.find("P");
  EXPECT_TRUE(g.hasEdge(P, *g.find("W0")));
  EXPECT_TRUE(g.hasEdge(P, *g.find("S")));
  EXPECT_FALSE(g.hasEdge(P, *g.find("W2")));  // the far wall
  EXPECT_FALSE(g.hasEdge(*g.find("W0"), *g.find("W2")));
  const GraspPlanResult r = planner.plan(g, request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.strategy.kind, StrategyKind::kCorner);  // 90 deg corner beside the pile
  EXPECT_DOUBLE_EQ(r.strategy.probability, 0.975);
  EXPECT_EQ(r.strategy.stepCount(), 3);
  // Heavy balls: corner and wall both 0.85 (Sec. 6.1.4), both three steps: the wall, whose
  // slide stays farther from the other walls than the corner's, wins on margin.
  request.object_type = "tennis_ball_180g";
  const GraspPlanResult heavy = planner.plan(makeBinPickingGraph(10, "tennis_ball_180g"), request);
  ASSERT_TRUE(heavy.success) << heavy.error;
  EXPECT_EQ(heavy.strategy.describe(), "MoveHand(free,S) MoveHand(S,W0) GraspObject(P,W0)");
  EXPECT_DOUBLE_EQ(heavy.strategy.probability, 0.85);
}

// The ranking's tolerance (probability_tolerance): a 0.004 deg difference in two corners'
// measured angles must not decide between them; steps do, then the margin to walls.
class Tolerance : public ::testing::Test {
 protected:
  // Table S, pile P of 10 at the origin, two corners beside it, both connected to P: CA at
  // +x (its slide runs along y = 0 to it), CB at +y (along x = 0). Wall WA stands 0.1 m
  // beside the end of CA's slide (y = -0.1, x from 0.12 to 0.42) and beside no part of
  // CB's, whose nearest other support is corner CA, 0.2 m away: margins 0.1 and 0.2 m.
  static EceGraph twoCorners(double angle_a, double angle_b) {
    EceGraph g = tableScene(10, WallSetup::kNone);
    const auto corner = [&](const std::string& id, const Eigen::Vector3d& p, const Eigen::AngleAxisd& normal_from_z,
                            double angle) {
      EceNode c = test::makeNode(id, EcKind::kCorner, p, {0.05, 0.05, 0.05});
      c.X_WN.linear() = normal_from_z.toRotationMatrix();
      c.corner_angle_deg = angle;
      g.nodes.push_back(c);
      connect(g, "S", id);
      connect(g, "P", id);
    };
    corner("CA", {0.2, 0, 0.05}, Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY()), angle_a);  // normal -x
    corner("CB", {0, 0.2, 0.05}, Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()), angle_b);   // normal -y
    EceNode w = test::makeNode("WA", EcKind::kWall, {0.27, -0.1, 0}, {0.15, 0.025, 0.05});
    w.X_WN.linear() << -1, 0, 0,  //
        0, 0, 1,                  //
        0, 1, 0;                  // z = +y (normal), y = up
    w.extent_m = 0.3;
    g.nodes.push_back(w);
    connect(g, "S", "WA");
    connect(g, "P", "WA");  // near enough to the pile to count for the margins
    return g;
  }
  GraspRequest request;
};

TEST_F(Tolerance, NearlyEqualProbabilitiesRankByMarginToWalls) {
  PlannerConfig config = test::defaultConfig();
  // CA 90 deg, CB 90.004 deg: CA is 1e-6 likelier but slides past WA, 0.1 m away; CB keeps
  // 0.2 m from everything else. Same steps: the margin decides.
  const EceGraph g = twoCorners(90.0, 90.004);
  const GraspPlanResult r = GraspPlanner(config).plan(g, request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.strategy.ec_node, "CB");
  EXPECT_LT(r.strategy.probability, 0.975);
  // Mirrored angles: CA would win on probability alone, still CB on margin.
  EXPECT_EQ(GraspPlanner(config).plan(twoCorners(90.004, 90.0), request).strategy.ec_node, "CB");
  // Tolerance 0: the old strict order, the likelier corner first.
  config.model.probability_tolerance = 0.0;
  EXPECT_EQ(GraspPlanner(config).plan(g, request).strategy.ec_node, "CA");
  // A difference above the tolerance still decides: CA at 90 deg against CB at 180 deg
  // (0.975 vs 0.95, tolerance 0.01).
  config.model.probability_tolerance = 0.01;
  EXPECT_EQ(GraspPlanner(config).plan(twoCorners(90.0, 180.0), request).strategy.ec_node, "CA");
  // ... and one just below it does not (tolerance 0.03 > 0.025).
  config.model.probability_tolerance = 0.03;
  EXPECT_EQ(GraspPlanner(config).plan(twoCorners(90.0, 180.0), request).strategy.ec_node, "CB");
}

TEST_F(Tolerance, NearlyEqualProbabilitiesRankByFewerStepsFirst) {
  PlannerConfig config = test::defaultConfig();
  EceGraph g = twoCorners(90.004, 90.0);  // now CB is the likelier one (by 1e-6)
  // Without the S - CB edges the hand reaches CB only through the pile: one step more than
  // CA. Although CB's margin is larger, fewer steps come first.
  g.edges.erase(std::remove_if(g.edges.begin(), g.edges.end(),
                               [&](const EceEdge& e) {
                                 const std::string& a = g.nodes[e.from].id;
                                 const std::string& b = g.nodes[e.to].id;
                                 return (a == "CB" && b == "S") || (a == "S" && b == "CB");
                               }),
                g.edges.end());
  const GraspPlanResult r = GraspPlanner(config).plan(g, request);
  ASSERT_TRUE(r.success) << r.error;
  EXPECT_EQ(r.strategy.ec_node, "CA");
  EXPECT_EQ(r.strategy.describe(), "MoveHand(free,S) MoveHand(S,CA) GraspObject(P,CA)");
  bool saw_cb = false;
  for (const GraspStrategy& c : r.candidates) {
    if (c.ec_node == "CB" && c.kind == StrategyKind::kCorner) {
      saw_cb = true;
      EXPECT_GT(c.stepCount(), r.strategy.stepCount());
      EXPECT_GT(c.probability, r.strategy.probability);  // likelier by 1e-6, and it does not matter
    }
  }
  EXPECT_TRUE(saw_cb);
}

// Table 6.3 is the out-of-sample check: R (attempts per order of N = 4) predicted from the
// Sec. 6.1 model alone. Asserted: only orders the model implies on its own grounds (light
// before heavy by Fig. 6.12, lime before apple by mass and size), never the table's numbers.
// The bench (grasp_model_bench) prints prediction against table.
TEST(Table63, PredictedAttemptsFollowTheModelsOwnOrder) {
  const GraspPlanner planner(test::defaultConfig());
  std::map<std::string, double> r;
  for (const char* type : {"tennis_ball_60g", "tennis_ball_180g", "cylinder", "lime_net_bag", "apple"}) {
    GraspRequest request;
    request.object_type = type;
    const auto p = predictOrderAttempts(planner, request, 4, 14);
    ASSERT_TRUE(p) << type << ": " << p.error();
    r[type] = p->attempts;
    // At least N / (1 + multi-object rate) attempts, the best a perfect grasp can do.
    EXPECT_GE(p->attempts, 4.0 / 1.15 - 1e-9) << type;
  }
  EXPECT_LT(r["tennis_ball_60g"], r["tennis_ball_180g"]);
  EXPECT_LT(r["lime_net_bag"], r["apple"]);
  EXPECT_LT(r["tennis_ball_180g"], r["lime_net_bag"]);
  EXPECT_DOUBLE_EQ(r["tennis_ball_60g"], r["cylinder"]);  // Sec. 6.1 finds no difference (Figs. 6.8, 6.10)
  // The recursion itself: one object at p = 0.975 without multi grasps is 1 / p attempts.
  GraspRequest one;
  const auto single = predictOrderAttempts(planner, one, 1, 14);
  ASSERT_TRUE(single);
  EXPECT_NEAR(single->attempts, 1.0 / (0.975 * (1.0 - 0.15)), 1e-9);
  EXPECT_FALSE(predictOrderAttempts(planner, one, 5, 4));
  one.end_effector = "shovel";
  one.object_type = "apple";
  EXPECT_FALSE(predictOrderAttempts(planner, one, 4, 14));  // the shovel cannot take apples
}

// --- bad input: every case is a failure naming the problem, never a crash.
TEST_F(Search, BadInputNamesTheProblem) {
  EXPECT_EQ(planner.plan(EceGraph{}, request).error, "empty ECE graph: no nodes");

  EceGraph no_pile = tableScene(5, WallSetup::kBeside);
  no_pile.nodes[1].object_type = "apple";
  EXPECT_EQ(planner.plan(no_pile, request).error,
            "no graspable node: the graph has no pile or object of type \"tennis_ball_60g\"");

  EceGraph missing = tableScene(5, WallSetup::kNone);
  missing.edges.push_back({0, 7});
  EXPECT_EQ(planner.plan(missing, request).error,
            "invalid ECE graph: edges[2].to = 7 refers to a missing node (graph has 2 nodes)");

  EceGraph nan = tableScene(5, WallSetup::kNone);
  nan.nodes[1].X_WN.translation().x() = std::nan("");
  EXPECT_EQ(planner.plan(nan, request).error, "invalid ECE graph: nodes[1].X_WN is not finite");

  GraspRequest unknown = request;
  unknown.object_type = "banana";
  EXPECT_EQ(planner.plan(tableScene(5, WallSetup::kNone), unknown).error,
            "invalid request: object_type \"banana\" is not in the grasp model");
  unknown = request;
  unknown.end_effector = "gripper";
  EXPECT_EQ(planner.plan(tableScene(5, WallSetup::kNone), unknown).error,
            "invalid request: end_effector \"gripper\" is not in the grasp model");
  unknown = request;
  unknown.min_probability = std::nan("");
  EXPECT_EQ(planner.plan(tableScene(5, WallSetup::kNone), unknown).error,
            "invalid request: min_probability must be in [0, 1]");
  unknown = request;
  unknown.start_node = "Z";
  EXPECT_EQ(planner.plan(tableScene(5, WallSetup::kNone), unknown).error,
            "start_node \"Z\" is not a node of the graph");

  // A single object alone on nothing but a wall: no surface to approach, nothing reachable.
  EceGraph no_surface;
  no_surface.nodes.push_back(test::makePile("P", 5, {0, 0, 0}));
  EXPECT_EQ(planner.plan(no_surface, request).error,
            "no support surface to approach from free space (give start_node)");

  // A pile no ECE sequence can exploit (not connected to anything, one object).
  EceGraph isolated = tableScene(1, WallSetup::kNone);
  isolated.edges.clear();
  EXPECT_EQ(planner.plan(isolated, request).error,
            "no graspable node: no ECE sequence from free space reaches a grasp of P with non-zero probability");

  // The shovel cannot take apples at all (no object factor for them, Fig. 6.10).
  GraspRequest apple = request;
  apple.object_type = "apple";
  apple.end_effector = "shovel";
  EXPECT_NE(planner.plan(tableScene(5, WallSetup::kNone, "apple"), apple).error.find("cannot grasp \"apple\""),
            std::string::npos);
}

// ---- hostile input (issue 12) ---------------------------------------------------------

TEST_F(Search, GraphInAnotherFrameIsRefusedNamingBothFrames) {
  EceGraph g = tableScene(5, WallSetup::kBeside);
  g.frame_id = "camera_depth_optical_frame";
  EXPECT_EQ(planner.checkGraph(g).error(),
            "frame_id is \"camera_depth_optical_frame\", but the grasp planner plans in \"world\" (transform the graph "
            "before publishing it)");
  const GraspPlanResult r = planner.plan(g, request);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.error.find("camera_depth_optical_frame"), std::string::npos) << r.error;
  planner.setGraphRules({.world_frame = "camera_depth_optical_frame", .max_pile_cardinality = 1000});
  EXPECT_TRUE(planner.plan(g, request).success);
}

TEST_F(Search, EmptyOrientationSetIsRefused) {
  EceGraph g = tableScene(5, WallSetup::kBeside);
  g.nodes[1].orientations_deg.clear();
  ASSERT_TRUE(validate(g));  // legal for the generic graph (buildEdges gives such a node no edge)
  EXPECT_EQ(planner.checkGraph(g).error(),
            "nodes[1].orientations_deg is empty (node \"P\" admits no hand orientation)");
  EXPECT_FALSE(planner.plan(g, request).success);
}

TEST_F(Search, HugePileCardinalityIsRefused) {
  EceGraph g = tableScene(5, WallSetup::kBeside);
  g.nodes[1].pile_cardinality = 2147483647;
  EXPECT_EQ(planner.checkGraph(g).error(),
            "nodes[1].pile_cardinality = 2147483647 is more than max_pile_cardinality = 1000 (node \"P\")");
  g.nodes[1].pile_cardinality = 1000;
  EXPECT_TRUE(planner.checkGraph(g));
}

TEST_F(Search, DuplicateEdgesAreRefused) {
  EceGraph g = tableScene(5, WallSetup::kBeside);
  g.edges.push_back(g.edges[2]);
  const GraspPlanResult r = planner.plan(g, request);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.error.find("edges[6] duplicates edges[2] (S -> W)"), std::string::npos) << r.error;
}

// 1000 nodes and 99 000 edges are within the service's limits: the search must be cheap
// (it used to take 30 s and 674 MB), and the budget must stop what is not.
TEST_F(Search, DenseGraphIsPlannedWellWithinTheDefaultBudget) {
  const EceGraph g = makeDenseGraph(1000, 99000);
  ASSERT_TRUE(planner.checkGraph(g)) << planner.checkGraph(g).error();
  const auto t0 = std::chrono::steady_clock::now();
  const GraspPlanResult r = planner.plan(g, request);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(r.success || r.error.find("search budget exhausted") != std::string::npos) << r.error;
  EXPECT_LT(s, 1.5);
  request.check_motion = true;  // adds the geometric filter over every candidate
  const auto t1 = std::chrono::steady_clock::now();
  const GraspPlanResult m = planner.plan(g, request);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 1.5) << m.error;
}

TEST_F(Search, SearchBudgetExhaustedNamesExpansionsAndTime) {
  planner.setSearchLimits({.time_limit_s = 10.0, .max_expansions = 3});
  const GraspPlanResult r = planner.plan(makeBinPickingGraph(10), request);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.error.rfind("search budget exhausted after 4 expansions / ", 0), 0u) << r.error;
  EXPECT_NE(r.error.find("max_search_expansions = 3"), std::string::npos) << r.error;
  planner.setSearchLimits({.time_limit_s = 0.0, .max_expansions = 100000});
  const GraspPlanResult t = planner.plan(makeDenseGraph(1000, 99000), request);
  EXPECT_FALSE(t.success);
  EXPECT_NE(t.error.find("search_time_limit_s = 0"), std::string::npos) << t.error;
}

TEST_F(Search, CancelEndsThePlan) {
  request.cancel = [] { return true; };
  const GraspPlanResult r = planner.plan(makeDenseGraph(1000, 99000), request);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.error.rfind("cancelled", 0), 0u) << r.error;
  int calls = 0;
  request.cancel = [&calls] { return calls > 0; };
  request.check_motion = true;
  planner.setMotionChecker([&calls](const EceGraph&, const GraspStrategy&, const GraspRequest&) {
    ++calls;
    return MotionVerdict::noAnswer("no reply within 7000 ms");
  });
  const GraspPlanResult m = planner.plan(tableScene(5, WallSetup::kBeside), request);
  EXPECT_EQ(calls, 1);
  EXPECT_EQ(m.error.rfind("cancelled", 0), 0u) << m.error;
}

TEST_F(Search, MotionPlannerWithoutAnswerIsNotCalledInfeasible) {
  request.check_motion = true;
  // The best (wall) strategy gets no answer, the rest are really infeasible.
  planner.setMotionChecker([](const EceGraph&, const GraspStrategy& s, const GraspRequest&) {
    return s.kind == StrategyKind::kWall ? MotionVerdict::noAnswer("approach: no reply within 7000 ms")
                                         : MotionVerdict::infeasible("slide: blocked by W");
  });
  const GraspPlanResult r = planner.plan(tableScene(5, WallSetup::kBeside), request);
  ASSERT_FALSE(r.success);
  EXPECT_EQ(r.error.rfind("the motion planner did not answer for wall grasp of P with W (approach: no reply within "
                          "7000 ms); of the other candidates above min_probability 1 are infeasible (last: ",
                          0),
            0u)
      << r.error;
  EXPECT_NE(r.error.find("motion infeasible: slide: blocked by W)"), std::string::npos) << r.error;
  ASSERT_EQ(r.unanswered.size(), 1u);

  // Nothing answered at all.
  planner.setMotionChecker([](const EceGraph&, const GraspStrategy&, const GraspRequest&) {
    return MotionVerdict::noAnswer("approach: no reply within 7000 ms");
  });
  const GraspPlanResult none = planner.plan(tableScene(5, WallSetup::kBeside), request);
  ASSERT_FALSE(none.success);
  EXPECT_EQ(none.error.rfind("the motion planner did not answer: wall grasp of P with W", 0), 0u) << none.error;

  // The next candidate answered feasible: chosen, and the unanswered one is on record.
  planner.setMotionChecker([](const EceGraph&, const GraspStrategy& s, const GraspRequest&) {
    return s.kind == StrategyKind::kWall ? MotionVerdict::noAnswer("approach: no reply within 7000 ms")
                                         : MotionVerdict::feasible();
  });
  const GraspPlanResult next = planner.plan(tableScene(5, WallSetup::kBeside), request);
  ASSERT_TRUE(next.success) << next.error;
  EXPECT_NE(next.strategy.kind, StrategyKind::kWall);
  EXPECT_EQ(next.unanswered.size(), 1u);
}

}  // namespace
}  // namespace ece::grasp
