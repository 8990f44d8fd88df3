// Round trips domain -> msg -> domain (random and hand-built values) and rejection of bad
// wire values with the field named.
#include "common/convert/convert.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace ece::convert {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kTol = 1e-12;

Eigen::Isometry3d randomPose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(u(rng), u(rng), u(rng), u(rng)).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return X;
}

void expectPoseNear(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  EXPECT_TRUE(a.matrix().isApprox(b.matrix(), kTol)) << a.matrix() << "\nvs\n" << b.matrix();
}

void expectNodeEq(const EceNode& a, const EceNode& b) {
  EXPECT_EQ(a.id, b.id);
  EXPECT_EQ(a.kind, b.kind);
  expectPoseNear(a.X_WN, b.X_WN);
  expectPoseNear(a.hand_region.X_WB, b.hand_region.X_WB);
  EXPECT_EQ(a.hand_region.half_extents_m, b.hand_region.half_extents_m);
  EXPECT_EQ(a.orientations_deg, b.orientations_deg);
  if (std::isnan(a.corner_angle_deg)) {
    EXPECT_TRUE(std::isnan(b.corner_angle_deg));
  } else {
    EXPECT_EQ(a.corner_angle_deg, b.corner_angle_deg);
  }
  EXPECT_EQ(a.pile_cardinality, b.pile_cardinality);
  EXPECT_EQ(a.object_type, b.object_type);
  EXPECT_EQ(a.extent_m, b.extent_m);
  EXPECT_EQ(a.height_m, b.height_m);
  EXPECT_EQ(a.support_angle_deg, b.support_angle_deg);
}

void expectGraphEq(const EceGraph& a, const EceGraph& b) {
  EXPECT_EQ(a.frame_id, b.frame_id);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    SCOPED_TRACE("node " + std::to_string(i));
    expectNodeEq(a.nodes[i], b.nodes[i]);
  }
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t e = 0; e < a.edges.size(); ++e) {
    EXPECT_EQ(a.edges[e].from, b.edges[e].from);
    EXPECT_EQ(a.edges[e].to, b.edges[e].to);
  }
}

// A valid random graph: every kind, kind-specific properties set as validate() wants.
EceGraph randomGraph(std::mt19937& rng, int n_nodes) {
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::uniform_int_distribution<int> kind(0, 5);
  EceGraph g;
  g.frame_id = "world";
  g.stamp_ns = std::uniform_int_distribution<std::int64_t>(-1'000'000'000'000'000'000, 2'000'000'000'000'000'000)(rng);
  for (int i = 0; i < n_nodes; ++i) {
    EceNode n;
    n.id = "n" + std::to_string(i);
    n.kind = static_cast<EcKind>(kind(rng));
    n.X_WN = randomPose(rng);
    n.hand_region.X_WB = randomPose(rng);
    n.hand_region.half_extents_m = Eigen::Vector3d(u01(rng), u01(rng), u01(rng)) * 0.3;
    for (int a = 0; a < 360; a += 15) {
      if (u01(rng) < 0.5) n.orientations_deg.push_back(a);
    }
    n.corner_angle_deg = n.kind == EcKind::kCorner ? 90.0 + 180.0 * u01(rng) : (u01(rng) < 0.5 ? 0.0 : kNaN);
    if (n.kind == EcKind::kPile || n.kind == EcKind::kObject) {
      n.pile_cardinality = n.kind == EcKind::kObject ? 1 : std::uniform_int_distribution<int>(1, 40)(rng);
      n.object_type = "type_" + std::to_string(i % 3);
    }
    if (n.kind == EcKind::kSurface || n.kind == EcKind::kWall || n.kind == EcKind::kEdge) n.extent_m = u01(rng);
    if (n.kind == EcKind::kWall) {
      n.height_m = u01(rng);
      n.support_angle_deg = 60.0 + 60.0 * u01(rng);
    }
    g.nodes.push_back(std::move(n));
  }
  buildEdges(g, HandParams{});
  return g;
}

// Tennis-ball bin corner: a hand-built graph with exact, readable values.
EceGraph handBuiltGraph() {
  EceGraph g;
  g.frame_id = "world";
  g.stamp_ns = 1'700'000'000'123'456'789;
  EceNode s;
  s.id = "S";
  s.kind = EcKind::kSurface;
  s.hand_region.half_extents_m = {0.3, 0.2, 0.02};
  s.orientations_deg = {0, 90, 180, 270};
  s.extent_m = 0.6;
  EceNode c = s;
  c.id = "C0";
  c.kind = EcKind::kCorner;
  c.X_WN.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  c.X_WN.translation() = Eigen::Vector3d(0.3, 0.2, 0.05);
  c.corner_angle_deg = 90;
  c.extent_m = 0;
  EceNode p = s;
  p.id = "P";
  p.kind = EcKind::kPile;
  p.X_WN.translation() = Eigen::Vector3d(0.2, 0.1, 0.03);
  p.pile_cardinality = 12;
  p.object_type = "tennis_ball_60g";
  p.extent_m = 0;
  g.nodes = {s, c, p};
  g.edges = {{0, 1}, {1, 0}, {0, 2}, {2, 0}};
  return g;
}

TEST(ConvertTime, RoundTripsIncludingNegativeAndSaturates) {
  for (std::int64_t ns : {std::int64_t{0}, std::int64_t{1}, std::int64_t{-1}, std::int64_t{999'999'999},
                          std::int64_t{1'700'000'000'123'456'789}, std::int64_t{-15'000'000'005}}) {
    const ece::msg::Time t = toTimeMsg(ns);
    EXPECT_LT(t.nanosec(), 1'000'000'000u);
    auto back = fromTimeMsg(t);
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(*back, ns);
  }
  const ece::msg::Time big = toTimeMsg(std::numeric_limits<std::int64_t>::max());
  EXPECT_EQ(big.sec(), std::numeric_limits<std::int32_t>::max());
}

TEST(ConvertTime, RejectsNanosecOutOfRange) {
  ece::msg::Time t;
  t.sec(1);
  t.nanosec(1'000'000'000u);
  auto r = fromTimeMsg(t, "header.stamp");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "header.stamp.nanosec = 1000000000 is not in [0, 1e9)");
}

TEST(ConvertGeometry, VectorRoundTripAndNaN) {
  const Eigen::Vector3d v(1.5, -2.25, 1e-300);
  auto back = fromMsg(toMsg(v));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, v);
  ece::msg::Vector3 m = toMsg(v);
  m.y(kNaN);
  auto r = fromMsg(m, "p");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "p.y is NaN");
  m.y(0);
  m.z(std::numeric_limits<double>::infinity());
  EXPECT_EQ(fromMsg(m, "p").error(), "p.z is not finite (inf)");
}

TEST(ConvertGeometry, PoseRoundTripsRandom) {
  std::mt19937 rng(1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d X = randomPose(rng);
    const ece::msg::Pose m = toMsg(X);
    auto back = fromMsg(m);
    ASSERT_TRUE(back) << back.error();
    expectPoseNear(X, *back);
    // msg -> domain -> msg: the same rotation (q and -q are the same rotation).
    const ece::msg::Pose m2 = toMsg(*back);
    const Eigen::Quaterniond q1(m.orientation().w(), m.orientation().x(), m.orientation().y(), m.orientation().z());
    const Eigen::Quaterniond q2(m2.orientation().w(), m2.orientation().x(), m2.orientation().y(), m2.orientation().z());
    EXPECT_NEAR(std::abs(q1.dot(q2)), 1.0, 1e-12);
    EXPECT_EQ(m.position().x(), m2.position().x());
  }
}

TEST(ConvertGeometry, QuaternionMustBeUnit) {
  ece::msg::Pose m = toMsg(Eigen::Isometry3d::Identity());
  m.orientation().w(0.5);
  auto r = fromMsg(m, "frame");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "frame.orientation is not a unit quaternion (norm 0.5)");
  m.orientation().w(0.0);  // the all-zero quaternion a forgotten field gives
  EXPECT_NE(fromMsg(m, "frame").error().find("not a unit quaternion (norm 0)"), std::string::npos);
  m.orientation().w(1.0 + 0.5 * kUnitQuaternionTolerance);  // within tolerance: normalised
  auto ok = fromMsg(m, "frame");
  ASSERT_TRUE(ok) << ok.error();
  EXPECT_TRUE(ok->linear().isApprox(Eigen::Matrix3d::Identity(), kTol));
  m.orientation().x(kNaN);
  EXPECT_EQ(fromMsg(m, "frame").error(), "frame.orientation.x is NaN");
}

TEST(ConvertGeometry, OrientedBoxRoundTripAndNegativeExtent) {
  std::mt19937 rng(2);
  ece::OrientedBox b;
  b.X_WB = randomPose(rng);
  b.half_extents_m = {0.1, 0.2, 0.0};
  auto back = fromMsg(toMsg(b));
  ASSERT_TRUE(back) << back.error();
  expectPoseNear(b.X_WB, back->X_WB);
  EXPECT_EQ(b.half_extents_m, back->half_extents_m);
  ece::msg::OrientedBox m = toMsg(b);
  m.half_extents().y(-0.1);
  EXPECT_EQ(fromMsg(m, "obb").error(), "obb.half_extents.y = -0.1 is negative");
}

TEST(ConvertGraph, EcKindEveryValueAndUnknown) {
  for (int k = 0; k <= 5; ++k) {
    auto back = fromMsg(toMsg(static_cast<EcKind>(k)));
    ASSERT_TRUE(back);
    EXPECT_EQ(static_cast<int>(*back), k);
  }
  EXPECT_EQ(toMsg(EcKind::kWall), ece::msg::EC_WALL);
  EXPECT_EQ(toMsg(EcKind::kObject), ece::msg::EC_OBJECT);
  auto r = fromMsg(static_cast<ece::msg::EcKind>(9), "nodes[0].kind");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error(), "nodes[0].kind = 9 is not a known EcKind (0..5)");
}

TEST(ConvertGraph, HandBuiltRoundTrip) {
  const EceGraph g = handBuiltGraph();
  ASSERT_TRUE(validate(g)) << validate(g).error();
  const ece::msg::EceGraph m = toMsg(g);
  EXPECT_EQ(m.header().frame_id(), "world");
  EXPECT_EQ(m.header().stamp().sec(), 1'700'000'000);
  EXPECT_EQ(m.header().stamp().nanosec(), 123'456'789u);
  ASSERT_EQ(m.nodes().size(), 3u);
  EXPECT_EQ(m.nodes()[1].kind(), ece::msg::EC_CORNER);
  EXPECT_EQ(m.nodes()[2].pile_cardinality(), 12);
  EXPECT_EQ(m.nodes()[0].extent(), 0.6);
  EXPECT_EQ(m.edges()[2].to_node(), 2u);
  auto back = fromMsg(m);
  ASSERT_TRUE(back) << back.error();
  expectGraphEq(g, *back);
}

TEST(ConvertGraph, RandomRoundTrips) {
  std::mt19937 rng(3);
  for (int i = 0; i < 50; ++i) {
    const EceGraph g = randomGraph(rng, 1 + i % 12);
    ASSERT_TRUE(validate(g)) << validate(g).error();
    auto back = fromMsg(toMsg(g));
    ASSERT_TRUE(back) << back.error();
    expectGraphEq(g, *back);
  }
}

TEST(ConvertGraph, RejectsBadValuesNamingTheField) {
  const ece::msg::EceGraph good = toMsg(handBuiltGraph());
  {
    auto m = good;
    m.nodes()[2].frame().position().x(kNaN);
    EXPECT_EQ(fromMsg(m).error(), "nodes[2].frame.position.x is NaN");
  }
  {
    auto m = good;
    m.nodes()[1].hand_region().pose().orientation().w(2.0);
    EXPECT_EQ(fromMsg(m).error().rfind("nodes[1].hand_region.pose.orientation is not a unit quaternion", 0), 0u)
        << fromMsg(m).error();
  }
  {
    auto m = good;
    m.edges()[3].to_node(99);
    EXPECT_EQ(fromMsg(m).error(), "edges[3].to_node = 99 refers to a missing node (graph has 3 nodes)");
  }
  {
    auto m = good;
    m.edges()[0].from_node(3);
    EXPECT_EQ(fromMsg(m).error(), "edges[0].from_node = 3 refers to a missing node (graph has 3 nodes)");
  }
  {
    auto m = good;
    m.nodes()[0].kind(static_cast<ece::msg::EcKind>(6));
    EXPECT_EQ(fromMsg(m).error(), "nodes[0].kind = 6 is not a known EcKind (0..5)");
  }
  {
    auto m = good;
    m.header().frame_id("");
    EXPECT_EQ(fromMsg(m).error(), "header.frame_id is empty");
  }
  {
    auto m = good;
    m.header().stamp().nanosec(2'000'000'000u);
    EXPECT_EQ(fromMsg(m).error(), "header.stamp.nanosec = 2000000000 is not in [0, 1e9)");
  }
  {  // graph-level rules come from ece::validate()
    auto m = good;
    m.nodes()[2].id("S");
    EXPECT_NE(fromMsg(m).error().find("nodes[2].id \"S\" duplicates nodes[0].id"), std::string::npos)
        << fromMsg(m).error();
  }
  {
    auto m = good;
    m.nodes()[2].pile_cardinality(0);
    EXPECT_NE(fromMsg(m).error().find("nodes[2].pile_cardinality"), std::string::npos) << fromMsg(m).error();
  }
  {
    auto m = good;
    m.nodes()[0].orientations_deg({0, 400});
    EXPECT_NE(fromMsg(m).error().find("nodes[0].orientations_deg[1]"), std::string::npos) << fromMsg(m).error();
  }
  {
    auto m = good;
    m.edges()[0].to_node(0);
    EXPECT_NE(fromMsg(m).error().find("edges[0] is a self-loop"), std::string::npos) << fromMsg(m).error();
  }
}

TEST(ConvertMatrix, RowMajorAndRoundTrips) {
  Eigen::MatrixXd m(2, 3);
  m << 1, 2, 3, 4, 5, 6;
  const ece::msg::Matrix w = toMsg(m);
  EXPECT_EQ(w.rows(), 2u);
  EXPECT_EQ(w.cols(), 3u);
  EXPECT_EQ(w.data(), (std::vector<double>{1, 2, 3, 4, 5, 6}));
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1e3, 1e3);
  for (auto [r, c] :
       {std::pair{0, 0}, std::pair{1, 1}, std::pair{7, 1}, std::pair{1, 5}, std::pair{4, 4}, std::pair{0, 3}}) {
    Eigen::MatrixXd x(r, c);
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = u(rng);
    auto back = fromMsg(toMsg(x));
    ASSERT_TRUE(back) << back.error();
    EXPECT_EQ(back->rows(), r);
    EXPECT_EQ(back->cols(), c);
    EXPECT_TRUE(*back == x);
  }
}

TEST(ConvertMatrix, RejectsMismatchedSizeAndNaN) {
  ece::msg::Matrix w;
  w.rows(2);
  w.cols(2);
  w.data({1, 2, 3});
  EXPECT_EQ(fromMsg(w, "goal").error(), "goal.data has 3 values, rows x cols = 2 x 2 needs 4");
  w.rows(0xffffffffu);  // rows * cols must not overflow into a match
  w.cols(0xffffffffu);
  EXPECT_FALSE(fromMsg(w, "goal"));
  w.rows(2);
  w.cols(2);
  w.data({1, 2, kNaN, 4});
  EXPECT_EQ(fromMsg(w, "goal").error(), "goal.data[2] is NaN");
}

ece::HybridAutomaton handBuiltAutomaton() {
  ece::HybridAutomaton ha;
  ha.name = "grasp_test";
  ha.initial_mode = "move";
  ece::HaControlMode move;
  move.name = "move";
  move.control_set_type = "NakamuraControlSet";
  move.control_set_name = "move_set";
  move.control_set_matrices = {{"js_kp", Eigen::MatrixXd::Constant(7, 1, 30.0)}};
  ece::HaController c;
  c.name = "go";
  c.type = "InterpolatedHTransformController";
  c.goal = Eigen::Matrix4d::Identity();
  c.goal(0, 3) = 0.25;
  c.goal_is_relative = true;
  c.parameters = {{"priority", 2.0}, {"completion_time", 1.5}};
  c.matrices = {{"kp", Eigen::MatrixXd::Constant(6, 1, 300.0)},
                {"v_max", (Eigen::MatrixXd(2, 1) << 0.1, 0.5).finished()}};
  c.attributes = {{"operational_frame", "EE"}, {"role", "cartesian_move"}};
  move.controllers.push_back(c);
  ece::HaControlMode stop;
  stop.name = "safety_stop";
  ece::HaController hold;
  hold.name = "hold";
  hold.type = "InterpolatedJointController";
  stop.controllers.push_back(hold);
  stop.is_safe = true;
  ece::HaControlMode finished;
  finished.name = "finished";
  ha.modes = {move, stop, finished};
  ece::HaControlSwitch done;
  done.name = "reached";
  done.source = "move";
  done.target = "finished";
  ece::HaJumpCondition conv;
  conv.sensor_type = "FramePoseSensor";
  conv.sensor_frame = "EE";
  conv.sensor_reference_frame = "world";
  conv.criterion = ece::JumpCriterion::kNormTransform;
  conv.controller = "go";
  conv.goal_is_relative = true;
  conv.norm_weights = (Eigen::MatrixXd(2, 1) << 0.1, 1.0).finished();
  conv.epsilon = 0.005;
  done.conditions.push_back(conv);
  ece::HaControlSwitch force;
  force.name = "move_force_limit";
  force.source = "move";
  force.target = "safety_stop";
  force.is_safety = true;
  ece::HaJumpCondition f;
  f.sensor_type = "ForceTorqueSensor";
  f.sensor_frame = "world";
  f.sensor_transform = Eigen::Matrix4d::Identity();
  f.sensor_transform(2, 3) = 0.1;
  f.criterion = ece::JumpCriterion::kNormL1;
  f.goal = Eigen::MatrixXd::Zero(6, 1);
  f.norm_weights = (Eigen::MatrixXd(6, 1) << 1, 1, 1, 0, 0, 0).finished();
  f.epsilon = 35;
  f.negate = true;
  force.conditions.push_back(f);
  ha.switches = {done, force};
  return ha;
}

void expectAutomatonEq(const ece::HybridAutomaton& a, const ece::HybridAutomaton& b) {
  // toXml writes every field in shortest round-trip form, so equal XML means equal automata.
  EXPECT_EQ(ece::toXml(a), ece::toXml(b));
  // is_safety, goal_is_relative and the controller link are compared directly as well.
  ASSERT_EQ(a.switches.size(), b.switches.size());
  for (std::size_t i = 0; i < a.switches.size(); ++i) {
    EXPECT_EQ(a.switches[i].is_safety, b.switches[i].is_safety);
    ASSERT_EQ(a.switches[i].conditions.size(), b.switches[i].conditions.size());
    for (std::size_t k = 0; k < a.switches[i].conditions.size(); ++k) {
      const auto& ca = a.switches[i].conditions[k];
      const auto& cb = b.switches[i].conditions[k];
      EXPECT_EQ(ca.criterion, cb.criterion);
      EXPECT_TRUE(ca.goal == cb.goal);
      EXPECT_TRUE(ca.norm_weights == cb.norm_weights);
      EXPECT_EQ(ca.controller, cb.controller);
      EXPECT_EQ(ca.epsilon, cb.epsilon);
      EXPECT_EQ(ca.negate, cb.negate);
      EXPECT_EQ(ca.goal_is_relative, cb.goal_is_relative);
      EXPECT_EQ(ca.sensor_frame, cb.sensor_frame);
      EXPECT_EQ(ca.sensor_reference_frame, cb.sensor_reference_frame);
      EXPECT_TRUE(ca.sensor_transform == cb.sensor_transform);
    }
  }
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (std::size_t i = 0; i < a.modes.size(); ++i) {
    EXPECT_EQ(a.modes[i].is_safe, b.modes[i].is_safe);
    EXPECT_EQ(a.modes[i].control_set_matrices, b.modes[i].control_set_matrices);
    ASSERT_EQ(a.modes[i].controllers.size(), b.modes[i].controllers.size());
    for (std::size_t k = 0; k < a.modes[i].controllers.size(); ++k) {
      const auto& ca = a.modes[i].controllers[k];
      const auto& cb = b.modes[i].controllers[k];
      EXPECT_TRUE(ca.goal == cb.goal);
      EXPECT_EQ(ca.goal_is_relative, cb.goal_is_relative);
      EXPECT_EQ(ca.parameters, cb.parameters);
      EXPECT_EQ(ca.attributes, cb.attributes);
      ASSERT_EQ(ca.matrices.size(), cb.matrices.size());
      for (const auto& [name, value] : ca.matrices) {
        ASSERT_TRUE(cb.matrices.count(name)) << name;
        EXPECT_TRUE(cb.matrices.at(name) == value) << name;
      }
    }
  }
}

TEST(ConvertAutomaton, HandBuiltRoundTrip) {
  const ece::HybridAutomaton ha = handBuiltAutomaton();
  ASSERT_TRUE(validate(ha)) << validate(ha).error();
  const ece::msg::HybridAutomaton m = toMsg(ha);
  ASSERT_EQ(m.modes().size(), 3u);
  EXPECT_TRUE(m.modes()[1].is_safe());
  EXPECT_EQ(m.modes()[0].control_set_matrices()[0].name(), "js_kp");
  EXPECT_EQ(m.switches()[0].conditions()[0].sensor_reference_frame(), "world");
  EXPECT_EQ(m.switches()[1].conditions()[0].sensor_transform().rows(), 4u);
  const ece::msg::Controller& c = m.modes()[0].controllers()[0];
  EXPECT_EQ(c.goal().rows(), 4u);
  EXPECT_EQ(c.goal().data()[3], 0.25);  // row-major: (0, 3) is the 4th value
  ASSERT_EQ(c.parameters().size(), 2u);
  EXPECT_EQ(c.parameters()[0].name(), "completion_time");  // map order
  EXPECT_EQ(m.switches()[1].conditions()[0].criterion(), ece::msg::JUMP_NORM_L1);
  EXPECT_TRUE(m.switches()[1].is_safety());
  auto back = fromMsg(m);
  ASSERT_TRUE(back) << back.error();
  expectAutomatonEq(ha, *back);
}

// What travels on the wire and what a Soma manager loads are the same automaton: IDL -> XML
// -> IDL keeps the roles and which switches are safety switches.
TEST(ConvertAutomaton, IdlToXmlAndBackKeepsRoleAndSafety) {
  const ece::HybridAutomaton ha = handBuiltAutomaton();
  auto from_wire = fromMsg(toMsg(ha));
  ASSERT_TRUE(from_wire) << from_wire.error();
  auto from_xml = ece::fromXml(ece::toXml(*from_wire));
  ASSERT_TRUE(from_xml) << from_xml.error();
  const ece::msg::HybridAutomaton m = toMsg(*from_xml);
  EXPECT_FALSE(m.switches()[0].is_safety());
  EXPECT_TRUE(m.switches()[1].is_safety());
  EXPECT_TRUE(m.modes()[1].is_safe());
  bool role = false;
  for (const ece::msg::NamedString& a : m.modes()[0].controllers()[0].attributes()) {
    role = role || (a.name() == "role" && a.value() == "cartesian_move");
  }
  EXPECT_TRUE(role);
  auto back = fromMsg(m);
  ASSERT_TRUE(back) << back.error();
  expectAutomatonEq(ha, *back);
}

TEST(ConvertAutomaton, RandomRoundTrips) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-10, 10);
  std::uniform_int_distribution<int> crit(0, 6);
  for (int iter = 0; iter < 30; ++iter) {
    ece::HybridAutomaton ha;
    ha.name = "ha" + std::to_string(iter);
    const int n_modes = 1 + iter % 4;
    for (int i = 0; i < n_modes; ++i) {
      ece::HaControlMode mode;
      mode.name = "m" + std::to_string(i);
      mode.is_safe = i == 2;
      if (i % 2 == 1) mode.control_set_matrices["js_kd"] = Eigen::MatrixXd::NullaryExpr(2, 1, [&] { return u(rng); });
      for (int k = 0; k < 1 + (iter + i) % 3; ++k) {
        ece::HaController c;
        c.name = "c" + std::to_string(k);
        c.type = "T" + std::to_string(k);
        c.goal = Eigen::MatrixXd::NullaryExpr(1 + k, 1 + (k % 2) * 3, [&] { return u(rng); });
        c.goal_is_relative = (k % 2) == 1;
        c.parameters["p" + std::to_string(k)] = u(rng);
        c.matrices["kp"] = Eigen::MatrixXd::NullaryExpr(3, 2, [&] { return u(rng); });
        c.attributes["frame"] = "f" + std::to_string(k);
        mode.controllers.push_back(c);
      }
      ha.modes.push_back(mode);
    }
    ha.initial_mode = ha.modes[0].name;
    for (int i = 0; i < n_modes; ++i) {
      ece::HaControlSwitch sw;
      sw.name = "s" + std::to_string(i);
      sw.source = ha.modes[static_cast<std::size_t>(i)].name;
      sw.target = ha.modes[static_cast<std::size_t>((i + 1) % n_modes)].name;
      sw.is_safety = ha.findMode(sw.target)->is_safe;
      ece::HaJumpCondition c;
      c.sensor_type = "S";
      c.sensor_reference_frame = i % 2 ? "world" : "";
      if (i % 2 == 0) c.sensor_transform = Eigen::MatrixXd::NullaryExpr(4, 4, [&] { return u(rng); });
      c.criterion = static_cast<ece::JumpCriterion>(crit(rng));
      c.goal = Eigen::MatrixXd::NullaryExpr(3, 1, [&] { return u(rng); });
      c.norm_weights = i % 2 ? Eigen::MatrixXd() : Eigen::MatrixXd::Ones(3, 1);
      c.epsilon = std::abs(u(rng));
      c.negate = i % 3 == 0;
      sw.conditions.push_back(c);
      ha.switches.push_back(sw);
    }
    ASSERT_TRUE(validate(ha)) << validate(ha).error();
    auto back = fromMsg(toMsg(ha));
    ASSERT_TRUE(back) << back.error();
    expectAutomatonEq(ha, *back);
  }
}

TEST(ConvertAutomaton, RejectsBadValuesNamingTheField) {
  const ece::msg::HybridAutomaton good = toMsg(handBuiltAutomaton());
  {
    auto m = good;
    m.modes()[0].controllers()[0].matrices()[0].value().data().pop_back();
    EXPECT_EQ(fromMsg(m).error(),
              "modes[0].controllers[0].matrices[0].value.data has 5 values, rows x cols = 6 x 1 needs 6");
  }
  {
    auto m = good;
    m.modes()[0].controllers()[0].goal().rows(3);
    EXPECT_EQ(fromMsg(m).error().rfind("modes[0].controllers[0].goal.data has 16 values", 0), 0u) << fromMsg(m).error();
  }
  {
    auto m = good;
    m.modes()[0].controllers()[0].parameters()[1].name("completion_time");
    EXPECT_EQ(fromMsg(m).error(),
              "modes[0].controllers[0].parameters[1].name \"completion_time\" duplicates "
              "modes[0].controllers[0].parameters[0].name");
  }
  {
    auto m = good;
    m.modes()[0].controllers()[0].attributes()[0].name("");
    EXPECT_EQ(fromMsg(m).error(), "modes[0].controllers[0].attributes[0].name is empty");
  }
  {
    auto m = good;
    m.modes()[0].controllers()[0].parameters()[0].value(kNaN);
    EXPECT_EQ(fromMsg(m).error(), "modes[0].controllers[0].parameters[0].value (completion_time) is NaN");
  }
  {
    auto m = good;
    m.switches()[1].conditions()[0].criterion(static_cast<ece::msg::JumpCriterion>(42));
    EXPECT_EQ(fromMsg(m).error(), "switches[1].conditions[0].criterion = 42 is not a known JumpCriterion (0..6)");
  }
  {
    auto m = good;
    m.switches()[0].conditions()[0].epsilon(kNaN);
    EXPECT_EQ(fromMsg(m).error(), "switches[0].conditions[0].epsilon is NaN");
  }
  {  // structural rules come from ece::validate()
    auto m = good;
    m.switches()[0].target("nowhere");
    EXPECT_EQ(fromMsg(m).error(), "switches[0].target \"nowhere\" is not a mode");
  }
  {
    auto m = good;
    m.initial_mode("missing");
    EXPECT_EQ(fromMsg(m).error(), "initial_mode \"missing\" is not a mode");
  }
}

TEST(ConvertStrategy, DescribedAsTheGraspPlannerWritesIt) {
  const auto step = [](ece::msg::StepAction a, const std::string& from, const std::string& to) {
    ece::msg::StrategyStep s;
    s.action(a);
    s.from_node(from);
    s.to_node(to);
    return s;
  };
  ece::msg::GraspStrategy s;
  EXPECT_EQ(describe(s), "");
  s.steps({step(ece::msg::STEP_MOVE_HAND, "", "surface"), step(ece::msg::STEP_MOVE_HAND, "surface", "pile_2"),
           step(ece::msg::STEP_CONNECT_PILE, "", "wall_0"), step(ece::msg::STEP_CONNECT_PILE, "pile_2", "wall_0"),
           step(ece::msg::STEP_GRASP_OBJECT, "pile_2", "wall_0")});
  EXPECT_EQ(describe(s),
            "MoveHand(free,surface) MoveHand(surface,pile_2) ConnectPile(wall_0) ConnectPile(pile_2,wall_0) "
            "GraspObject(pile_2,wall_0)");
}

}  // namespace
}  // namespace ece::convert
