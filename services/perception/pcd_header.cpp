#include "services/perception/pcd_header.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>

namespace ece::perception {
namespace {

using Tokens = std::vector<std::string_view>;

// Spaces, tabs and carriage returns separate values, as in PCL's reader (CRLF files read).
bool isSeparator(char c) { return c == ' ' || c == '\t' || c == '\r'; }

void split(std::string_view line, Tokens& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isSeparator(line[i])) ++i;
    const std::size_t start = i;
    while (i < line.size() && !isSeparator(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

std::string str(std::uint64_t v) { return std::to_string(v); }

// User text in a message: quoted, cut at 40 characters, bytes that are not printable as \xNN.
std::string quoted(std::string_view s) {
  std::string q = "'";
  for (std::size_t i = 0; i < s.size() && i < 40; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c >= 0x20 && c < 0x7f) {
      q += char(c);
    } else {
      static const char* const kHex = "0123456789abcdef";
      q += "\\x";
      q += kHex[c >> 4];
      q += kHex[c & 15];
    }
  }
  return q + (s.size() > 40 ? "...'" : "'");
}

// A decimal unsigned integer and nothing else. PCL reads header numbers with operator>>,
// which also takes "+5", "-1" (wrapped) or "5x" (as 5); only what both read alike passes.
bool parseCount(std::string_view s, std::uint64_t& v) {
  if (s.empty() || s[0] < '0' || s[0] > '9') return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size();
}

// "+1" reads as 1, as with operator>> (PCL's reader) and strtod.
std::string_view withoutPlus(std::string_view s) {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-' && s[1] != '+') s.remove_prefix(1);
  return s;
}

// A decimal number, also nan and inf (PCL writes NaN coordinates as "nan"). A value too
// small for a double reads as (nearly) 0; one too large is not a number.
bool parseFloat(std::string_view s, double& v) {
  s = withoutPlus(s);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (end != s.data() + s.size()) return false;
  if (ec == std::errc::result_out_of_range) {
    v = std::strtod(std::string(s).c_str(), nullptr);  // the syntax is right: over- or underflow
    return std::abs(v) != HUGE_VAL;
  }
  return ec == std::errc();
}

template <class T>
bool parseInteger(std::string_view s, T& v) {
  s = withoutPlus(s);
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc() && end == s.data() + s.size();
}

// "a 4-byte float", "a 2-byte unsigned integer": what a value of the field must be.
std::string typeName(const PcdField& f) {
  const std::string bytes = (f.size == 8 ? "an " : "a ") + std::to_string(f.size) + "-byte ";
  switch (f.type) {
    case 'F': return bytes + "float";
    case 'U': return bytes + "unsigned integer";
    case 'I': return bytes + "signed integer";
    default: return "a bool (0 or 1)";
  }
}

// Whether `s` is a value of the field's TYPE and SIZE; `out` receives it (integers of more
// than 53 bits rounded: only F values and labels are used).
bool parseValue(std::string_view s, const PcdField& f, double& out) {
  switch (f.type) {
    case 'F':
      return parseFloat(s, out) &&
             (f.size == 8 || !std::isfinite(out) || std::abs(out) <= std::numeric_limits<float>::max());
    case 'U':
    case 'B': {
      std::uint64_t v = 0;
      if (!parseInteger(s, v)) return false;
      out = double(v);
      const std::uint64_t max = f.type == 'B' ? 1
                                : f.size == 8 ? ~std::uint64_t(0)
                                              : (std::uint64_t(1) << (8 * f.size)) - 1;
      return v <= max;
    }
    default: {
      std::int64_t v = 0;
      if (!parseInteger(s, v)) return false;
      out = double(v);
      if (f.size == 8) return true;
      const std::int64_t max = (std::int64_t(1) << (8 * f.size - 1)) - 1;
      return v >= -max - 1 && v <= max;
    }
  }
}

// A (TYPE, SIZE) pair that PCL maps to a PCLPointField datatype (pcl::getFieldType).
bool knownType(char type, std::uint64_t size) {
  switch (type) {
    case 'F': return size == 4 || size == 8;
    case 'U':
    case 'I': return size == 1 || size == 2 || size == 4 || size == 8;
    case 'B': return size == 1;
    default: return false;
  }
}

enum Key { kVersion, kFields, kSize, kType, kCount, kWidth, kHeight, kViewpoint, kPoints, kData, kKeys };
constexpr std::string_view kKeyNames[kKeys] = {"VERSION", "FIELDS", "SIZE",      "TYPE",   "COUNT",
                                               "WIDTH",   "HEIGHT", "VIEWPOINT", "POINTS", "DATA"};

std::uint32_t readU32(std::string_view bytes, std::size_t at) {
  std::uint32_t v = 0;
  std::memcpy(&v, bytes.data() + at, 4);  // host order, as PCL reads (and writes) them
  return v;
}

// LZF output per input byte: a back reference of 3 bytes copies at most 264, literals less.
constexpr std::uint64_t kLzfMaxExpansion = 88;

using HeaderResult = Result<PcdHeader>;

// One keyword line's values into h. `values` are the tokens after the keyword.
Status parseKeyword(Key key, const Tokens& values, PcdHeader& h, const DecodeLimits& limits) {
  const auto perField = [&](const char* what) -> Status {
    if (values.size() != h.fields.size()) {
      return Status::fail(std::string(what) + " has " + str(values.size()) + " values, FIELDS has " +
                          str(h.fields.size()));
    }
    return Status::ok();
  };
  const auto one = [&](const char* what, std::uint64_t max, std::uint64_t& v) -> Status {
    if (values.size() != 1) return Status::fail(std::string(what) + ": expected 1 value, got " + str(values.size()));
    if (!parseCount(values[0], v) || v > max)
      return Status::fail(std::string(what) + ": " + quoted(values[0]) + " is not a number of points");
    return Status::ok();
  };
  switch (key) {
    case kVersion:  // PCL does not read it either
      return Status::ok();
    case kFields:
      if (values.empty()) return Status::fail("FIELDS: no field names");
      for (std::string_view name : values) {
        if (name != "_" &&
            std::any_of(h.fields.begin(), h.fields.end(), [&](const PcdField& f) { return f.name == name; }))
          return Status::fail("FIELDS: " + quoted(name) + " twice");
        h.fields.push_back(PcdField{std::string(name)});
      }
      return Status::ok();
    case kSize:
      if (Status s = perField("SIZE"); !s) return s;
      for (std::size_t i = 0; i < values.size(); ++i) {
        std::uint64_t v = 0;
        if (!parseCount(values[i], v) || (v != 1 && v != 2 && v != 4 && v != 8))
          return Status::fail("SIZE: " + quoted(values[i]) + " of field " + h.fields[i].name + " is not 1, 2, 4 or 8");
        h.fields[i].size = std::uint32_t(v);
      }
      return Status::ok();
    case kType:
      if (Status s = perField("TYPE"); !s) return s;
      for (std::size_t i = 0; i < values.size(); ++i) {
        PcdField& f = h.fields[i];
        if (values[i].size() != 1 || !std::strchr("FUIB", values[i][0]))
          return Status::fail("TYPE: " + quoted(values[i]) + " of field " + f.name + " is not F, U, I or B");
        f.type = values[i][0];
        if (!knownType(f.type, f.size)) {
          return Status::fail("field " + f.name + ": TYPE " + std::string(1, f.type) + " with SIZE " + str(f.size) +
                              " is not a PCD type");
        }
      }
      return Status::ok();
    case kCount: {
      if (Status s = perField("COUNT"); !s) return s;
      // PCL adds SIZE * COUNT up in an int: the point must stay below 2^31 bytes.
      constexpr std::uint64_t kMaxPointBytes = std::numeric_limits<std::int32_t>::max();
      std::uint64_t offset = 0;
      for (std::size_t i = 0; i < values.size(); ++i) {
        PcdField& f = h.fields[i];
        std::uint64_t n = 0;
        if (!parseCount(values[i], n) || n < 1 || n > kMaxPointBytes)
          return Status::fail("COUNT: " + quoted(values[i]) + " of field " + f.name + " is not a count >= 1");
        f.count = std::uint32_t(n);
        f.offset = std::uint32_t(offset);
        offset += n * f.size;
        h.values_per_point += n;
        if (offset > kMaxPointBytes) {
          return Status::fail("COUNT: a point of more than " + str(kMaxPointBytes) +
                              " bytes (SIZE * COUNT summed up to field " + f.name + ")");
        }
      }
      h.point_size = std::uint32_t(offset);
      static constexpr const char* kXyz[3] = {"x", "y", "z"};
      for (int k = 0; k < 3; ++k) {
        const auto it =
            std::find_if(h.fields.begin(), h.fields.end(), [&](const PcdField& f) { return f.name == kXyz[k]; });
        if (it == h.fields.end())
          return Status::fail(std::string("FIELDS has no ") + kXyz[k] + " (x, y and z are needed)");
        if (it->type != 'F') {
          return Status::fail("field " + it->name + ": TYPE " + std::string(1, it->type) +
                              ", expected F (coordinates are floats)");
        }
        if (it->count != 1) return Status::fail("field " + it->name + ": COUNT " + str(it->count) + ", expected 1");
        h.xyz[std::size_t(k)] = std::size_t(it - h.fields.begin());
      }
      for (std::size_t i = 0; i < h.fields.size(); ++i) {
        const PcdField& f = h.fields[i];
        if (f.name == "label" && f.type == 'U' && f.size <= 4 && f.count == 1) h.label = i;
      }
      return Status::ok();
    }
    case kWidth: {
      std::uint64_t v = 0;
      if (Status s = one("WIDTH", std::numeric_limits<std::uint32_t>::max(), v); !s) return s;
      h.width = std::uint32_t(v);
      return Status::ok();
    }
    case kHeight: {
      std::uint64_t v = 0;
      if (Status s = one("HEIGHT", std::numeric_limits<std::uint32_t>::max(), v); !s) return s;
      h.height = std::uint32_t(v);
      return Status::ok();
    }
    case kViewpoint:
      if (values.size() != 7)
        return Status::fail("VIEWPOINT: expected 7 numbers (tx ty tz qw qx qy qz), got " + str(values.size()));
      for (std::string_view v : values) {
        double x = 0;
        if (!parseFloat(v, x) || !std::isfinite(x)) return Status::fail("VIEWPOINT: " + quoted(v) + " is not a number");
      }
      return Status::ok();
    case kPoints: {
      std::uint64_t n = 0;
      if (Status s = one("POINTS", std::numeric_limits<std::uint64_t>::max(), n); !s) return s;
      if (n > limits.max_points)
        return Status::fail("header claims " + str(n) + " points, the limit is " + str(limits.max_points));
      if (std::uint64_t(h.width) * h.height != n) {
        return Status::fail("WIDTH " + str(h.width) + " * HEIGHT " + str(h.height) + " = " +
                            str(std::uint64_t(h.width) * h.height) + ", but POINTS is " + str(n));
      }
      h.points = n;
      return Status::ok();
    }
    case kData:
      if (values.size() != 1) return Status::fail("DATA: expected 1 value, got " + str(values.size()));
      if (values[0] == "ascii") {
        h.data = PcdData::kAscii;
      } else if (values[0] == "binary") {
        h.data = PcdData::kBinary;
      } else if (values[0] == "binary_compressed") {
        h.data = PcdData::kBinaryCompressed;
      } else {
        return Status::fail("DATA " + quoted(values[0]) + ": expected ascii, binary or binary_compressed");
      }
      return Status::ok();
    default: return Status::fail("unknown keyword");
  }
}

// The body's size against the file; sets h.body_bytes.
Status checkBody(std::string_view head, std::uint64_t file_size, PcdHeader& h) {
  const std::uint64_t available = file_size - h.data_offset;
  if (h.point_size != 0 && h.points > std::numeric_limits<std::uint64_t>::max() / h.point_size)
    return Status::fail("POINTS " + str(h.points) + " * " + str(h.point_size) + " bytes overflow");
  const std::uint64_t need = h.points * h.point_size;
  switch (h.data) {
    case PcdData::kBinary:
      if (need > available) {
        return Status::fail("binary data has " + str(available) + " bytes, POINTS " + str(h.points) + " * " +
                            str(h.point_size) + " bytes need " + str(need));
      }
      h.body_bytes = need;
      return Status::ok();
    case PcdData::kBinaryCompressed: {
      // PCL unpacks binary_compressed fields at offsets that count padding it skips.
      for (const PcdField& f : h.fields)
        if (f.name == "_") return Status::fail("FIELDS: padding field '_' in binary_compressed data");
      if (available < 8) {
        return Status::fail("binary_compressed data has " + str(available) + " bytes, fewer than its two 4-byte sizes");
      }
      if (h.data_offset + 8 > head.size()) return Status::fail("binary_compressed sizes beyond the bytes given");
      const std::uint64_t compressed = readU32(head, h.data_offset);
      const std::uint64_t uncompressed = readU32(head, h.data_offset + 4);
      if (uncompressed != need) {
        return Status::fail("binary_compressed: uncompressed size " + str(uncompressed) + " bytes, but POINTS " +
                            str(h.points) + " * " + str(h.point_size) + " bytes = " + str(need));
      }
      if (compressed > available - 8) {
        return Status::fail("binary_compressed: compressed size " + str(compressed) + " bytes, but the file has " +
                            str(available - 8) + " after the sizes");
      }
      // Refused here rather than after PCL allocated `need` bytes to decompress into.
      if (uncompressed > kLzfMaxExpansion * compressed) {
        return Status::fail("binary_compressed: " + str(compressed) + " compressed bytes cannot hold " +
                            str(uncompressed) + " (LZF expands at most " + str(kLzfMaxExpansion) + " times)");
      }
      h.body_bytes = 8 + compressed;
      return Status::ok();
    }
    case PcdData::kAscii: {
      // A value takes at least a digit and a separator (the last one may lack its newline).
      const std::uint64_t most = (available + 1) / (2 * h.values_per_point);
      if (h.points > most) {
        return Status::fail("header claims " + str(h.points) + " points, the ascii data (" + str(available) +
                            " bytes) holds at most " + str(most));
      }
      h.body_bytes = available;
      return Status::ok();
    }
  }
  return Status::ok();
}

}  // namespace

float pcdCoordinate(double v) {
  return std::isfinite(v) && std::abs(v) <= std::numeric_limits<float>::max() ? float(v)
                                                                              : std::numeric_limits<float>::quiet_NaN();
}

Result<PcdHeader> parsePcdHeader(std::string_view head, std::uint64_t file_size, const DecodeLimits& limits) {
  if (head.size() > file_size) return HeaderResult::fail("more bytes given than the file size");
  if (file_size == 0) return HeaderResult::fail("empty file (0 bytes), not a PCD file");
  PcdHeader h;
  int next = kVersion;  // the keyword expected next (VERSION may be left out)
  std::size_t pos = 0, line_no = 0;
  Tokens tokens;
  const auto expected = [&] {
    return next == kVersion ? std::string("VERSION or FIELDS") : std::string(kKeyNames[next]);
  };
  while (next < kKeys) {
    const std::size_t nl = head.find('\n', pos);
    const std::size_t end = nl == std::string_view::npos ? head.size() : nl;
    if (end > kPcdMaxHeaderBytes || (nl == std::string_view::npos && head.size() < file_size))
      return HeaderResult::fail("no DATA line in the first " + str(kPcdMaxHeaderBytes) + " bytes");
    if (pos >= head.size()) {
      return HeaderResult::fail(line_no == 0 ? "not a PCD file: no header"
                                             : "the header ends after line " + str(line_no) + ", before " + expected());
    }
    const std::string_view line = head.substr(pos, end - pos);
    ++line_no;
    pos = nl == std::string_view::npos ? head.size() : nl + 1;
    for (const char c : line) {
      const auto u = static_cast<unsigned char>(c);
      if (u != '\t' && u != '\r' && (u < 0x20 || u >= 0x7f)) {
        const std::string what = next == kVersion ? "not a PCD file: " : "";
        return HeaderResult::fail(what + "line " + str(line_no) + ": not text (byte " +
                                  quoted(std::string_view(&c, 1)) + ")");
      }
    }
    if (line.empty()) continue;  // PCL skips empty lines ...
    split(line, tokens);
    // ... but stops reading its header at a line of only spaces.
    if (tokens.empty()) return HeaderResult::fail("line " + str(line_no) + ": a line of only spaces in the header");
    if (tokens[0][0] == '#') continue;
    const auto* k = std::find(std::begin(kKeyNames), std::end(kKeyNames), tokens[0]);
    const int key = int(k - std::begin(kKeyNames));
    if (key == kKeys && next == kVersion) {
      return HeaderResult::fail("not a PCD file: line " + str(line_no) + " starts with " + quoted(tokens[0]) +
                                ", expected VERSION or FIELDS");
    }
    if (key != next && !(next == kVersion && key == kFields)) {
      return HeaderResult::fail("line " + str(line_no) + ": expected " + expected() + ", found " + quoted(tokens[0]));
    }
    const Tokens values(tokens.begin() + 1, tokens.end());
    // The keyword names the line: "SIZE has 2 values, FIELDS has 3".
    if (Status s = parseKeyword(Key(key), values, h, limits); !s) return HeaderResult::fail(s.error());
    next = key + 1;
  }
  h.data_offset = pos;
  h.data_line = line_no;
  if (Status s = checkBody(head, file_size, h); !s) return HeaderResult::fail(s.error());
  return HeaderResult::ok(std::move(h));
}

Result<ece::PointCloud> readPcdAscii(std::istream& rows, const PcdHeader& h, std::vector<std::uint32_t>* labels) {
  using CloudResult = Result<ece::PointCloud>;
  ece::PointCloud c;
  c.width = h.width;
  c.height = h.height;
  c.points.reserve(h.points);      // parsePcdHeader bounded POINTS by the file's size
  if (!h.label) labels = nullptr;  // nothing to read
  if (labels) {
    labels->clear();
    labels->reserve(h.points);
  }
  const std::size_t values_per_point = std::size_t(h.values_per_point);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::string line;
  Tokens tokens;
  std::size_t line_no = h.data_line;
  while (std::getline(rows, line)) {
    ++line_no;
    split(line, tokens);
    if (tokens.empty()) continue;  // blank lines, as PCL skips them
    const std::string at = "line " + str(line_no) + ": ";
    if (c.points.size() == h.points) return CloudResult::fail(at + "more rows than POINTS (" + str(h.points) + ")");
    if (tokens.size() != values_per_point) {
      const bool counts = values_per_point != h.fields.size();
      return CloudResult::fail(at + str(tokens.size()) + " values, FIELDS " + (counts ? "with COUNT gives " : "has ") +
                               str(values_per_point));
    }
    double xyz[3] = {0, 0, 0};
    std::size_t v = 0;
    for (std::size_t i = 0; i < h.fields.size(); ++i) {
      const PcdField& f = h.fields[i];
      for (std::uint32_t k = 0; k < f.count; ++k, ++v) {
        double value = 0;
        if (!parseValue(tokens[v], f, value))
          return CloudResult::fail(at + "field " + f.name + ": " + quoted(tokens[v]) + " is not " + typeName(f));
        for (std::size_t a = 0; a < 3; ++a)
          if (h.xyz[a] == i) xyz[a] = value;
        if (labels && *h.label == i) labels->push_back(std::uint32_t(value));
      }
    }
    const Eigen::Vector3f p(pcdCoordinate(xyz[0]), pcdCoordinate(xyz[1]), pcdCoordinate(xyz[2]));
    c.points.push_back(p.allFinite() ? p : Eigen::Vector3f(nan, nan, nan));
  }
  if (rows.bad()) return CloudResult::fail("read error after line " + str(line_no));
  if (c.points.size() != h.points) {
    return CloudResult::fail("POINTS is " + str(h.points) + " but the data has " + str(c.points.size()) + " rows");
  }
  return CloudResult::ok(std::move(c));
}

}  // namespace ece::perception
