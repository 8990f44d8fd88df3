// ece_detect as a user runs it: every bad file or flag exits 1 with the reason on stderr
// and no result on stdout, never a signal.
#include "services/perception/test/pcd_test_files.hpp"
#include "tests/support/child_process.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace ece::perception {
namespace {

namespace fs = std::filesystem;

class EceDetect : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("ece_detect_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }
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
  fs::path dir_;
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

}  // namespace
}  // namespace ece::perception
