#include "common/policy/policy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>

using namespace ece;

namespace {
// 1-D world: q moves by dq plus Gaussian noise sigma; a guarded move stops at a wall at 1.0
// (contact state "wall"); goal is |q - 1| < 0.05.
class LineWorld : public policy::PolicySimulator {
 public:
  explicit LineWorld(double sigma) : sigma_(sigma) {}
  Eigen::VectorXd sampleStart(belief::Rng& rng) override {
    return Eigen::VectorXd::Constant(1, 0.2 * belief::standardNormal(rng));
  }
  Outcome execute(const policy::Action& a, const policy::PolicyNode&, const Eigen::VectorXd& q,
                  belief::Rng& rng) override {
    Outcome o;
    o.ok = true;
    o.q = q + a.dq + Eigen::VectorXd::Constant(1, sigma_ * belief::standardNormal(rng));
    if (a.type == policy::ActionType::kGuardedMove) o.q[0] = std::min(o.q[0] + 10.0, 1.0);
    if (o.q[0] > 1.0) {
      o.ok = false;
      o.failure = "penetration";
    }
    if (o.q[0] == 1.0) o.contact.contacts.push_back(robot::Contact{0, 0, Eigen::Vector3d::UnitX(), {}, 0.0});
    return o;
  }
  bool reachedGoal(const Eigen::VectorXd& q) override { return std::abs(q[0] - 1.0) < 0.05; }

 private:
  double sigma_;
};

policy::PolicyNode node(double mean) {
  policy::PolicyNode n;
  n.mean = Eigen::VectorXd::Constant(1, mean);
  n.particles = {n.mean};
  return n;
}

TEST(Policy, ChainStructureAndPathLength) {
  policy::Policy p;
  const int a = p.addNode(node(0.0)), b = p.addNode(node(0.5)), c = p.addNode(node(1.5));
  p.addEdge({a, b, {}, {}, 1.0});
  p.addEdge({b, c, {}, {}, 1.0});
  EXPECT_TRUE(p.isChain());
  EXPECT_NEAR(p.pathLength(), 1.5, 1e-12);
  EXPECT_THROW(p.addEdge({a, 7, {}, {}, 1.0}), std::invalid_argument);
  p.addEdge({a, c, {}, {}, 0.5});
  EXPECT_FALSE(p.isChain());
}

TEST(Policy, GuardedMoveIsRobustOpenLoopConnectIsNot) {
  robot::ContactState wall;
  wall.contacts.push_back(robot::Contact{0, 0, Eigen::Vector3d::UnitX(), {}, 0.0});
  policy::Policy guarded;
  guarded.addNode(node(0.0));
  guarded.addNode(node(1.0));
  guarded.addEdge({0, 1, {policy::ActionType::kGuardedMove, Eigen::VectorXd::Constant(1, 1.0), {}}, wall, 1.0});
  policy::Policy blind;
  blind.addNode(node(0.0));
  blind.addNode(node(0.99));
  blind.addEdge({0, 1, {policy::ActionType::kConnect, Eigen::VectorXd::Constant(1, 0.99), {}}, {}, 1.0});
  LineWorld world(0.05);
  const auto g = policy::validatePolicy(guarded, world, 200, 3);
  const auto b = policy::validatePolicy(blind, world, 200, 3);
  EXPECT_EQ(g.runs, 200);
  EXPECT_EQ(g.successes, 200);
  EXPECT_LT(b.success_rate(), 0.5);
  EXPECT_GT(b.failures.size(), 0u);
  // Same seed, same verdict.
  EXPECT_EQ(policy::validatePolicy(blind, world, 200, 3).successes, b.successes);
}

TEST(Policy, FailureReasonsAreReported) {
  // A noise-free CONNECT of 0.5 ends far from the goal at 1.0: the executor says why.
  policy::Policy p;
  p.addNode(node(0.0));
  p.addNode(node(0.5));
  p.addEdge({0, 1, {policy::ActionType::kConnect, Eigen::VectorXd::Constant(1, 0.5), {}}, {}, 1.0});
  LineWorld world(0.0);
  const auto r = policy::validatePolicy(p, world, 10, 1);
  EXPECT_EQ(r.successes, 0);
  EXPECT_EQ(r.failures.at("goal not reached"), 10);
  // Failures are also counted per edge ("goal not reached" on the last edge run).
  EXPECT_EQ(r.edge_failures, std::vector<int>{10});
  const auto g = policy::validatePolicy(p, world, 0, 1);
  EXPECT_TRUE(g.edge_failures.empty());
  policy::ActionType t;
  EXPECT_TRUE(policy::actionTypeFromString("GUARDED_SLIDE", &t));
  EXPECT_EQ(t, policy::ActionType::kGuardedSlide);
  EXPECT_FALSE(policy::actionTypeFromString("JUMP", &t));
}

}  // namespace

TEST(Policy, ValidationBatchesPool) {
  ece::policy::ValidationResult a;
  a.runs = 100;
  a.successes = 97;
  a.failures["goal not reached"] = 3;
  a.edge_failures = {1, 2};
  ece::policy::ValidationResult b;
  b.runs = 100;
  b.successes = 90;
  b.failures["goal not reached"] = 4;
  b.failures["CONNECT: penetration"] = 6;
  b.edge_failures = {6, 4};
  a.add(b);
  EXPECT_EQ(a.runs, 200);
  EXPECT_DOUBLE_EQ(a.success_rate(), 187.0 / 200.0);
  EXPECT_EQ(a.failures["goal not reached"], 7);
  EXPECT_EQ(a.failures["CONNECT: penetration"], 6);
  EXPECT_EQ(a.edge_failures, (std::vector<int>{7, 6}));
}

// ---- sensor models, partitioning and the branch rule (issue 16) --------------------------

namespace {
robot::NamedContacts contacts(std::initializer_list<std::tuple<const char*, const char*, Eigen::Vector3d>> list) {
  robot::NamedContacts out;
  for (const auto& [link, surface, n] : list) out.push_back({link, surface, n});
  return out;
}
const Eigen::Vector3d kUp = Eigen::Vector3d::UnitZ();
}  // namespace

TEST(Observation, TactileSeesPatchesNotSurfaces) {
  policy::SensorModel tactile{policy::SensorKind::kTactile, {{"fingertip_left", "left"}, {"finger_left", "left"}}};
  const auto a = policy::observe(tactile, contacts({{"fingertip_left", "table", kUp}}));
  const auto b = policy::observe(tactile, contacts({{"finger_left", "box/+x", Eigen::Vector3d::UnitX()},
                                                   {"fingertip_left", "table", kUp}}));
  EXPECT_EQ(policy::describe(a), "{left}");
  EXPECT_TRUE(policy::sameObservation(tactile, a, b));  // one patch, whatever it touches
  const auto c = policy::observe(tactile, contacts({{"finger_right", "box/-x", -Eigen::Vector3d::UnitX()}}));
  EXPECT_FALSE(policy::sameObservation(tactile, a, c));
  EXPECT_FALSE(policy::sameObservation(tactile, a, policy::observe(tactile, {})));
  // contact_state tells the surfaces apart.
  policy::SensorModel exact;
  EXPECT_FALSE(policy::sameObservation(exact, policy::observe(exact, contacts({{"fingertip_left", "table", kUp}})),
                                       policy::observe(exact, contacts({{"fingertip_left", "box/+z", kUp}}))));
}

TEST(Observation, ForceSplitsNormalsMoreThanFifteenDegreesApart) {
  policy::SensorModel force{policy::SensorKind::kForce, {}};
  auto tilted = [](double deg) {
    const double r = deg * M_PI / 180.0;
    return Eigen::Vector3d(std::sin(r), 0.0, std::cos(r));
  };
  const auto up = policy::observe(force, contacts({{"rod", "floor", kUp}}));
  EXPECT_TRUE(policy::sameObservation(force, up, policy::observe(force, contacts({{"rod", "ramp", tilted(14.0)}}))));
  EXPECT_FALSE(policy::sameObservation(force, up, policy::observe(force, contacts({{"rod", "ramp", tilted(16.0)}}))));
  // Leader clustering: 0 and 10 degrees go together, 20 starts its own partition (it is
  // within 15 of 10 but not of the partition's first member), 90 (a wall) its own.
  std::vector<policy::Observation> obs;
  for (double d : {0.0, 10.0, 20.0, 90.0, 5.0})
    obs.push_back(policy::observe(force, contacts({{"rod", "s", tilted(d)}})));
  obs.push_back(policy::observe(force, {}));
  const auto groups = policy::partitionByObservation(force, obs);
  ASSERT_EQ(groups.size(), 4u);
  EXPECT_EQ(groups[0], (std::vector<int>{0, 1, 4}));
  EXPECT_EQ(groups[1], (std::vector<int>{2}));
  EXPECT_EQ(groups[2], (std::vector<int>{3}));
  EXPECT_EQ(groups[3], (std::vector<int>{5}));
}

TEST(Observation, SensorModelChecksNameTheEntry) {
  policy::SensorModel s{policy::SensorKind::kTactile, {{"palm", "p"}}};
  EXPECT_EQ(s.check({"finger"}).error(), "sensing.patches.palm: 'palm' is not a sensing link (sensing links: finger)");
  s.patches.clear();
  s.normal_tolerance_deg = 200;
  EXPECT_EQ(s.check({}).error(), "sensing.normal_tolerance_deg = 200.000000 must be in (0, 180)");
  policy::SensorModel body{policy::SensorKind::kContactState, {{"finger", "hand"}}};
  EXPECT_TRUE(body.check({"finger"}));  // contact_state patches are bodies (next test)
  EXPECT_FALSE(body.check({"palm"}));
}

// contact_state with a patch: the hand and its fingers are one body, so which of them touches
// a surface does not matter, the surface does.
TEST(Observation, AContactStatePatchIsOneBodyOnEachSurface) {
  policy::SensorModel hand{policy::SensorKind::kContactState,
                           {{"palm", "hand"}, {"finger_left", "hand"}, {"finger_right", "hand"}}};
  const auto palm = policy::observe(hand, contacts({{"palm", "wall/-x", -Eigen::Vector3d::UnitX()}}));
  const auto fingers = policy::observe(hand, contacts({{"finger_left", "wall/-x", -Eigen::Vector3d::UnitX()},
                                                      {"finger_right", "wall/-x", -Eigen::Vector3d::UnitX()}}));
  EXPECT_EQ(policy::describe(fingers), "{hand/wall/-x}");
  EXPECT_TRUE(policy::sameObservation(hand, palm, fingers));
  const auto two_faces = policy::observe(hand, contacts({{"finger_left", "wall/-x", -Eigen::Vector3d::UnitX()},
                                                        {"palm", "floor", kUp}}));
  EXPECT_EQ(two_faces.size(), 2u);
  EXPECT_FALSE(policy::sameObservation(hand, palm, two_faces));
  // A link outside every patch is its own, as without patches.
  EXPECT_EQ(policy::describe(policy::observe(hand, contacts({{"wrist", "floor", kUp}}))), "{wrist/floor}");
}

namespace {
// 1-D: a guarded move right from q ~ N(0, 0.3) ends on surface 0 when q > 0.05, on surface 1
// when q < -0.05, in free space between (an outcome the test policy may leave out).
class SplitWorld : public policy::PolicySimulator {
 public:
  Eigen::VectorXd sampleStart(belief::Rng& rng) override {
    return Eigen::VectorXd::Constant(1, 0.3 * belief::standardNormal(rng));
  }
  Outcome execute(const policy::Action&, const policy::PolicyNode&, const Eigen::VectorXd& q, belief::Rng&) override {
    Outcome o;
    o.ok = true;
    o.q = q;
    if (std::abs(q[0]) > 0.05) o.contact.contacts.push_back(robot::Contact{0, q[0] > 0 ? 0 : 1, kUp, {}, 0.0});
    return o;
  }
  bool reachedGoal(const Eigen::VectorXd&) override { return true; }
};

policy::Policy splitPolicy(bool with_free_branch, bool unsolved_right) {
  policy::Policy p;
  p.addNode(node(0.0));
  for (int i = 0; i < 3; ++i) {
    auto n = node(0.0);
    n.is_goal = !(unsolved_right && i == 1);
    n.unsolved = unsolved_right && i == 1;
    p.addNode(n);
  }
  policy::Action a{policy::ActionType::kGuardedMove, Eigen::VectorXd::Constant(1, 1.0), {}, true};
  robot::ContactState s0, s1;
  s0.contacts.push_back(robot::Contact{0, 0, kUp, {}, 0.0});
  s1.contacts.push_back(robot::Contact{0, 1, kUp, {}, 0.0});
  p.addEdge({0, 1, a, s0, 0.45});
  p.addEdge({0, 2, a, s1, with_free_branch ? 0.45 : 0.55});
  if (with_free_branch) p.addEdge({0, 3, a, {}, 0.1});
  return p;
}
}  // namespace

TEST(Policy, ValidatorFollowsTheBranchTheObservationSelects) {
  SplitWorld world;
  const auto full = policy::validatePolicy(splitPolicy(true, false), world, 400, 5);
  EXPECT_EQ(full.successes, 400);
  // Without the free-space branch, runs that end in free space stop there.
  const auto partial = policy::validatePolicy(splitPolicy(false, false), world, 400, 5);
  ASSERT_EQ(partial.failures.size(), 1u);
  EXPECT_GT(partial.failures.at("GUARDED_MOVE: unexpected observation"), 20);  // P(|q| < 0.05) = 0.13
  EXPECT_LT(partial.failures.at("GUARDED_MOVE: unexpected observation"), 90);
  // A run that reaches an unsolved contingency fails there.
  const auto unsolved = policy::validatePolicy(splitPolicy(true, true), world, 400, 5);
  EXPECT_GT(unsolved.failures.at("unsolved contingency"), 120);  // surface 1: P(q < -0.05) = 0.43
  EXPECT_EQ(unsolved.successes + unsolved.failures.at("unsolved contingency"), 400);
  // Each run's end and reason, in order: the unsolved ones ended on surface 1 (q < -0.05).
  ASSERT_EQ(unsolved.ends.size(), 400u);
  int at_unsolved = 0;
  for (const auto& end : unsolved.ends) {
    if (end.failure.empty()) continue;
    ++at_unsolved;
    EXPECT_EQ(end.failure, "unsolved contingency");
    EXPECT_LT(end.q[0], -0.05);
  }
  EXPECT_EQ(at_unsolved, unsolved.failures.at("unsolved contingency"));
}

TEST(Policy, SuccessProbabilityIsTheMassThatReachesAGoal) {
  EXPECT_DOUBLE_EQ(policy::successProbability(policy::Policy()), 0.0);
  EXPECT_NEAR(policy::successProbability(splitPolicy(true, false)), 1.0, 1e-12);
  EXPECT_NEAR(policy::successProbability(splitPolicy(true, true)), 0.55, 1e-12);
  // A DAG: two branches rejoin one node whose onward edge splits 0.5 / 0.5 (one unsolved).
  policy::Policy q;
  std::vector<policy::PolicyNode> ns(6, node(0.0));
  ns[4].is_goal = true;
  ns[5].unsolved = true;
  for (auto& n : ns) q.addNode(n);
  q.addEdge({0, 1, {}, {}, 0.3});
  q.addEdge({0, 2, {}, {}, 0.7});
  q.addEdge({1, 3, {}, {}, 1.0});
  q.addEdge({2, 3, {}, {}, 1.0});
  q.addEdge({3, 4, {}, {}, 0.5});
  q.addEdge({3, 5, {}, {}, 0.5});
  EXPECT_NEAR(policy::successProbability(q), 0.5, 1e-12);
  EXPECT_EQ(q.branchCount(), 2);
}
