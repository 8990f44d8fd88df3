// ece_detect FILE.pcd|depth.png [--config FILE] [--json] [--overlay out.png] [--labels-out FILE]
//            [--fx F --fy F --cx C --cy C] [--object-type T] [--cardinality N]
//            [--up-hint X Y Z | --camera-pose X Y Z QW QX QY QZ]
// Offline EC detection. Prints the ECE graph as JSON (nodes with "kind" among surface,
// wall, corner, edge, pile, object) plus "ok", "error", "reason", "time_ms".
// The sensor's pose: --camera-pose (X_W_sensor, world z up), else the cloud's frame ("sensor"
// for PCD, "camera_depth_optical_frame" for depth images) under `frames:` in the config;
// when neither gives it the tool estimates gravity from the scene (gravity: scene), as
// recorded scans carry no extrinsics. --labels-out writes one integer per input point
// (row-major, in input order, one per line): the index in the JSON's "nodes" of the node
// the point belongs to (assignPoints, point_labels.hpp), or -1.
// Exit status: 0 detected, 2 detection failed (JSON still printed), 1 bad input/config: a
// bad flag (--up-hint without a direction, an unknown --object-type, non-finite or
// non-positive intrinsics), a file that cannot be read (loadPcd checks a PCD file before
// PCL reads it), --overlay on an unorganized cloud. Exit 1 prints the reason on stderr and
// nothing on stdout: the overlay is checked before detection and written before the
// result is printed, so a printed result is never followed by exit 1.
#include "common/core/object_catalog.hpp"
#include "services/perception/depth_image.hpp"
#include "services/perception/detector.hpp"
#include "services/perception/graph_json.hpp"
#include "services/perception/point_labels.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <sstream>

namespace {

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && std::equal(suffix.rbegin(), suffix.rend(), s.rbegin(),
                                                 [](char a, char b) { return std::tolower(a) == std::tolower(b); });
}

// Per pixel: grey depth, tinted by the node the point belongs to (`node`, assignPoints):
// green on the support surface, blue on walls, red in objects and piles; yellow along convex
// edges. The cloud is organized (checked in main).
void writeOverlay(const std::string& path, const ece::PointCloud& cloud, const ece::perception::Detection& r,
                  const std::vector<int>& node) {
  cv::Mat img(int(cloud.height), int(cloud.width), CV_8UC3, cv::Scalar(0, 0, 0));
  float zmin = 1e9f, zmax = -1e9f;
  for (const auto& p : cloud.points)
    if (p.allFinite()) {
      zmin = std::min(zmin, p.z());
      zmax = std::max(zmax, p.z());
    }
  const auto& g = r.geometry;
  const Eigen::Isometry3d S_inv = g.support.X_WS.inverse();
  for (std::uint32_t v = 0; v < cloud.height; ++v)
    for (std::uint32_t u = 0; u < cloud.width; ++u) {
      const Eigen::Vector3f& p = cloud.at(u, v);
      if (!p.allFinite()) continue;
      const int grey = int(255 - 200 * (p.z() - zmin) / std::max(1e-6f, zmax - zmin));
      const auto gv = static_cast<uchar>(grey);
      cv::Vec3b c{gv, gv, gv};
      const Eigen::Vector3d q = r.X_W_sensor * p.cast<double>();
      const Eigen::Vector3d s = S_inv * q;
      const int k = node[std::size_t(v) * cloud.width + u];
      const ece::EcKind* kind = k >= 0 ? &r.graph->nodes[std::size_t(k)].kind : nullptr;  // none: no node
      if (kind && *kind == ece::EcKind::kSurface) c = cv::Vec3b(uchar(grey / 2), 200, uchar(grey / 2));
      if (kind && *kind == ece::EcKind::kWall) c = cv::Vec3b(220, uchar(grey / 2), uchar(grey / 2));
      for (const auto& e : g.edges) {
        const Eigen::Vector3d along = (e.p1 - e.p0).normalized();
        const Eigen::Vector3d d = q - e.p0;
        if (std::abs(d.dot(e.outward)) < 0.015 && d.dot(along) >= 0 && d.dot(along) <= (e.p1 - e.p0).norm() &&
            std::abs(s.z()) < 0.02)
          c = cv::Vec3b(0, 230, 230);
      }
      if (kind && (*kind == ece::EcKind::kObject || *kind == ece::EcKind::kPile)) c = cv::Vec3b(40, 40, 230);
      img.at<cv::Vec3b>(int(v), int(u)) = c;
    }
  if (!cv::imwrite(path, img)) throw std::runtime_error("cannot write overlay '" + path + "'");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ece_detect: environmental constraints and the ECE graph from a PCD file or a depth image"};
  std::string input, config_file, overlay, labels_out, object_type;
  bool json = false;
  int cardinality = 0;
  ece::perception::PinholeIntrinsics K;
  app.add_option("input", input, "FILE.pcd, or a depth image (16-bit PNG in mm, 32-bit float in m)")->required();
  app.add_option("--config", config_file, "perception YAML config (services/perception/config/perception.yaml)");
  app.add_flag("--json", json, "print the graph as JSON (default: a one-line summary)");
  app.add_option("--overlay", overlay, "write a PNG overlay of the detected ECs");
  app.add_option("--labels-out", labels_out, "write the node index (or -1) of every input point, one per line");
  std::vector<double> camera_pose;
  app.add_option("--camera-pose", camera_pose, "the sensor's pose in the world (z up): X Y Z QW QX QY QZ")->expected(7);
  app.add_option("--fx", K.fx, "depth image focal length x [px]");
  app.add_option("--fy", K.fy, "depth image focal length y [px]");
  app.add_option("--cx", K.cx, "depth image principal point x [px]");
  app.add_option("--cy", K.cy, "depth image principal point y [px]");
  app.add_option("--object-type", object_type, "Table 6.1 type of the order (" + ece::objectTypeNames() + ")");
  app.add_option("--cardinality", cardinality, "pile cardinality from the order (skips the estimate)")
      ->check(CLI::NonNegativeNumber);
  std::vector<double> up_hint;
  app.add_option("--up-hint", up_hint, "sensor-frame 'up' hint for gravity: scene (default from config: 0 -1 0)")
      ->expected(3);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;  // --help, or the flag's error on stderr
  }
  // What CLI11 does not check: each is a bad input, refused before anything is read.
  std::ostringstream bad;
  const Eigen::Vector3d up =
      up_hint.size() == 3 ? Eigen::Vector3d(up_hint[0], up_hint[1], up_hint[2]) : Eigen::Vector3d::UnitZ();
  if (!up.allFinite() || up.norm() < 1e-9)  // the config's up_hint check, and NaN/inf from the shell
    bad << "--up-hint " << up_hint[0] << " " << up_hint[1] << " " << up_hint[2]
        << ": expected a finite, non-zero direction";
  else if (!Eigen::Vector4d(K.fx, K.fy, K.cx, K.cy).allFinite() || !(K.fx > 0 && K.fy > 0))
    bad << "--fx " << K.fx << " --fy " << K.fy << " --cx " << K.cx << " --cy " << K.cy
        << ": expected finite intrinsics, focal lengths > 0";
  else if (!object_type.empty() && !ece::objectTypeFromString(object_type))
    bad << "--object-type " << object_type << ": expected one of " << ece::objectTypeNames();
  else if (camera_pose.size() == 7 && up_hint.size() == 3)
    bad << "--camera-pose and --up-hint: give one (the pose says where up is)";
  else if (camera_pose.size() == 7 &&
           (!Eigen::Map<const Eigen::Matrix<double, 7, 1>>(camera_pose.data()).allFinite() ||
            Eigen::Vector4d(camera_pose[3], camera_pose[4], camera_pose[5], camera_pose[6]).norm() < 1e-9))
    bad << "--camera-pose: expected 7 finite numbers, X Y Z and a non-zero quaternion QW QX QY QZ";
  if (!bad.str().empty()) {
    std::cerr << "ece_detect: " << bad.str() << "\n";
    return 1;
  }
  try {
    ece::perception::DetectorConfig cfg =
        config_file.empty() ? ece::perception::DetectorConfig{} : ece::perception::loadDetectorConfig(config_file);
    ece::PointCloud cloud =
        endsWith(input, ".pcd") ? ece::perception::loadPcd(input) : ece::perception::loadDepthImage(input, K);
    if (cloud.frame_id != cfg.world_frame && !cfg.frames.count(cloud.frame_id))
      cfg.gravity = ece::perception::DetectorConfig::Gravity::kScene;
    if (!overlay.empty() && !cloud.organized()) {
      throw std::runtime_error("--overlay needs an organized cloud (an image); " + input + " is unorganized (" +
                               std::to_string(cloud.width) + " x " + std::to_string(cloud.height) + " points)");
    }
    if (!overlay.empty() && !cv::haveImageWriter(overlay))
      throw std::runtime_error("--overlay " + overlay + ": no image format for this file name (use .png)");
    if (up_hint.size() == 3) cfg.up_hint = up;
    if (camera_pose.size() == 7) cfg.gravity = ece::perception::DetectorConfig::Gravity::kFrame;
    const ece::perception::Detector det(cfg);
    ece::perception::DetectOptions opt;
    if (!object_type.empty()) opt.object_type = object_type;
    if (cardinality > 0) opt.pile_cardinality = cardinality;
    Eigen::Isometry3d X_W_sensor = Eigen::Isometry3d::Identity();
    if (camera_pose.size() == 7) {
      X_W_sensor.translation() = Eigen::Vector3d(camera_pose[0], camera_pose[1], camera_pose[2]);
      X_W_sensor.linear() =
          Eigen::Quaterniond(camera_pose[3], camera_pose[4], camera_pose[5], camera_pose[6]).normalized().toRotationMatrix();
    }
    const ece::perception::Detection r =
        camera_pose.size() == 7 ? det.detect(cloud, X_W_sensor, opt) : det.detect(cloud, opt);
    nlohmann::json out = r.graph ? nlohmann::json::parse(ece::perception::toJson(*r.graph)) : nlohmann::json::object();
    out["ok"] = r.ok();
    out["error"] = ece::perception::toString(r.error);
    out["reason"] = r.reason;
    out["time_ms"] = r.time_ms;
    out["input"] = input;
    out["points"] = r.input_points;
    const std::vector<int> node =
        overlay.empty() && labels_out.empty() ? std::vector<int>{} : ece::perception::assignPoints(cloud, r, cfg);
    if (!overlay.empty()) writeOverlay(overlay, cloud, r, node);
    if (!labels_out.empty()) {
      std::ofstream f(labels_out);
      for (int k : node) f << k << "\n";
      if (!f.flush()) throw std::runtime_error("--labels-out " + labels_out + ": cannot write the file");
    }
    if (json) {
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << input << ": " << (r.ok() ? "ok" : ece::perception::toString(r.error)) << ", "
                << (r.graph ? r.graph->nodes.size() : 0) << " nodes, " << (r.graph ? r.graph->edges.size() : 0)
                << " edges, " << r.time_ms << " ms" << (r.reason.empty() ? "" : " (" + r.reason + ")") << "\n";
    }
    return r.ok() ? 0 : 2;
  } catch (const std::exception& e) {
    std::cerr << "ece_detect: " << e.what() << "\n";
    return 1;
  }
}
