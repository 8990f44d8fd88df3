#include "common/convert/point_cloud.hpp"

#include <cmath>
#include <cstring>
#include <limits>

namespace ece::convert {

ece::PointCloud2Layout toLayout(ece::msg::PointCloud&& msg) {
  ece::PointCloud2Layout l;
  l.frame_id = msg.header().frame_id();
  l.stamp_ns = static_cast<std::int64_t>(msg.header().stamp().sec()) * 1000000000 + msg.header().stamp().nanosec();
  l.height = msg.height();
  l.width = msg.width();
  for (const auto& f : msg.fields()) l.fields.push_back({f.name(), f.offset(), f.datatype(), f.count()});
  l.is_bigendian = msg.is_bigendian();
  l.point_step = msg.point_step();
  l.row_step = msg.row_step();
  l.data = std::move(msg.data());
  l.is_dense = msg.is_dense();
  return l;
}

ece::msg::PointCloud toMsg(const ece::PointCloud2Layout& l) {
  ece::msg::PointCloud m;
  m.header().frame_id(l.frame_id);
  // Floor division so that stamps before the epoch keep nanosec in [0, 1e9).
  std::int64_t sec = l.stamp_ns / 1000000000, ns = l.stamp_ns % 1000000000;
  if (ns < 0) ns += 1000000000, --sec;
  m.header().stamp().sec(static_cast<std::int32_t>(sec));
  m.header().stamp().nanosec(static_cast<std::uint32_t>(ns));
  m.height(l.height);
  m.width(l.width);
  for (const auto& f : l.fields) {
    ece::msg::PointField pf;
    pf.name(f.name);
    pf.offset(f.offset);
    pf.datatype(f.datatype);
    pf.count(f.count);
    m.fields().push_back(pf);
  }
  m.is_bigendian(l.is_bigendian);
  m.point_step(l.point_step);
  m.row_step(l.row_step);
  m.data(l.data);
  m.is_dense(l.is_dense);
  return m;
}

Result<DepthMetres> fromMsg(const ece::msg::DepthImage& msg) {
  using R = Result<DepthMetres>;
  const std::string& enc = msg.encoding();
  const std::size_t bytes = enc == "16UC1" ? 2 : enc == "32FC1" ? 4 : 0;
  if (bytes == 0) return R::fail("encoding '" + enc + "' is not 16UC1 (mm) or 32FC1 (m)");
  if (msg.width() == 0 || msg.height() == 0)
    return R::fail("width x height = " + std::to_string(msg.width()) + " x " + std::to_string(msg.height()) +
                   ": empty image");
  // 16384 x 16384 is far beyond any depth camera; it also keeps the products below in range.
  if (msg.width() > 16384 || msg.height() > 16384) return R::fail("width x height exceeds 16384 x 16384");
  if (msg.step() < msg.width() * bytes) {
    return R::fail("step = " + std::to_string(msg.step()) + " but width * " + std::to_string(bytes) + " = " +
                   std::to_string(msg.width() * bytes));
  }
  if (msg.data().size() != static_cast<std::size_t>(msg.step()) * msg.height()) {
    return R::fail("data has " + std::to_string(msg.data().size()) +
                   " bytes but step * height = " + std::to_string(static_cast<std::size_t>(msg.step()) * msg.height()));
  }
  for (const auto& [name, v] : {std::pair{"fx", msg.fx()}, {"fy", msg.fy()}}) {
    if (!std::isfinite(v) || v <= 0)
      return R::fail(std::string(name) + " = " + std::to_string(v) + " is not a positive focal length");
  }
  if (!std::isfinite(msg.cx()) || !std::isfinite(msg.cy())) return R::fail("cx/cy is not finite");
  DepthMetres d;
  d.frame_id = msg.header().frame_id();
  d.stamp_ns = static_cast<std::int64_t>(msg.header().stamp().sec()) * 1000000000 + msg.header().stamp().nanosec();
  d.width = static_cast<int>(msg.width());
  d.height = static_cast<int>(msg.height());
  d.fx = msg.fx(), d.fy = msg.fy(), d.cx = msg.cx(), d.cy = msg.cy();
  d.depth_m.resize(static_cast<std::size_t>(d.width) * d.height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < d.height; ++v) {
    const std::uint8_t* row = msg.data().data() + static_cast<std::size_t>(v) * msg.step();
    for (int u = 0; u < d.width; ++u) {
      float z;  // little-endian on the wire (IDL comment), as on every supported host
      if (bytes == 2) {
        std::uint16_t mm;
        std::memcpy(&mm, row + 2 * u, 2);
        z = mm == 0 ? nan : static_cast<float>(mm) * 1e-3f;
      } else {
        std::memcpy(&z, row + 4 * u, 4);
        if (!std::isfinite(z) || z <= 0) z = nan;
      }
      d.depth_m[static_cast<std::size_t>(v) * d.width + u] = z;
    }
  }
  return R::ok(std::move(d));
}

}  // namespace ece::convert
