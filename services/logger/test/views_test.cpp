// The logger's Foxglove views: each source topic's CDR sample becomes the Foxglove message
// Foxglove would draw (graph boxes where the graph has them, the cloud's points, the robot's
// frames from the base placement, particles at the TCP coloured by node), bad samples give an
// error naming the topic, and the Recorder writes view channels as protobuf with a protobuf
// schema that holds the message.
#include "services/logger/views.hpp"
#include "common/bus/cdr.hpp"
#include "common/bus/topics.hpp"
#include "common/convert/convert.hpp"
#include "common/convert/planning.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/mcap/mcap.hpp"
#include "foxglove/FrameTransforms.pb.h"
#include "foxglove/JointStates.pb.h"
#include "foxglove/PointCloud.pb.h"
#include "foxglove/SceneUpdate.pb.h"

#include <google/protobuf/descriptor.pb.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

namespace {

namespace bus = ece::bus;
using ece::logger::View;
using ece::logger::ViewMaker;
using ece::logger::ViewOptions;

ece::robot::RobotSetup panda() {
  YAML::Node n = YAML::Load("{urdf: " + std::string(ECE_SHARED_DIR) +
                            "/data/robots/panda/panda_arm_hand.urdf, base_xyz: [0, -0.45, 0], tcp_link: panda_hand, "
                            "tcp_xyz: [0, 0, 0.1034], tcp_rpy: [0, -1.5707963267948966, 0]}");
  return ece::robot::loadRobotSetup(n, "").value();
}

ViewOptions withRobot() {
  ViewOptions o;
  o.robot = panda();
  o.frames["camera"] = Eigen::Isometry3d(Eigen::Translation3d(0.05, -0.08, 1.15));
  return o;
}

template <class M>
std::vector<std::uint8_t> cdr(const M& msg) {
  return bus::toCdr(msg);
}

const View* find(const std::vector<View>& views, const std::string& topic) {
  for (const auto& v : views)
    if (v.topic == topic) return &v;
  return nullptr;
}

TEST(LoggerViews, ChannelsAreProtobufWithTheirMessagesFileDescriptorSet) {
  EXPECT_EQ(ViewMaker(ViewOptions{}).channels().size(), 3u);  // no robot: no tf, belief, policy
  const auto channels = ViewMaker(withRobot()).channels();
  ASSERT_EQ(channels.size(), 6u);
  for (const auto& c : channels) {
    google::protobuf::FileDescriptorSet set;
    ASSERT_TRUE(set.ParseFromArray(c.schema.data(), static_cast<int>(c.schema.size()))) << c.topic;
    // The last file defines the message (files come after their imports).
    const auto& last = set.file(set.file_size() - 1);
    bool defines = false;
    for (const auto& m : last.message_type()) defines |= last.package() + "." + m.name() == c.schema_name;
    EXPECT_TRUE(defines) << c.topic << ": " << c.schema_name;
    const auto info = c.topicInfo();
    EXPECT_EQ(info.type, c.schema_name);
    EXPECT_EQ(info.topic.rfind("foxglove/", 0), 0u);
  }
}

TEST(LoggerViews, GraphBecomesASceneWithOneBoxPerNode) {
  ece::EceGraph g;
  g.frame_id = "world";
  g.stamp_ns = 2'000'000'000;
  for (int i = 0; i < 3; ++i) {
    ece::EceNode n;
    n.id = "surface_" + std::to_string(i);
    n.kind = ece::EcKind::kSurface;
    n.hand_region.X_WB.translation() = Eigen::Vector3d(0.1 * i, 0, 0);
    n.hand_region.half_extents_m = Eigen::Vector3d(0.05, 0.05, 0.05);
    g.nodes.push_back(n);
  }
  g.edges = {{0, 1}, {1, 2}};
  const auto bytes = cdr(ece::convert::toMsg(g));
  ViewMaker views(ViewOptions{});
  ASSERT_TRUE(views.hasView("ece/ece_graph"));
  auto v = views.make("ece/ece_graph", "ece::msg::EceGraph", bytes.data(), bytes.size(), 5);
  ASSERT_TRUE(v) << v.error();
  ASSERT_EQ(v->size(), 1u);
  foxglove::SceneUpdate scene;
  ASSERT_TRUE(scene.ParseFromString((*v)[0].data));
  ASSERT_EQ(scene.entities_size(), 1);
  EXPECT_EQ(scene.entities(0).cubes_size(), 3);
  EXPECT_DOUBLE_EQ(scene.entities(0).cubes(2).pose().position().x(), 0.2);
  EXPECT_EQ(scene.entities(0).timestamp().seconds(), 2);
}

TEST(LoggerViews, CloudKeepsItsPointsAndFrame) {
  ece::PointCloud c;
  c.frame_id = "camera";
  c.stamp_ns = 3'000'000'007;
  c.points = {{0.1f, 0.2f, 0.3f}, {1.0f, 2.0f, 3.0f}};
  c.width = 2;
  c.height = 1;
  ece::msg::PointCloud msg = ece::convert::toMsg(ece::encodePointCloud2(c));
  const auto bytes = cdr(msg);
  auto v = ViewMaker(ViewOptions{}).make("ece/points", "ece::msg::PointCloud", bytes.data(), bytes.size(), 1);
  ASSERT_TRUE(v) << v.error();
  foxglove::PointCloud out;
  ASSERT_TRUE(out.ParseFromString(find(*v, "foxglove/points")->data));
  EXPECT_EQ(out.frame_id(), "camera");
  EXPECT_EQ(out.timestamp().nanos(), 7);
  ASSERT_EQ(out.data().size(), 2u * out.point_stride());
  float xyz[3];
  std::memcpy(xyz, out.data().data() + out.point_stride(), 12);
  EXPECT_FLOAT_EQ(xyz[2], 3.0f);
}

TEST(LoggerViews, JointStatesGiveJointsAndFramesFromTheBasePlacement) {
  const ViewOptions o = withRobot();
  const auto& model = o.robot->model;
  ece::msg::JointState js;
  js.header().stamp().sec(10);
  js.name(model.jointNames());
  Eigen::VectorXd q = Eigen::VectorXd::Constant(model.dof(), 0.02);
  js.position(std::vector<double>(q.data(), q.data() + q.size()));
  js.name().push_back("some_other_joint");  // a joint the model lacks is ignored
  js.position().push_back(1.0);
  const auto bytes = cdr(js);
  auto v = ViewMaker(o).make("ece/joint_states", "ece::msg::JointState", bytes.data(), bytes.size(), 1);
  ASSERT_TRUE(v) << v.error();
  foxglove::JointStates joints;
  ASSERT_TRUE(joints.ParseFromString(find(*v, "foxglove/joint_states")->data));
  EXPECT_EQ(joints.joints_size(), model.dof() + 1);
  EXPECT_EQ(joints.timestamp().seconds(), 10);
  foxglove::FrameTransforms tf;
  ASSERT_TRUE(tf.ParseFromString(find(*v, "foxglove/tf")->data));
  // world -> root at the base placement, one per joint, and world -> camera.
  ASSERT_EQ(tf.transforms_size(), 1 + static_cast<int>(model.joints().size()) + 1);
  EXPECT_EQ(tf.transforms(0).parent_frame_id(), "world");
  EXPECT_DOUBLE_EQ(tf.transforms(0).translation().y(), -0.45);
  const auto& cam = tf.transforms(tf.transforms_size() - 1);
  EXPECT_EQ(cam.child_frame_id(), "camera");
  EXPECT_DOUBLE_EQ(cam.translation().z(), 1.15);
}

TEST(LoggerViews, JointStatesWithoutOneOfTheRobotsJointsNameIt) {
  const ViewOptions o = withRobot();
  ece::msg::JointState js;
  std::vector<std::string> names = o.robot->model.jointNames();
  const std::string missing = names[2];
  names.erase(names.begin() + 2);
  js.name(names);
  js.position(std::vector<double>(names.size(), 0.0));
  const auto bytes = cdr(js);
  auto v = ViewMaker(o).make("ece/joint_states", "ece::msg::JointState", bytes.data(), bytes.size(), 1);
  ASSERT_FALSE(v);
  EXPECT_NE(v.error().find("ece/joint_states: no position for joint '" + missing + "'"), std::string::npos)
      << v.error();
}

TEST(LoggerViews, PolicyParticlesAreTcpPointsColouredByNode) {
  const ViewOptions o = withRobot();
  const auto& r = *o.robot;
  ece::msg::Policy policy;
  policy.joint_names(r.model.jointNames());
  std::vector<Eigen::VectorXd> qs;
  for (int node = 0; node < 2; ++node) {
    ece::msg::PolicyNode n;
    n.id(static_cast<std::uint32_t>(node));
    for (int p = 0; p < 3; ++p) {
      Eigen::VectorXd q = Eigen::VectorXd::Constant(r.model.dof(), 0.1 * node + 0.01 * p);
      qs.push_back(q);
      n.belief().particles().push_back(ece::convert::toConfigurationMsg(q));
    }
    policy.nodes().push_back(n);
  }
  const auto bytes = cdr(policy);
  ViewMaker views(o);
  ASSERT_TRUE(views.hasView("ece/policy"));
  auto v = views.make("ece/policy", "ece::msg::Policy", bytes.data(), bytes.size(), 1);
  ASSERT_TRUE(v) << v.error();
  foxglove::PointCloud c;
  ASSERT_TRUE(c.ParseFromString(find(*v, "foxglove/policy")->data));
  ASSERT_EQ(c.data().size(), 6u * c.point_stride());
  for (std::size_t i = 0; i < 6; ++i) {
    float xyz[3];
    std::memcpy(xyz, c.data().data() + i * c.point_stride(), 12);
    EXPECT_NEAR(xyz[0], r.tcpPose(qs[i]).translation().x(), 1e-6);
  }
  // Node 0's points and node 1's have different colours (byte 12 = red).
  EXPECT_NE(c.data()[12], c.data()[3 * c.point_stride() + 12]);
  // Without a robot, no belief or policy view.
  EXPECT_FALSE(ViewMaker(ViewOptions{}).hasView("ece/policy"));
}

TEST(LoggerViews, BadSamplesAreErrorsNamingTheTopic) {
  ViewMaker views(withRobot());
  const std::vector<std::uint8_t> junk{0, 1, 0, 0, 0xff, 0xff, 0xff, 0x7f};
  auto v = views.make("ece/ece_graph", "ece::msg::EceGraph", junk.data(), junk.size(), 1);
  ASSERT_FALSE(v);
  EXPECT_EQ(v.error().rfind("ece/ece_graph: malformed CDR", 0), 0u) << v.error();
  auto w = views.make("ece/points", "ece::msg::Heartbeat", junk.data(), junk.size(), 1);
  ASSERT_FALSE(w);
  EXPECT_NE(w.error().find("its view needs 'ece::msg::PointCloud'"), std::string::npos) << w.error();
  // A particle with the wrong number of joints.
  ece::msg::Belief b;
  b.particles().push_back(ece::convert::toConfigurationMsg(Eigen::VectorXd::Zero(3)));
  const auto bytes = cdr(b);
  auto x = views.make("ece/belief", "ece::msg::Belief", bytes.data(), bytes.size(), 1);
  ASSERT_FALSE(x);
  EXPECT_NE(x.error().find("ece/belief: particle"), std::string::npos) << x.error();
  // A topic without a view gives nothing.
  auto none = views.make("ece/heartbeat", "ece::msg::Heartbeat", junk.data(), junk.size(), 1);
  ASSERT_TRUE(none);
  EXPECT_TRUE(none->empty());
}

TEST(LoggerViews, TheRecorderWritesViewChannelsAsProtobuf) {
  const std::string dir = (std::filesystem::temp_directory_path() / "ece_logger_views_test").string();
  std::filesystem::remove_all(dir);
  ece::logger::RecorderOptions ro;
  ro.output_dir = dir;
  std::string path;
  {
    ece::logger::Recorder rec(ro, nullptr);
    ASSERT_TRUE(rec.start(1'000'000'000));
    const auto scene = ViewMaker(ViewOptions{}).channels()[0];
    ASSERT_TRUE(rec.addTopic(scene.topicInfo(), scene.schema));
    foxglove::SceneUpdate s;
    s.add_entities()->set_id("x");
    const std::string data = s.SerializeAsString();
    ASSERT_TRUE(rec.write({scene.topic, scene.schema_name, reinterpret_cast<const std::uint8_t*>(data.data()),
                           data.size(), 0, 2'000'000'000}));
    // The same topic as a DDS topic (no protobuf schema) is refused.
    const auto refused = rec.addTopic({scene.topic, scene.schema_name, "", false});
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error(), "foxglove/ece_graph: is a view channel, not also a DDS topic");
    path = rec.currentPath();
    ASSERT_TRUE(rec.close());
  }
  auto reader = ece::mcap::Reader::open(path);
  ASSERT_TRUE(reader) << reader.error();
  ASSERT_EQ(reader->channels().size(), 1u);
  const auto& ch = reader->channels().begin()->second;
  EXPECT_EQ(ch.message_encoding, "protobuf");
  const auto& schema = reader->schemas().at(ch.schema_id);
  EXPECT_EQ(schema.encoding, "protobuf");
  EXPECT_EQ(schema.name, "foxglove.SceneUpdate");
  EXPECT_EQ(schema.data, ViewMaker(ViewOptions{}).channels()[0].schema);
  std::vector<ece::mcap::Message> messages;
  ASSERT_TRUE(
      reader->forEachMessage([&](const ece::mcap::Channel&, const ece::mcap::Message& m) { messages.push_back(m); }));
  ASSERT_EQ(messages.size(), 1u);
  foxglove::SceneUpdate back;
  ASSERT_TRUE(back.ParseFromArray(messages[0].data.data(), static_cast<int>(messages[0].data.size())));
  EXPECT_EQ(back.entities(0).id(), "x");
  std::filesystem::remove_all(dir);
}

}  // namespace
