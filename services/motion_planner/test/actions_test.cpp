#include "services/motion_planner/actions.hpp"

#include "services/motion_planner/test/test_util.hpp"

#include "common/robot/explain.hpp"

#include <gtest/gtest.h>

#include <limits>

using namespace ece;
using motion_planner::ActionSimulator;
using policy::ActionType;

namespace {
// Sphere finger (r = 0.05) on x/z prismatic joints above a floor (z = 0) with a wall whose
// -x face is at x = 1.
const char* kFinger = R"(<robot name="finger">
  <link name="world"/><link name="px"/>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="x" type="prismatic"><parent link="world"/><child link="px"/><axis xyz="1 0 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="z" type="prismatic"><parent link="px"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
</robot>)";

struct World {
  std::shared_ptr<const robot::RobotModel> model =
      std::make_shared<const robot::RobotModel>(robot::RobotModel::fromUrdfString(kFinger));
  robot::CollisionChecker checker{model, env(), {"tip"}, 0.01};
  motion_planner::PlannerParams params = makeParams();
  ActionSimulator sim{checker, params};
  static robot::Environment env() {
    robot::Environment e;
    robot::Obstacle floor;
    floor.name = "floor";
    floor.kind = robot::Obstacle::Kind::kPlane;
    floor.size = Eigen::Vector3d(20, 20, 0);
    e.obstacles.push_back(floor);
    robot::Obstacle wall;
    wall.name = "wall";
    wall.X_WO.translation() = Eigen::Vector3d(1.5, 0, 1.0);
    wall.size = Eigen::Vector3d(1.0, 2.0, 2.0);
    e.obstacles.push_back(wall);
    return e;
  }
  static motion_planner::PlannerParams makeParams() {
    motion_planner::PlannerParams p;
    p.delta_step = 0.05;
    p.sigma_init = Eigen::Vector2d(0.1, 0.1);
    p.sigma_motion = Eigen::Vector2d(0.05, 0.05);
    return p;
  }
  policy::Action action(ActionType t, double dx, double dz) const {
    policy::Action a;
    a.type = t;
    a.dq = Eigen::Vector2d(dx, dz);
    return a;
  }
};

// Ten particles in a row along x at height z (a belief spread along a surface).
belief::Belief rowOfParticles(double x0, double dx, double z) {
  std::vector<Eigen::VectorXd> ps;
  for (int i = 0; i < 10; ++i) ps.push_back(Eigen::Vector2d(x0 + dx * i, z));
  return belief::Belief(ps);
}

TEST(Actions, GuardedMoveCollapsesUncertaintyOntoTheFloor) {
  World w;
  belief::Rng rng(5);
  auto b0 = belief::sampleInitialBelief(Eigen::Vector2d(0.0, 0.6), w.params.sigma_init, 20, rng);
  const auto r = w.sim.simulate(b0, w.action(ActionType::kGuardedMove, 0.0, -0.55), rng);
  ASSERT_TRUE(r.valid) << r.failure;
  ASSERT_EQ(r.belief.contact().contacts.size(), 1u);
  EXPECT_EQ(w.checker.environment().surfaceName(r.belief.contact().contacts[0].surface), "floor");
  for (const auto& p : r.belief.particles()) EXPECT_NEAR(p[1], 0.05, 0.01);  // resting on the floor
  EXPECT_LT(std::sqrt(r.belief.covariance()(1, 1)), 0.005);
  EXPECT_GT(std::sqrt(b0.covariance()(1, 1)), 0.05);
}

TEST(Actions, SlideKeepsContactByTaskProjection) {
  World w;
  belief::Rng rng(6);
  belief::Belief b = rowOfParticles(-1.0, 0.02, 0.055);
  ASSERT_TRUE(belief::checkBelief(b, w.checker).valid);
  // Commanded slide also pushes 0.1 into the floor and carries noise on z: projection must
  // keep every particle within the contact band.
  const auto r = w.sim.simulate(b, w.action(ActionType::kSlide, 1.0, -0.1), rng);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_EQ(r.belief.contact(), b.contact());
  for (const auto& p : r.belief.particles()) {
    EXPECT_GT(p[1], 0.05);
    EXPECT_LE(p[1], 0.05 + 0.01);
  }
  EXPECT_NEAR(r.belief.mean()[0], b.mean()[0] + 1.0, 0.15);
}

// Contacts are unilateral (Sec. 2.3): a guarded slide whose direction lifts off the floor
// releases it at the first step -- a contact change -- instead of being held on the floor.
TEST(Actions, AGuardedSlideThatLiftsOffReleasesTheContactAtOnce) {
  World w;
  belief::Rng rng(8);
  belief::Belief b = rowOfParticles(-1.0, 0.02, 0.055);
  ASSERT_TRUE(belief::checkBelief(b, w.checker).valid);
  const auto r = w.sim.simulate(b, w.action(ActionType::kGuardedSlide, 0.5, 0.5), rng);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_TRUE(r.belief.contact().empty());
  for (std::size_t i = 0; i < b.particles().size(); ++i) {
    const Eigen::VectorXd d = r.belief.particles()[i] - b.particles()[i];
    EXPECT_GT(d[1], 0.0) << "particle " << i << " left the floor upwards";
    EXPECT_LT(d.norm(), 2.0 * w.params.delta_step) << "particle " << i << " ended at the first step";
  }
}

// A slide's noise lies on the contact manifold (Fig. 2.6): with a large sigma_motion every
// step along the floor stays in the contact band, so no step needs a task projection -- one
// collision query per step and particle.
TEST(Actions, SlideNoiseStaysOnTheSurface) {
  World w;
  w.params.sigma_motion = Eigen::Vector2d(0.3, 0.3);
  ActionSimulator sim{w.checker, w.params};
  belief::Rng rng(10);
  belief::Belief b = rowOfParticles(-2.0, 0.02, 0.055);
  ASSERT_TRUE(belief::checkBelief(b, w.checker).valid);
  const auto before = w.checker.queryCount() + sim.workerQueries();
  const auto r = sim.simulate(b, w.action(ActionType::kSlide, 1.0, 0.0), rng);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_EQ(r.belief.contact(), b.contact());
  for (const auto& p : r.belief.particles()) EXPECT_NEAR(p[1], 0.055, 1e-4);
  EXPECT_GT(std::sqrt(r.belief.covariance()(0, 0)), 0.1);  // spread along the floor
  const double steps = std::ceil(1.0 / w.params.delta_step);
  const double queries = static_cast<double>(w.checker.queryCount() + sim.workerQueries() - before);
  EXPECT_LT(queries, 1.5 * steps * 2.0 * static_cast<double>(b.particles().size()));  // particles + sentinels
}

TEST(Actions, GuardedSlideEndsInTheCornerWhereTheWallIsHit) {
  World w;
  belief::Rng rng(7);
  belief::Belief b = rowOfParticles(0.3, 0.03, 0.055);
  ASSERT_TRUE(belief::checkBelief(b, w.checker).valid);
  const auto r = w.sim.simulate(b, w.action(ActionType::kGuardedSlide, 0.5, 0.0), rng);
  ASSERT_TRUE(r.valid) << r.failure;
  ASSERT_EQ(r.belief.contact().contacts.size(), 2u);  // floor and wall
  for (const auto& p : r.belief.particles()) EXPECT_NEAR(p[0], 0.95, 0.011);
  EXPECT_LT(r.belief.sqrtTrace(), 0.01);
}

TEST(Actions, GuardedSlideOffAnEdgeLocalizesAlongTheSlide) {
  // The tip slides right along the wall's top face (z = 2, x in [1, 2]); contact is lost
  // where the tip passes the edge at x = 2, wherever along the face each particle started.
  World w;
  belief::Rng rng(9);
  belief::Belief b = rowOfParticles(1.2, 0.04, 2.055);
  ASSERT_TRUE(belief::checkBelief(b, w.checker).valid);
  ASSERT_EQ(b.contact().contacts.size(), 1u);
  const auto r = w.sim.simulate(b, w.action(ActionType::kGuardedSlide, 1.5, 0.0), rng);
  ASSERT_TRUE(r.valid) << r.failure;
  EXPECT_TRUE(r.belief.contact().empty());  // slid off: the edge itself is not a contact
  for (const auto& p : r.belief.particles()) {
    EXPECT_GT(p[0], 2.0 - 1e-6);
    EXPECT_LT(p[0], 2.0 + 2 * w.params.delta_step);
    EXPECT_NEAR(p[1], 2.055, 0.01);  // still at the height the face gave it
  }
  EXPECT_LT(std::sqrt(r.belief.covariance()(0, 0)), 0.03);
  EXPECT_GT(std::sqrt(b.covariance()(0, 0)), 0.1);
}

TEST(Actions, MotionNoiseIsDrawnOncePerActionAlongAStraightLine) {
  World w;
  w.params.sigma_motion = Eigen::Vector2d(0.2, 0.2);
  w.params.threads = 1;
  w.params.belief_inflation = 0.0;  // the particles' own motion only
  ActionSimulator sim(w.checker, w.params);
  // Free-space CONNECT of length 2: end deviation ~ N(0, sqrt(2) * 0.2) per joint.
  const auto a = w.action(ActionType::kConnect, 2.0, 0.0);
  belief::Rng rng(10);
  double sum = 0, sum2 = 0;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const auto r = sim.simulateParticle(Eigen::Vector2d(-2.5, 1.5), a, {}, 0.0, &rng);
    ASSERT_TRUE(r.ok) << r.failure;
    sum += r.q[1] - 1.5;
    sum2 += (r.q[1] - 1.5) * (r.q[1] - 1.5);
  }
  const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
  EXPECT_NEAR(sd, std::sqrt(2.0) * 0.2, 0.03);
  // Leaving the floor at 45 degrees: per-delta_step noise (0.045 per 0.05 step) would push
  // about a fifth of the particles into the floor on the first step; a straight noisy line
  // (deviation 0.28 over 1.41 up) keeps them all out.
  std::vector<Eigen::VectorXd> ps;
  for (int i = 0; i < 20; ++i) ps.push_back(Eigen::Vector2d(-2.0 + 0.05 * i, 0.055));
  const auto r = sim.simulate(belief::Belief(ps), w.action(ActionType::kConnect, 1.0, 1.0), rng);
  EXPECT_TRUE(r.valid) << r.failure;
}

// A guarded move commanded 8 down that stops on the floor after t ~ 1: its sideways spread is
// sqrt(t) sigma under motion_noise distance (thesis Sec. 3.1), t sigma / sqrt(|dq|) under line.
TEST(Actions, MotionNoiseGrowsWithTheDistanceTravelledUnderTheDistanceModel) {
  for (const bool per_distance : {false, true}) {
    World w;
    w.params.sigma_motion = Eigen::Vector2d(0.2, 0.2);
    w.params.threads = 1;
    w.params.belief_inflation = 0.0;
    w.params.noise_per_distance = per_distance;
    ActionSimulator sim(w.checker, w.params);
    const auto a = w.action(ActionType::kGuardedMove, 0.0, -8.0);
    belief::Rng rng(11);
    double sum = 0, sum2 = 0, travelled = 0;
    const int n = 400;
    for (int i = 0; i < n; ++i) {
      const auto r = sim.simulateParticle(Eigen::Vector2d(-1.0, 1.0), a, {}, 0.0, &rng);
      ASSERT_TRUE(r.ok) << r.failure << " at " << r.q.transpose() << " (particle " << i << ", " << per_distance << ")";
      sum += r.q[0] + 1.0;
      sum2 += (r.q[0] + 1.0) * (r.q[0] + 1.0);
      travelled += 1.0 - r.q[1];
    }
    const double sd = std::sqrt(sum2 / n - (sum / n) * (sum / n));
    const double t = travelled / n;
    EXPECT_NEAR(sd, per_distance ? std::sqrt(t) * 0.2 : t * 0.2 / std::sqrt(8.0), 0.02) << "t = " << t;
  }
}

TEST(Actions, ConnectIntoTheWallIsInvalidAndMixedOutcomesAreRejected) {
  World w;
  belief::Rng rng(8);
  belief::Belief b({Eigen::Vector2d(0.5, 0.5)});
  const auto r = w.sim.simulate(b, w.action(ActionType::kConnect, 1.0, 0.0), rng);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.failure.find("penetration"), std::string::npos);
  // One particle lands on the floor, the other on top of the wall: the contact states
  // differ, so the belief is invalid.
  belief::Belief mixed({Eigen::Vector2d(0.0, 0.3), Eigen::Vector2d(1.5, 2.3)});
  const auto m = w.sim.simulate(mixed, w.action(ActionType::kGuardedMove, 0.0, -0.3), rng);
  EXPECT_FALSE(m.valid);
}

TEST(Actions, ContingentGuardedMovesEndAtContactOrWithoutItAsAnOutcome) {
  World w;
  belief::Rng rng(8);
  std::vector<motion_planner::ActionSimulator::ParticleResult> r;
  // A contingent guarded move runs past its target (the guard margin) to the contact that
  // ends it: the floor 0.1 below the target here.
  policy::Action down = w.action(ActionType::kGuardedMove, 0.0, -0.4);
  down.contingent = true;
  r = w.sim.simulateEach({Eigen::Vector2d(-1.0, 0.55)}, {robot::ContactState{}}, down, rng);
  ASSERT_TRUE(r[0].ok) << r[0].failure;
  EXPECT_FALSE(r[0].state.contact.empty());
  EXPECT_NEAR(r[0].q[1], 0.05, 0.011);
  // Without a surface within the margin it ends beyond the target without contact: an
  // outcome ("no contact"), not a failure.
  policy::Action up = w.action(ActionType::kGuardedMove, 0.0, 0.3);
  up.contingent = true;
  r = w.sim.simulateEach({Eigen::Vector2d(-1.0, 0.5)}, {robot::ContactState{}}, up, rng);
  ASSERT_TRUE(r[0].ok) << r[0].failure;
  EXPECT_TRUE(r[0].state.contact.empty());
  EXPECT_GT(r[0].q[1], 0.8);
  up.contingent = false;  // a conformant one is defined by its contact event
  r = w.sim.simulateEach({Eigen::Vector2d(-1.0, 0.5)}, {robot::ContactState{}}, up, rng);
  EXPECT_FALSE(r[0].ok);
  EXPECT_EQ(r[0].failure, "no contact change within the travel limit");
}

TEST(Actions, SimulationIsDeterministicForASeed) {
  World w;
  belief::Rng a(11), b(11);
  auto b0 = belief::sampleInitialBelief(Eigen::Vector2d(0.0, 0.6), w.params.sigma_init, 20, a);
  auto b1 = belief::sampleInitialBelief(Eigen::Vector2d(0.0, 0.6), w.params.sigma_init, 20, b);
  const auto r0 = w.sim.simulate(b0, w.action(ActionType::kGuardedMove, 0.3, -0.55), a);
  const auto r1 = w.sim.simulate(b1, w.action(ActionType::kGuardedMove, 0.3, -0.55), b);
  ASSERT_TRUE(r0.valid && r1.valid);
  for (int i = 0; i < 20; ++i)
    EXPECT_EQ(r0.belief.particles()[static_cast<size_t>(i)], r1.belief.particles()[static_cast<size_t>(i)]);
}

TEST(Actions, SentinelsRejectAMotionThatOnlyTheSampledParticlesSurvive) {
  // Three particles 0.06 apart in x beside the wall (-x face at x = 1, tip radius 0.05): a
  // noise-free 0.05 step right keeps every particle free (outermost tip at 0.96), but the
  // belief inflated by 2 (outermost at 0.92 + 0.05) touches the wall.
  World w;
  w.params.sigma_motion = Eigen::Vector2d::Zero();
  belief::Belief b({Eigen::Vector2d(0.74, 1.0), Eigen::Vector2d(0.8, 1.0), Eigen::Vector2d(0.86, 1.0)});
  ASSERT_TRUE(belief::checkBelief(b, w.checker).valid);
  const auto step = w.action(ActionType::kConnect, 0.05, 0.0);
  for (int threads : {1, 2}) {
    w.params.threads = threads;
    w.params.belief_inflation = 0.0;
    belief::Rng rng(3);
    ActionSimulator plain(w.checker, w.params);
    const auto r0 = plain.simulate(b, step, rng);
    EXPECT_TRUE(r0.valid) << r0.failure;
    EXPECT_TRUE(r0.sentinels.empty());
    w.params.belief_inflation = 2.0;
    ActionSimulator conservative(w.checker, w.params);
    const auto r1 = conservative.simulate(b, step, rng);
    EXPECT_FALSE(r1.valid);
    EXPECT_NE(r1.failure.find("sentinel"), std::string::npos) << r1.failure;
    // Away from the wall the sentinels pass and are returned (one per particle).
    const auto r2 = conservative.simulate(b, w.action(ActionType::kConnect, -0.3, 0.0), rng);
    ASSERT_TRUE(r2.valid) << r2.failure;
    ASSERT_EQ(r2.sentinels.size(), 3u);
    EXPECT_NEAR(r2.sentinels[2][0], 0.8 - 0.3 + 2 * 0.06, 1e-9);
  }
}

TEST(Actions, AFreeBeliefWhoseInflatedStartIsInTheWallTakesNoActionAndCostsNoParticle) {
  // Particles at x = 0.7, 0.8, 0.9 (tips 0.05 short of the wall at x = 1 at most): inflated by
  // 2 the third starts at x = 1.0, inside the wall. Every action fails before a particle moves.
  World w;
  w.params.belief_inflation = 2.0;
  w.params.threads = 1;
  ActionSimulator sim(w.checker, w.params);
  belief::Belief b({Eigen::Vector2d(0.7, 1.0), Eigen::Vector2d(0.8, 1.0), Eigen::Vector2d(0.9, 1.0)});
  ASSERT_TRUE(belief::checkBelief(b, w.checker).valid);
  EXPECT_EQ(sim.firstInvalidSentinelStart(b, nullptr), 2);
  belief::Rng rng(4);
  const auto before = w.checker.queryCount();
  const auto away = sim.simulate(b, w.action(ActionType::kConnect, -0.3, 0.0), rng);
  EXPECT_FALSE(away.valid);
  EXPECT_EQ(away.failure, "sentinel 2: inflated start invalid");
  EXPECT_LE(w.checker.queryCount() - before, 3u);  // the three inflated starts, no particle step
  // The start belief must be left however close to the wall it is.
  EXPECT_TRUE(sim.simulate(b, w.action(ActionType::kConnect, -0.3, 0.0), rng, nullptr, true).valid);
  // Without sentinels, or in contact (inflated starts are projected back onto the surface),
  // nothing is refused.
  w.params.belief_inflation = 1.0;
  EXPECT_EQ(ActionSimulator(w.checker, w.params).firstInvalidSentinelStart(b, nullptr), -1);
  w.params.belief_inflation = 2.0;
  belief::Rng rng2(5);
  auto b0 = belief::sampleInitialBelief(Eigen::Vector2d(0.0, 0.6), w.params.sigma_init, 20, rng2);
  const auto floor = sim.simulate(b0, w.action(ActionType::kGuardedMove, 0.0, -0.55), rng2, nullptr, true);
  ASSERT_TRUE(floor.valid) << floor.failure;
  EXPECT_EQ(sim.firstInvalidSentinelStart(floor.belief, nullptr), -1);
}

TEST(Actions, TwoThreadsGiveTheSameBeliefAsOne) {
  World w;
  auto b0 = [&] {
    belief::Rng rng(21);
    return belief::sampleInitialBelief(Eigen::Vector2d(0.0, 0.6), w.params.sigma_init, 20, rng);
  }();
  std::vector<motion_planner::ActionSimulator::BeliefResult> out;
  std::vector<std::uint64_t> queries;
  for (int threads : {1, 2}) {
    auto params = w.params;
    params.threads = threads;
    robot::CollisionChecker checker = w.checker.clone();
    ActionSimulator sim(checker, params);
    belief::Rng rng(4);
    out.push_back(sim.simulate(b0, w.action(ActionType::kGuardedMove, 0.0, -0.55), rng));
    out.push_back(sim.simulate(b0, w.action(ActionType::kConnect, 2.0, 0.0), rng));  // into the wall: fails
    queries.push_back(checker.queryCount() + sim.workerQueries());
  }
  ASSERT_TRUE(out[0].valid && out[2].valid);
  EXPECT_EQ(out[0].belief.particles(), out[2].belief.particles());
  EXPECT_EQ(out[0].sentinels, out[2].sentinels);
  EXPECT_FALSE(out[1].valid);
  EXPECT_EQ(out[1].failure, out[3].failure);
  EXPECT_GT(queries[0], 0u);
}

TEST(Actions, TaskProjectionKeepsContactOnTheRealIiwa) {
  // All iiwa links sense contact here so only the projected pair matters. Place a table just
  // below the lowest point of link 7 at a bent-down configuration, slide the joints a
  // little and project back: link 7 must stay in contact with the table.
  auto model = std::make_shared<const robot::RobotModel>(
      robot::RobotModel::fromUrdfFile(motion_planner::test::robotsDir() + "/iiwa14/iiwa14_spheres_collision.urdf"));
  std::vector<std::string> all;
  for (const auto& l : model->links()) all.push_back(l.name);
  const int l7 = model->linkIndex("iiwa_link_7");
  robot::Environment probe;
  robot::Obstacle far_plane;
  far_plane.name = "table";
  far_plane.kind = robot::Obstacle::Kind::kPlane;
  far_plane.X_WO.translation() = Eigen::Vector3d(0, 0, -5.0);
  far_plane.size = Eigen::Vector3d(20, 20, 0);
  probe.obstacles.push_back(far_plane);
  robot::CollisionChecker probe_checker(model, probe, all, 0.01);
  // A configuration where link 7 is the lowest link by at least 2 cm (seeded search).
  belief::Rng rng(3);
  Eigen::VectorXd q(7);
  double d = 0;
  for (int attempt = 0; attempt < 2000; ++attempt) {
    for (int i = 0; i < 7; ++i)
      q[i] = std::uniform_real_distribution<double>(model->lowerLimits()[i], model->upperLimits()[i])(rng);
    bool pen = false;
    d = probe_checker.linkSurfaceDistance(q, l7, 4, nullptr, nullptr, &pen);
    double others = std::numeric_limits<double>::infinity();
    for (int l = 0; l < static_cast<int>(model->links().size()); ++l)
      if (l != l7 && !model->links()[static_cast<size_t>(l)].collision.empty())
        others = std::min(others, probe_checker.linkSurfaceDistance(q, l, 4, nullptr, nullptr, &pen));
    if (others > d + 0.02) break;
  }
  robot::Environment env = probe;
  env.obstacles[0].X_WO.translation().z() = -5.0 + d - 0.005;  // 5 mm below link 7
  robot::CollisionChecker checker(model, env, all, 0.01);
  auto s = checker.check(q);
  ASSERT_TRUE(s.valid()) << robot::toString(s.reason);
  ASSERT_EQ(s.contact.contacts.size(), 1u);
  ASSERT_EQ(s.contact.contacts[0].link, l7);
  motion_planner::PlannerParams params;
  params.sigma_motion = Eigen::VectorXd::Zero(7);
  ActionSimulator sim(checker, params);
  Eigen::VectorXd moved = q;
  moved[0] += 0.05;
  moved[1] += 0.03;  // pushes link 7 into the table
  ASSERT_TRUE(sim.projectToContact(moved, s.contact));
  const auto after = checker.check(moved);
  ASSERT_TRUE(after.valid()) << robot::toString(after.reason);
  EXPECT_EQ(after.contact, s.contact);
  EXPECT_GT((moved - q).norm(), 0.03);
}

}  // namespace

namespace {
// The Panda with the manufacturer's collision meshes: a guarded move of joint 1 swings the
// arm into a wall; every particle stops where link 7's mesh (a sensing link) touches the
// wall, on its -x face, with that face's normal.
TEST(Actions, AGuardedMoveStopsOnTheWallWhereTheMeshTouchesIt) {
  auto model = std::make_shared<const robot::RobotModel>(
      robot::RobotModel::fromUrdfFile(motion_planner::test::robotsDir() + "/panda/panda_arm_meshes.urdf"));
  robot::Environment env;
  robot::Obstacle wall;
  wall.name = "wall";
  wall.X_WO.translation() = Eigen::Vector3d(0.65, 0, 0.5);
  wall.size = Eigen::Vector3d(0.1, 2.0, 1.0);
  env.obstacles.push_back(wall);
  robot::CollisionChecker checker(model, env, {"panda_link7"}, 0.005);
  motion_planner::PlannerParams params;
  params.delta_step = 0.02;
  params.sigma_init = Eigen::VectorXd::Constant(7, 0.01);
  params.sigma_motion = Eigen::VectorXd::Constant(7, 0.01);
  params.belief_inflation = 1.0;  // the particles alone (sentinels: PlannerParams)
  ActionSimulator sim(checker, params);
  Eigen::VectorXd q0(7);
  q0 << 0, -0.3, 0, -2.2, 0, 2.5, 0.8;  // the flange 0.3 rad of joint 2 before the wall
  belief::Rng rng(3);
  const auto b0 = belief::sampleInitialBelief(q0, params.sigma_init, 10, rng);
  auto b_check = b0;
  const auto v = belief::checkBelief(b_check, checker);
  ASSERT_TRUE(v.valid) << robot::explainInvalid(
      checker, b0.particles()[static_cast<std::size_t>(std::max(0, v.invalid_particle))]);
  policy::Action a;
  a.type = ActionType::kGuardedMove;
  a.dq = Eigen::VectorXd::Zero(7);
  a.dq[1] = 1.5;  // shoulder forward
  const auto r = sim.simulate(b0, a, rng);
  ASSERT_TRUE(r.valid) << r.failure;
  ASSERT_EQ(r.belief.contact().contacts.size(), 1u) << r.belief.contact().toString(*model, env);
  for (const robot::Contact& c : r.belief.contact().contacts) {
    EXPECT_EQ(model->links()[static_cast<std::size_t>(c.link)].name, "panda_link7");
    EXPECT_EQ(env.surfaceName(c.surface), "wall/-x") << r.belief.contact().toString(*model, env);
    EXPECT_TRUE(c.normal_W.isApprox(Eigen::Vector3d(-1, 0, 0)));
    EXPECT_NEAR(c.p_robot_W.x(), 0.6, checker.contactTolerance() + 1e-6);  // on the mesh, at the face
  }
  // The shoulder moved forward by about the 0.3 rad to the wall, not the commanded 1.5.
  EXPECT_NEAR(r.belief.mean()[1] - q0[1], 0.3, 0.1);
}
}  // namespace
