#pragma once
// PCD files for the loader's tests and its fuzz driver: a header builder, binary and
// binary_compressed bodies, and the bad files a user has tried, each with the error
// loadPcd/parsePcd must give (without the file name).

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include <unistd.h>

namespace ece::perception::test {

// A folder of its own under the system's temp folder (removed with the object), and the
// files a test writes into it.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix)
      : path_(std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  // Writes `bytes` to the file `name` in it; its path.
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string path = (path_ / name).string();
    std::ofstream(path, std::ios::binary) << bytes;
    return path;
  }

 private:
  std::filesystem::path path_;
};

// A PCD v0.7 header, line by line: 1 comment, 2 VERSION, 3 FIELDS, 4 SIZE, 5 TYPE, 6 COUNT,
// 7 WIDTH, 8 HEIGHT, 9 VIEWPOINT, 10 POINTS, 11 DATA; the body starts on line 12.
struct PcdHeaderText {
  std::string fields = "x y z", size = "4 4 4", type = "F F F", count = "1 1 1";
  std::string width = "3", height = "1", points = "3", data = "ascii";
  std::string text() const {
    return "# .PCD v0.7 - Point Cloud Data file format\nVERSION 0.7\nFIELDS " + fields + "\nSIZE " + size + "\nTYPE " +
           type + "\nCOUNT " + count + "\nWIDTH " + width + "\nHEIGHT " + height +
           "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " + points + "\nDATA " + data + "\n";
  }
};

template <class T>
void append(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  out.append(b, sizeof(T));
}

// LZF data of literal runs only (a run of n <= 32 bytes: the byte n - 1, then the bytes),
// which PCL's lzfDecompress reads like any other LZF stream.
inline std::string lzfLiterals(const std::string& raw) {
  std::string out;
  for (std::size_t i = 0; i < raw.size(); i += 32) {
    const std::size_t n = std::min<std::size_t>(32, raw.size() - i);
    out += char(n - 1);
    out.append(raw, i, n);
  }
  return out;
}

// xyz float points as a binary body (row by row) or a binary_compressed one (PCL's layout:
// each field's values together, LZF-compressed, after the compressed and raw sizes).
inline std::string binaryBody(const std::vector<float>& xyz) {
  std::string out;
  for (float v : xyz) append(out, v);
  return out;
}
inline std::string compressedBody(const std::vector<float>& xyz) {
  std::string raw;
  for (std::size_t field = 0; field < 3; ++field)
    for (std::size_t i = field; i < xyz.size(); i += 3) append(raw, xyz[i]);
  const std::string lzf = lzfLiterals(raw);
  std::string out;
  append(out, std::uint32_t(lzf.size()));
  append(out, std::uint32_t(raw.size()));
  return out + lzf;
}

inline const std::vector<float> kThreePoints = {1, 2, 3, 4, 5, 6, 7, 8, 9};

inline std::string asciiFile() { return PcdHeaderText{}.text() + "1 2 3\n4 5 6\n7 8 9\n"; }
inline std::string binaryFile() {
  PcdHeaderText h;
  h.data = "binary";
  return h.text() + binaryBody(kThreePoints);
}
inline std::string compressedFile() {
  PcdHeaderText h;
  h.data = "binary_compressed";
  return h.text() + compressedBody(kThreePoints);
}

struct BadPcd {
  std::string name;  // file name in the test's folder
  std::string bytes;
  std::string error;  // parsePcd's error; loadPcd's is "<path>: " + error
};

// Every case the tests assert and the fuzz driver starts from (not the directory: that is
// no file's content).
inline std::vector<BadPcd> badPcdFiles() {
  std::vector<BadPcd> v;
  v.push_back({"empty.pcd", "", "empty file (0 bytes), not a PCD file"});
  v.push_back({"text.pcd", "hello world\nthis is not a point cloud\n",
               "not a PCD file: line 1 starts with 'hello', expected VERSION or FIELDS"});
  v.push_back(
      {"png.pcd", std::string("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16), "not a PCD file: line 1: not text (byte '\\x89')"});
  {
    PcdHeaderText h;  // 10^9 points claimed over a 1.2 KB body
    h.width = h.points = "1000000000";
    h.data = "binary";
    v.push_back(
        {"huge.pcd", h.text() + std::string(1200, '\0'), "header claims 1000000000 points, the limit is 50000000"});
  }
  {
    PcdHeaderText h;
    h.width = h.points = "10";
    h.data = "binary";
    v.push_back({"truncated_binary.pcd", h.text() + binaryBody(kThreePoints),
                 "binary data has 36 bytes, POINTS 10 * 12 bytes need 120"});
  }
  {
    std::string f = compressedFile();
    f.resize(f.size() - 10);
    v.push_back({"truncated_compressed.pcd", f,
                 "binary_compressed: compressed size 38 bytes, but the file has 28 after the sizes"});
  }
  {
    PcdHeaderText h;
    h.data = "binary_compressed";
    v.push_back({"compressed_no_sizes.pcd", h.text() + "abc",
                 "binary_compressed data has 3 bytes, fewer than its two 4-byte sizes"});
    std::string body = compressedBody(kThreePoints);
    const std::uint32_t wrong = 40;
    std::memcpy(&body[4], &wrong, 4);
    v.push_back({"compressed_wrong_size.pcd", h.text() + body,
                 "binary_compressed: uncompressed size 40 bytes, but POINTS 3 * 12 bytes = 36"});
    h.width = h.points = "1000000";
    std::string tiny;
    append(tiny, std::uint32_t(16));
    append(tiny, std::uint32_t(12000000));
    v.push_back({"compressed_claim.pcd", h.text() + tiny + std::string(16, '\x1f'),
                 "binary_compressed: 16 compressed bytes cannot hold 12000000 (LZF expands at most 88 times)"});
    h.width = h.points = "3";
    body = compressedBody(kThreePoints);
    body[8] = char(0xe0);  // a back reference before the first byte of output
    v.push_back({"compressed_corrupt.pcd", h.text() + body, "binary_compressed data does not decompress to 36 bytes"});
  }
  v.push_back({"garbage_row.pcd", PcdHeaderText{}.text() + "1 2 3\n4 abc 6\n7 8 9\n",
               "line 13: field y: 'abc' is not a 4-byte float"});
  v.push_back({"short_row.pcd", PcdHeaderText{}.text() + "1 2 3\n4 5   \n7 8 9\n", "line 13: 2 values, FIELDS has 3"});
  v.push_back({"long_row.pcd", PcdHeaderText{}.text() + "1 2 3 4\n4 5 6\n7 8 9\n", "line 12: 4 values, FIELDS has 3"});
  v.push_back(
      {"few_rows.pcd", PcdHeaderText{}.text() + "1.0 2.0 3.0\n4.0 5.0 6.0\n", "POINTS is 3 but the data has 2 rows"});
  v.push_back({"many_rows.pcd", asciiFile() + "1 1 1\n", "line 15: more rows than POINTS (3)"});
  {
    PcdHeaderText h;
    h.width = h.points = "1000";
    v.push_back({"ascii_claim.pcd", h.text() + "1 2 3\n4 5 6\n7 8 9\n",
                 "header claims 1000 points, the ascii data (18 bytes) holds at most 3"});
  }
  {
    PcdHeaderText h;
    h.fields = "x y w";
    v.push_back({"no_z.pcd", h.text() + "1 2 3\n4 5 6\n7 8 9\n", "FIELDS has no z (x, y and z are needed)"});
  }
  {
    PcdHeaderText h;
    h.data = "binary_lzma";
    v.push_back({"unknown_data.pcd", h.text() + binaryBody(kThreePoints),
                 "DATA 'binary_lzma': expected ascii, binary or binary_compressed"});
  }
  {
    PcdHeaderText h;
    h.width = "2";
    h.height = "2";
    v.push_back({"width_height.pcd", h.text() + "1 2 3\n4 5 6\n7 8 9\n", "WIDTH 2 * HEIGHT 2 = 4, but POINTS is 3"});
  }
  {
    PcdHeaderText h;
    h.type = "U F F";
    v.push_back(
        {"int_x.pcd", h.text() + "1 2 3\n4 5 6\n7 8 9\n", "field x: TYPE U, expected F (coordinates are floats)"});
  }
  {
    PcdHeaderText h;
    h.size = "4 4";
    v.push_back({"size_count.pcd", h.text() + "1 2 3\n", "SIZE has 2 values, FIELDS has 3"});
  }
  {
    PcdHeaderText h;
    h.size = "4 2 4";
    v.push_back({"float16.pcd", h.text() + "1 2 3\n", "field y: TYPE F with SIZE 2 is not a PCD type"});
  }
  v.push_back(
      {"order.pcd", "VERSION 0.7\nFIELDS x y z\nTYPE F F F\nSIZE 4 4 4\n", "line 3: expected SIZE, found 'TYPE'"});
  v.push_back({"no_data.pcd", PcdHeaderText{}.text().substr(0, PcdHeaderText{}.text().find("DATA")),
               "the header ends after line 10, before DATA"});
  return v;
}

}  // namespace ece::perception::test
