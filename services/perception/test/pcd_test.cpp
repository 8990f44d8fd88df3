// PCD files: every bad file a user has tried is refused with an error naming the file and
// the problem, before PCL allocates anything; good files (and the real scans) load as before.
#include "services/perception/detector.hpp"
#include "services/perception/evaluation.hpp"
#include "services/perception/pcd_header.hpp"
#include "services/perception/test/pcd_test_files.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <unistd.h>

namespace ece::perception {
namespace {

namespace fs = std::filesystem;
using test::PcdHeaderText;

class PcdFiles : public ::testing::Test {
 protected:
  std::string write(const std::string& name, const std::string& bytes) const { return tmp_.write(name, bytes); }
  // loadPcd's error, "" when it loaded.
  static std::string loadError(const std::string& path) {
    try {
      loadPcd(path);
    } catch (const ece::Error& e) {
      return e.what();
    }
    return "";
  }
  test::TempDir tmp_{"ece_pcd_test"};
  const fs::path& dir_ = tmp_.path();
};

TEST_F(PcdFiles, BadFilesAreRefusedWithTheirReason) {
  for (const test::BadPcd& bad : test::badPcdFiles()) {
    SCOPED_TRACE(bad.name);
    const std::string path = write(bad.name, bad.bytes);
    EXPECT_EQ(loadError(path), path + ": " + bad.error);
    const Result<ece::PointCloud> r = parsePcd(bad.bytes);
    EXPECT_FALSE(r);
    EXPECT_EQ(r.error(), bad.error);
  }
}

TEST_F(PcdFiles, DirectoryAndMissingFileSaySo) {
  EXPECT_EQ(loadError(dir_.string()), dir_.string() + ": cannot read (a directory, not a file)");
  const std::string missing = (dir_ / "missing.pcd").string();
  EXPECT_EQ(loadError(missing), missing + ": cannot read (no such file)");
  EXPECT_THROW(loadPcd("/nonexistent.pcd"), std::runtime_error);  // what callers catch
}

// No allocation proportional to the claim: refused in well under 10 ms (200 ms here, as a
// sanity bound on a loaded machine); it took PCL 21 s and 11.8 GB.
TEST_F(PcdFiles, HugeClaimIsRefusedAtOnce) {
  PcdHeaderText h;
  h.width = h.points = "1000000000";
  h.data = "binary";
  const std::string path = write("learn0.pcd", h.text() + std::string(1200, '\0'));
  const auto t0 = std::chrono::steady_clock::now();
  const std::string error = loadError(path);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(error, path + ": header claims 1000000000 points, the limit is 50000000");
  EXPECT_LT(ms, 200.0);
  std::cout << "huge header refused in " << ms << " ms\n";
  // The limit is the point-cloud messages' (DecodeLimits::max_points): one more is refused.
  h.width = h.points = std::to_string(DecodeLimits{}.max_points + 1);
  EXPECT_EQ(parsePcd(h.text()).error(), "header claims 50000001 points, the limit is 50000000");
}

TEST_F(PcdFiles, AsciiBinaryAndCompressedGiveTheSamePoints) {
  for (const std::string& bytes : {test::asciiFile(), test::binaryFile(), test::compressedFile()}) {
    const ece::PointCloud c = loadPcd(write("good.pcd", bytes));
    EXPECT_EQ(c.width, 3u);
    EXPECT_EQ(c.height, 1u);
    EXPECT_EQ(c.frame_id, "sensor");
    ASSERT_EQ(c.points.size(), 3u);
    for (std::size_t i = 0; i < 3; ++i)
      EXPECT_EQ(c.points[i], Eigen::Vector3f(test::kThreePoints[3 * i], test::kThreePoints[3 * i + 1],
                                             test::kThreePoints[3 * i + 2]));
  }
}

TEST_F(PcdFiles, FieldsBesideXyzDoublesNanAndCrlf) {
  // The mOSD layout (label x y z rgba), binary, organized 2 x 1 ... x at offset 4.
  PcdHeaderText h;
  h.fields = "label x y z rgba";
  h.size = "4 4 4 4 4";
  h.type = "U F F F U";
  h.count = "1 1 1 1 1";
  h.width = "2";
  h.height = "1";
  h.points = "2";
  h.data = "binary";
  std::string body;
  for (int i = 0; i < 2; ++i) {
    test::append(body, std::uint32_t(7));
    for (float v : {1.f + i, 2.f, 3.f}) test::append(body, v);
    test::append(body, std::uint32_t(0xff00ff00));
  }
  ece::PointCloud c = loadPcd(write("labels.pcd", h.text() + body));
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[1], Eigen::Vector3f(2, 2, 3));
  // Double coordinates, an extra field with COUNT 2, nan, CRLF line ends, an organized 2 x 2.
  h = PcdHeaderText{};
  h.fields = "x y z normal";
  h.size = "8 8 8 4";
  h.type = "F F F F";
  h.count = "1 1 1 2";
  h.width = "2";
  h.height = "2";
  h.points = "4";
  std::string text = h.text() + "1.5 -2 3e-1 0 0\n+4 5 6 nan 1\nnan 0 0 1 1\n1 1 inf 0 0\n";
  for (std::size_t p = text.find('\n'); p != std::string::npos; p = text.find('\n', p + 2)) text.insert(p, "\r");
  c = loadPcd(write("doubles.pcd", text));
  EXPECT_EQ(c.width, 2u);
  EXPECT_EQ(c.height, 2u);
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_EQ(c.points[0], Eigen::Vector3f(1.5f, -2, 0.3f));
  EXPECT_EQ(c.points[1], Eigen::Vector3f(4, 5, 6));
  EXPECT_FALSE(c.points[2].allFinite());
  EXPECT_FALSE(c.points[3].array().isFinite().any());  // one non-finite coordinate: the point is NaN
  // A row with COUNT 2's values short by one names the expected number.
  h.width = "1";
  h.height = "1";
  h.points = "1";
  EXPECT_EQ(parsePcd(h.text() + "1.0 2.0 3.0 4.0\n").error(), "line 12: 4 values, FIELDS with COUNT gives 5");
  // No points is a valid (empty) file: the detector reports the empty cloud.
  h = PcdHeaderText{};
  h.width = h.points = "0";
  const Result<ece::PointCloud> empty = parsePcd(h.text());
  ASSERT_TRUE(empty) << empty.error();
  EXPECT_EQ(empty->size(), 0u);
  EXPECT_EQ(parsePcd(h.text() + "1 2 3\n").error(), "line 12: more rows than POINTS (0)");
}

TEST_F(PcdFiles, HeaderErrors) {
  PcdHeaderText h;
  h.points = "-3";
  EXPECT_EQ(parsePcd(h.text()).error(), "POINTS: '-3' is not a number of points");
  h = PcdHeaderText{};
  h.count = "1 0 1";
  EXPECT_EQ(parsePcd(h.text()).error(), "COUNT: '0' of field y is not a count >= 1");
  h = PcdHeaderText{};
  h.count = "3 1 1";
  EXPECT_EQ(parsePcd(h.text()).error(), "field x: COUNT 3, expected 1");
  h = PcdHeaderText{};
  h.fields = "x y z x";
  EXPECT_EQ(parsePcd(h.text()).error(), "FIELDS: 'x' twice");
  h = PcdHeaderText{};
  h.type = "F F Float";
  EXPECT_EQ(parsePcd(h.text()).error(), "TYPE: 'Float' of field z is not F, U, I or B");
  std::string text = PcdHeaderText{}.text();
  text.replace(text.find("VIEWPOINT 0 0 0 1 0 0 0"), 23, "VIEWPOINT 0 0 0");
  EXPECT_EQ(parsePcd(text).error(), "VIEWPOINT: expected 7 numbers (tx ty tz qw qx qy qz), got 3");
  text = PcdHeaderText{}.text();
  text.insert(text.find("WIDTH"), "  \n");
  EXPECT_EQ(parsePcd(text + "1 2 3\n").error(), "line 7: a line of only spaces in the header");
  text = PcdHeaderText{}.text();
  text.insert(text.find("WIDTH"), "HEIGHT 1\n");
  EXPECT_EQ(parsePcd(text).error(), "line 7: expected WIDTH, found 'HEIGHT'");
  // Integer fields are range-checked in ascii rows.
  h = PcdHeaderText{};
  h.fields = "x y z label";
  h.size = "4 4 4 1";
  h.type = "F F F U";
  h.count = "1 1 1 1";
  h.width = h.points = "1";
  EXPECT_TRUE(parsePcd(h.text() + "1 2 3 255\n"));
  EXPECT_EQ(parsePcd(h.text() + "1 2 3 256\n").error(), "line 12: field label: '256' is not a 1-byte unsigned integer");
  EXPECT_EQ(parsePcd(h.text() + "1 2 1e39 0\n").error(), "line 12: field z: '1e39' is not a 4-byte float");
}

// loadPcdLabels reads the label field through the same checks (ascii and binary).
TEST_F(PcdFiles, LabelsGoThroughTheSameChecks) {
  PcdHeaderText h;
  h.fields = "label x y z";
  h.size = "2 4 4 4";
  h.type = "U F F F";
  h.count = "1 1 1 1";
  h.width = h.points = "2";
  EXPECT_EQ(loadPcdLabels(write("labels.pcd", h.text() + "7 1 2 3\n65535 4 5 6\n")),
            (std::vector<std::uint32_t>{7, 65535}));
  h.data = "binary";
  std::string body;
  for (std::uint16_t l : {3, 9}) {
    test::append(body, l);
    for (float v : {1.f, 2.f, 3.f}) test::append(body, v);
  }
  EXPECT_EQ(loadPcdLabels(write("labels.pcd", h.text() + body)), (std::vector<std::uint32_t>{3, 9}));
  EXPECT_TRUE(loadPcdLabels(write("plain.pcd", test::binaryFile())).empty());
  h.type = "I F F F";
  std::string path = write("signed.pcd", h.text() + body);
  EXPECT_EQ(loadPcd(path).size(), 2u);  // the cloud needs no label
  try {
    loadPcdLabels(path);
    ADD_FAILURE() << "a signed label field was read";
  } catch (const ece::Error& e) {
    EXPECT_EQ(std::string(e.what()), path + ": field label: expected TYPE U, SIZE 1, 2 or 4, COUNT 1");
  }
  path = write("text.pcd", "hello\n");
  EXPECT_THROW(loadPcdLabels(path), ece::Error);  // PCL crashed on this
}

// The real scans load as before this check existed (counts measured with the previous
// PCL-only loader; the points themselves compared bit for bit once, by hand).
TEST(PcdRealFiles, LoadAsBefore) {
  struct Expect {
    const char* file;
    std::uint32_t width, height;
    std::size_t finite;
  };
  const Expect files[] = {
      {"milk_cartoon_all_small_clorox.pcd", 640, 480, 241407},
      {"room_scan1.pcd", 112586, 1, 112586},
      {"table_scene_mug_stereo_textured.pcd", 640, 480, 209280},
      {"mosd-learn/learn0.pcd", 640, 480, 182292},
      {"mosd-learn/learn12.pcd", 640, 480, 208644},
      {"mosd-learn/learn17.pcd", 640, 480, 197828},
      {"mosd-learn/learn20.pcd", 640, 480, 194137},
      {"mosd-learn/learn24.pcd", 640, 480, 192206},
      {"mosd-learn/learn25.pcd", 640, 480, 195021},
      {"mosd-learn/learn29.pcd", 640, 480, 201530},
      {"mosd-learn/learn33.pcd", 640, 480, 179131},
      {"mosd-learn/learn38.pcd", 640, 480, 169969},
      {"mosd-learn/learn4.pcd", 640, 480, 208868},
      {"mosd-learn/learn43.pcd", 640, 480, 167027},
      {"mosd-learn/learn8.pcd", 640, 480, 208535},
  };
  for (const Expect& e : files) {
    SCOPED_TRACE(e.file);
    const ece::PointCloud c = loadPcd(std::string(ECE_SHARED_DIR) + "/data/pointclouds/" + e.file);
    EXPECT_EQ(c.width, e.width);
    EXPECT_EQ(c.height, e.height);
    EXPECT_EQ(c.points.size(), std::size_t(e.width) * e.height);
    EXPECT_EQ(c.countFinite(), e.finite);
    EXPECT_EQ(c.frame_id, "sensor");
  }
}

}  // namespace
}  // namespace ece::perception
