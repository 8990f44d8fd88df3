// PCD reading through PCL (any encoding, incl. binary_compressed) for the offline tool and
// the real-scan tests. Kept apart from detector.cpp so pcl/io stays out of the detector.
#include "services/perception/detector.hpp"
#include "services/perception/evaluation.hpp"

#include <pcl/PCLPointCloud2.h>
#include <pcl/conversions.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace ece::perception {

ece::PointCloud loadPcd(const std::string& path) {
  pcl::PointCloud<pcl::PointXYZ> in;
  pcl::PCDReader reader;
  if (reader.read(path, in) < 0) throw std::runtime_error("cannot read PCD file '" + path + "'");
  ece::PointCloud c;
  c.width = in.width;
  c.height = in.height;
  c.frame_id = "sensor";
  c.stamp_ns = std::int64_t(in.header.stamp) * 1000;  // PCL stamps are microseconds
  c.points.reserve(in.size());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const auto& p : in) {
    const Eigen::Vector3f v = p.getVector3fMap();
    c.points.push_back(v.allFinite() ? v : Eigen::Vector3f(nan, nan, nan));
  }
  if (c.points.size() != std::size_t(c.width) * c.height) {
    c.width = std::uint32_t(c.points.size());
    c.height = 1;
  }
  return c;
}

std::vector<std::uint32_t> loadPcdLabels(const std::string& path) {
  pcl::PCLPointCloud2 blob;
  if (pcl::PCDReader().read(path, blob) < 0) throw std::runtime_error("cannot read PCD file '" + path + "'");
  if (std::none_of(blob.fields.begin(), blob.fields.end(), [](const pcl::PCLPointField& f) { return f.name == "label"; }))
    return {};
  pcl::PointCloud<pcl::PointXYZL> cloud;
  pcl::fromPCLPointCloud2(blob, cloud);
  std::vector<std::uint32_t> out;
  out.reserve(cloud.size());
  for (const auto& p : cloud) out.push_back(p.label);
  return out;
}

}  // namespace ece::perception
