#include "common/policy/policy.hpp"

#include <gtest/gtest.h>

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
