// ece_detect as a user runs it: every bad file or flag exits 1 with the reason on stderr
// and no result on stdout, never a signal.
#include "services/perception/test/pcd_test_files.hpp"
#include "services/perception/evaluation.hpp"
#include "tests/support/child_process.hpp"

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace ece::perception {
namespace {

namespace fs = std::filesystem;

class EceDetect : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& bytes) const { return tmp_.write(name, bytes); }
  struct Run {
    int code = -1;
    std::string output;
  };
  Run run(const std::vector<std::string>& args) const {
    ece::test::ChildProcess p(ECE_DETECT_BIN, args, {}, (dir_ / "ece_detect.log").string());
    Run r;
    if (p.waitExit(std::chrono::seconds(60))) r.code = *p.exitCode();  // 128 + signal if one killed it
    r.output = p.output();
    return r;
  }
  test::TempDir tmp_{"ece_detect_test"};
  const fs::path& dir_ = tmp_.path();
};

TEST_F(EceDetect, BadFilesExitOneWithTheReason) {
  for (const test::BadPcd& bad : test::badPcdFiles()) {
    SCOPED_TRACE(bad.name);
    const std::string path = write(bad.name, bad.bytes);
    const Run r = run({path, "--json"});
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find("ece_detect: " + path + ": " + bad.error), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("\"ok\""), std::string::npos) << r.output;
  }
  for (const std::string& dir : {dir_.string(), (dir_ / "sub.pcd").string()}) {
    fs::create_directories(dir);
    const Run r = run({dir});
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find(dir + ": cannot read (a directory, not a file)"), std::string::npos) << r.output;
  }
}

TEST_F(EceDetect, BadFlagsExitOne) {
  const std::string good = write("good.pcd", test::asciiFile());
  const std::pair<std::vector<std::string>, std::string> cases[] = {
      {{good, "--up-hint", "0", "0", "0"}, "--up-hint 0 0 0: expected a finite, non-zero direction"},
      {{good, "--up-hint", "nan", "0", "1"}, "--up-hint nan 0 1: expected a finite, non-zero direction"},
      {{good, "--up-hint", "0", "inf", "1"}, "--up-hint 0 inf 1: expected a finite, non-zero direction"},
      {{good, "--overlay", (dir_ / "o.png").string()},
       "--overlay needs an organized cloud (an image); " + good + " is unorganized (3 x 1 points)"},
      {{good, "--cardinality", "many"}, "--cardinality"},
      {{good, "--cardinality", "-3"}, "--cardinality"},
      {{good, "--object-type", "teapot"}, "--object-type teapot: expected one of"},
      {{good, "--fx", "0"}, "--fx 0 --fy 525 --cx 319.5 --cy 239.5: expected finite intrinsics, focal lengths > 0"},
      {{good, "--cy", "nan"}, "expected finite intrinsics"},
      {{good, "--no-such-flag"}, "--no-such-flag"},
      {{good, "--camera-pose", "0", "0", "1", "0", "0", "0", "0"},
       "--camera-pose: expected 7 finite numbers, X Y Z and a non-zero quaternion QW QX QY QZ"},
      {{good, "--camera-pose", "0", "0", "1", "1", "0", "0", "0", "--up-hint", "0", "-1", "0"},
       "--camera-pose and --up-hint: give one"},
      {{good, "--labels-out", dir_.string()}, "--labels-out " + dir_.string() + ": cannot write the file"},
      {{}, "input is required"},
  };
  for (const auto& [args, message] : cases) {
    SCOPED_TRACE(message);
    const Run r = run(args);
    EXPECT_EQ(r.code, 1) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("\"ok\""), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "o.png"));
}

// A good organized scan: the overlay is written, then the result printed, exit 0.
TEST_F(EceDetect, OverlayOfARealScan) {
  const std::string overlay = (dir_ / "overlay.png").string();
  const Run r = run({std::string(ECE_SHARED_DIR) + "/data/pointclouds/milk_cartoon_all_small_clorox.pcd", "--up-hint",
                     "0", "1", "0", "--json", "--overlay", overlay});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"ok\": true"), std::string::npos) << r.output;
  EXPECT_GT(fs::file_size(overlay), 1000u);
}

// --labels-out: one node index per input point, in input order; on a labelled mOSD scan the
// table's points are the surface node's (0), the objects' in object nodes (>= 1).
TEST_F(EceDetect, LabelsOutGivesEveryPointItsNode) {
  const std::string scan = std::string(ECE_SHARED_DIR) + "/data/pointclouds/mosd-learn/learn0.pcd";
  const std::string labels = (dir_ / "learn0.labels").string();
  const Run r = run({scan, "--labels-out", labels});
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream f(labels);
  std::vector<int> node;
  for (int k; f >> k;) node.push_back(k);
  ASSERT_EQ(node.size(), 640u * 480u);
  const std::vector<std::uint32_t> truth = loadPcdLabels(scan);
  std::size_t table = 0, table_on_surface = 0, object = 0, object_in_node = 0;
  for (std::size_t i = 0; i < node.size(); ++i) {
    EXPECT_GE(node[i], -1);
    if (truth[i] >= 1 && truth[i] <= 9) {
      ++table;
      table_on_surface += node[i] == 0;
    } else if (truth[i] >= 20) {
      ++object;
      object_in_node += node[i] >= 1;
    }
  }
  EXPECT_GT(table_on_surface, 0.95 * double(table));
  EXPECT_GT(object_in_node, 0.8 * double(object));
}

// --camera-pose gives gravity: the milk-carton scan's sensor has y up and z backwards, so
// the default guess is not needed; with the pose that turns its table's normal up, it is
// detected as in a calibrated cell.
TEST_F(EceDetect, CameraPoseGivesGravity) {
  const Eigen::Quaterniond q =
      Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d(0.0069, 0.8222, 0.5691).normalized(), Eigen::Vector3d::UnitZ());
  const Run r = run({std::string(ECE_SHARED_DIR) + "/data/pointclouds/milk_cartoon_all_small_clorox.pcd",
                     "--camera-pose", "0", "0", "1", std::to_string(q.w()), std::to_string(q.x()),
                     std::to_string(q.y()), std::to_string(q.z()), "--json"});
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("\"ok\": true"), std::string::npos) << r.output;
  // Turned upside down, the table is a ceiling: no support, and the tool says so (exit 2).
  const Run flipped = run({std::string(ECE_SHARED_DIR) + "/data/pointclouds/milk_cartoon_all_small_clorox.pcd",
                           "--camera-pose", "0", "0", "1", std::to_string(q.x()), std::to_string(-q.w()),
                           std::to_string(q.z()), std::to_string(-q.y())});
  EXPECT_EQ(flipped.code, 2) << flipped.output;
  EXPECT_NE(flipped.output.find("no support surface"), std::string::npos) << flipped.output;
}

}  // namespace
}  // namespace ece::perception
