#pragma once
// Scene description for the depth-camera model (bins, tables, walls, Table 6.1 objects).
//
//   Scene s = loadSceneFile("bin.yaml").value();    // or its error, naming the field
//   DepthImage d = renderDepth(s.camera, s, s.noise); // depth_camera.hpp
//   GroundTruth gt = groundTruth(s);                // ground_truth.hpp
//
// World frame W: z up (against gravity), metres. Every pose is X_W<thing>.
//
// YAML format (all keys optional except where noted; see scenes/*.yaml):
//   camera: {width, height, fx, fy, cx, cy,
//            pose: {xyz: [..], rpy_deg: [..]} | look_at: {eye: [..], target: [..], up: [0,0,1]}}
//   noise:  {sigma_m, sigma_quadratic, dropout, seed}
//   ground_z: 0.0                       # infinite floor plane at this height (omit for none)
//   bins:   [{name, pose, inner_size: [length, width], wall_height, wall_thickness, floor_thickness}]
//   tables: [{name, pose, size: [length, width], thickness}]
//   walls:  [{name, pose, size: [length, height], thickness}]
//   objects: [{type: a name of the object catalog (common/core/object_catalog.hpp), pose, pile: name}]
// pose: {xyz: [x, y, z], rpy_deg: [r, p, y]} or {xyz: [..], yaw_deg: y}.
// Bin pose: the top of the floor at the inner centre, x along the length.
// Table pose: the centre of the top surface. Wall pose: the centre of its bottom, x along
// its length, y through its thickness. Object pose: its centre (cylinder axis along z).

#include "common/core/object_catalog.hpp"
#include "common/core/result.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ece::render {

struct Intrinsics {
  std::uint32_t width = 640;
  std::uint32_t height = 480;
  double fx = 525.0, fy = 525.0;  // Kinect-class defaults
  double cx = 319.5, cy = 239.5;
};

// Optical frame C: z forward, x right, y down (as ROS *_optical_frame).
struct Camera {
  Intrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  std::string frame_id = "camera_depth_optical_frame";
};

// X_WC for a camera at eye looking at target (optical frame).
Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                         const Eigen::Vector3d& up = Eigen::Vector3d::UnitZ());

struct NoiseModel {
  double sigma_m = 0.0;          // constant part of the depth standard deviation
  double sigma_quadratic = 0.0;  // + sigma_quadratic * z^2 (structured-light sensors)
  double dropout = 0.0;          // probability that a pixel returns no depth
  std::uint64_t seed = 1;
};

struct Bin {
  std::string name;
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  double inner_length = 0.595, inner_width = 0.395;  // Sec. 7.2.2 / Ocado bin
  double wall_height = 0.18, wall_thickness = 0.01, floor_thickness = 0.01;
};

struct Table {
  std::string name;
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
  double length = 0.8, width = 0.6, thickness = 0.03;
};

struct Wall {
  std::string name;
  Eigen::Isometry3d X_WW = Eigen::Isometry3d::Identity();
  double length = 1.0, height = 0.3, thickness = 0.02;
};

struct Object {
  ObjectType type = ObjectType::kTennisBall;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  std::string pile;  // objects sharing a name form one pile; empty = a single object
};

struct Scene {
  Camera camera;
  NoiseModel noise;
  std::optional<double> ground_z;
  std::vector<Bin> bins;
  std::vector<Table> tables;
  std::vector<Wall> walls;
  std::vector<Object> objects;
};

Result<Scene> loadSceneFile(const std::string& path);
Result<Scene> parseScene(const std::string& yaml_text);
std::string toYaml(const Scene& scene);  // round-trips through parseScene

// Random scenes for accuracy tests and benchmarks: a bin or a table (optionally with a
// wall behind it), one or two piles/objects of one Table 6.1 type placed either against a
// wall/corner or well away from every EC, a camera above looking down with a random tilt.
Scene randomScene(std::uint64_t seed);
// The built-in benchmark scene: the Sec. 7.2.2 bin with a tennis-ball pile in a corner.
Scene defaultBinScene();

}  // namespace ece::render
