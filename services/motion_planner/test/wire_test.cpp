// Motion planning conversions (common/convert/planning.hpp): round trips on the scenes we
// ship and on a real plan, and rejection of every bad field with its wire path named.
#include "common/convert/planning.hpp"
#include "common/planning/scene.hpp"
#include "services/motion_planner/motion_planner.hpp"
#include "services/motion_planner/test/test_util.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <limits>
#include <sstream>

namespace ece::convert {
namespace {

namespace mp = ece::motion_planner;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
const std::string kScenes = std::string(ECE_SOURCE_DIR) + "/deploy/scenes";

ece::planning::Scene pomdp() { return ece::planning::loadScene(kScenes + "/grasping-pomdp").value(); }

std::shared_ptr<const robot::RobotModel> modelOf(const mp::PlanRequest& r) {
  return std::make_shared<const robot::RobotModel>(r.robot_urdf.empty()
                                                       ? robot::RobotModel::fromUrdfFile(r.robot_urdf_path)
                                                       : robot::RobotModel::fromUrdfString(r.robot_urdf));
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The scene request as a client of the scene names it: only the required fields.
ece::msg::PlanRequest sceneMsg(const std::string& planner = "ceet_b") {
  ece::msg::PlanRequest m;
  m.scene("grasping-pomdp");
  m.planner(planner);
  m.particles(20);
  m.time_limit(5.0);
  m.seed(4);
  return m;
}

ece::msg::Parameter param(const std::string& name, double value) {
  ece::msg::Parameter p;
  p.name(name);
  p.value(value);
  return p;
}

// Why the motion planner rejects `m` (scenes directory of the repository): the wire
// decoding's error, else the registry's, else makePlanningProblem's -- what planMotion
// answers, without planning.
std::string errorOf(const ece::msg::PlanRequest& m) {
  auto r = fromMsg(m, kScenes);
  if (!r) return r.error();
  const auto names = mp::plannerNames();
  if (std::find(names.begin(), names.end(), r->planner) == names.end()) return mp::planMotion(*r).error;
  auto p = ece::planning::makePlanningProblem(*r);
  EXPECT_FALSE(p) << "accepted a bad request";
  return p ? std::string() : p.error();
}

void expectParamsEq(const mp::PlannerParams& a, const mp::PlannerParams& b) {
  EXPECT_EQ(a.particles, b.particles);
  EXPECT_EQ(a.delta_step, b.delta_step);
  EXPECT_EQ(a.epsilon_goal, b.epsilon_goal);
  EXPECT_EQ(a.goal_space, b.goal_space);
  EXPECT_EQ(a.gamma, b.gamma);
  EXPECT_EQ(a.beta_init, b.beta_init);
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.sigma_init, b.sigma_init);
  EXPECT_EQ(a.sigma_motion, b.sigma_motion);
  EXPECT_EQ(a.contact_tolerance, b.contact_tolerance);
  EXPECT_EQ(a.goal_bias, b.goal_bias);
  EXPECT_EQ(a.slides, b.slides);
  EXPECT_EQ(a.range, b.range);
  EXPECT_EQ(a.epsilon_ec, b.epsilon_ec);
  EXPECT_EQ(a.epsilon_position, b.epsilon_position);
  EXPECT_EQ(a.epsilon_angle, b.epsilon_angle);
  EXPECT_EQ(a.singularity_threshold, b.singularity_threshold);
  EXPECT_EQ(a.orientation_weight, b.orientation_weight);
  EXPECT_EQ(a.min_sphere_radius, b.min_sphere_radius);
  EXPECT_EQ(a.robot_radius, b.robot_radius);
  EXPECT_EQ(a.sphere_samples, b.sphere_samples);
  EXPECT_EQ(a.restart_iterations, b.restart_iterations);
  EXPECT_EQ(a.max_steer_steps, b.max_steer_steps);
  EXPECT_EQ(a.acceptance_runs, b.acceptance_runs);
  EXPECT_EQ(a.acceptance_target, b.acceptance_target);
  EXPECT_EQ(a.acceptance_good, b.acceptance_good);
  EXPECT_EQ(a.acceptance_error, b.acceptance_error);
  EXPECT_EQ(a.gamma_schedule, b.gamma_schedule);
  EXPECT_EQ(a.guard_overshoot, b.guard_overshoot);
}

void expectEnvironmentEq(const robot::Environment& a, const robot::Environment& b) {
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].name, b.obstacles[i].name);
    EXPECT_EQ(a.obstacles[i].kind, b.obstacles[i].kind);
    EXPECT_TRUE(a.obstacles[i].X_WO.isApprox(b.obstacles[i].X_WO, 1e-12)) << a.obstacles[i].name;
    EXPECT_TRUE(a.obstacles[i].size.isApprox(b.obstacles[i].size, 1e-12)) << a.obstacles[i].name;
  }
}

TEST(ConvertPlanning, ActionTypesEveryValueAndUnknown) {
  for (auto t : {policy::ActionType::kConnect, policy::ActionType::kGuardedMove, policy::ActionType::kSlide,
                 policy::ActionType::kGuardedSlide}) {
    EXPECT_EQ(*fromMsg(toMsg(t)), t);
  }
  EXPECT_EQ(toMsg(policy::ActionType::kGuardedSlide), ece::msg::ACTION_GUARDED_SLIDE);
  EXPECT_EQ(fromMsg(static_cast<ece::msg::ActionType>(4), "edges[2].action").error(),
            "edges[2].action = 4 is not a known ActionType (0..3)");
}

TEST(ConvertPlanning, ConfigurationChecksSizeAndNumbers) {
  const Eigen::Vector3d q(0.5, -1, 2);
  auto back = fromMsg(toConfigurationMsg(q), 3, "start");
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(*back, Eigen::VectorXd(q));
  EXPECT_EQ(fromMsg(toConfigurationMsg(q), 2, "start").error(), "start.q has 3 values, the robot has 2 joints");
  ece::msg::Configuration bad = toConfigurationMsg(q);
  bad.q()[1] = kNaN;
  EXPECT_EQ(fromMsg(bad, 3, "goal").error(), "goal.q[1] is NaN");
  bad.q()[1] = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(fromMsg(bad, -1, "goal").error(), "goal.q[1] is not finite (-inf)");
}

TEST(ConvertPlanning, ContactStateRoundTripsAndRejectsUnknownNames) {
  const ece::planning::Scene s = pomdp();
  const auto model = modelOf(s.request);
  const robot::Environment& env = s.request.environment;
  // Right finger on the floor and against the object's left side (the goal corner).
  robot::ContactState c;
  for (const auto& [link, surface] : {std::pair{"finger_right", "object/-x"}, std::pair{"finger_right", "floor/+z"},
                                      std::pair{"finger_left", "floor/+z"}}) {
    robot::Contact k;
    k.link = model->linkIndex(link);
    ASSERT_GE(k.link, 0) << link;
    for (int id = 0; id < 6 * static_cast<int>(env.obstacles.size()); ++id)
      if (env.surfaceName(id) == surface) k.surface = id;
    ASSERT_GE(k.surface, 0) << surface;
    k.normal_W = env.surfaceNormal(k.surface);
    c.contacts.push_back(k);
  }
  std::sort(c.contacts.begin(), c.contacts.end());
  const ece::msg::ContactState m = toMsg(c, *model, env);
  ASSERT_EQ(m.contacts().size(), 3u);
  EXPECT_EQ(m.contacts()[0].robot_link(), model->links()[static_cast<std::size_t>(c.contacts[0].link)].name);
  auto back = fromMsg(m, *model, env);
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(*back, c);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(back->contacts[i].normal_W, c.contacts[i].normal_W);

  // Order on the wire does not matter: the domain state is sorted.
  ece::msg::ContactState reversed = m;
  std::reverse(reversed.contacts().begin(), reversed.contacts().end());
  EXPECT_EQ(*fromMsg(reversed, *model, env), c);

  ece::msg::ContactState bad = m;
  bad.contacts()[1].robot_link("palm_typo");
  EXPECT_EQ(fromMsg(bad, *model, env, "nodes[2].belief.contact_state").error(),
            "nodes[2].belief.contact_state.contacts[1].robot_link 'palm_typo' is not a link of the robot");
  bad = m;
  bad.contacts()[0].surface("ceiling/-z");
  EXPECT_EQ(fromMsg(bad, *model, env).error(),
            "contact_state.contacts[0].surface 'ceiling/-z' is not a surface of the environment");
  bad = m;
  std::size_t on_floor = 0;
  while (on_floor < 3 && bad.contacts()[on_floor].surface() != "floor/+z") ++on_floor;
  ASSERT_LT(on_floor, 3u);
  bad.contacts()[on_floor].normal().z(-1);
  EXPECT_EQ(fromMsg(bad, *model, env).error(),
            "contact_state.contacts[" + std::to_string(on_floor) +
                "].normal (0, 0, -1) is not the outward normal of 'floor/+z' (0, 0, 1)");
  bad = m;
  bad.contacts()[0].normal().x(kNaN);
  EXPECT_EQ(fromMsg(bad, *model, env).error(), "contact_state.contacts[0].normal.x is NaN");
  bad = m;
  bad.contacts().push_back(m.contacts()[0]);
  EXPECT_NE(fromMsg(bad, *model, env).error().find("contact_state.contacts[3]: ("), std::string::npos);
}

TEST(ConvertPlanning, EnvironmentRoundTripsBoxesAndPlanes) {
  robot::Environment env = pomdp().request.environment;
  robot::Obstacle tilted;
  tilted.name = "ramp";
  tilted.X_WO.translation() = Eigen::Vector3d(1, 2, 3);
  tilted.X_WO.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  tilted.size = Eigen::Vector3d(0.2, 0.4, 0.6);
  env.obstacles.push_back(tilted);
  robot::Obstacle table;
  table.name = "table";
  table.kind = robot::Obstacle::Kind::kPlane;
  table.X_WO.translation() = Eigen::Vector3d(0, 0, 0.7);
  table.size = Eigen::Vector3d(1.5, 0.8, 0);
  env.obstacles.push_back(table);

  const auto wire = toSurfaceMsgs(env);
  ASSERT_EQ(wire.size(), env.obstacles.size());
  EXPECT_EQ(wire.back().box().half_extents().z(), 0.0);
  EXPECT_EQ(wire.back().box().half_extents().x(), 0.75);
  auto back = environmentFromMsg(wire);
  ASSERT_TRUE(back) << back.error();
  expectEnvironmentEq(*back, env);
  EXPECT_EQ(back->surfaceCount(), env.surfaceCount());

  auto bad = wire;
  bad[1].name("");
  EXPECT_EQ(environmentFromMsg(bad).error(), "surfaces[1].name is empty");
  bad = wire;
  bad[2].name(wire[0].name());
  EXPECT_EQ(environmentFromMsg(bad).error(), "surfaces[2].name 'floor' duplicates surfaces[0].name");
  bad = wire;
  bad[0].name("floor/+z");
  EXPECT_NE(environmentFromMsg(bad).error().find("surfaces[0].name 'floor/+z' contains '/'"), std::string::npos);
  bad = wire;
  bad[3].box().half_extents().y(0);
  EXPECT_EQ(environmentFromMsg(bad).error(), "surfaces[3].box.half_extents: x and y must be positive");
  bad = wire;
  bad[3].box().half_extents().z(-1);
  EXPECT_NE(environmentFromMsg(bad).error().find("surfaces[3].box.half_extents.z"), std::string::npos)
      << environmentFromMsg(bad).error();
  bad = wire;
  bad[4].box().pose().orientation().w(3);
  EXPECT_NE(environmentFromMsg(bad).error().find("surfaces[4].box.pose.orientation is not a unit quaternion"),
            std::string::npos)
      << environmentFromMsg(bad).error();
  bad = wire;
  bad[0].box().pose().position().y(kNaN);
  EXPECT_EQ(environmentFromMsg(bad).error(), "surfaces[0].box.pose.position.y is NaN");
}

TEST(ConvertPlanning, BeliefRoundTripsAndRejectsBadShapes) {
  const ece::planning::Scene s = pomdp();
  const auto model = modelOf(s.request);
  belief::Rng rng(5);
  const belief::Belief b = belief::sampleInitialBelief(s.request.q_start, s.request.params.sigma_init, 20, rng);
  const ece::msg::Belief m = toMsg(b, *model, s.request.environment);
  ASSERT_EQ(m.particles().size(), 20u);
  ASSERT_EQ(m.covariance().size(), 4u);
  EXPECT_EQ(m.covariance()[1], b.covariance()(0, 1));  // row-major
  EXPECT_EQ(m.covariance()[2], b.covariance()(1, 0));
  EXPECT_EQ(m.sqrt_trace(), b.sqrtTrace());
  auto back = fromMsg(m, *model, s.request.environment);
  ASSERT_TRUE(back) << back.error();
  ASSERT_EQ(back->size(), b.size());
  for (int i = 0; i < b.size(); ++i)
    EXPECT_EQ(back->particles()[static_cast<std::size_t>(i)], b.particles()[static_cast<std::size_t>(i)]);
  EXPECT_TRUE(back->mean().isApprox(b.mean(), 1e-12));
  EXPECT_TRUE(back->covariance().isApprox(b.covariance(), 1e-12));

  ece::msg::Belief bad = m;
  bad.particles().clear();
  EXPECT_EQ(fromMsg(bad, *model, s.request.environment).error(), "belief.particles is empty");
  bad = m;
  bad.particles()[7].q().push_back(1.0);
  EXPECT_EQ(fromMsg(bad, *model, s.request.environment).error(),
            "belief.particles[7].q has 3 values, the robot has 2 joints");
  bad = m;
  bad.particles()[3].q()[0] = kNaN;
  EXPECT_EQ(fromMsg(bad, *model, s.request.environment).error(), "belief.particles[3].q[0] is NaN");
  bad = m;
  bad.covariance().pop_back();
  EXPECT_EQ(fromMsg(bad, *model, s.request.environment).error(),
            "belief.covariance has 3 values, DOF x DOF = 2 x 2 needs 4");
  bad = m;
  bad.sqrt_trace(-1);
  EXPECT_EQ(fromMsg(bad, *model, s.request.environment).error(), "belief.sqrt_trace = -1 is negative");
}

// One real plan, shared by the policy tests (planning takes a fraction of a second).
const mp::PlanResult& pomdpPlan() {
  static const mp::PlanResult result = [] {
    mp::PlanRequest r = pomdp().request;
    r.planner = "ceet_b";
    r.seed = 2;
    r.time_limit_s = 30;
    return mp::planMotion(r);
  }();
  return result;
}

TEST(ConvertPlanning, PolicyOfARealPlanRoundTripsAndReplaysTheSame) {
  const ece::planning::Scene s = pomdp();
  const auto model = modelOf(s.request);
  const robot::Environment& env = s.request.environment;
  const mp::PlanResult& plan = pomdpPlan();
  ASSERT_TRUE(plan.solved()) << plan.error;
  const policy::Policy& p = plan.policy;
  ASSERT_GE(p.nodes().size(), 2u);

  const ece::msg::Policy m = toMsg(p, *model, env, "ceet_b");
  EXPECT_EQ(m.planner(), "ceet_b");
  EXPECT_EQ(m.joint_names(), model->jointNames());
  EXPECT_EQ(m.header().frame_id(), model->links().front().name);
  EXPECT_EQ(m.root(), 0u);
  ASSERT_EQ(m.nodes().size(), p.nodes().size());
  ASSERT_EQ(m.edges().size(), p.edges().size());
  EXPECT_TRUE(m.nodes().back().is_goal());
  bool some_contact = false;
  for (const auto& e : m.edges()) some_contact = some_contact || !e.expected_contact().contacts().empty();
  EXPECT_TRUE(some_contact) << "a CEET plan into a corner should expect contact somewhere";

  auto back = fromMsg(m, *model, env);
  ASSERT_TRUE(back) << back.error();
  ASSERT_EQ(back->nodes().size(), p.nodes().size());
  for (std::size_t i = 0; i < p.nodes().size(); ++i) {
    const auto& a = back->nodes()[i];
    const auto& b = p.nodes()[i];
    EXPECT_EQ(a.particles, b.particles);
    EXPECT_EQ(a.mean, b.mean);
    EXPECT_EQ(a.covariance, b.covariance);
    EXPECT_EQ(a.sqrt_trace, b.sqrt_trace);
    EXPECT_EQ(a.contact, b.contact);
    EXPECT_EQ(a.is_goal, b.is_goal);
  }
  for (std::size_t i = 0; i < p.edges().size(); ++i) {
    const auto& a = back->edges()[i];
    const auto& b = p.edges()[i];
    EXPECT_EQ(a.from, b.from);
    EXPECT_EQ(a.to, b.to);
    EXPECT_EQ(a.action.type, b.action.type);
    EXPECT_EQ(a.action.q_target, b.action.q_target);
    EXPECT_TRUE(a.action.dq.isApprox(b.action.dq, 1e-9)) << "edge " << i;
    EXPECT_EQ(a.observation, b.observation);
    EXPECT_EQ(a.probability, b.probability);
  }
  // The rebuilt dq must drive the executor like the original one.
  const auto v1 = mp::validatePlan(s.request, p, 30, 9);
  const auto v2 = mp::validatePlan(s.request, *back, 30, 9);
  EXPECT_EQ(v1.successes, v2.successes);
  EXPECT_GT(v2.successes, 0);
}

TEST(ConvertPlanning, ReplySizeEstimateBoundsTheEncodedSize) {
  const ece::planning::Scene s = pomdp();
  const auto model = modelOf(s.request);
  mp::PlanRequest request = s.request;
  request.planner = "ceet_b";
  const mp::PlanResult& plan = pomdpPlan();
  ASSERT_TRUE(plan.solved()) << plan.error;
  ece::msg::PlanResult reply = toMsg(plan, request, *model);
  reply.request().client_id("motion_planner_test_client_0123456789");  // what the bus Server adds
  const std::size_t encoded = ece::msg::PlanResult::getCdrSerializedSize(reply);
  const std::size_t estimate = estimatePlanResultBytes(plan, request, *model);
  EXPECT_GE(estimate, encoded);
  EXPECT_LE(estimate, encoded + encoded / 4 + 1024) << "estimate " << estimate << ", encoded " << encoded;

  mp::PlanResult failed;
  failed.status = mp::PlanResult::Status::kNotSolved;
  failed.error = "time limit reached without a solution";
  EXPECT_GE(estimatePlanResultBytes(failed, request, *model),
            ece::msg::PlanResult::getCdrSerializedSize(toMsg(failed, request, *model)));
}

TEST(ConvertPlanning, RequestLimitsAreCheckedNamingTheLimit) {
  const ece::planning::RequestLimits defaults;
  const std::string gripper = readFile(kScenes + "/grasping-pomdp/gripper.urdf");
  auto errorWith = [](const ece::msg::PlanRequest& m, const ece::planning::RequestLimits& limits) {
    auto r = fromMsg(m, kScenes, limits);
    return r ? std::string("<accepted>") : r.error();
  };
  ece::msg::PlanRequest m = sceneMsg();
  m.robot_urdf(gripper);
  EXPECT_EQ(errorWith(m, defaults), "<accepted>");
  EXPECT_EQ(errorWith(m, {.max_urdf_bytes = 1000}),
            "robot_urdf is " + std::to_string(gripper.size()) + " bytes, more than max_urdf_bytes = 1000");
  EXPECT_EQ(errorWith(m, {.max_joints = 3}), "robot_urdf does not load: robot has 4 joints, more than max_joints = 3");
  EXPECT_EQ(errorWith(m, {.max_links = 4}), "robot_urdf does not load: robot has 5 links, more than max_links = 4");
  // The scene's own robot is held to the same limits.
  const std::string scene_error = errorWith(sceneMsg(), {.max_urdf_bytes = 1000});
  EXPECT_EQ(scene_error.rfind("scene 'grasping-pomdp' robot does not load: URDF file '", 0), 0u) << scene_error;
  EXPECT_NE(scene_error.find("' is " + std::to_string(gripper.size()) + " bytes, more than max_urdf_bytes = 1000"),
            std::string::npos)
      << scene_error;
  // particles x dof, once the robot is known: 20 x 2 = 40.
  EXPECT_EQ(errorWith(sceneMsg(), {.max_belief_values = 39}),
            "particles x dof = 20 x 2 = 40, more than max_belief_values = 39");
  EXPECT_EQ(errorWith(sceneMsg(), {.max_belief_values = 40}), "<accepted>");

  // The hostile chains, at the default limits: bytes first, joints next.
  m.robot_urdf(mp::test::chainUrdf(3000));
  EXPECT_EQ(errorWith(m, defaults),
            "robot_urdf is " + std::to_string(m.robot_urdf().size()) + " bytes, more than max_urdf_bytes = 262144");
  m.robot_urdf(mp::test::chainUrdf(1000));
  ASSERT_LE(m.robot_urdf().size(), defaults.max_urdf_bytes);
  EXPECT_EQ(errorWith(m, defaults), "robot_urdf does not load: robot has 1000 joints, more than max_joints = 64");
  m.robot_urdf(mp::test::chainUrdf(65));
  EXPECT_EQ(errorWith(m, defaults), "robot_urdf does not load: robot has 65 joints, more than max_joints = 64");
}

TEST(ConvertPlanning, PolicyRejectsBrokenGraphs) {
  const ece::planning::Scene s = pomdp();
  const auto model = modelOf(s.request);
  const robot::Environment& env = s.request.environment;
  ASSERT_TRUE(pomdpPlan().solved()) << pomdpPlan().error;
  const ece::msg::Policy good = toMsg(pomdpPlan().policy, *model, env, "ceet_b");
  ASSERT_GE(good.edges().size(), 2u);
  auto err = [&](const ece::msg::Policy& m) {
    auto r = fromMsg(m, *model, env);
    EXPECT_FALSE(r);
    return r.error();
  };
  ece::msg::Policy m = good;
  m.joint_names({"z", "x"});
  EXPECT_NE(err(m).find("joint_names [z, x] are not the robot's joints"), std::string::npos) << err(m);
  m = good;
  m.root(1);
  EXPECT_EQ(err(m), "root = 1: the policy must start at node 0");
  m = good;
  m.nodes()[1].id(5);
  EXPECT_EQ(err(m), "nodes[1].id = 5 is not its index 1");
  m = good;
  m.nodes()[1].belief().mean().q()[0] = kNaN;
  EXPECT_EQ(err(m), "nodes[1].belief.mean.q[0] is NaN");
  m = good;
  m.edges()[1].to_node(99);
  EXPECT_NE(err(m).find("edges[1].to_node = 99 refers to a missing node"), std::string::npos) << err(m);
  m = good;
  m.edges()[0].to_node(m.edges()[0].from_node());
  EXPECT_EQ(err(m), "edges[0] is a loop on node 0");
  m = good;
  m.edges()[0].action(static_cast<ece::msg::ActionType>(9));
  EXPECT_EQ(err(m), "edges[0].action = 9 is not a known ActionType (0..3)");
  m = good;
  m.edges()[0].target().q().pop_back();
  EXPECT_EQ(err(m), "edges[0].target.q has 1 values, the robot has 2 joints");
  m = good;
  m.edges()[1].probability(1.5);
  EXPECT_EQ(err(m), "edges[1].probability = 1.500000 must be in [0, 1]");
  m = good;
  m.edges()[1].probability(0.5);
  EXPECT_EQ(err(m), "policy: the probabilities of the edges leaving node 1 sum to 0.500000, not 1");
  // A node without an action must be a goal or an unsolved contingency.
  m = good;
  m.nodes().back().is_goal(false);
  EXPECT_EQ(err(m), "nodes[" + std::to_string(m.nodes().size() - 1) +
                        "] has no action but is neither a goal nor an unsolved contingency");
  m.nodes().back().unsolved(true);
  EXPECT_TRUE(fromMsg(m, *model, env)) << fromMsg(m, *model, env).error();
  ece::msg::PolicyEdge onward = m.edges()[0];
  onward.from_node(static_cast<std::uint32_t>(m.nodes().size() - 1));
  m.edges().push_back(onward);
  EXPECT_NE(err(m).find("is an unsolved contingency but has an action"), std::string::npos) << err(m);
  m = good;
  m.sensing().model("sonar");
  EXPECT_EQ(err(m), "sensing.model = 'sonar' is not a sensor model (contact_state, tactile or force)");
  m = good;
  m.edges()[1].expected_contact().contacts().resize(1);
  m.edges()[1].expected_contact().contacts()[0].robot_link("finger_left");
  m.edges()[1].expected_contact().contacts()[0].surface("nowhere");
  EXPECT_NE(err(m).find("edges[1].expected_contact.contacts[0].surface 'nowhere'"), std::string::npos) << err(m);
  // A cycle: the last node leads back to the root.
  m = good;
  ece::msg::PolicyEdge back_edge = m.edges().back();
  back_edge.from_node(static_cast<std::uint32_t>(m.nodes().size() - 1));
  back_edge.to_node(0);
  m.edges().push_back(back_edge);
  EXPECT_EQ(err(m), "policy: the edges form a cycle through node 0");
  // Two branches from one node with different actions.
  m = good;
  ece::msg::PolicyEdge branch = m.edges()[0];
  branch.to_node(static_cast<std::uint32_t>(m.nodes().size() - 1));
  branch.action(branch.action() == ece::msg::ACTION_CONNECT ? ece::msg::ACTION_SLIDE : ece::msg::ACTION_CONNECT);
  m.edges().push_back(branch);
  EXPECT_NE(err(m).find("with another action or target than edges[0]"), std::string::npos) << err(m);
  // The same action with the same observation: the executor could not tell the branches apart.
  branch.action(good.edges()[0].action());
  m.edges().back() = branch;
  m.edges()[0].probability(0.5);
  m.edges().back().probability(0.5);
  EXPECT_NE(err(m).find("expects the same observation as edges[0]"), std::string::npos) << err(m);
  // With another observation it is a legal branch (contingent planners).
  ece::msg::Contact wall;
  wall.robot_link("finger_left");
  wall.surface("left_wall/+x");
  wall.normal().x(1.0);
  ASSERT_TRUE(good.edges()[0].expected_contact().contacts().empty() ||
              good.edges()[0].expected_contact().contacts()[0].surface() != "left_wall/+x");
  m.edges().back().expected_contact().contacts({wall});
  EXPECT_TRUE(fromMsg(m, *model, env)) << fromMsg(m, *model, env).error();
}

TEST(ConvertPlanning, SceneRequestTakesTheSceneForUnsetFields) {
  auto r = fromMsg(sceneMsg(), kScenes);
  ASSERT_TRUE(r) << r.error();
  ASSERT_TRUE(r->robot);  // parsed once, carried to makePlanningProblem
  EXPECT_EQ(r->robot->dof(), 2);
  const ece::planning::Scene s = pomdp();
  EXPECT_EQ(r->robot_urdf_path, s.request.robot_urdf_path);
  EXPECT_EQ(r->tool_link, s.request.tool_link);
  EXPECT_EQ(r->sensing_links, s.request.sensing_links);
  EXPECT_EQ(r->q_start, s.request.q_start);
  EXPECT_EQ(r->q_goal, s.request.q_goal);
  EXPECT_EQ(r->workspace_min, s.request.workspace_min);
  EXPECT_EQ(r->workspace_max, s.request.workspace_max);
  expectEnvironmentEq(r->environment, s.request.environment);
  expectParamsEq(r->params, s.request.params);
  EXPECT_EQ(r->planner, "ceet_b");
  EXPECT_EQ(r->time_limit_s, 5.0);
  EXPECT_EQ(r->seed, 4u);

  // Set fields and parameters override the scene.
  ece::msg::PlanRequest m = sceneMsg("cerrt");
  m.start(toConfigurationMsg(Eigen::Vector2d(4.5, 2.0)));
  m.sigma_init(0.05);
  m.goal_tolerance(0.2);
  m.particles(7);
  m.parameters().push_back(param("sigma_motion[1]", 0.01));
  m.parameters().push_back(param("gamma", 0.5));
  m.parameters().push_back(param("sphere_samples", 12));
  m.parameters().push_back(param("goal_space", 1));
  m.parameters().push_back(param("workspace_max_z", 6));
  m.parameters().push_back(param("sigma_motion", 0.1));  // whole vector first, whatever the order
  r = fromMsg(m, kScenes);
  ASSERT_TRUE(r) << r.error();
  EXPECT_EQ(r->q_start, Eigen::Vector2d(4.5, 2.0));
  EXPECT_EQ(r->params.sigma_init, Eigen::Vector2d(0.05, 0.05));
  EXPECT_EQ(r->params.sigma_motion, Eigen::Vector2d(0.1, 0.01));
  EXPECT_EQ(r->params.epsilon_goal, 0.2);
  EXPECT_EQ(r->params.particles, 7);
  EXPECT_EQ(r->params.gamma, 0.5);
  EXPECT_EQ(r->params.sphere_samples, 12);
  EXPECT_EQ(r->params.goal_space, ece::planning::GoalSpace::kTool);
  EXPECT_EQ(r->workspace_max.z(), 6);
  EXPECT_EQ(r->planner, "cerrt");
}

TEST(ConvertPlanning, ExplicitRequestRoundTrips) {
  mp::PlanRequest r = pomdp().request;
  r.q_start = Eigen::Vector2d(4.5, 2.0);
  r.params.sigma_motion = Eigen::Vector2d(0.2, 0.05);
  r.params.goal_space = ece::planning::GoalSpace::kTool;
  r.params.acceptance_runs = 10;
  r.params.restart_iterations = 777;
  r.params.slides = false;
  r.planner = "cet";
  r.time_limit_s = 2.5;
  r.seed = 0xfeedbeefcafeULL;
  const ece::msg::PlanRequest m = toMsg(r);
  EXPECT_TRUE(m.scene().empty());
  EXPECT_EQ(m.robot_urdf(), readFile(r.robot_urdf_path));
  auto back = fromMsg(m, "");
  ASSERT_TRUE(back) << back.error();
  EXPECT_EQ(back->robot_urdf, m.robot_urdf());
  EXPECT_TRUE(back->robot_urdf_path.empty());
  EXPECT_EQ(back->tool_link, r.tool_link);
  EXPECT_EQ(back->sensing_links, r.sensing_links);
  expectEnvironmentEq(back->environment, r.environment);
  EXPECT_EQ(back->workspace_min, r.workspace_min);
  EXPECT_EQ(back->workspace_max, r.workspace_max);
  EXPECT_EQ(back->q_start, r.q_start);
  EXPECT_EQ(back->q_goal, r.q_goal);
  expectParamsEq(back->params, r.params);
  EXPECT_EQ(back->planner, r.planner);
  EXPECT_EQ(back->time_limit_s, r.time_limit_s);
  EXPECT_EQ(back->seed, r.seed);

  // Same request, same plan: the wire path changes nothing the planner sees.
  mp::PlanRequest via_wire = *back;
  r.planner = via_wire.planner = "ceet_b";
  r.time_limit_s = via_wire.time_limit_s = 30;
  r.params.acceptance_runs = via_wire.params.acceptance_runs = 0;
  r.params.goal_space = via_wire.params.goal_space = ece::planning::GoalSpace::kJoint;
  const mp::PlanResult a = mp::planMotion(r);
  const mp::PlanResult b = mp::planMotion(via_wire);
  ASSERT_TRUE(a.solved()) << a.error;
  ASSERT_TRUE(b.solved()) << b.error;
  ASSERT_EQ(a.policy.nodes().size(), b.policy.nodes().size());
  for (std::size_t i = 0; i < a.policy.nodes().size(); ++i)
    EXPECT_EQ(a.policy.nodes()[i].mean, b.policy.nodes()[i].mean);
}

TEST(ConvertPlanning, ExplicitRequestWithoutWorkspaceUsesTheSurfacesBounds) {
  mp::PlanRequest r = pomdp().request;
  ece::msg::PlanRequest m = toMsg(r);
  auto& ps = m.parameters();
  ps.erase(std::remove_if(ps.begin(), ps.end(),
                          [](const ece::msg::Parameter& p) { return p.name().rfind("workspace_", 0) == 0; }),
           ps.end());
  auto back = fromMsg(m, "");
  ASSERT_TRUE(back) << back.error();
  // Floor [-1, 11] x [-1, 1] x [-1, 0]; walls up to z = 7.
  EXPECT_TRUE(back->workspace_min.isApprox(Eigen::Vector3d(-1, -1, -1), 1e-12)) << back->workspace_min.transpose();
  EXPECT_TRUE(back->workspace_max.isApprox(Eigen::Vector3d(11, 1, 7), 1e-12)) << back->workspace_max.transpose();
}

TEST(ConvertPlanning, BadRequestsAreRejectedNamingTheField) {
  ASSERT_TRUE(fromMsg(sceneMsg(), kScenes));
  ece::msg::PlanRequest m = sceneMsg();
  m.planner("");
  EXPECT_NE(errorOf(m).find("planner '' is not known (known: "), std::string::npos) << errorOf(m);
  m = sceneMsg("rrt_star");
  EXPECT_NE(errorOf(m).find("planner 'rrt_star' is not known (known: "), std::string::npos) << errorOf(m);
  EXPECT_NE(errorOf(m).find("ceet_b"), std::string::npos);
  m = sceneMsg();
  m.particles(0);
  EXPECT_EQ(errorOf(m), "parameters: particles = 0 must be in [1, 1e+06]");
  m = sceneMsg();
  m.time_limit(-1);
  EXPECT_EQ(errorOf(m), "time_limit_s = -1 must be positive");
  m.time_limit(0);
  EXPECT_EQ(errorOf(m), "time_limit_s = 0 must be positive");
  m.time_limit(kNaN);
  EXPECT_EQ(errorOf(m), "time_limit is NaN");
  m.time_limit(1e300);
  EXPECT_EQ(errorOf(m), "time_limit_s = 1e+300 exceeds 1e6 s");
  m = sceneMsg();
  m.sigma_init(-0.1);
  EXPECT_EQ(errorOf(m), "sigma_init = -0.1 must be >= 0");
  m.sigma_init(kNaN);
  EXPECT_EQ(errorOf(m), "sigma_init is NaN");
  m = sceneMsg();
  m.goal_tolerance(std::numeric_limits<double>::infinity());
  EXPECT_EQ(errorOf(m), "goal_tolerance is not finite (inf)");

  // Scenes: unknown, path-like, no directory configured, mixed with surfaces.
  m = sceneMsg();
  m.scene("grasping-moon");
  EXPECT_NE(errorOf(m).find("scene 'grasping-moon' is not known (known: "), std::string::npos) << errorOf(m);
  EXPECT_NE(errorOf(m).find("grasping-pomdp"), std::string::npos) << errorOf(m);
  m.scene("../scenes/grasping-pomdp");
  EXPECT_EQ(errorOf(m), "scene '../scenes/grasping-pomdp' is not a scene name (a folder name)");
  m.scene("..");
  EXPECT_EQ(errorOf(m), "scene '..' is not a scene name (a folder name)");
  EXPECT_EQ(fromMsg(sceneMsg(), "").error(), "scene 'grasping-pomdp': this service has no scenes directory");
  m = sceneMsg();
  m.surfaces(toSurfaceMsgs(pomdp().request.environment));
  EXPECT_NE(errorOf(m).find("surfaces has 4 entries, but scene 'grasping-pomdp' brings its own environment"),
            std::string::npos)
      << errorOf(m);

  // Start and goal.
  m = sceneMsg();
  m.start(toConfigurationMsg(Eigen::Vector2d(kNaN, 1)));
  EXPECT_EQ(errorOf(m), "start.q[0] is NaN");
  m = sceneMsg();
  m.start(toConfigurationMsg(Eigen::Vector3d(1, 1, 1)));
  EXPECT_EQ(errorOf(m), "start.q has 3 values, the robot has 2 joints");
  m = sceneMsg();
  m.goal(toConfigurationMsg(Eigen::Vector2d(6.5, 99)));
  EXPECT_NE(errorOf(m).find("q_goal[1] = 99 is outside the joint limits ["), std::string::npos) << errorOf(m);
  EXPECT_NE(errorOf(m).find("of joint '"), std::string::npos) << errorOf(m);

  // Robot and links.
  m = sceneMsg();
  m.robot_urdf("<robot name='broken'><link name='a'/><joint name='j' type='revolute'>");
  EXPECT_EQ(errorOf(m).rfind("robot_urdf does not load: ", 0), 0u) << errorOf(m);
  m.robot_urdf("certainly not XML");
  EXPECT_EQ(errorOf(m).rfind("robot_urdf does not load: ", 0), 0u) << errorOf(m);
  m = sceneMsg();
  m.scene("");
  EXPECT_EQ(errorOf(m), "robot_urdf is empty and no scene is named");
  m = sceneMsg();
  m.tool_frame("wrist");
  EXPECT_EQ(errorOf(m), "tool_link 'wrist' is not a link of the robot");
  m = sceneMsg();
  m.sensing_links({"finger_left", "thumb"});
  EXPECT_EQ(errorOf(m), "sensing_links[1] 'thumb' is not a link of the robot");

  // Parameters.
  auto withParam = [](const std::string& name, double value) {
    ece::msg::PlanRequest p = sceneMsg();
    p.parameters().push_back(param("gamma", 0.3));
    p.parameters().push_back(param(name, value));
    return p;
  };
  EXPECT_NE(errorOf(withParam("beta", 0.1)).find("parameters[1].name 'beta' is not a known parameter (known: "),
            std::string::npos);
  EXPECT_EQ(errorOf(withParam("gamma", 0.4)), "parameters[1].name 'gamma' duplicates parameters[0].name");
  EXPECT_EQ(errorOf(withParam("alpha", kNaN)), "parameters[1].value is NaN (alpha)");
  EXPECT_EQ(errorOf(withParam("particles", 5)), "parameters[1].name 'particles': set the particles field instead");
  EXPECT_EQ(errorOf(withParam("epsilon_goal", 5)),
            "parameters[1].name 'epsilon_goal': set the goal_tolerance field instead");
  EXPECT_EQ(errorOf(withParam("sphere_samples", 2.5)), "parameters[1].value = 2.5 (sphere_samples) must be an integer");
  EXPECT_EQ(errorOf(withParam("max_steer_steps", 1e9)),
            "parameters[1].value = 1e+09 (max_steer_steps) must be in [1, 100000]");
  EXPECT_EQ(errorOf(withParam("goal_space", 2)),
            "parameters[1].value = 2 (goal_space) must be one of 0 (joint), 1 (tool)");
  EXPECT_EQ(errorOf(withParam("sigma_motion[2]", 0.1)),
            "parameters[1].name 'sigma_motion[2]': the robot has 2 joints (0..1)");
  EXPECT_EQ(errorOf(withParam("sigma_init", -1)), "parameters[1].value = -1 (sigma_init) must be >= 0");
  EXPECT_NE(errorOf(withParam("delta_step", 1e-9)).find("parameters[1].value = 1e-09 (delta_step) must be >= 0.0001"),
            std::string::npos);
  EXPECT_EQ(errorOf(withParam("beta_init", 2)), "parameters[1].value = 2 (beta_init) must be in (0, 1]");
  EXPECT_EQ(errorOf(withParam("workspace_min_x", 50)),
            "workspace_min must be <= workspace_max on every axis, and both finite");
  m = sceneMsg();
  m.parameters().push_back(param("", 1));
  EXPECT_EQ(errorOf(m), "parameters[0].name is empty");

  // Without a scene: surfaces are checked and sigma_motion is required.
  mp::PlanRequest explicit_request = pomdp().request;
  ece::msg::PlanRequest e = toMsg(explicit_request);
  e.surfaces()[2].box().half_extents().x(0);
  EXPECT_EQ(errorOf(e), "surfaces[2].box.half_extents: x and y must be positive");
  e = toMsg(explicit_request);
  auto& ps = e.parameters();
  ps.erase(std::remove_if(ps.begin(), ps.end(),
                          [](const ece::msg::Parameter& p) { return p.name().rfind("sigma_motion", 0) == 0; }),
           ps.end());
  EXPECT_EQ(errorOf(e), "parameters: sigma_motion is not set (no scene provides it)");
  e = toMsg(explicit_request);
  e.tool_frame("");
  EXPECT_EQ(errorOf(e), "tool_link is empty");
  e = toMsg(explicit_request);
  e.goal().q().clear();
  EXPECT_EQ(errorOf(e), "goal.q is empty");
}

TEST(ConvertPlanning, PlanResultCarriesPolicyOrReason) {
  const ece::planning::Scene s = pomdp();
  const auto model = modelOf(s.request);
  mp::PlanRequest req = s.request;
  req.planner = "ceet_b";
  const mp::PlanResult& plan = pomdpPlan();
  ASSERT_TRUE(plan.solved());
  ece::msg::PlanResult m = toMsg(plan, req, *model);
  EXPECT_TRUE(m.success());
  EXPECT_EQ(m.error(), "");
  EXPECT_EQ(m.policy().nodes().size(), plan.policy.nodes().size());
  EXPECT_EQ(m.policy().planner(), "ceet_b");
  EXPECT_EQ(m.planning_time(), plan.time_s);
  EXPECT_EQ(m.collision_checks(), plan.stats.collision_checks);
  EXPECT_EQ(m.tree_nodes(), static_cast<std::uint32_t>(plan.stats.nodes));

  mp::PlanResult bad;
  bad.status = mp::PlanResult::Status::kBadRequest;
  bad.error = "q_goal is outside the joint limits";
  m = toMsg(bad, req, *model);
  EXPECT_FALSE(m.success());
  EXPECT_EQ(m.error(), "invalid request: q_goal is outside the joint limits");
  EXPECT_TRUE(m.policy().nodes().empty());

  mp::PlanResult unsolved;
  unsolved.status = mp::PlanResult::Status::kNotSolved;
  unsolved.error = "time limit reached without a solution";
  unsolved.time_s = 0.5;
  unsolved.stats.nodes = 40;
  m = toMsg(unsolved, req, *model);
  EXPECT_FALSE(m.success());
  EXPECT_EQ(m.error(), "no solution: time limit reached without a solution (ceet_b, 0.5 s)");
  EXPECT_EQ(m.tree_nodes(), 40u);
  EXPECT_EQ(failedPlanResultMsg("x").error(), "x");
}

}  // namespace
}  // namespace ece::convert
