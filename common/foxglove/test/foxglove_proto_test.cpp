// ece_foxglove_proto: Foxglove messages as an ECE writer fills them (a scene with a cube, an
// arrow and a labelled line; a packed x/y/z/rgba point cloud; frame transforms; joint states)
// survive serialization, and the FileDescriptorSet schema data is complete and ordered: a pool
// built from it alone decodes the messages, as a Foxglove app does.
#include "common/foxglove/schema.hpp"

#include "foxglove/FrameTransforms.pb.h"
#include "foxglove/JointStates.pb.h"
#include "foxglove/PointCloud.pb.h"
#include "foxglove/SceneUpdate.pb.h"

#include <google/protobuf/descriptor.pb.h>
#include <google/protobuf/dynamic_message.h>
#include <google/protobuf/util/message_differencer.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <string>

namespace fox = ece::foxglove;
namespace pb = google::protobuf;

namespace {

void setPose(::foxglove::Pose* pose, double x, double y, double z) {
  pose->mutable_position()->set_x(x);
  pose->mutable_position()->set_y(y);
  pose->mutable_position()->set_z(z);
  pose->mutable_orientation()->set_w(1.0);  // identity: proto3 has no default of 1
}

void setColor(::foxglove::Color* c, double r, double g, double b, double a) {
  c->set_r(r);
  c->set_g(g);
  c->set_b(b);
  c->set_a(a);
}

// A scene as the ECE graph view draws it: a pile box, an approach arrow, an edge with its label.
::foxglove::SceneUpdate demoScene() {
  ::foxglove::SceneUpdate u;
  auto* del = u.add_deletions();
  del->set_type(::foxglove::SceneEntityDeletion::ALL);
  del->mutable_timestamp()->set_seconds(99);

  auto* e = u.add_entities();
  e->mutable_timestamp()->set_seconds(100);
  e->mutable_timestamp()->set_nanos(250'000'000);
  e->set_frame_id("world");
  e->set_id("ece_graph");
  e->set_frame_locked(true);
  auto* meta = e->add_metadata();
  meta->set_key("nodes");
  meta->set_value("2");

  auto* cube = e->add_cubes();
  setPose(cube->mutable_pose(), 0.5, 0.0, 0.05);
  cube->mutable_size()->set_x(0.2);
  cube->mutable_size()->set_y(0.3);
  cube->mutable_size()->set_z(0.1);
  setColor(cube->mutable_color(), 0.8, 0.5, 0.2, 0.6);

  auto* arrow = e->add_arrows();
  setPose(arrow->mutable_pose(), 0.5, 0.0, 0.4);
  arrow->mutable_pose()->mutable_orientation()->set_y(0.7071067811865476);  // +x turned to -z
  arrow->mutable_pose()->mutable_orientation()->set_w(0.7071067811865476);
  arrow->set_shaft_length(0.2);
  arrow->set_shaft_diameter(0.01);
  arrow->set_head_length(0.05);
  arrow->set_head_diameter(0.03);
  setColor(arrow->mutable_color(), 0, 1, 0, 1);

  auto* line = e->add_lines();
  line->set_type(::foxglove::LinePrimitive::LINE_LIST);
  setPose(line->mutable_pose(), 0, 0, 0);
  line->set_thickness(2.0);
  line->set_scale_invariant(true);
  for (double x : {0.0, 0.5}) {
    auto* p = line->add_points();
    p->set_x(x);
    p->set_z(0.05);
  }
  line->add_indices(0);
  line->add_indices(1);
  setColor(line->mutable_color(), 1, 1, 1, 1);

  auto* text = e->add_texts();
  setPose(text->mutable_pose(), 0.25, 0.0, 0.1);
  text->set_billboard(true);
  text->set_font_size(12.0);
  text->set_scale_invariant(true);
  setColor(text->mutable_color(), 1, 1, 1, 1);
  text->set_text("ConnectPile p=0.82");
  return u;
}

pb::FileDescriptorSet parseSet(const fox::Bytes& b) {
  pb::FileDescriptorSet set;
  EXPECT_TRUE(set.ParseFromArray(b.data(), static_cast<int>(b.size())));
  return set;
}

}  // namespace

TEST(FoxgloveProto, SceneUpdateRoundTrip) {
  const ::foxglove::SceneUpdate u = demoScene();
  std::string wire;
  ASSERT_TRUE(u.SerializeToString(&wire));
  ::foxglove::SceneUpdate back;
  ASSERT_TRUE(back.ParseFromString(wire));
  EXPECT_TRUE(pb::util::MessageDifferencer::Equals(u, back)) << back.DebugString();

  ASSERT_EQ(back.entities_size(), 1);
  const auto& e = back.entities(0);
  EXPECT_EQ(e.id(), "ece_graph");
  EXPECT_EQ(e.timestamp().nanos(), 250'000'000);
  ASSERT_EQ(e.cubes_size(), 1);
  EXPECT_DOUBLE_EQ(e.cubes(0).size().y(), 0.3);
  ASSERT_EQ(e.arrows_size(), 1);
  EXPECT_DOUBLE_EQ(e.arrows(0).head_diameter(), 0.03);
  ASSERT_EQ(e.lines_size(), 1);
  EXPECT_EQ(e.lines(0).type(), ::foxglove::LinePrimitive::LINE_LIST);
  EXPECT_EQ(e.lines(0).points_size(), 2);
  EXPECT_EQ(e.lines(0).indices(1), 1u);
  ASSERT_EQ(e.texts_size(), 1);
  EXPECT_EQ(e.texts(0).text(), "ConnectPile p=0.82");
  EXPECT_EQ(back.deletions(0).type(), ::foxglove::SceneEntityDeletion::ALL);
}

TEST(FoxgloveProto, PointCloudWithPackedXyzRgba) {
  // 16 bytes a point: x, y, z float32, then rgba as one uint32 (r in the lowest byte).
  struct Point {
    float x, y, z;
    std::uint32_t rgba;
  };
  static_assert(sizeof(Point) == 16);
  const std::array<Point, 3> points{{{0.1f, 0.2f, 0.3f, 0xff0000ffu}, {1.f, 2.f, 3.f, 0x80ff00ffu}, {-1.f, 0.f, 0.5f, 0u}}};

  ::foxglove::PointCloud pc;
  pc.mutable_timestamp()->set_seconds(5);
  pc.set_frame_id("camera");
  setPose(pc.mutable_pose(), 0, 0, 0);
  pc.set_point_stride(sizeof(Point));
  const std::array<std::pair<const char*, ::foxglove::PackedElementField::NumericType>, 4> layout{{
      {"x", ::foxglove::PackedElementField::FLOAT32},
      {"y", ::foxglove::PackedElementField::FLOAT32},
      {"z", ::foxglove::PackedElementField::FLOAT32},
      {"rgba", ::foxglove::PackedElementField::UINT32},
  }};
  for (std::size_t i = 0; i < layout.size(); ++i) {
    auto* f = pc.add_fields();
    f->set_name(layout[i].first);
    f->set_offset(static_cast<std::uint32_t>(4 * i));
    f->set_type(layout[i].second);
  }
  std::string data(points.size() * sizeof(Point), '\0');
  std::memcpy(data.data(), points.data(), data.size());
  pc.set_data(data);

  ::foxglove::PointCloud back;
  ASSERT_TRUE(back.ParseFromString(pc.SerializeAsString()));
  EXPECT_TRUE(pb::util::MessageDifferencer::Equals(pc, back));
  ASSERT_EQ(back.fields_size(), 4);
  EXPECT_EQ(back.fields(3).name(), "rgba");
  EXPECT_EQ(back.fields(3).offset(), 12u);
  EXPECT_EQ(back.fields(3).type(), ::foxglove::PackedElementField::UINT32);
  ASSERT_EQ(back.data().size(), 3 * back.point_stride());
  Point p1{};
  std::memcpy(&p1, back.data().data() + back.point_stride(), sizeof p1);
  EXPECT_FLOAT_EQ(p1.y, 2.f);
  EXPECT_EQ(p1.rgba, 0x80ff00ffu);
}

TEST(FoxgloveProto, FrameTransformsAndJointStatesRoundTrip) {
  ::foxglove::FrameTransforms tfs;
  for (const char* link : {"base_link", "link1"}) {
    auto* t = tfs.add_transforms();
    t->mutable_timestamp()->set_seconds(7);
    t->set_parent_frame_id(std::string(link) == "base_link" ? "world" : "base_link");
    t->set_child_frame_id(link);
    t->mutable_translation()->set_z(0.333);
    t->mutable_rotation()->set_w(1.0);
  }
  ::foxglove::FrameTransforms tfs_back;
  ASSERT_TRUE(tfs_back.ParseFromString(tfs.SerializeAsString()));
  EXPECT_TRUE(pb::util::MessageDifferencer::Equals(tfs, tfs_back));
  EXPECT_EQ(tfs_back.transforms(1).child_frame_id(), "link1");

  // proto3 optional: a joint that reports only its position keeps velocity "not reported",
  // and a reported 0 is told apart from an absent value.
  ::foxglove::JointStates js;
  js.mutable_timestamp()->set_seconds(7);
  auto* j = js.add_joints();
  j->set_name("panda_joint1");
  j->set_position(0.0);
  ::foxglove::JointStates js_back;
  ASSERT_TRUE(js_back.ParseFromString(js.SerializeAsString()));
  ASSERT_EQ(js_back.joints_size(), 1);
  EXPECT_TRUE(js_back.joints(0).has_position());
  EXPECT_EQ(js_back.joints(0).position(), 0.0);
  EXPECT_FALSE(js_back.joints(0).has_velocity());
  EXPECT_FALSE(js_back.joints(0).has_effort());
}

TEST(FoxgloveSchema, FileDescriptorSetHoldsEveryImportBeforeItsImporter) {
  const pb::FileDescriptorSet set = parseSet(fox::fileDescriptorSet(::foxglove::SceneUpdate::descriptor()));
  std::map<std::string, int> position;
  for (int i = 0; i < set.file_size(); ++i) {
    EXPECT_TRUE(position.emplace(set.file(i).name(), i).second) << set.file(i).name() << " appears twice";
  }
  for (const char* f : {"foxglove/SceneUpdate.proto", "foxglove/SceneEntity.proto", "foxglove/SceneEntityDeletion.proto",
                        "foxglove/ArrowPrimitive.proto", "foxglove/CubePrimitive.proto", "foxglove/LinePrimitive.proto",
                        "foxglove/TextPrimitive.proto", "foxglove/ModelPrimitive.proto", "foxglove/Pose.proto",
                        "foxglove/Vector3.proto", "foxglove/Quaternion.proto", "foxglove/Color.proto",
                        "foxglove/Point3.proto", "foxglove/KeyValuePair.proto", "google/protobuf/timestamp.proto",
                        "google/protobuf/duration.proto"}) {
    EXPECT_TRUE(position.count(f)) << f << " is missing";
  }
  EXPECT_EQ(set.file(set.file_size() - 1).name(), "foxglove/SceneUpdate.proto") << "the message's own file comes last";
  EXPECT_FALSE(position.count("foxglove/PointCloud.proto")) << "only what SceneUpdate imports";
  for (int i = 0; i < set.file_size(); ++i) {
    for (const auto& dep : set.file(i).dependency()) {
      ASSERT_TRUE(position.count(dep)) << set.file(i).name() << " imports " << dep << ", which is not in the set";
      EXPECT_LT(position[dep], i) << set.file(i).name() << " comes before its import " << dep;
    }
  }
  EXPECT_EQ(set.file(position["foxglove/SceneUpdate.proto"]).package(), "foxglove");
  EXPECT_EQ(set.file(position["foxglove/SceneUpdate.proto"]).syntax(), "proto3");
}

TEST(FoxgloveSchema, PoolFromTheSchemaDataAloneDecodesTheMessage) {
  const pb::FileDescriptorSet set = parseSet(fox::fileDescriptorSet(::foxglove::SceneUpdate::descriptor()));
  pb::DescriptorPool pool;  // empty: knows nothing but what the schema data brings
  for (const auto& file : set.file()) ASSERT_NE(pool.BuildFile(file), nullptr) << file.name();
  const pb::Descriptor* d = pool.FindMessageTypeByName("foxglove.SceneUpdate");
  ASSERT_NE(d, nullptr);
  EXPECT_NE(pool.FindEnumTypeByName("foxglove.LinePrimitive.Type"), nullptr);

  pb::DynamicMessageFactory factory(&pool);
  std::unique_ptr<pb::Message> m(factory.GetPrototype(d)->New());
  ASSERT_TRUE(m->ParseFromString(demoScene().SerializeAsString()));
  // Read the label back through reflection, as a generic viewer does.
  const pb::Reflection* r = m->GetReflection();
  const pb::Message& entity = r->GetRepeatedMessage(*m, d->FindFieldByName("entities"), 0);
  const pb::Descriptor* ed = entity.GetDescriptor();
  const pb::Message& text = entity.GetReflection()->GetRepeatedMessage(entity, ed->FindFieldByName("texts"), 0);
  EXPECT_EQ(text.GetReflection()->GetString(text, text.GetDescriptor()->FindFieldByName("text")), "ConnectPile p=0.82");
  EXPECT_EQ(m->SerializeAsString(), demoScene().SerializeAsString()) << "decoded and re-encoded without loss";
}

TEST(FoxgloveSchema, ByNameIsTheSameAndStable) {
  const fox::Bytes a = fox::fileDescriptorSet(::foxglove::PointCloud::descriptor());
  EXPECT_EQ(a, fox::fileDescriptorSet(::foxglove::PointCloud::descriptor()));
  const ece::Result<fox::Bytes> b = fox::fileDescriptorSet("foxglove.PointCloud");
  ASSERT_TRUE(b) << b.error();
  EXPECT_EQ(*b, a);

  // A message that this program names nowhere is still found: compiledFiles() links it.
  const ece::Result<fox::Bytes> m = fox::fileDescriptorSet("foxglove.ModelPrimitive");
  ASSERT_TRUE(m) << m.error();
  EXPECT_EQ(parseSet(*m).file(parseSet(*m).file_size() - 1).name(), "foxglove/ModelPrimitive.proto");
}

TEST(FoxgloveSchema, UnknownNameFailsNamingIt) {
  const ece::Result<fox::Bytes> r = fox::fileDescriptorSet("foxglove.PosesInFrame");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().find("'foxglove.PosesInFrame'"), std::string::npos) << r.error();
  EXPECT_FALSE(fox::fileDescriptorSet(""));
  EXPECT_THROW((void)fox::fileDescriptorSet(static_cast<const pb::Descriptor*>(nullptr)), ece::Error);
}

TEST(FoxgloveSchema, CompiledFilesFollowFoxglovesOneMessageAFileConvention) {
  const auto& files = fox::compiledFiles();
  std::set<std::string> messages;
  for (const pb::FileDescriptor* f : files) {
    ASSERT_EQ(f->message_type_count(), 1) << f->name();
    const std::string name = f->message_type(0)->name();
    EXPECT_EQ(f->name(), "foxglove/" + name + ".proto");
    EXPECT_EQ(f->package(), "foxglove") << f->name();
    messages.insert(name);
  }
  EXPECT_TRUE(std::is_sorted(files.begin(), files.end(),
                             [](const auto* a, const auto* b) { return a->name() < b->name(); }));
  for (const char* m : {"SceneUpdate", "SceneEntity", "SceneEntityDeletion", "ArrowPrimitive", "CubePrimitive",
                        "SpherePrimitive", "CylinderPrimitive", "LinePrimitive", "TextPrimitive",
                        "TriangleListPrimitive", "ModelPrimitive", "KeyValuePair", "Color", "Point3", "Pose",
                        "Vector3", "Quaternion", "PointCloud", "PackedElementField", "FrameTransform",
                        "FrameTransforms", "JointState", "JointStates"}) {
    EXPECT_TRUE(messages.count(m)) << "foxglove." << m << " is not compiled";
  }
}
