#include "common/convert/point_cloud.hpp"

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

}  // namespace ece::convert
