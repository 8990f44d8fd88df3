#include "common/core/file.hpp"
#include "common/core/object_catalog.hpp"
#include "common/core/paths.hpp"
#include "common/core/pose.hpp"
#include "common/core/result.hpp"
#include "common/core/yaml.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>

namespace {

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ece::Error& e) {
    return e.what();
  }
  return "";
}

TEST(Result, CarriesValueOrReason) {
  auto good = ece::Result<int>::ok(3);
  ASSERT_TRUE(good);
  EXPECT_EQ(*good, 3);
  EXPECT_TRUE(good.status());
  auto bad = ece::Result<int>::fail("x.y must be positive");
  EXPECT_FALSE(bad);
  EXPECT_EQ(bad.error(), "x.y must be positive");
  EXPECT_THROW((void)bad.value(), ece::Error);
  // An empty reason must not read as success.
  EXPECT_FALSE(ece::Status::fail(""));
  EXPECT_FALSE(ece::Result<int>::fail(""));
  EXPECT_TRUE(ece::Status::ok());
}

TEST(File, ReadsAndNamesTheFileOnFailure) {
  const auto dir = std::filesystem::temp_directory_path() / "ece_core_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "a.txt").string();
  std::ofstream(path) << "hello\nworld";
  auto text = ece::readFile(path);
  ASSERT_TRUE(text) << text.error();
  EXPECT_EQ(*text, "hello\nworld");
  auto missing = ece::readFile((dir / "missing.txt").string());
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().find("missing.txt: cannot read"), std::string::npos) << missing.error();
  auto directory = ece::readFile(dir.string());
  ASSERT_FALSE(directory);
  EXPECT_NE(directory.error().find("a directory"), std::string::npos) << directory.error();
  auto big = ece::readFile(path, 4);
  ASSERT_FALSE(big);
  EXPECT_NE(big.error().find("exceed the limit of 4"), std::string::npos) << big.error();
}

TEST(File, RegularFileSizeRefusesWhatIsNotAFile) {
  const auto dir = std::filesystem::temp_directory_path() / "ece_core_test_size";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "a.bin").string();
  std::ofstream(path) << "12345";
  const auto size = ece::regularFileSize(path);
  ASSERT_TRUE(size) << size.error();
  EXPECT_EQ(*size, 5u);
  EXPECT_EQ(ece::regularFileSize(dir.string()).error(), dir.string() + ": cannot read (a directory, not a file)");
  EXPECT_EQ(ece::regularFileSize(path + ".no").error(), path + ".no: cannot read (no such file)");
  EXPECT_EQ(ece::regularFileSize("/dev/null").error(), "/dev/null: cannot read (not a regular file)");
  std::filesystem::remove_all(dir);
}

TEST(Yaml, ErrorsNameTheKeyPath) {
  const YAML::Node n = ece::yaml::load("a: {b: fast, c: [1, 2], d: [1, x, 3], e: .nan}", "test.yaml");
  EXPECT_EQ(errorOf([&] { ece::yaml::number(n["a"]["b"], "a.b"); }), "a.b: expected a number, got 'fast'");
  EXPECT_EQ(errorOf([&] { ece::yaml::vector3(n["a"]["c"], "a.c"); }), "a.c: expected 3 numbers, got 2");
  EXPECT_EQ(errorOf([&] { ece::yaml::numbers(n["a"]["d"], "a.d"); }), "a.d[1]: expected a number, got 'x'");
  EXPECT_EQ(errorOf([&] { ece::yaml::number(n["a"]["e"], "a.e"); }), "a.e: expected a finite number, got '.nan'");
  EXPECT_EQ(errorOf([&] { ece::yaml::required(n["a"], "a", "z"); }), "a.z: missing");
  int i = 7;
  EXPECT_FALSE(ece::yaml::read(n["a"], "a", "absent", &i));
  EXPECT_EQ(i, 7);
  EXPECT_EQ(errorOf([&] { ece::yaml::read(n["a"], "a", "b", &i); }), "a.b: expected an integer, got 'fast'");
  EXPECT_NE(errorOf([] { ece::yaml::load("a: [1, 2", "broken.yaml"); }).find("broken.yaml"), std::string::npos);
  EXPECT_NE(errorOf([] { ece::yaml::loadFile("/nonexistent/x.yaml"); }).find("/nonexistent/x.yaml: cannot read"),
            std::string::npos);
}

TEST(Pose, RpyIsUrdfConventionAndRoundTrips) {
  // URDF: R = Rz(yaw) Ry(pitch) Rx(roll); a pure yaw of 90 deg maps x to y.
  const Eigen::Matrix3d R = ece::rotationFromRpy(Eigen::Vector3d(0, 0, M_PI / 2));
  EXPECT_TRUE((R * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  const Eigen::Vector3d rpy(0.3, -0.4, 1.2);
  const Eigen::Matrix3d R2 = ece::rotationFromRpy(rpy);
  EXPECT_TRUE(ece::rotationFromRpy(ece::rpyFromRotation(R2)).isApprox(R2, 1e-12));
  // Roll acts first: roll 90 deg then yaw 90 deg sends z to x... (Rz * Rx) z = Rz(-y) = x.
  const Eigen::Matrix3d R3 = ece::rotationFromRpy(Eigen::Vector3d(M_PI / 2, 0, M_PI / 2));
  EXPECT_TRUE((R3 * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
}

TEST(ObjectCatalog, Table61Sizes) {
  const auto ball = ece::objectTypeFromString("tennis_ball_60g");
  ASSERT_TRUE(ball);
  EXPECT_DOUBLE_EQ(ece::objectSpec(*ball).radius_m, 0.027);
  EXPECT_NEAR(ece::objectSpec(*ball).size_m(), 0.054, 1e-12);
  EXPECT_NEAR(ece::objectSpec(ece::ObjectType::kCube).size_m(), 0.045, 1e-12);
  EXPECT_NEAR(ece::objectSpec(ece::ObjectType::kCylinder).size_m(), 0.050, 1e-12);
  EXPECT_FALSE(ece::objectTypeFromString("bowling_ball"));
  // objectSpec indexes by the enum: every entry must sit at its own index.
  for (const ece::ObjectSpec& s : ece::objectCatalog()) EXPECT_EQ(&ece::objectSpec(s.type), &s) << s.name;
  EXPECT_NE(ece::objectTypeNames().find("lime_net_bag"), std::string::npos);
}

TEST(Paths, DataDirFollowsTheEnvironmentThenTheExecutable) {
  setenv("ECE_DATA_DIR", "/opt/ece/share/ece", 1);
  EXPECT_EQ(ece::dataPath("dds/local/fastdds.xml"), "/opt/ece/share/ece/dds/local/fastdds.xml");
  unsetenv("ECE_DATA_DIR");
  // This test runs from <build>/bin: its data dir is <build>/share/ece, which configure fills.
  EXPECT_TRUE(std::filesystem::exists(ece::dataPath("dds/local/fastdds.xml"))) << ece::dataDir();
}

}  // namespace
