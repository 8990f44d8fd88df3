#include "common/pointcloud/point_cloud.hpp"

#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>

namespace ece {

std::size_t PointCloud::countFinite() const {
  std::size_t n = 0;
  for (const auto& p : points) n += p.allFinite() ? 1 : 0;
  return n;
}

std::uint32_t pointFieldSize(std::uint8_t datatype) {
  switch (datatype) {
    case 1:
    case 2: return 1;
    case 3:
    case 4: return 2;
    case 5:
    case 6:
    case 7: return 4;
    case 8: return 8;
    default: return 0;
  }
}

namespace {

template <typename T>
T readScalar(const std::uint8_t* p, bool swap) {
  std::uint8_t buf[sizeof(T)];
  std::memcpy(buf, p, sizeof(T));
  if (swap) {
    for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(buf[i], buf[sizeof(T) - 1 - i]);
  }
  T v;
  std::memcpy(&v, buf, sizeof(T));
  return v;
}

}  // namespace

Result<PointCloud> decodePointCloud2(const PointCloud2Layout& msg, const DecodeLimits& limits) {
  using R = Result<PointCloud>;
  std::ostringstream e;
  const std::uint64_t n = std::uint64_t(msg.width) * msg.height;
  if (n == 0) {
    e << "empty cloud: width = " << msg.width << ", height = " << msg.height;
    return R::fail(e.str());
  }
  // Checked before anything proportional to n is touched, so a hostile header cannot make
  // us allocate.
  if (n > limits.max_points) {
    e << "width * height = " << n << " points exceeds the limit of " << limits.max_points;
    return R::fail(e.str());
  }
  if (msg.point_step == 0) {
    return R::fail("point_step = 0");
  }
  const PointField* xyz[3] = {nullptr, nullptr, nullptr};
  const char* names[3] = {"x", "y", "z"};
  for (std::size_t i = 0; i < msg.fields.size(); ++i) {
    const PointField& f = msg.fields[i];
    const std::uint32_t sz = pointFieldSize(f.datatype);
    if (sz == 0) {
      e << "fields[" << i << "] ('" << f.name << "').datatype = " << int(f.datatype)
        << " is not a PointField type (1..8)";
      return R::fail(e.str());
    }
    if (f.count == 0) {
      e << "fields[" << i << "] ('" << f.name << "').count = 0";
      return R::fail(e.str());
    }
    if (std::uint64_t(f.offset) + std::uint64_t(sz) * f.count > msg.point_step) {
      e << "fields[" << i << "] ('" << f.name << "') ends at byte "
        << std::uint64_t(f.offset) + std::uint64_t(sz) * f.count << ", beyond point_step = " << msg.point_step;
      return R::fail(e.str());
    }
    for (int k = 0; k < 3; ++k) {
      if (f.name == names[k]) {
        if (xyz[k]) {
          e << "field '" << f.name << "' appears twice (fields[" << i << "])";
          return R::fail(e.str());
        }
        xyz[k] = &f;
      }
    }
  }
  for (int k = 0; k < 3; ++k) {
    if (!xyz[k]) {
      e << "fields has no '" << names[k] << "' field";
      return R::fail(e.str());
    }
    if (xyz[k]->datatype != 7 && xyz[k]->datatype != 8) {
      e << "field '" << names[k] << "' has datatype " << int(xyz[k]->datatype)
        << "; only FLOAT32 (7) or FLOAT64 (8) is supported for coordinates";
      return R::fail(e.str());
    }
  }
  for (int a = 0; a < 3; ++a) {
    for (int b = a + 1; b < 3; ++b) {
      const std::uint32_t a0 = xyz[a]->offset, a1 = a0 + pointFieldSize(xyz[a]->datatype);
      const std::uint32_t b0 = xyz[b]->offset, b1 = b0 + pointFieldSize(xyz[b]->datatype);
      if (a0 < b1 && b0 < a1) {
        e << "fields '" << names[a] << "' (offset " << a0 << ") and '" << names[b] << "' (offset " << b0 << ") overlap";
        return R::fail(e.str());
      }
    }
  }
  if (std::uint64_t(msg.row_step) != std::uint64_t(msg.width) * msg.point_step) {
    e << "row_step = " << msg.row_step << " but width * point_step = " << std::uint64_t(msg.width) * msg.point_step;
    return R::fail(e.str());
  }
  if (std::uint64_t(msg.data.size()) != std::uint64_t(msg.row_step) * msg.height) {
    e << "data has " << msg.data.size()
      << " bytes but height * row_step = " << std::uint64_t(msg.row_step) * msg.height;
    return R::fail(e.str());
  }

  const bool host_big = std::endian::native == std::endian::big;
  const bool swap = msg.is_bigendian != host_big;
  PointCloud c;
  c.width = msg.width;
  c.height = msg.height;
  c.frame_id = msg.frame_id;
  c.stamp_ns = msg.stamp_ns;
  c.points.resize(n);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::size_t finite = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    const std::uint8_t* p = msg.data.data() + i * msg.point_step;
    Eigen::Vector3f v;
    for (int k = 0; k < 3; ++k) {
      const std::uint8_t* q = p + xyz[k]->offset;
      v[k] = xyz[k]->datatype == 7 ? readScalar<float>(q, swap) : float(readScalar<double>(q, swap));
    }
    if (v.allFinite()) {
      ++finite;
    } else {
      v.setConstant(nan);  // one representation of "invalid" downstream
    }
    c.points[i] = v;
  }
  if (finite == 0 && limits.reject_all_invalid) {
    e << "all " << n << " points are NaN/Inf (no valid x, y, z)";
    return R::fail(e.str());
  }
  return R::ok(std::move(c));
}

PointCloud2Layout encodePointCloud2(const PointCloud& cloud) {
  PointCloud2Layout m;
  m.frame_id = cloud.frame_id;
  m.stamp_ns = cloud.stamp_ns;
  m.height = cloud.height;
  m.width = cloud.width;
  m.fields = {{"x", 0, 7, 1}, {"y", 4, 7, 1}, {"z", 8, 7, 1}};
  m.is_bigendian = std::endian::native == std::endian::big;
  m.point_step = 16;
  m.row_step = m.width * m.point_step;
  m.data.assign(std::size_t(m.row_step) * m.height, 0);
  bool dense = true;
  for (std::size_t i = 0; i < cloud.points.size() && i < std::size_t(m.width) * m.height; ++i) {
    std::memcpy(m.data.data() + i * 16, cloud.points[i].data(), 12);
    dense = dense && cloud.points[i].allFinite();
  }
  m.is_dense = dense;
  return m;
}

}  // namespace ece
