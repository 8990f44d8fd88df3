#include "common/robot/collision.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace ece::robot;

namespace {
// A point finger (sensing sphere "tip") on an xyz gantry with a non-sensing "knuckle"
// sphere 0.3 m above the tip.
const char* kFingerUrdf = R"(<robot name="finger">
  <link name="world"/><link name="px"/><link name="py"/>
  <link name="tip"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="knuckle"><collision><origin xyz="0 0 0.3"/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="x" type="prismatic"><parent link="world"/><child link="px"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="y" type="prismatic"><parent link="px"/><child link="py"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="z" type="prismatic"><parent link="py"/><child link="tip"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="k" type="fixed"><parent link="tip"/><child link="knuckle"/></joint>
</robot>)";

Environment tableAndWall() {
  Environment env;
  Obstacle table;
  table.name = "table";
  table.X_WO.translation() = Eigen::Vector3d(0, 0, -0.5);
  table.size = Eigen::Vector3d(2, 2, 1);  // top face at z = 0
  env.obstacles.push_back(table);
  Obstacle wall;
  wall.name = "wall";
  wall.X_WO.translation() = Eigen::Vector3d(0.6, 0, 0.1);
  wall.size = Eigen::Vector3d(0.2, 2, 0.2);  // -x face at x = 0.5, top at z = 0.2 (below the knuckle)
  env.obstacles.push_back(wall);
  return env;
}

CollisionChecker makeChecker(double tol = 0.01) {
  auto model = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(kFingerUrdf));
  return CollisionChecker(model, tableAndWall(), {"tip"}, tol);
}

TEST(Collision, FreeSpaceHasEmptyContactState) {
  auto c = makeChecker();
  const auto s = c.check(Eigen::Vector3d(0, 0, 0.2));
  EXPECT_TRUE(s.valid());
  EXPECT_TRUE(s.contact.empty());
}

TEST(Collision, TipOnTableIsOneContactWithUpwardNormal) {
  auto c = makeChecker();
  const auto s = c.check(Eigen::Vector3d(0, 0, 0.055));  // 5 mm above the table
  ASSERT_TRUE(s.valid()) << toString(s.reason);
  ASSERT_EQ(s.contact.contacts.size(), 1u);
  const auto& k = s.contact.contacts[0];
  EXPECT_EQ(c.environment().surfaceName(k.surface), "table/+z");
  EXPECT_TRUE(k.normal_W.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(k.distance, 0.005, 1e-6);
  EXPECT_NEAR(k.p_robot_W.z(), 0.005, 1e-6);
}

TEST(Collision, CornerGivesTwoContacts) {
  auto c = makeChecker();
  const auto s = c.check(Eigen::Vector3d(0.445, 0, 0.055));
  ASSERT_TRUE(s.valid());
  ASSERT_EQ(s.contact.contacts.size(), 2u);
  EXPECT_EQ(s.contact.toString(c.model(), c.environment()), "{(tip, table/+z), (tip, wall/-x)}");
  EXPECT_TRUE(c.environment().surfaceNormal(s.contact.contacts[1].surface).isApprox(-Eigen::Vector3d::UnitX()));
}

TEST(Collision, EdgeOnlyTouchIsNotAContact) {
  auto c = makeChecker();
  // Over the wall's top face: a face contact.
  const auto face = c.check(Eigen::Vector3d(0.6, 0, 0.255));
  ASSERT_TRUE(face.valid());
  EXPECT_EQ(face.contact.toString(c.model(), c.environment()), "{(tip, wall/+z)}");
  // Diagonally off the wall's top edge (x = 0.5, z = 0.2), 4.4 mm from it: within the
  // tolerance, but neither over the top face nor beside the -x face.
  const double off = 0.054 / std::sqrt(2.0);
  const auto edge = c.check(Eigen::Vector3d(0.5 - off, 0, 0.2 + off));
  ASSERT_TRUE(edge.valid()) << toString(edge.reason);
  EXPECT_TRUE(edge.contact.empty()) << edge.contact.toString(c.model(), c.environment());
  // Same distance straight beside the -x face: a contact again.
  const auto side = c.check(Eigen::Vector3d(0.5 - 0.054, 0, 0.1));
  EXPECT_EQ(side.contact.toString(c.model(), c.environment()), "{(tip, wall/-x)}");
}

TEST(Collision, PenetrationAndLimitsAreInvalid) {
  auto c = makeChecker();
  EXPECT_EQ(c.check(Eigen::Vector3d(0, 0, 0.02)).reason, Validity::kPenetration);
  EXPECT_EQ(c.check(Eigen::Vector3d(0, 1.5, 0.3)).reason, Validity::kJointLimits);
  EXPECT_EQ(c.check(Eigen::Vector3d(0, std::nan(""), 0.3)).reason, Validity::kNotFinite);
  EXPECT_EQ(c.check(Eigen::Vector2d(0, 0)).reason, Validity::kNotFinite);
}

TEST(Collision, NonSensingLinkInContactIsInvalid) {
  auto c = makeChecker();
  // A shelf at knuckle height only: the non-sensing knuckle touches it, the tip does not.
  Environment env;
  Obstacle shelf;
  shelf.name = "shelf";
  shelf.X_WO.translation() = Eigen::Vector3d(0.6, 0, 0.6);
  shelf.size = Eigen::Vector3d(0.2, 2, 0.2);  // spans z in [0.5, 0.7]
  env.obstacles.push_back(shelf);
  CollisionChecker k(c.modelPtr(), env, {"tip"}, 0.01);
  EXPECT_EQ(k.check(Eigen::Vector3d(0.445, 0, 0.3)).reason, Validity::kNonSensingContact);  // knuckle at z 0.6
  EXPECT_TRUE(k.check(Eigen::Vector3d(0.3, 0, 0.3)).valid());
  CollisionChecker all_sense(c.modelPtr(), env, {"tip", "knuckle"}, 0.01);
  EXPECT_TRUE(all_sense.check(Eigen::Vector3d(0.445, 0, 0.3)).valid());
}

TEST(Collision, PlaneSurfaceAndDistanceQuery) {
  auto model = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(kFingerUrdf));
  Environment env;
  Obstacle floor;
  floor.name = "floor";
  floor.kind = Obstacle::Kind::kPlane;
  floor.size = Eigen::Vector3d(10, 10, 0);
  env.obstacles.push_back(floor);
  CollisionChecker c(model, env, {"tip"}, 0.01);
  const auto s = c.check(Eigen::Vector3d(0.2, 0.1, 0.052));
  ASSERT_EQ(s.contact.contacts.size(), 1u);
  EXPECT_EQ(env.surfaceName(s.contact.contacts[0].surface), "floor");
  Eigen::Vector3d pr, pe;
  bool pen = false;
  const double d = c.linkSurfaceDistance(Eigen::Vector3d(0.2, 0.1, 0.3), model->linkIndex("tip"), 4, &pr, &pe, &pen);
  EXPECT_FALSE(pen);
  EXPECT_NEAR(d, 0.25, 1e-6);
  EXPECT_NEAR(pe.z(), 0.0, 1e-6);
  c.linkSurfaceDistance(Eigen::Vector3d(0.2, 0.1, 0.0), model->linkIndex("tip"), 4, &pr, &pe, &pen);
  EXPECT_TRUE(pen);
  EXPECT_GE(c.queryCount(), 3u);
}

TEST(Collision, BadConstructionArgumentsThrow) {
  auto model = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(kFingerUrdf));
  EXPECT_THROW(CollisionChecker(model, tableAndWall(), {"no_such_link"}, 0.01), std::invalid_argument);
  EXPECT_THROW(CollisionChecker(model, tableAndWall(), {"tip"}, 0.0), std::invalid_argument);
}

}  // namespace

// Planar three-link arm (capsules along x, joints about y): folded, the last link crosses the
// first. "cover" is a sphere on link 2 over the elbow that overlaps link 1 at q = 0.
const char* kFolderUrdf = R"(<robot name="folder">
  <link name="base"><collision><origin xyz="0 0 -0.3"/><geometry><box size="0.1 0.1 0.1"/></geometry></collision></link>
  <link name="l1"><collision name="l1_capsule"><origin xyz="0.25 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision></link>
  <link name="l2"><collision name="l2_capsule"><origin xyz="0.25 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision></link>
  <link name="cover"><collision><geometry><sphere radius="0.08"/></geometry></collision></link>
  <link name="l3"><collision name="l3_capsule"><origin xyz="0.25 0 0" rpy="0 1.5708 0"/><geometry><cylinder radius="0.05" length="0.4"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 1 0"/><limit lower="-2.8" upper="2.8" effort="1" velocity="1"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/><origin xyz="0.5 0 0"/><axis xyz="0 1 0"/><limit lower="-2.8" upper="2.8" effort="1" velocity="1"/></joint>
  <joint name="c" type="fixed"><parent link="l2"/><child link="cover"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/><origin xyz="0.5 0 0"/><axis xyz="0 1 0"/><limit lower="-2.8" upper="2.8" effort="1" velocity="1"/></joint>
</robot>)";

TEST(Collision, FoldedArmIsASelfCollision) {
  auto model = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(kFolderUrdf));
  CollisionChecker c(model, Environment{}, {}, 0.01);
  EXPECT_TRUE(c.check(Eigen::Vector3d(0, 0, 0)).valid());
  EXPECT_TRUE(c.check(Eigen::Vector3d(0, 1.2, 0)).valid());  // bent, links apart
  const auto folded = c.check(Eigen::Vector3d(0, -2.5, -2.5));
  EXPECT_EQ(folded.reason, Validity::kSelfCollision) << toString(folded.reason);
  EXPECT_STREQ(toString(Validity::kSelfCollision), "self-collision");
}

TEST(Collision, AdjacentAndReferenceTouchingLinksMayTouch) {
  auto model = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(kFolderUrdf));
  CollisionChecker c(model, Environment{}, {}, 0.01);
  std::set<std::pair<std::string, std::string>> pairs;
  for (const auto& [a, b] : c.selfCollisionPairs()) pairs.insert({model->links()[a].name, model->links()[b].name});
  EXPECT_TRUE(pairs.count({"l1", "l3"}));
  EXPECT_TRUE(pairs.count({"base", "l2"}));
  EXPECT_FALSE(pairs.count({"base", "l1"}));   // adjacent
  EXPECT_FALSE(pairs.count({"l1", "l2"}));     // adjacent (they touch at the elbow)
  EXPECT_FALSE(pairs.count({"l2", "cover"}));  // adjacent through the fixed joint
  EXPECT_FALSE(pairs.count({"l1", "cover"}));  // overlaps at q = 0
  // The cover sits on the elbow whatever j2 does: never a self-collision.
  EXPECT_TRUE(c.check(Eigen::Vector3d(0, 2.0, 0)).valid());
}

// The finger's tip and knuckle as one body (a hand sensing through its wrist): against a tall
// wall both touch the wall's -x face, which is one contact of the body, reported under the
// body's first sensing link; the body's distance to the table is the tip's.
TEST(Collision, LinksOfOneBodySenseAsOne) {
  auto model = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(kFingerUrdf));
  Environment env = tableAndWall();
  env.obstacles[1].X_WO.translation().z() = 1.0;
  env.obstacles[1].size.z() = 2.0;  // the wall now reaches past the knuckle
  const Eigen::Vector3d q(0.445, 0, 0.055);

  CollisionChecker per_link(model, env, {"tip", "knuckle"}, 0.01);
  const auto a = per_link.check(q);
  ASSERT_TRUE(a.valid()) << toString(a.reason);
  EXPECT_EQ(a.contact.toString(*model, env), "{(tip, table/+z), (tip, wall/-x), (knuckle, wall/-x)}");

  CollisionChecker one_body(model, env, {"tip", "knuckle"}, 0.01, {{"tip", "finger"}, {"knuckle", "finger"}});
  const auto b = one_body.check(q);
  ASSERT_TRUE(b.valid());
  EXPECT_EQ(b.contact.toString(*model, env), "{(tip, table/+z), (tip, wall/-x)}");
  const int tip = model->linkIndex("tip"), knuckle = model->linkIndex("knuckle");
  EXPECT_EQ(one_body.reportingLink(knuckle), tip);
  EXPECT_EQ(per_link.reportingLink(knuckle), knuckle);
  // The first link in sensing_links reports, whatever the link order of the model.
  CollisionChecker knuckle_first(model, env, {"knuckle", "tip"}, 0.01, {{"tip", "finger"}, {"knuckle", "finger"}});
  const auto k = knuckle_first.check(q);
  EXPECT_EQ(k.contact.toString(*model, env), "{(knuckle, table/+z), (knuckle, wall/-x)}");
  EXPECT_EQ(k.contact.contacts[0].pointLink(), model->linkIndex("tip"));  // the table touches the tip
  // The clone keeps the bodies.
  EXPECT_EQ(one_body.clone().check(q).contact, b.contact);

  const int table_top = 4;  // obstacle 0, face +z
  bool pen = false;
  EXPECT_NEAR(one_body.linkSurfaceDistance(q, knuckle, table_top, nullptr, nullptr, &pen), 0.305, 1e-6);
  Eigen::Vector3d p_robot;
  int point_link = -1;
  EXPECT_NEAR(one_body.bodySurfaceDistance(q, knuckle, table_top, &p_robot, nullptr, &pen, &point_link), 0.005, 1e-6);
  EXPECT_EQ(point_link, tip);
  EXPECT_NEAR(p_robot.z(), 0.005, 1e-6);  // on the tip
  EXPECT_FALSE(pen);
}

TEST(Collision, ABodyOfANonSensingLinkIsRefused) {
  auto model = std::make_shared<const RobotModel>(RobotModel::fromUrdfString(kFingerUrdf));
  try {
    CollisionChecker(model, tableAndWall(), {"tip"}, 0.01, {{"tip", "finger"}, {"knuckle", "finger"}});
    FAIL() << "accepted a body with a non-sensing link";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "body 'finger': link 'knuckle' is not a sensing link");
  }
}
