#pragma once
// ece_perception: environmental-constraint detection -> ECE graph (thesis Sec. 6.2.2 line 3
// of Alg. 8, Sec. 7.2.2). No DDS, no PCL in this header.
//
//   DetectorConfig cfg = loadDetectorConfig("services/perception/config/perception.yaml");
//   cfg.frames["camera_depth_optical_frame"] = X_WC;   // or in the YAML under `frames:`
//   Detector det(cfg);
//   Result<PointCloud> in = decodePointCloud2(msg_fields);  // common/pointcloud
//   if (!in) -> report in.error()
//   Detection r = det.detect(*in);                      // thread-safe: const, no shared state
//   if (r.ok()) publish(*r.graph); else report(r.reason);  // r.error says which failure
//
// Frames: the cloud's frame_id is looked up in cfg.frames (X_W<frame>, world z up); the world
// frame itself maps to identity. `gravity: scene` instead estimates "up" from the largest
// planes (for recorded scans without extrinsics; cfg.up_hint narrows the choice).
// Modes: general (support surface, walls, corners, edges, objects/piles) or known-bin
// (cfg.known_bin.enabled: only the bin pose from two perpendicular walls, then the
// predefined bin graph; Sec. 7.2.2's task-tailored detector).

#include "common/core/result.hpp"
#include "common/ece_graph/ece_graph.hpp"
#include "common/pointcloud/point_cloud.hpp"
#include "services/perception/geometry.hpp"

#include <Eigen/Geometry>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

namespace ece::perception {

struct KnownBinConfig {
  bool enabled = false;
  double inner_length_m = 0.595, inner_width_m = 0.395, wall_height_m = 0.18;  // Sec. 7.2.2 bin
  double floor_height_m = 0.01;  // world z of the bin floor (fixed installation)
  int stride = 8;                // pixel stride for the wall search (organized clouds)
  int pile_stride = 4;           // pixel stride for the pile box
};

struct DetectorConfig {
  // Frames: X_W<frame_id> for every frame a cloud may arrive in. "world" is implicit.
  std::string world_frame = "world";
  std::map<std::string, Eigen::Isometry3d> frames;
  enum class Gravity { kFrame, kScene } gravity = Gravity::kFrame;
  // gravity: scene: a sensor-frame hint of "up" (optical frames: (0 -1 0) is image up). Set,
  // "up" is the largest plane within 60 deg of it; unset, the largest plane, with image up
  // breaking ties (Detector::Impl::estimateUp).
  std::optional<Eigen::Vector3d> up_hint;

  // Input filtering.
  // Every n-th pixel in u and v. 3 (640x480 -> 214x160) meets the 30 ms budget with all
  // accuracy targets (2 gives ~1.5 mm better worst-case wall offsets at ~2.3x the time).
  int organized_stride = 3;
  double voxel_leaf_m = 0.01;  // unorganized clouds: voxel-grid leaf
  double max_range_m = 4.0;    // from the sensor
  Eigen::Vector3d crop_min_W = Eigen::Vector3d::Constant(-1e3), crop_max_W = Eigen::Vector3d::Constant(1e3);

  // Planes (RANSAC on a subsample, inliers on all points, least-squares refit).
  int ransac_points = 3000;
  int ransac_iterations = 400;
  double plane_distance_m = 0.006;
  double horizontal_tolerance_deg = 10;
  double vertical_tolerance_deg = 6;
  int max_horizontal_planes = 5;
  double min_support_fraction = 0.04;  // of the filtered points
  // A horizontal plane standing on the support replaces it when its short side is at least
  // this (a table over the floor) or walls rise around it (a bin floor); smaller, unwalled
  // ones are object tops (README "Algorithm", step 3).
  double support_min_platform_m = 0.35;
  int max_walls = 6;
  std::size_t min_wall_points = 60;
  double min_wall_height_m = 0.08;  // above the support surface (cube faces are not walls)
  double min_wall_length_m = 0.12;
  double max_wall_gap_m = 0.05;  // wall foot above the support surface / beyond its side
  double max_wall_thickness_m = 0.03;  // a vertical face whose top reaches farther back is an object's side
  double connect_cell_m = 0.03;  // connected-component grid for plane inliers (> 2x point spacing)
  double corner_max_gap_m = 0.08;
  double side_tolerance_m = 0.05;
  double edge_drop_m = 0.05;  // convex edge: points this far below the surface beyond it
  std::size_t edge_min_points = 10;

  // Objects.
  double object_min_height_m = 0.012;  // above the support plane
  double max_object_height_m = 0.5;
  double wall_clearance_m = 0.008;  // points this close to a wall belong to it
  double cluster_tolerance_m = 0.02;
  std::size_t min_cluster_points = 12;
  double heightmap_cell_m = 0.006;
  // The bin's good (Table 6.1 name; one type per bin, Sec. 6.2.3): its size turns a cluster's
  // volume into a pile cardinality. "" = unknown: every cluster is one object with its
  // measured box (a tennis ball's size says nothing about a box's count).
  std::string object_type;
  int pile_cardinality = 0;                     // > 0: given by the order, not estimated

  GraphParams graph;
  KnownBinConfig known_bin;
};

// Throw ece::Error naming the key ("planes.distance_m: must be > 0"); loadDetectorConfig
// puts the file name first.
DetectorConfig parseDetectorConfig(const std::string& yaml_text);
DetectorConfig loadDetectorConfig(const std::string& path);

enum class DetectError { kNone, kEmptyCloud, kUnknownFrame, kNoSupportSurface, kNoObject, kNoBin };
const char* toString(DetectError e);  // "none", "empty_cloud", "unknown_frame", ...

struct DetectOptions {
  std::optional<int> pile_cardinality;  // from the order; overrides the estimate
  std::optional<std::string> object_type;
};

// What detect() found: the graph and its geometry, or why there is none (error, reason).
struct Detection {
  DetectError error = DetectError::kNone;
  std::string reason;                  // human-readable, empty on success
  std::optional<ece::EceGraph> graph;  // set whenever a support surface was found
  SceneGeometry geometry;              // what the graph was built from
  Eigen::Isometry3d X_W_sensor = Eigen::Isometry3d::Identity();
  std::size_t input_points = 0, used_points = 0;
  double time_ms = 0;
  bool ok() const { return error == DetectError::kNone; }
};

class Detector {
 public:
  explicit Detector(DetectorConfig config);  // throws ece::Error on inconsistent values
  ~Detector();
  Detector(Detector&&) noexcept;
  Detector& operator=(Detector&&) noexcept;

  const DetectorConfig& config() const;
  // Cloud in a frame listed in config().frames (or the world frame).
  Detection detect(const ece::PointCloud& cloud, const DetectOptions& options = {}) const;
  // Cloud with an explicit sensor pose (ignores frame_id).
  Detection detect(const ece::PointCloud& cloud, const Eigen::Isometry3d& X_W_sensor,
                   const DetectOptions& options = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The comparison baseline: plain PCL RANSAC (SACMODEL_PLANE, no normals, no gravity prior)
// extracting up to max_planes planes from the same cloud, every pixel, no decimation.
struct BaselineResult {
  int planes = 0;
  std::size_t points = 0;
  double time_ms = 0;
};
BaselineResult runRansacBaseline(const ece::PointCloud& cloud, int max_planes, double distance_m, int max_iterations);

// Unorganized/organized PCD files (pcd_io.cpp): x, y, z fields (float or double), ascii,
// binary or binary_compressed. The file is checked first (pcd_header.hpp: a regular file,
// its header, POINTS <= DecodeLimits::max_points, the body's size, every ascii row), then
// PCL reads binary bodies. Frame "sensor"; points with a non-finite coordinate are NaN.
// Throws ece::Error (a std::runtime_error) naming the file and the problem, e.g.
// "scan.pcd: header claims 1000000000 points, the limit is 50000000".
ece::PointCloud loadPcd(const std::string& path);
// The same from the file's bytes (tests, fuzzing); the error has no file name.
Result<ece::PointCloud> parsePcd(std::string_view bytes);

}  // namespace ece::perception
