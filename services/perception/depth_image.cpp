#include "services/perception/depth_image.hpp"

#include "common/core/file.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>
#include <stdexcept>

namespace ece::perception {
namespace {

ece::PointCloud fromMat(const cv::Mat& metres, const PinholeIntrinsics& K, const DepthFilter& f,
                        const std::string& frame_id) {
  cv::Mat d = metres;
  if (f.median_kernel == 3 || f.median_kernel == 5) {
    // medianBlur on float images supports kernels 3 and 5; invalid pixels are 0 there.
    cv::Mat z = d.clone();
    z.setTo(0.0f, d != d);
    cv::medianBlur(z, d, f.median_kernel);
  }
  ece::PointCloud c;
  c.width = std::uint32_t(d.cols);
  c.height = std::uint32_t(d.rows);
  c.frame_id = frame_id;
  c.points.resize(std::size_t(d.cols) * std::size_t(d.rows));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < d.rows; ++v) {
    const float* row = d.ptr<float>(v);
    for (int u = 0; u < d.cols; ++u) {
      const float z = row[u];
      Eigen::Vector3f p(nan, nan, nan);
      if (std::isfinite(z) && z > f.min_m && z < f.max_m)
        p = Eigen::Vector3f(float((u - K.cx) / K.fx) * z, float((v - K.cy) / K.fy) * z, z);
      c.points[std::size_t(v) * std::size_t(d.cols) + std::size_t(u)] = p;
    }
  }
  return c;
}

}  // namespace

ece::PointCloud loadDepthImage(const std::string& path, const PinholeIntrinsics& K, const DepthFilter& filter,
                               const std::string& frame_id) {
  // OpenCV says only "cannot read" for a missing file or a directory: say which.
  if (const Result<std::uint64_t> size = ece::regularFileSize(path); !size) throw std::runtime_error(size.error());
  const cv::Mat raw = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  if (raw.empty()) throw std::runtime_error("cannot read depth image '" + path + "'");
  cv::Mat m;
  if (raw.type() == CV_16UC1) {
    raw.convertTo(m, CV_32F, 0.001);
  } else if (raw.type() == CV_32FC1) {
    m = raw;
  } else {
    throw std::runtime_error("depth image '" + path +
                             "': expected 16-bit (mm) or 32-bit float (m) single channel, got type " +
                             std::to_string(raw.type()));
  }
  return fromMat(m, K, filter, frame_id);
}

ece::PointCloud depthToCloud(const float* depth_m, int width, int height, const PinholeIntrinsics& K,
                             const DepthFilter& filter, const std::string& frame_id) {
  const cv::Mat m(height, width, CV_32F, const_cast<float*>(depth_m));
  return fromMat(m, K, filter, frame_id);
}

void saveDepthPng(const std::string& path, const float* depth_m, int width, int height) {
  cv::Mat mm(height, width, CV_16U);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      const float z = depth_m[std::size_t(v) * std::size_t(width) + std::size_t(u)];
      mm.at<std::uint16_t>(v, u) = std::isfinite(z) && z > 0 && z < 65.535f ? std::uint16_t(std::lround(z * 1000)) : 0;
    }
  if (!cv::imwrite(path, mm)) throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace ece::perception
