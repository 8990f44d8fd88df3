#pragma once
// Pinhole depth camera by ray casting against the scene's primitives.
//
//   DepthImage d = renderDepth(scene.camera, scene, scene.noise);
//   PointCloud c = toPointCloud(d, scene.camera);   // organized, camera optical frame
//
// depth_m holds the z coordinate in the optical frame (what depth sensors report), NaN
// where the ray hits nothing or the pixel dropped out.

#include "common/pointcloud/point_cloud.hpp"
#include "common/render/scene.hpp"

#include <vector>

namespace ece::render {

struct DepthImage {
  std::uint32_t width = 0, height = 0;
  std::vector<float> depth_m;  // row-major
  float at(std::uint32_t u, std::uint32_t v) const { return depth_m[std::size_t(v) * width + u]; }
};

// Noise: depth += N(0, sigma_m + sigma_quadratic * z^2), then dropout with probability
// `dropout`; deterministic for a given seed. Rays beyond max_range_m return NaN.
DepthImage renderDepth(const Camera& camera, const Scene& scene, const NoiseModel& noise, double max_range_m = 10.0);

// Back-projects a depth image; stamp_ns and frame_id from the arguments / camera.
ece::PointCloud toPointCloud(const DepthImage& depth, const Camera& camera, std::int64_t stamp_ns = 0);

// Convenience: render + back-project with the scene's own camera and noise.
ece::PointCloud renderCloud(const Scene& scene);

}  // namespace ece::render
