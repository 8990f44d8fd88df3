// Every wire type: the run-time IDL codec (used by tools and the logger) and the generated
// fastddsgen classes (used by services) produce and accept the same bytes, and bad bytes
// are rejected with the field named.
#include "common/bus/bus.hpp"
#include "common/core/paths.hpp"
#include "common/idl/dynamic.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

const ece::idl::TypeRegistry& registry() {
  static auto reg = ece::idl::TypeRegistry::fromDirectory(ece::dataPath("idl"));
  return reg;
}

template <class T>
void roundTrip(std::uint64_t seed) {
  const std::string name = ece::bus::kMessageName<T>;
  const auto* type = registry().find(name);
  ASSERT_NE(type, nullptr) << name << " is not in the IDL";
  std::mt19937_64 rng(seed);
  for (int i = 0; i < 20; ++i) {
    const auto value = ece::idl::randomValue(*type, rng, 3);
    const auto bytes = ece::idl::encode(*type, value);
    T msg;
    ASSERT_EQ(ece::bus::fromCdr(bytes.data(), bytes.size(), msg), "") << name;
    const auto again = ece::bus::toCdr(msg);
    ASSERT_EQ(again, bytes) << name << ": generated class re-encodes differently";
    EXPECT_EQ(ece::idl::decode(*type, again.data(), again.size()), value) << name;
    EXPECT_EQ(ece::idl::validate(*type, bytes.data(), bytes.size()), "");
    // Every strict prefix is malformed, and both decoders say so instead of crashing.
    for (std::size_t cut : {std::size_t{3}, bytes.size() / 2, bytes.size() - 1}) {
      if (cut >= bytes.size() || cut == 0) continue;
      T broken;
      const bool typed_ok = ece::bus::fromCdr(bytes.data(), cut, broken).empty();
      const bool dyn_ok = ece::idl::validate(*type, bytes.data(), cut).empty();
      // Trailing padding-free types may still parse when the cut only removes zero-length
      // tails; the two decoders must agree with each other in any case.
      EXPECT_EQ(typed_ok, dyn_ok) << name << " cut at " << cut;
    }
  }
}

#define ECE_TEST_ROUNDTRIP(T) roundTrip<T>(std::hash<std::string>{}(#T));

TEST(WireRoundTrip, EveryMessageTypeMatchesTheGeneratedClasses){ECE_BUS_MESSAGE_TYPES(ECE_TEST_ROUNDTRIP)}

TEST(WireRoundTrip, EveryIdlStructIsAKnownMessageOrPartOfOne) {
  // Guards against a type added to idl/ but forgotten in messages.hpp's list.
  std::set<std::string> listed;
#define ECE_LIST(T) listed.insert(ece::bus::kMessageName<T>);
  ECE_BUS_MESSAGE_TYPES(ECE_LIST)
#undef ECE_LIST
  std::set<std::string> nested;
  for (const auto& n : registry().structNames()) {
    for (const auto& m : registry().find(n)->members) {
      const auto* t = m.type;
      while (t->element) t = t->element;
      nested.insert(t->name);
    }
  }
  for (const auto& n : registry().structNames()) {
    EXPECT_TRUE(listed.count(n) || nested.count(n)) << n << " is neither a listed message nor nested in one";
  }
}

TEST(WireRoundTrip, RosPointCloud2AndOurPointCloudShareTheirBytes) {
  sensor_msgs::msg::dds_::PointCloud2_ ros;
  ros.header().frame_id("camera");
  ros.header().stamp().sec(12);
  ros.height(1);
  ros.width(2);
  sensor_msgs::msg::dds_::PointField_ f;
  f.name("x");
  f.offset(0);
  f.datatype(7);
  f.count(1);
  ros.fields().push_back(f);
  ros.point_step(4);
  ros.row_step(8);
  ros.data() = {1, 2, 3, 4, 5, 6, 7, 8};
  ros.is_dense(true);
  const auto bytes = ece::bus::toCdr(ros);
  ece::msg::PointCloud ours;
  ASSERT_EQ(ece::bus::fromCdr(bytes.data(), bytes.size(), ours), "");
  EXPECT_EQ(ours.header().frame_id(), "camera");
  EXPECT_EQ(ours.width(), 2u);
  EXPECT_EQ(ours.fields().at(0).name(), "x");
  EXPECT_EQ(ece::bus::toCdr(ours), bytes);
}

TEST(WireRoundTrip, HugeSequenceLengthIsRejectedWithTheFieldNamed) {
  const auto* type = registry().find("ece::msg::Belief");
  ASSERT_NE(type, nullptr);
  // particles length = 0xFFFFFFFF right after the header
  std::vector<std::uint8_t> bytes = {0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff};
  const std::string err = ece::idl::validate(*type, bytes.data(), bytes.size());
  EXPECT_NE(err.find("particles"), std::string::npos) << err;
  EXPECT_THROW(ece::idl::decode(*type, bytes.data(), bytes.size()), ece::Error);
}

TEST(WireRoundTrip, EncodeRejectsWrongJsonNamingTheField) {
  const auto* type = registry().find("ece::msg::TaskOrder");
  ASSERT_NE(type, nullptr);
  try {
    ece::idl::encode(*type, nlohmann::json{{"count", "four"}});
    FAIL() << "accepted a string for uint32";
  } catch (const ece::Error& e) {
    EXPECT_NE(std::string(e.what()).find("count"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ece::idl::encode(*type, nlohmann::json{{"cuont", 4}}), ece::Error);
  EXPECT_THROW(ece::idl::encode(*type, nlohmann::json{{"count", -1}}), ece::Error);
  const auto* status = registry().find("ece::msg::TaskStatus");
  EXPECT_THROW(ece::idl::encode(*status, nlohmann::json{{"state", "TASK_SLEEPING"}}), ece::Error);
}

TEST(IdlEncode, MissingMembersAreZeroFloatsIncluded) {
  const auto* type = registry().find("ece::msg::GraspRequest");
  ASSERT_NE(type, nullptr);
  const auto bytes = ece::idl::encode(*type, nlohmann::json{{"object_type", "tennis_ball"}});
  ece::msg::GraspRequest req;
  ASSERT_EQ(ece::bus::fromCdr(bytes.data(), bytes.size(), req), "");
  EXPECT_EQ(req.object_type(), "tennis_ball");
  // The bug was NaN here ("alpha_deg is not finite" from the grasp planner).
  EXPECT_EQ(req.alpha_deg(), 0.0);
  EXPECT_EQ(req.beta_deg(), 0.0);
  EXPECT_EQ(req.min_probability(), 0.0);
  EXPECT_EQ(req.header().stamp().sec(), 0);
  EXPECT_EQ(req.request().client_id(), "");
  EXPECT_EQ(req.mode(), ece::msg::SelectionMode{});
  // The same bytes as a default-constructed generated message with the one field set.
  ece::msg::GraspRequest expected;
  expected.object_type("tennis_ball");
  EXPECT_EQ(ece::bus::toCdr(expected), bytes);
}

TEST(IdlEncode, ExplicitNullFloatIsNanSoEchoOutputReadsBack) {
  const auto* type = registry().find("ece::msg::GraspRequest");
  ASSERT_NE(type, nullptr);
  const auto bytes = ece::idl::encode(*type, nlohmann::json{{"alpha_deg", nullptr}});
  ece::msg::GraspRequest req;
  ASSERT_EQ(ece::bus::fromCdr(bytes.data(), bytes.size(), req), "");
  EXPECT_TRUE(std::isnan(req.alpha_deg()));
  EXPECT_EQ(req.beta_deg(), 0.0);
  // decode() prints NaN as null; that JSON encodes to the same bytes again.
  const auto again =
      ece::idl::encode(*type, nlohmann::json::parse(ece::idl::decode(*type, bytes.data(), bytes.size()).dump()));
  EXPECT_EQ(again, bytes);
}

TEST(IdlEncode, StrictModeNamesTheFirstMissingFieldWithItsPath) {
  const auto* type = registry().find("ece::msg::GraspRequest");
  ASSERT_NE(type, nullptr);
  std::mt19937_64 rng(5);
  auto full = ece::idl::randomValue(*type, rng);
  // Complete input: strict and lenient agree.
  EXPECT_EQ(ece::idl::encode(*type, full, ece::idl::EncodeMode::kStrict), ece::idl::encode(*type, full));
  auto expectMissing = [&](const nlohmann::json& value, const std::string& path) {
    try {
      ece::idl::encode(*type, value, ece::idl::EncodeMode::kStrict);
      ADD_FAILURE() << "strict encoding accepted a value without " << path;
    } catch (const ece::Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(path + ": missing", 0), 0u) << e.what();
    }
  };
  auto no_client = full;
  no_client["request"].erase("client_id");
  expectMissing(no_client, "request.client_id");
  auto no_alpha = full;
  no_alpha.erase("alpha_deg");
  expectMissing(no_alpha, "alpha_deg");
  auto no_header = full;
  no_header.erase("header");
  expectMissing(no_header, "header");
  // A null string is not a string in strict mode; a null float is NaN in both.
  auto null_string = full;
  null_string["object_type"] = nullptr;
  EXPECT_THROW(ece::idl::encode(*type, null_string, ece::idl::EncodeMode::kStrict), ece::Error);
  auto null_float = full;
  null_float["alpha_deg"] = nullptr;
  EXPECT_NO_THROW(ece::idl::encode(*type, null_float, ece::idl::EncodeMode::kStrict));

  // Paths through sequences: fields[1].name of a PointCloud.
  const auto* cloud = registry().find("ece::msg::PointCloud");
  ASSERT_NE(cloud, nullptr);
  auto c = ece::idl::randomValue(*cloud, rng, 2);
  const nlohmann::json field = {{"name", "x"}, {"offset", 0}, {"datatype", 7}, {"count", 1}};
  c["fields"] = nlohmann::json::array({field, field});
  c["fields"][1].erase("name");
  try {
    ece::idl::encode(*cloud, c, ece::idl::EncodeMode::kStrict);
    ADD_FAILURE() << "strict encoding accepted fields[1] without a name";
  } catch (const ece::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("fields[1].name: missing", 0), 0u) << e.what();
  }
  EXPECT_NO_THROW(ece::idl::encode(*cloud, c));
}

TEST(IdlEncode, LargeOctetSequenceEncodesAndWrongElementIsNamed) {
  const auto* cloud = registry().find("ece::msg::PointCloud");
  ASSERT_NE(cloud, nullptr);
  nlohmann::json value = {{"width", 1}, {"data", nlohmann::json::array()}};
  for (int i = 0; i < 1 << 20; ++i) value["data"].push_back(i & 0xff);
  const auto bytes = ece::idl::encode(*cloud, value);
  ece::msg::PointCloud msg;
  ASSERT_EQ(ece::bus::fromCdr(bytes.data(), bytes.size(), msg), "");
  ASSERT_EQ(msg.data().size(), std::size_t{1} << 20);
  EXPECT_EQ(msg.data()[1000], 1000 & 0xff);
  value["data"][777] = 256;
  try {
    ece::idl::encode(*cloud, value);
    FAIL() << "accepted 256 for an octet";
  } catch (const ece::Error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("data[777]: 256 is out of range", 0), 0u) << e.what();
  }
}

TEST(WireRoundTrip, BadEncapsulationIsRejected) {
  ece::msg::TaskOrder o;
  const std::vector<std::uint8_t> xcdr2 = {0x00, 0x07, 0x00, 0x00, 0, 0, 0, 0};
  EXPECT_NE(ece::bus::fromCdr(xcdr2.data(), xcdr2.size(), o), "");
  EXPECT_NE(ece::bus::fromCdr(xcdr2.data(), 2, o), "");
}

TEST(IdlParser, ReportsFileAndLineForUnsupportedInput) {
  ece::idl::TypeRegistry reg;
  try {
    reg.parseText("module m {\n struct S { map<string, long> x; };\n};\n", "bad.idl");
    FAIL();
  } catch (const ece::Error& e) {
    EXPECT_NE(std::string(e.what()).find("bad.idl:2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(reg.parseText("module m { struct T { Unknown u; }; };", "u.idl"), ece::Error);
}

}  // namespace
