#pragma once
// PCD files checked before PCL reads them. No PCL here: PCL's reader trusts its header (a
// text file crashes it, a header claiming 10^9 points makes it allocate them), so every
// number PCL will use is checked first, against the file's real size.
//
//   Result<PcdHeader> h = parsePcdHeader(head, file_size);  // the header and the body's size
//   if (!h) fail(h.error());          // "header claims 1000000000 points, the limit is 50000000"
//   ascii:  Result<PointCloud> c = readPcdAscii(rows, *h);  // every row checked and parsed
//   binary, binary_compressed: PCL reads the body (loadPcd, pcd_io.cpp)
//
// Accepted header (PCD v0.7, as PCL writes it): the keywords VERSION (optional, its value not
// read, as PCL does), FIELDS, SIZE, TYPE, COUNT, WIDTH, HEIGHT, VIEWPOINT, POINTS, DATA in
// this order, each once, one line each; `#` comment lines and empty lines between them.
// Errors name the keyword, field or line; the file name is the caller's to add.

#include "common/core/result.hpp"
#include "common/pointcloud/point_cloud.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <istream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ece::perception {

// The header, the DATA line included, must end within this many bytes (PCL writes ~200).
inline constexpr std::size_t kPcdMaxHeaderBytes = 64 * 1024;
// parsePcdHeader reads binary_compressed's two sizes after the header: a reader passes the
// file's first min(file size, kPcdHeadBytes) bytes.
inline constexpr std::size_t kPcdHeadBytes = kPcdMaxHeaderBytes + 8;

enum class PcdData { kAscii, kBinary, kBinaryCompressed };

struct PcdField {
  std::string name;          // "_" is padding
  char type = 'F';           // TYPE: F float, U unsigned, I signed integer, B bool
  std::uint32_t size = 4;    // SIZE: bytes of one value
  std::uint32_t count = 1;   // COUNT: values of the field in a point
  std::uint32_t offset = 0;  // bytes before it in a binary point
};

struct PcdHeader {
  std::vector<PcdField> fields;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint64_t points = 0;            // POINTS == WIDTH * HEIGHT
  std::uint32_t point_size = 0;        // bytes of a binary point: the sum of SIZE * COUNT
  std::uint64_t values_per_point = 0;  // values of an ascii row: the sum of COUNT
  PcdData data = PcdData::kAscii;
  std::size_t data_offset = 0;  // the body's first byte, just after the DATA line
  std::size_t data_line = 0;    // the DATA line's number (1-based); ascii rows follow it
  // binary: POINTS * point_size; binary_compressed: 8 + the compressed size (what PCL
  // reads after the header); ascii: the rest of the file.
  std::uint64_t body_bytes = 0;
  std::array<std::size_t, 3> xyz{};  // indices of x, y, z in fields
  // The index of a field named "label" of TYPE U, SIZE 1, 2 or 4, COUNT 1 (per-point
  // segment ids, as in the mOSD scans), when there is one.
  std::optional<std::size_t> label;
};

// Parses the header at the start of `head` (the file's first bytes, or all of them) and
// checks it against the file of `file_size` bytes: PCD keywords in order, SIZE/TYPE/COUNT
// one per field and a type PCL knows, x, y, z once each with TYPE F, SIZE 4 or 8, COUNT 1,
// WIDTH * HEIGHT == POINTS <= limits.max_points, and the body's size: binary
// POINTS * point_size bytes present, binary_compressed's uncompressed size equal to that
// and its compressed size present, ascii at least 2 bytes per value. Allocates nothing
// proportional to what the header claims.
Result<PcdHeader> parsePcdHeader(std::string_view head, std::uint64_t file_size, const DecodeLimits& limits = {});

// Reads the ascii rows of a checked header from `rows` (the bytes after the DATA line):
// every non-blank row has values_per_point values, each a number of its field's type
// (nan and inf allowed for F), and there are exactly POINTS rows. The cloud has the
// header's WIDTH and HEIGHT; points with a non-finite coordinate are NaN. Errors name the
// line: "line 14: 2 values, FIELDS has 3". `labels`, when given and header.label is set,
// receives the label of every point.
Result<ece::PointCloud> readPcdAscii(std::istream& rows, const PcdHeader& header,
                                     std::vector<std::uint32_t>* labels = nullptr);

// An F 8 coordinate as the cloud's float: NaN where it is not finite or beyond float's range.
float pcdCoordinate(double v);

}  // namespace ece::perception
