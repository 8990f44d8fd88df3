// PCD reading for the offline tools (ece_detect, perception_eval) and the real-scan tests.
// Kept apart from detector.cpp so pcl/io stays out of the detector.
//
// A file is checked by parsePcdHeader (pcd_header.cpp) before PCL sees a byte of it. Then:
// binary and binary_compressed bodies are read by PCL from memory (exactly the bytes the
// check sized, so PCL never reads past them); ascii rows are parsed by readPcdAscii, which
// has to read every value to check it anyway (PCL's ascii reader takes a garbage row as
// numbers). x, y, z (and for loadPcdLabels the label field) are taken by their offsets and
// types from PCL's blob.
#include "common/core/file.hpp"
#include "services/perception/detector.hpp"
#include "services/perception/evaluation.hpp"
#include "services/perception/pcd_header.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/io/pcd_io.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

namespace ece::perception {
namespace {

using CloudResult = Result<ece::PointCloud>;

float coordinate(const std::uint8_t* point, const PcdField& f) {
  if (f.size == 4) {
    float v = 0;
    std::memcpy(&v, point + f.offset, 4);
    return v;
  }
  double v = 0;
  std::memcpy(&v, point + f.offset, 8);
  return pcdCoordinate(v);
}

std::uint32_t label(const std::uint8_t* point, const PcdField& f) {
  std::uint32_t v = 0;
  if (f.size == 1) v = point[f.offset];
  if (f.size == 2) {
    std::uint16_t u = 0;
    std::memcpy(&u, point + f.offset, 2);
    v = u;
  }
  if (f.size == 4) std::memcpy(&v, point + f.offset, 4);
  return v;
}

// A binary or binary_compressed body read by PCL. `bytes` holds the file from its first
// byte through the body: PCL indexes the body from the start of the file. `labels` as for
// readPcdAscii.
CloudResult readBinary(const PcdHeader& h, std::string_view bytes, std::vector<std::uint32_t>* labels) {
  pcl::PCLPointCloud2 blob;
  Eigen::Vector4f origin;
  Eigen::Quaternionf orientation;
  int version = 0, data_type = 0;
  unsigned int data_idx = 0;
  pcl::PCDReader reader;
  std::istringstream header{std::string(bytes.substr(0, h.data_offset))};
  // PCL parses the header again into its own structures; they must be what was checked.
  bool same = reader.readHeader(header, blob, origin, orientation, version, data_type, data_idx) == 0 &&
              data_type == (h.data == PcdData::kBinary ? 1 : 2) && data_idx == h.data_offset && blob.width == h.width &&
              blob.height == h.height && blob.point_step == h.point_size &&
              blob.data.size() == h.points * h.point_size && blob.fields.size() == h.fields.size();
  for (std::size_t i = 0; same && i < h.fields.size(); ++i) same = blob.fields[i].offset == h.fields[i].offset;
  if (!same) return CloudResult::fail("PCL reads the header differently from its check (please report the file)");
  const bool compressed = h.data == PcdData::kBinaryCompressed;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  if (reader.readBodyBinary(data, blob, version, compressed, data_idx) < 0) {
    return CloudResult::fail(compressed ? "binary_compressed data does not decompress to " +
                                              std::to_string(blob.data.size()) + " bytes"
                                        : "PCL cannot read the binary data");
  }
  ece::PointCloud c;
  c.width = h.width;
  c.height = h.height;
  c.points.reserve(h.points);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const PcdField& x = h.fields[h.xyz[0]];
  const PcdField& y = h.fields[h.xyz[1]];
  const PcdField& z = h.fields[h.xyz[2]];
  if (labels && h.label) labels->reserve(h.points);
  for (std::size_t i = 0; i < h.points; ++i) {
    const std::uint8_t* point = blob.data.data() + i * h.point_size;
    const Eigen::Vector3f p(coordinate(point, x), coordinate(point, y), coordinate(point, z));
    c.points.push_back(p.allFinite() ? p : Eigen::Vector3f(nan, nan, nan));
    if (labels && h.label) labels->push_back(label(point, h.fields[*h.label]));
  }
  return CloudResult::ok(std::move(c));
}

// The cloud of a checked header; `bytes` as for readBinary (the header only, for ascii),
// `rows` the ascii rows, `labels` (may be null) as for readPcdAscii.
CloudResult readBody(const PcdHeader& h, std::string_view bytes, std::istream& rows,
                     std::vector<std::uint32_t>* labels = nullptr) {
  if (labels) labels->clear();
  ece::PointCloud empty;
  empty.width = h.width;
  empty.height = h.height;
  // No points, no PCL (its reader warns on an empty body); ascii rows are checked even then.
  CloudResult r = h.data == PcdData::kAscii ? readPcdAscii(rows, h, labels)
                  : h.points == 0           ? CloudResult::ok(std::move(empty))
                                            : readBinary(h, bytes, labels);
  if (r) r->frame_id = "sensor";  // PCD files have no frame; no stamp either (0)
  return r;
}

// `labels`: null, or where the label field's values go (refused when it is not U 1/2/4).
CloudResult readPcdFile(const std::string& path, std::vector<std::uint32_t>* labels = nullptr) {
  const Result<std::uint64_t> size = ece::regularFileSize(path);
  if (!size) return CloudResult::fail(size.error());
  const auto fail = [&](const std::string& why) { return CloudResult::fail(path + ": " + why); };
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(std::string("cannot read (") + std::strerror(errno) + ")");
  // The header first: nothing is allocated for what it claims before it was checked.
  std::string bytes(std::size_t(std::min<std::uint64_t>(*size, kPcdHeadBytes)), '\0');
  if (!in.read(bytes.data(), std::streamsize(bytes.size()))) return fail("read error");
  const Result<PcdHeader> h = parsePcdHeader(bytes, *size);
  if (!h) return fail(h.error());
  const bool has_label =
      std::any_of(h->fields.begin(), h->fields.end(), [](const PcdField& f) { return f.name == "label"; });
  if (labels && has_label && !h->label) return fail("field label: expected TYPE U, SIZE 1, 2 or 4, COUNT 1");
  if (h->data == PcdData::kAscii) {
    in.clear();
    in.seekg(std::streamoff(h->data_offset));
  } else {
    const std::size_t total = h->data_offset + std::size_t(h->body_bytes);
    const std::size_t have = bytes.size();
    if (total > have) {
      bytes.resize(total);
      if (!in.read(bytes.data() + have, std::streamsize(total - have))) return fail("read error (file shortened?)");
    }
  }
  CloudResult r = readBody(*h, bytes, in, labels);
  return r ? std::move(r) : fail(r.error());
}

}  // namespace

Result<ece::PointCloud> parsePcd(std::string_view bytes) {
  const Result<PcdHeader> h = parsePcdHeader(bytes.substr(0, std::min(bytes.size(), kPcdHeadBytes)), bytes.size());
  if (!h) return CloudResult::fail(h.error());
  std::istringstream rows{h->data == PcdData::kAscii ? std::string(bytes.substr(h->data_offset)) : std::string()};
  return readBody(*h, bytes, rows);
}

ece::PointCloud loadPcd(const std::string& path) { return readPcdFile(path).value(); }

std::vector<std::uint32_t> loadPcdLabels(const std::string& path) {
  std::vector<std::uint32_t> labels;
  (void)readPcdFile(path, &labels).value();  // the same checks as loadPcd, the same errors
  return labels;
}

}  // namespace ece::perception
