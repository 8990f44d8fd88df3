#include "services/motion_planner/planners.hpp"
#include "services/motion_planner/motion_planner.hpp"
#include "services/motion_planner/test/test_util.hpp"

#include "common/core/file.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <regex>
#include <set>

namespace mp = ece::motion_planner;
using mp::PlanResult;

namespace {

class EachPlanner : public ::testing::TestWithParam<std::string> {};

TEST_P(EachPlanner, SolvesTheSmallGripperScene) {
  const auto req = mp::test::smallGripperRequest(GetParam(), 4);
  const auto r = mp::planMotion(req);
  ASSERT_TRUE(r.solved()) << r.error;
  ASSERT_GE(r.policy.nodes().size(), 2u);
  EXPECT_TRUE(r.policy.isChain());
  EXPECT_TRUE(r.policy.nodes().back().is_goal);
  EXPECT_GT(r.stats.collision_checks, 0u);
  // The mean of the final node is in the goal region.
  EXPECT_LE((r.policy.nodes().back().mean - req.q_goal).norm(), req.params.epsilon_goal);
  if (GetParam().find("rrt_connect") == std::string::npos) {
    // Belief planners: every particle of the final belief is within epsilon_goal, which from
    // sigma_init = 0.2 is only possible through contact.
    for (const auto& p : r.policy.nodes().back().particles) EXPECT_LE((p - req.q_goal).norm(), req.params.epsilon_goal);
    EXPECT_FALSE(r.policy.nodes().back().contact.empty());
    bool used_contact_action = false;
    for (const auto& e : r.policy.edges()) used_contact_action |= e.action.type != ece::policy::ActionType::kConnect;
    EXPECT_TRUE(used_contact_action);
  }
}

TEST_P(EachPlanner, SameSeedSamePlan) {
  const auto a = mp::planMotion(mp::test::smallGripperRequest(GetParam(), 9));
  const auto b = mp::planMotion(mp::test::smallGripperRequest(GetParam(), 9));
  ASSERT_TRUE(a.solved() && b.solved());
  ASSERT_EQ(a.policy.nodes().size(), b.policy.nodes().size());
  for (size_t i = 0; i < a.policy.nodes().size(); ++i) {
    EXPECT_EQ(a.policy.nodes()[i].mean, b.policy.nodes()[i].mean);
    EXPECT_EQ(a.policy.nodes()[i].particles, b.policy.nodes()[i].particles);
  }
  EXPECT_EQ(a.stats.collision_checks, b.stats.collision_checks);
}

INSTANTIATE_TEST_SUITE_P(Registered, EachPlanner,
                         ::testing::Values("rrt_connect", "ompl_rrt_connect", "cerrt", "cet", "ceet_b", "ceet_e"));

TEST(Planners, RegistryHoldsExactlyTheFinishedPlanners) {
  EXPECT_EQ(mp::plannerNames(), (std::vector<std::string>{"ceet_b", "ceet_e", "cerrt", "cet", "concerrt", "concet",
                                                          "ompl_rrt_connect", "rrt_connect"}));
  EXPECT_EQ(mp::makePlanner("pomdp", {}, 1), nullptr);
}

TEST(Planners, BeliefPlansSurviveNoiseAndMeanOnlyPlansDoNot) {
  auto req = mp::test::smallGripperRequest("ceet_e", 4);
  const auto ceet = mp::planMotion(req);
  ASSERT_TRUE(ceet.solved());
  req.planner = "rrt_connect";
  const auto rrt = mp::planMotion(req);
  ASSERT_TRUE(rrt.solved());
  const auto v_ceet = mp::validatePlan(req, ceet.policy, 100, 77);
  const auto v_rrt = mp::validatePlan(req, rrt.policy, 100, 77);
  EXPECT_EQ(v_ceet.runs, 100);
  EXPECT_GE(v_ceet.success_rate(), 0.8);
  EXPECT_LE(v_rrt.success_rate(), 0.1);
}

// Issue 3 acceptance on the small scene: the returned plan succeeds in >= 95 % of 200 fresh
// replays (new start samples, new motion noise). Without the conservative belief
// (belief_inflation) and the acceptance test, CERRT plans here replay at ~0.85-0.97.
TEST(Planners, BeliefPlansValidateAtLeast95PercentUnderTheScenesNoise) {
  for (const std::string planner : {"cerrt", "ceet_b"})
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      auto req = mp::test::smallGripperRequest(planner, seed);
      const auto r = mp::planMotion(req);
      ASSERT_TRUE(r.solved()) << planner << " seed " << seed << ": " << r.error;
      const auto v = mp::validatePlan(req, r.policy, 200, 1000 + seed);
      EXPECT_GE(v.success_rate(), 0.95) << planner << " seed " << seed;
    }
}

// The maze needs localization on the way (guarded moves onto shelves, slides off their
// edges): unsolvable with per-step motion noise, distance-capped guarded moves or edge
// touches labelled with a face. CET, seed 3, solves it in ~3 s on the 2-core machine.
TEST(Planners, CetSolvesTheMazeWithARobustPlan) {
  auto req = ece::planning::loadScene(mp::test::scenesDir() + "/grasping-maze").value().request;
  req.planner = "cet";
  req.seed = 3;
  req.time_limit_s = 40.0;
  const auto r = mp::planMotion(req);
  ASSERT_TRUE(r.solved()) << r.error;
  int guarded = 0;
  for (const auto& e : r.policy.edges())
    guarded += e.action.type == ece::policy::ActionType::kGuardedMove ||
               e.action.type == ece::policy::ActionType::kGuardedSlide;
  EXPECT_GE(guarded, 2);
  EXPECT_GE(mp::validatePlan(req, r.policy, 200, 77).success_rate(), 0.95);
}

// The arm scenes need contact localization in the opening's corner (three guarded
// actions at least: onto the back, then the two sides). Unsolved within minutes with the
// 16 cm deepening / 30 cm windows, uniform-orientation steering or the greedy wavefront
// order (RESULTS.md). Seeds among the fast ones on the 2-core machine (a few seconds).
TEST(Planners, CeetBReachesIntoTheWamDeepeningAndUmanWindow) {
  for (const auto& [scene, seed] :
       {std::pair<std::string, std::uint64_t>{"wam-wall-deepening", 1}, {"uman-windows", 3}}) {
    auto req = ece::planning::loadScene(mp::test::scenesDir() + "/" + scene).value().request;
    req.planner = "ceet_b";
    req.seed = seed;
    req.time_limit_s = 60.0;
    const auto r = mp::planMotion(req);
    ASSERT_TRUE(r.solved()) << scene << ": " << r.error;
    int guarded = 0;
    for (const auto& e : r.policy.edges())
      guarded += e.action.type == ece::policy::ActionType::kGuardedMove ||
                 e.action.type == ece::policy::ActionType::kGuardedSlide;
    EXPECT_GE(guarded, 3) << scene;
    EXPECT_EQ(r.policy.nodes().back().contact.contacts.size(), 3u) << scene << ": the corner localizes x, y and z";
    EXPECT_GE(mp::validatePlan(req, r.policy, 100, 91).success_rate(), 0.95) << scene;
  }
}

TEST(Planners, LubyRestartSequence) {
  std::vector<long> terms;
  for (long i = 1; i <= 15; ++i) terms.push_back(mp::lubyTerm(i));
  EXPECT_EQ(terms, (std::vector<long>{1, 1, 2, 1, 1, 2, 4, 1, 1, 2, 1, 1, 2, 4, 8}));
  EXPECT_EQ(mp::lubyTerm(1023), 512);
}

// A CEET attempt that goes restart_iterations without progress along its sphere sequence
// starts over on a new one; patience counts iterations, so a seed still gives one plan.
TEST(Planners, CeetRestartsStayDeterministicForASeed) {
  for (const std::string planner : {"ceet_b", "ceet_e"}) {
    auto req = mp::test::smallGripperRequest(planner, 9);
    req.params.restart_iterations = 2;
    const auto a = mp::planMotion(req);
    const auto b = mp::planMotion(req);
    ASSERT_TRUE(a.solved() && b.solved()) << planner << ": " << a.error << " / " << b.error;
    EXPECT_GT(a.stats.restarts, 0) << planner;
    EXPECT_EQ(a.stats.restarts, b.stats.restarts) << planner;
    ASSERT_EQ(a.policy.nodes().size(), b.policy.nodes().size()) << planner;
    for (size_t i = 0; i < a.policy.nodes().size(); ++i)
      EXPECT_EQ(a.policy.nodes()[i].particles, b.policy.nodes()[i].particles);
    EXPECT_GE(mp::validatePlan(req, a.policy, 100, 5).success_rate(), 0.95) << planner;
    req.params.restart_iterations = 0;
    EXPECT_EQ(mp::planMotion(req).stats.restarts, 0) << planner;
  }
  // Out of time after restarts: the reason says so.
  auto req = ece::planning::loadScene(mp::test::scenesDir() + "/uman-windows").value().request;
  req.planner = "ceet_b";
  req.params.restart_iterations = 1;
  req.time_limit_s = 1.0;
  const auto r = mp::planMotion(req);
  ASSERT_FALSE(r.solved()) << "attempts of a few iterations cannot reach window B";
  EXPECT_GT(r.stats.restarts, 0);
  EXPECT_NE(r.error.find("attempts, see restart_iterations"), std::string::npos) << r.error;
}

// The trace (thesis Fig. 3.11) follows Alg. 2: beta restarts at beta_init on a new sphere and
// grows by (1 + alpha) per expansion that reaches none; every gamma schedule of Fig. 3.10
// gives the nearest-neighbour weight its formula names, from the state the iteration started in.
TEST(Planners, CeetTraceAndGammaSchedulesFollowTheirFormulas) {
  using Event = ece::planning::SearchTrace::Event;
  using G = mp::PlannerParams::GammaSchedule;
  for (const G schedule : {G::kConstant, G::kBetaInit, G::kBeta, G::kStuckCount, G::kSphereRadius}) {
    auto req = mp::test::smallGripperRequest("ceet_b", 9);
    req.params.gamma_schedule = schedule;
    req.params.gamma = 0.42;
    req.params.restart_iterations = 0;  // one sphere sequence
    std::vector<ece::planning::SearchTrace> trace;
    req.trace = [&trace](const ece::planning::SearchTrace& t) { trace.push_back(t); };
    const auto r = mp::planMotion(req);
    ASSERT_TRUE(r.solved()) << r.error;
    ASSERT_GE(trace.size(), 2u);
    ASSERT_EQ(trace.front().event, Event::kNewSequence);
    const auto& spheres = trace.front().spheres;
    ASSERT_FALSE(spheres.empty());
    double r_max = 0;
    for (const auto& s : spheres) r_max = std::max(r_max, s[3]);
    EXPECT_EQ(trace.back().iteration, r.stats.iterations);
    const double a = req.params.alpha, b0 = req.params.beta_init;
    for (size_t i = 1; i < trace.size(); ++i) {
      const auto& prev = trace[i - 1];
      const auto& t = trace[i];
      ASSERT_NE(t.event, Event::kNewSequence) << "no restart expected here";
      EXPECT_EQ(t.iteration, prev.iteration + 1);
      EXPECT_GE(t.beta, b0 - 1e-12);
      EXPECT_LE(t.beta, 1.0);
      if (t.event == Event::kSphereReached) {
        EXPECT_EQ(t.beta, b0);
      }
      if (t.event == Event::kIteration && t.stuck_count == prev.stuck_count) {
        const double growth = t.beta / prev.beta;
        EXPECT_TRUE(std::abs(growth - (1 + a)) < 1e-9 || std::abs(growth - (1 + a) * (1 + a)) < 1e-9) << growth;
      }
      double expected = 0;
      switch (schedule) {
        case G::kConstant: expected = 0.42; break;
        case G::kBetaInit: expected = b0; break;
        case G::kBeta: expected = prev.beta; break;
        case G::kStuckCount: expected = std::min(1.0, b0 * std::pow(1 + a, prev.stuck_count)); break;
        case G::kSphereRadius: expected = 1.0 - spheres[static_cast<size_t>(prev.next_sphere)][3] / r_max; break;
      }
      EXPECT_NEAR(t.gamma, expected, 1e-12)
          << "schedule " << static_cast<int>(schedule) << ", iteration " << t.iteration;
    }
  }
}

// Alg. 2 line 13 counts only a sphere after s as reached (Sec. 3.2.4: "the next sphere or one
// even closer to the goal"). Reading it as "any unvisited sphere" sent s back to a sphere the
// tree had skipped (on this seed at iterations 352, 429, ... of CEET_e), toward a next sphere
// the tree had passed, where no node could count until the escape rule fired.
// A rejected plan moves s back only in CEET_b: CEET_e keeps it, so that its random phase
// spreads the tree (the checked variant, without restarts or sentinels, rejects plans often).
TEST(Planners, CeetsCurrentSphereMovesBackOnlyByBacktrackingOrARejectedPlan) {
  using Event = ece::planning::SearchTrace::Event;
  struct Variant {
    std::string planner;
    bool checked;  // the thesis' algorithm held to the acceptance test
  };
  for (const auto& [planner, checked] : {Variant{"ceet_e", false}, {"ceet_b", false}, {"ceet_e", true}}) {
    const std::string variant = (checked ? "checked " : "") + planner;
    auto req = ece::planning::loadScene(mp::test::scenesDir() + "/grasping-maze").value().request;
    req.planner = planner;
    req.seed = 1;
    req.time_limit_s = 60;
    if (checked) {
      req.params.restart_iterations = 0;
      req.params.belief_inflation = 1;
    }
    std::vector<ece::planning::SearchTrace> trace;
    req.trace = [&trace](const ece::planning::SearchTrace& t) { trace.push_back(t); };
    const auto r = mp::planMotion(req);
    ASSERT_TRUE(r.solved()) << variant << ": " << r.error;
    int reached = 0, rejected = 0;
    for (size_t i = 1; i < trace.size(); ++i) {
      const auto& prev = trace[i - 1];
      const auto& t = trace[i];
      if (t.event == Event::kSphereReached) {
        EXPECT_GT(t.sphere, prev.sphere) << variant << ", iteration " << t.iteration;
        ++reached;
      } else if (t.event == Event::kIteration || t.event == Event::kRandomPhase ||
                 (t.event == Event::kPlanRejected && planner == "ceet_e")) {
        EXPECT_EQ(t.sphere, prev.sphere) << variant << ", iteration " << t.iteration;
      }
      rejected += t.event == Event::kPlanRejected;
    }
    EXPECT_GT(reached, 5) << variant << ": the tree moves along the sequence";
    if (checked) {
      EXPECT_GT(rejected, 0) << variant << ": the case under test occurs";
    }
  }
}

TEST(Planners, OneOrTwoThreadsGiveTheSamePlan) {
  auto req = mp::test::smallGripperRequest("ceet_b", 5);
  req.params.threads = 1;
  const auto a = mp::planMotion(req);
  req.params.threads = 2;
  const auto b = mp::planMotion(req);
  ASSERT_TRUE(a.solved() && b.solved());
  ASSERT_EQ(a.policy.nodes().size(), b.policy.nodes().size());
  for (size_t i = 0; i < a.policy.nodes().size(); ++i)
    EXPECT_EQ(a.policy.nodes()[i].particles, b.policy.nodes()[i].particles);
  // The acceptance test replays in pairs on two threads and drops a pair's result after its
  // decision: the same replays decide.
  EXPECT_GT(a.stats.acceptance_replays, 0);
  EXPECT_EQ(a.stats.acceptance_replays, b.stats.acceptance_replays);
  EXPECT_EQ(a.stats.rejected_plans, b.stats.rejected_plans);
}

TEST(Planners, WavefrontSpheresLinkStartToGoal) {
  const auto req = mp::test::smallGripperRequest("cet", 1);
  const auto p = ece::planning::makePlanningProblem(req).value();
  ece::belief::Rng rng(1);
  const auto seq = mp::computeSpheres(p, rng);
  ASSERT_TRUE(seq.reaches_goal);
  ASSERT_GE(seq.spheres.size(), 2u);
  for (size_t i = 0; i < seq.spheres.size(); ++i) {
    const auto& s = seq.spheres[i];
    EXPECT_LE(s.radius, mp::obstacleClearance(req.environment, s.center) + 1e-9);
    EXPECT_EQ(s.center.y(), 0.0);  // planar workspace
    if (i > 0) {
      EXPECT_LE((s.center - seq.spheres[i - 1].center).norm(), seq.spheres[i - 1].radius + 1e-9);
    }
  }
  // The goal lies in the corner of floor and object: both are ECs of the sequence, the left
  // wall (far from the path) is not.
  std::set<std::string> names;
  for (const auto& sp : seq.spheres)
    for (const auto& e : sp.ecs) names.insert(req.environment.surfaceName(e.surface));
  EXPECT_FALSE(names.count("left_wall/+x"));
  EXPECT_TRUE(names.count("floor/+z"));
  EXPECT_TRUE(names.count("object/-x"));
}

// Uman starts behind the wall (rod through window A) with the goal in window B, whose back
// is closed: the sequence must come back out through window A and go around the front. The
// remaining-distance (greedy) order ran along the back of the wall toward window B first and
// crossed window A in its corner with 4-5 cm spheres; the hop-count order crosses it with
// spheres that leave room for the belief.
TEST(Planners, WavefrontLeavesUmansWindowThroughItsMiddle) {
  const auto p = ece::planning::makePlanningProblem(
                     ece::planning::loadScene(mp::test::scenesDir() + "/uman-windows").value().request)
                     .value();
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    ece::belief::Rng rng(seed);
    const auto seq = mp::computeSpheres(p, rng);
    const Eigen::Vector3d goal = p.model->linkPose(p.q_goal, p.model->linkIndex(p.tool_link)).translation();
    EXPECT_LT((seq.spheres.back().center - goal).norm(), 0.1) << "seed " << seed;
    double smallest_in_window_a = 1e9;
    int behind_wall = 0;
    for (size_t i = 1; i < seq.spheres.size(); ++i) {
      const auto& c = seq.spheres[i].center;
      if (c.x() > 1.0 && c.x() < 1.15 && c.y() < 0)
        smallest_in_window_a = std::min(smallest_in_window_a, seq.spheres[i].radius);
      behind_wall += c.x() >= 1.15;
    }
    EXPECT_EQ(behind_wall, 0) << "seed " << seed;
    EXPECT_GE(smallest_in_window_a, 0.08) << "seed " << seed;
  }
}

TEST(Planners, BadRequestsAreRejectedWithTheProblemNamed) {
  auto expectError = [](mp::PlanRequest r, const std::string& needle) {
    const auto res = mp::planMotion(r);
    EXPECT_EQ(res.status, PlanResult::Status::kBadRequest) << needle;
    EXPECT_NE(res.error.find(needle), std::string::npos) << res.error;
  };
  const auto good = mp::test::smallGripperRequest("cerrt", 1);
  auto r = good;
  r.planner = "dijkstra";
  expectError(r, "planner 'dijkstra' is not known (known: ");
  r = good;
  r.q_goal = Eigen::Vector2d(50.0, 1.0);
  expectError(r, "q_goal[0] = 50 is outside the joint limits");
  r = good;
  r.q_start[1] = std::nan("");
  expectError(r, "q_start[1] is NaN");
  r = good;
  r.q_goal = Eigen::Vector3d(1, 1, 1);
  expectError(r, "q_goal has 3 values");
  r = good;
  r.params.particles = 0;
  expectError(r, "parameters: particles = 0 must be in [1, 1e+06]");
  r = good;
  r.robot_urdf = "<robot name='x'><link name='a'/><joint name='j' type='revolute'><parent link='a'/></joint></robot>";
  expectError(r, "URDF does not parse");
  r = good;
  r.robot_urdf_path = "/no/such.urdf";
  expectError(r, "cannot read URDF");
  r = good;
  r.sensing_links.push_back("thumb");
  expectError(r, "'thumb' is not a link of the robot");
  r = good;
  r.params.sigma_motion = Eigen::VectorXd::Constant(1, 0.1);
  expectError(r, "sigma_motion");
  r = good;
  r.time_limit_s = 0;
  expectError(r, "time_limit_s");
}

TEST(Planners, CancelEndsPlanningBeforeTheTimeLimit) {
  mp::PlanRequest r = mp::test::smallGripperRequest("cerrt", 3);
  r.params.epsilon_goal = 1e-6;  // unreachable: runs until the time limit or the cancel
  r.time_limit_s = 30;
  const auto t0 = std::chrono::steady_clock::now();
  r.cancel = [t0] { return std::chrono::steady_clock::now() - t0 > std::chrono::milliseconds(200); };
  const PlanResult res = mp::planMotion(r);
  EXPECT_EQ(res.status, PlanResult::Status::kNotSolved);
  EXPECT_EQ(res.error, "cancelled");
  EXPECT_LT(res.time_s, 5.0);
}

TEST(Planners, TheTreeStopsAtMaxTreeValuesNamingTheLimit) {
  for (const std::string planner : {"cerrt", "cet", "ceet_b"}) {
    SCOPED_TRACE(planner);
    mp::PlanRequest r = mp::test::smallGripperRequest(planner, 3);
    r.params.epsilon_goal = 1e-6;  // unreachable: without the cap it runs for 30 s
    r.time_limit_s = 30;
    const long per_node = r.params.particles * 2;  // 2 DOF
    r.max_tree_values = 50 * per_node;             // 50 nodes
    const PlanResult res = mp::planMotion(r);
    EXPECT_EQ(res.status, PlanResult::Status::kNotSolved);
    EXPECT_NE(
        res.error.find("values (particles x dof), more than max_tree_values = " + std::to_string(r.max_tree_values)),
        std::string::npos)
        << res.error;
    EXPECT_LE(res.stats.nodes, 60);  // stopped at the first poll past the cap
    EXPECT_LT(res.time_s, 10.0);
  }
}

// Start and goal are checked before any planning time is spent, by every planner, and the
// error names what is wrong.
TEST(Planners, AnInvalidStartOrGoalIsABadRequestNamingTheLinkWithinASecond) {
  for (const std::string& planner : mp::plannerNames()) {
    for (const std::string field : {"q_start", "q_goal"}) {
      auto r = mp::test::smallGripperRequest(planner, 1);
      (field == "q_start" ? r.q_start : r.q_goal) = Eigen::Vector2d(8.5, 1.0);  // the hand inside the object
      r.time_limit_s = 30;
      const auto res = mp::planMotion(r);
      EXPECT_EQ(res.status, PlanResult::Status::kBadRequest) << planner << " " << field << ": " << res.error;
      EXPECT_EQ(res.error, field + " is invalid: link 'hand' penetrates obstacle 'object'") << planner;
      EXPECT_LT(res.time_s, 1.0) << planner;
    }
  }
}

TEST(Planners, AMostlyInvalidStartBeliefIsABadRequest) {
  for (const std::string planner : {"cerrt", "cet", "ceet_b", "ceet_e", "concerrt"}) {
    auto r = mp::test::smallGripperRequest(planner, 1);
    r.q_start = Eigen::Vector2d(6.45, 0.7);  // valid, but sigma_init 0.2 puts the fingers into the object
    const auto res = mp::planMotion(r);
    EXPECT_EQ(res.status, PlanResult::Status::kBadRequest) << planner;
    EXPECT_NE(res.error.find("start belief invalid: "), std::string::npos) << res.error;
    EXPECT_NE(res.error.find("% of the particles drawn from N(q_start, sigma_init) are invalid, e.g. "),
              std::string::npos)
        << res.error;
  }
}

// The Panda's fingers slide 0..0.04 m; a sigma_init of 0.02 given for every joint (radians
// for the arm) puts a third of the start particles outside that range.
TEST(Planners, AStartBeliefOutsideTheJointLimitsIsABadRequestNamingTheJoint) {
  auto req = mp::test::realArmRequest("panda/panda_arm_hand.urdf", "panda_hand", "ceet_b");
  auto model = ece::robot::RobotModel::fromUrdfFile(req.robot_urdf_path);
  const int n = model.dof();
  req.q_start = 0.5 * (model.lowerLimits() + model.upperLimits());
  req.q_goal = req.q_start;
  req.q_goal[0] += 0.5;
  req.params.sigma_init = Eigen::VectorXd::Constant(n, 0.02);
  req.params.sigma_motion = Eigen::VectorXd::Constant(n, 0.02);
  for (const auto& l : model.links())
    if (!l.collision.empty()) req.sensing_links.push_back(l.name);
  for (const std::string planner : {"cerrt", "cet", "ceet_b", "concerrt"}) {
    req.planner = planner;
    const auto res = mp::planMotion(req);
    EXPECT_EQ(res.status, PlanResult::Status::kBadRequest) << planner << ": " << res.error;
    EXPECT_NE(res.error.find("start belief invalid: "), std::string::npos) << res.error;
    EXPECT_NE(res.error.find("joint 'panda_finger_joint"), std::string::npos) << res.error;
    EXPECT_NE(res.error.find("is in metres for this prismatic joint"), std::string::npos) << res.error;
    EXPECT_LT(res.time_s, 1.0) << planner;
  }
  // The uncertainty-unaware planners plan from q_start alone.
  req.planner = "rrt_connect";
  EXPECT_TRUE(mp::planMotion(req).solved());
}

// CEET_b on two of the shared arms it was not tuned for, each reaching into a wall deepening
// with the WAM scene's parameters (deploy/scenes/*-wall-deepening); a seed gives one plan.
// (The Panda with its hand is not solved yet: BENCHMARKS.md, "Any robot".)
TEST(Planners, CeetSolvesTheSharedArmsDeepeningsDeterministically) {
  for (const auto& [scene, seed] : {std::pair{"ur5-wall-deepening", 5}, std::pair{"iiwa-wall-deepening", 1},
                                    std::pair{"panda-wall-deepening", 1}}) {
    auto req = ece::planning::loadScene(mp::test::scenesDir() + "/" + scene).value().request;
    req.planner = "ceet_b";
    req.seed = static_cast<std::uint64_t>(seed);
    req.time_limit_s = 60;
    const auto a = mp::planMotion(req);
    ASSERT_TRUE(a.solved()) << scene << ": " << a.error;
    const auto b = mp::planMotion(req);
    ASSERT_TRUE(b.solved()) << scene << ": " << b.error;
    EXPECT_EQ(a.stats.iterations, b.stats.iterations) << scene;
    ASSERT_EQ(a.policy.nodes().size(), b.policy.nodes().size()) << scene;
    for (std::size_t i = 0; i < a.policy.nodes().size(); ++i)
      EXPECT_EQ(a.policy.nodes()[i].mean, b.policy.nodes()[i].mean) << scene << " node " << i;
    EXPECT_FALSE(a.policy.nodes().back().contact.empty()) << scene << ": the goal is reached in contact";
    if (std::string(scene) == "panda-wall-deepening") {
      // The hand and its fingers are one patch (one body): every contact is the hand's.
      const int hand = ece::robot::RobotModel::fromUrdfFile(req.robot_urdf_path).linkIndex("panda_hand");
      for (std::size_t i = 0; i < a.policy.nodes().size(); ++i)
        for (const auto& c : a.policy.nodes()[i].contact.contacts) EXPECT_EQ(c.link, hand) << "node " << i;
    }
  }
}

// Without the patch the hand and its fingers are three sensors, and particles touching a face
// with the hand in one and a finger in another fail the belief: the failure says so and
// names the fix.
TEST(Planners, AFailureFromLinksThatShouldSenseAsOneNamesThePatch) {
  auto req = ece::planning::loadScene(mp::test::scenesDir() + "/panda-wall-deepening").value().request;
  ASSERT_FALSE(req.sensing.patches.empty());
  req.sensing.patches.clear();
  req.planner = "ceet_b";
  req.seed = 1;
  req.time_limit_s = 6;
  const auto r = mp::planMotion(req);
  ASSERT_EQ(r.status, PlanResult::Status::kNotSolved);
  EXPECT_NE(r.error.find("left the particles on the same surfaces with different sensing links (panda_hand, "
                         "panda_leftfinger, panda_rightfinger): if these links sense as one body, make them one "
                         "contact_state patch (sensing: {model: contact_state, patches: {panda_hand: body, "),
            std::string::npos)
      << r.error;
}

// The manufacturer's collision meshes: a 4 mm pebble at a corner of the base that the mesh
// covers and the sphere model leaves 2 cm clear of (common/robot/test/mesh_test.cpp).
TEST(Planners, AStartTouchingAnObstacleOnlyThroughTheMeshIsABadRequest) {
  for (const std::string urdf : {"panda/panda_arm_meshes.urdf", "panda/panda_arm.urdf"}) {
    auto req = mp::test::realArmRequest(urdf, "panda_link8", "rrt_connect");
    ece::robot::Obstacle pebble;
    pebble.name = "pebble";
    pebble.X_WO.translation() = Eigen::Vector3d(-0.1454, 0.0509, 0.0);
    pebble.size = Eigen::Vector3d::Constant(0.004);
    req.environment.obstacles = {pebble};
    req.q_start = Eigen::VectorXd(7);
    req.q_start << 0, 0.3, 0, -1.5, 0, 1.8, 0.8;
    req.q_goal = req.q_start;
    req.q_goal[0] = 0.5;
    req.params.sigma_init = req.params.sigma_motion = Eigen::VectorXd::Constant(7, 0.005);
    const auto r = mp::planMotion(req);
    if (urdf == "panda/panda_arm.urdf") {
      EXPECT_TRUE(r.solved()) << r.error;  // the spheres miss the pebble
    } else {
      EXPECT_EQ(r.status, PlanResult::Status::kBadRequest);
      EXPECT_EQ(r.error, "q_start is invalid: link 'panda_link0' penetrates obstacle 'pebble'");
    }
  }
}

// A continuous joint is a circle: a start 2 pi away from the goal's pose is the goal's pose,
// and both RRT-Connects go the short way round (1 rad, not 2 pi - 1 rad).
TEST(Planners, ContinuousJointsGoTheShortWayRound) {
  std::string urdf = ece::readFile(mp::test::robotsDir() + "/ur5/ur5_spherized.urdf").value();
  const std::string revolute = R"(<joint name="shoulder_pan_joint" type="revolute">)";
  ASSERT_NE(urdf.find(revolute), std::string::npos);
  urdf.replace(urdf.find(revolute), revolute.size(), R"(<joint name="shoulder_pan_joint" type="continuous">)");
  for (const std::string planner : {"rrt_connect", "ompl_rrt_connect"}) {
    auto req = mp::test::realArmRequest("ur5/ur5_spherized.urdf", "tool0", planner);
    req.robot_urdf_path.clear();
    req.robot_urdf = urdf;
    req.q_goal = Eigen::VectorXd::Zero(6);
    req.q_goal << 0.5, -1.2, 1.0, -1.4, -1.57, 0.0;
    req.q_start = req.q_goal;
    req.q_start[0] = -0.5 + 2 * M_PI;
    req.params.sigma_init = req.params.sigma_motion = Eigen::VectorXd::Constant(6, 0.005);
    const auto r = mp::planMotion(req);
    ASSERT_TRUE(r.solved()) << planner << ": " << r.error;
    double turned = 0.0;
    for (const auto& e : r.policy.edges()) turned += std::abs(e.action.dq[0]);
    // The long way round is 2 pi - 1 = 5.28 rad at least; RRT paths are not shortened.
    EXPECT_LT(turned, M_PI) << planner << " turned the continuous joint " << turned << " rad";
    // The plan ends at the goal's pose and starts at the start as given.
    EXPECT_NEAR(ece::robot::wrapAngle(r.policy.nodes().back().mean[0] - 0.5), 0.0, 1e-9) << planner;
    EXPECT_NEAR(r.policy.nodes().front().mean[0], req.q_start[0], 1e-9) << planner;
  }
}

struct ArmCase {
  std::string urdf, tool, planner;
};
void PrintTo(const ArmCase& c, std::ostream* os) { *os << c.urdf << " / " << c.planner; }
class RealArm : public ::testing::TestWithParam<ArmCase> {};

TEST_P(RealArm, PlansAboveATable) {
  auto req = mp::test::realArmRequest(GetParam().urdf, GetParam().tool, GetParam().planner);
  auto model = ece::robot::RobotModel::fromUrdfFile(req.robot_urdf_path);
  const int n = model.dof();
  req.q_start = 0.5 * (model.lowerLimits() + model.upperLimits());
  req.q_goal = req.q_start;
  req.q_start[0] = -0.8;
  req.q_goal[0] = 0.8;
  req.params.particles = 5;
  req.params.delta_step = 0.05;
  req.params.range = 0.5;
  req.params.epsilon_goal = 0.2;
  req.params.sigma_init = Eigen::VectorXd::Constant(n, 0.005);
  req.params.sigma_motion = Eigen::VectorXd::Constant(n, 0.005);
  req.params.min_sphere_radius = 0.05;
  // Every link may touch the table (the arm only needs to be valid, not to exploit contact).
  for (const auto& l : model.links())
    if (!l.collision.empty()) req.sensing_links.push_back(l.name);
  // Joints with a tiny range (the Panda's 4 cm finger slides) are not moved by these plans:
  // no noise on them (Table 3.1 likewise gives the WAM's last joint sigma_motion = 0).
  // With 5 mm noise they would leave their limits in a good share of the replays, which the
  // acceptance test (on by default) rightly rejects.
  for (int j = 0; j < n; ++j)
    if (model.upperLimits()[j] - model.lowerLimits()[j] < 0.1)
      req.params.sigma_init[j] = req.params.sigma_motion[j] = 0.0;
  const auto r = mp::planMotion(req);
  ASSERT_TRUE(r.solved()) << r.error;
  EXPECT_LE((r.policy.nodes().back().mean - req.q_goal).norm(), req.params.epsilon_goal);
}

INSTANTIATE_TEST_SUITE_P(SharedRobots, RealArm,
                         ::testing::Values(ArmCase{"iiwa14/iiwa14_spheres_collision.urdf", "iiwa_link_ee", "cerrt"},
                                           ArmCase{"panda/panda_arm_hand.urdf", "panda_hand", "ceet_b"},
                                           ArmCase{"ur5/ur5_spherized.urdf", "tool0", "rrt_connect"},
                                           ArmCase{"ur5/ur5_spherized.urdf", "tool0", "cet"}));

}  // namespace

// A hostile-input finding: a URDF whose collision geometry urdfdom dropped (NaN or 1e999
// origin) or that FCL could not use (negative box) loaded without collision geometry, and a
// start inside an obstacle was then solved. The real URDF gives an invalid start; every
// corrupted variant is now rejected at load, for every planner.
TEST(Planners, StartInsideAnObstacleIsNeverSolved) {
  const std::string scene = mp::test::scenesDir() + "/grasping-pomdp";
  const std::string urdf = ece::readFile(scene + "/gripper.urdf").value();
  auto replaceAll = [&urdf](const std::regex& what, const std::string& with) {
    const std::string out = std::regex_replace(urdf, what, with);
    EXPECT_NE(out, urdf);
    return out;
  };
  const std::regex origin(R"(<origin xyz="[^"]*"/>)");
  const std::regex box(R"(<box size="[^"]*"/>)");
  const std::vector<std::pair<std::string, std::string>> variants = {
      {"real", urdf},
      {"nan origin", replaceAll(origin, R"(<origin xyz="nan nan nan"/>)")},
      {"1e999 origin", replaceAll(origin, R"(<origin xyz="1e999 0 0"/>)")},
      {"negative box", replaceAll(box, R"(<box size="-1 -1 -1"/>)")},
  };
  for (const std::string& planner : mp::plannerNames()) {
    for (const auto& [name, text] : variants) {
      auto r = mp::test::smallGripperRequest(planner, 1);
      r.robot_urdf = text;
      r.q_start = Eigen::Vector2d(8.5, 1.0);  // palm and both fingers inside the object
      r.time_limit_s = 2.0;
      const auto res = mp::planMotion(r);
      EXPECT_FALSE(res.solved()) << planner << ", " << name;
      if (name == "real") {
        EXPECT_EQ(res.status, PlanResult::Status::kBadRequest) << planner;
        EXPECT_NE(res.error.find("q_start is invalid: link 'hand' penetrates obstacle 'object'"), std::string::npos)
            << planner << ": " << res.error;
      } else {
        EXPECT_EQ(res.status, PlanResult::Status::kBadRequest) << planner << ", " << name;
        EXPECT_NE(res.error.find("robot_urdf does not load: link 'hand' collision 0: "), std::string::npos)
            << planner << ", " << name << ": " << res.error;
      }
    }
  }
}

// ---- contingent planners (issue 16) -----------------------------------------------------

namespace {
// gripper-2d-tactile at sigma = 0.3 (at 0.1 a conformant chain is found at once), planned
// for a fixed number of iterations (not a time limit, so the policy depends on the seed alone).
struct Contingent {
  mp::PlanningProblem problem;
  ece::policy::Policy policy;
  double p_success = 0.0;
  int open = 0;
  std::vector<double> improvements;
};
Contingent planContingent(const std::string& name, std::uint64_t seed, long iterations) {
  auto req = ece::planning::loadScene(mp::test::scenesDir() + "/gripper-2d-tactile").value().request;
  req.params.sigma_init = Eigen::Vector2d::Constant(0.3);
  req.params.sigma_motion = Eigen::Vector2d::Constant(0.3);
  Contingent c;
  req.progress = [&c](const ece::planning::PlanProgress& p) {
    if (p.policy) c.improvements.push_back(p.success_probability);
  };
  c.problem = ece::planning::makePlanningProblem(req).value();
  auto planner = mp::makePlanner(name, c.problem, seed);
  planner->setup();
  EXPECT_TRUE(planner->solve(mp::Termination(120.0, iterations))) << planner->failure();
  c.policy = planner->policy();
  auto* con = dynamic_cast<mp::ConcerrtPlanner*>(planner.get());
  c.p_success = con->successProbability();
  c.open = con->openContingencies();
  return c;
}
}  // namespace

TEST(Planners, ConcerrtBranchesOnTactileContactsDeterministicallyForASeed) {
  const Contingent a = planContingent("concerrt", 1, 300);
  // A DAG with contingencies: the fingers' and fingertips' contacts select the branch.
  EXPECT_GE(a.policy.branchCount(), 2);
  EXPECT_FALSE(a.policy.isChain());
  EXPECT_EQ(a.policy.sensing.kind, ece::policy::SensorKind::kTactile);
  EXPECT_GT(a.p_success, 0.3);
  EXPECT_NEAR(a.p_success, ece::policy::successProbability(a.policy), 1e-12);
  // Anytime: every improvement was reported, P(pi) never decreased, the last is the result.
  ASSERT_FALSE(a.improvements.empty());
  for (std::size_t i = 1; i < a.improvements.size(); ++i) EXPECT_GE(a.improvements[i], a.improvements[i - 1] - 1e-12);
  EXPECT_NEAR(a.improvements.back(), a.p_success, 1e-12);
  // Each node's edges share one action and their probabilities sum to 1.
  for (std::size_t v = 0; v < a.policy.nodes().size(); ++v) {
    const auto out = a.policy.outgoing(static_cast<int>(v));
    double sum = 0.0;
    for (int e : out) sum += a.policy.edges()[static_cast<std::size_t>(e)].probability;
    if (out.empty()) {
      EXPECT_TRUE(a.policy.nodes()[v].is_goal || a.policy.nodes()[v].unsolved) << "node " << v;
    } else {
      EXPECT_NEAR(sum, 1.0, 1e-9) << "node " << v;
    }
  }
  // Replayed against the model with fresh starts and noise, the policy succeeds about as
  // often as its P(pi) says (the unsolved branches are the failures).
  mp::ProblemSimulator world(a.problem);
  const auto v = ece::policy::validatePolicy(a.policy, world, 300, 11);
  EXPECT_NEAR(v.success_rate(), a.p_success, 0.15);
  // Same seed, same policy.
  const Contingent b = planContingent("concerrt", 1, 300);
  ASSERT_EQ(a.policy.nodes().size(), b.policy.nodes().size());
  ASSERT_EQ(a.policy.edges().size(), b.policy.edges().size());
  for (std::size_t i = 0; i < a.policy.nodes().size(); ++i)
    EXPECT_EQ(a.policy.nodes()[i].mean, b.policy.nodes()[i].mean);
  EXPECT_EQ(a.p_success, b.p_success);
}

TEST(Planners, ConcetPlansInTheSphereSequence) {
  const Contingent c = planContingent("concet", 4, 300);
  EXPECT_GT(c.p_success, 0.3);
  EXPECT_GE(c.policy.branchCount(), 2);
}

TEST(Planners, ConcerrtLocalizesADisplacedBoxByTouchWithoutSlides) {
  // Sec. 4.3.3 in simulation: one policy, replayed from the start itself against the box
  // moved 4 cm either way, ends with the hand centred in front of the box each time.
  auto req = ece::planning::loadScene(mp::test::scenesDir() + "/box-localization").value().request;
  ASSERT_FALSE(req.params.slides);
  const auto problem = ece::planning::makePlanningProblem(req).value();
  auto planner = mp::makePlanner("concerrt", problem, 1);
  planner->setup();
  ASSERT_TRUE(planner->solve(mp::Termination(60.0, 2000))) << planner->failure();
  const ece::policy::Policy policy = planner->policy();
  EXPECT_GE(dynamic_cast<mp::ConcerrtPlanner*>(planner.get())->successProbability(), 0.9);
  EXPECT_GE(policy.branchCount(), 2);
  for (const auto& e : policy.edges()) {
    EXPECT_NE(e.action.type, ece::policy::ActionType::kGuardedSlide);
    EXPECT_NE(e.action.type, ece::policy::ActionType::kSlide);
  }
  const int hand = problem.model->linkIndex("hand");
  for (const double dx : {-0.04, 0.04}) {
    auto moved = req;
    moved.environment.obstacles.at(0).X_WO.translation().x() += dx;
    moved.params.sigma_init.setZero();
    const auto v = mp::validatePlan(moved, policy, 20, 5);
    ASSERT_EQ(v.ends.size(), 20u);
    for (const auto& end : v.ends) {
      EXPECT_TRUE(end.failure.empty() || end.failure == "goal not reached") << end.failure;
      const Eigen::Vector3d error = problem.model->linkPose(end.q, hand).translation() -
                                    problem.model->linkPose(problem.q_goal, hand).translation() -
                                    Eigen::Vector3d(dx, 0, 0);
      EXPECT_LT(error.norm(), req.params.epsilon_goal) << "box moved by " << dx;
    }
  }
}

TEST(Planners, ConcerrtBranchesOnForceNormalsOnTheWam) {
  // 7-DOF, force sensing (Fig. 4.5 right): the rod's contacts with the container and the box
  // are told apart by their normals alone (rod and tip are one patch).
  auto req = ece::planning::loadScene(mp::test::scenesDir() + "/wam-container-force").value().request;
  ASSERT_EQ(req.sensing.kind, ece::policy::SensorKind::kForce);
  const auto problem = ece::planning::makePlanningProblem(req).value();
  auto planner = mp::makePlanner("concerrt", problem, 2);
  planner->setup();
  ASSERT_TRUE(planner->solve(mp::Termination(60.0, 5000))) << planner->failure();
  const ece::policy::Policy policy = planner->policy();
  EXPECT_GE(dynamic_cast<mp::ConcerrtPlanner*>(planner.get())->successProbability(), 0.9);
  ASSERT_GE(policy.branchCount(), 1);
  // Some node branches on two contacts whose normals differ (not on contact or none).
  mp::ProblemSimulator world(problem);
  int normal_branches = 0;
  for (std::size_t n = 0; n < policy.nodes().size(); ++n) {
    const auto out = policy.outgoing(static_cast<int>(n));
    for (std::size_t i = 0; i < out.size(); ++i)
      for (std::size_t k = i + 1; k < out.size(); ++k) {
        const auto& a = policy.edges()[static_cast<std::size_t>(out[i])].observation.contacts;
        const auto& b = policy.edges()[static_cast<std::size_t>(out[k])].observation.contacts;
        if (a.size() == 1 && b.size() == 1 && a[0].normal_W.dot(b[0].normal_W) < std::cos(15.0 * M_PI / 180.0))
          ++normal_branches;
      }
  }
  EXPECT_GE(normal_branches, 1);
  const auto v = ece::policy::validatePolicy(policy, world, 100, 3);
  EXPECT_GE(v.success_rate(), 0.85);
}
