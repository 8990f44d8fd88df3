// perception_eval DIR [--config FILE] [--up-hint X Y Z]
// Accuracy on labelled real scans: every .pcd in DIR (sorted by name, numbers by value) that
// has a `label` field in the mOSD convention (0 invalid, 1-9 the supporting surface, 20-29
// the first object, 30-39 the second, ...) is detected as ece_detect would (gravity from the
// scene unless the config lists the sensor frame), each point is assigned to a graph node
// (assignPoints), and one JSON line per scene is printed:
//   support_iou, support_precision, support_recall  detected surface points vs labels 1-9
//   walls                                           wall nodes (a cropped tabletop has none)
//   objects_found / objects_total                   labelled objects with >= 50 % of their
//                                                   points in one object or pile node
//   object_nodes, time_ms, error, reason
// and a last line with "summary": true. Exit status 0 when every scene was read, 1 otherwise.
#include "services/perception/detector.hpp"
#include "services/perception/evaluation.hpp"
#include "tool_stats.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <vector>

namespace {

using ece::perception::tools::median;

namespace fs = std::filesystem;

// "learn4" before "learn12".
bool byName(const fs::path& a, const fs::path& b) {
  const std::string x = a.stem().string(), y = b.stem().string();
  const auto digits = [](const std::string& s) { return s.find_first_of("0123456789"); };
  const std::size_t i = digits(x), j = digits(y);
  if (i != std::string::npos && j != std::string::npos && x.substr(0, i) == y.substr(0, j)) {
    const std::string nx = x.substr(i), ny = y.substr(j);
    if (nx.size() != ny.size()) return nx.size() < ny.size();
  }
  return x < y;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"perception_eval: the detector against labelled scans (mOSD labels)"};
  std::string dir, config_file;
  std::vector<double> up_hint;
  app.add_option("dir", dir, "folder of labelled .pcd files")->required();
  app.add_option("--config", config_file, "perception YAML config (default: the built-in defaults)");
  app.add_option("--up-hint", up_hint, "sensor-frame 'up' hint for gravity: scene (default from config)")->expected(3);
  CLI11_PARSE(app, argc, argv);
  try {
    ece::perception::DetectorConfig cfg =
        config_file.empty() ? ece::perception::DetectorConfig{} : ece::perception::loadDetectorConfig(config_file);
    if (up_hint.size() == 3) cfg.up_hint = Eigen::Vector3d(up_hint[0], up_hint[1], up_hint[2]);
    if (!fs::is_directory(dir)) throw std::runtime_error("'" + dir + "' is not a directory");
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(dir))
      if (e.is_regular_file() && e.path().extension() == ".pcd") files.push_back(e.path());
    std::sort(files.begin(), files.end(), byName);
    if (files.empty()) throw std::runtime_error("no .pcd file in '" + dir + "'");

    int scenes = 0, read_errors = 0, iou_ok = 0, walls_total = 0, scenes_with_walls = 0, found = 0, total = 0;
    std::vector<double> ious, times;
    for (const fs::path& f : files) {
      nlohmann::json line;
      line["scene"] = f.filename().string();
      std::vector<std::uint32_t> labels;
      ece::PointCloud cloud;
      try {
        labels = ece::perception::loadPcdLabels(f.string());
        cloud = ece::perception::loadPcd(f.string());
      } catch (const std::exception& e) {
        line["error"] = "read_failed";
        line["reason"] = e.what();
        std::cout << line.dump() << std::endl;
        ++read_errors;
        continue;
      }
      if (labels.empty()) continue;  // not a labelled scan
      if (labels.size() != cloud.points.size()) {
        line["error"] = "read_failed";
        line["reason"] = "labels and points differ in number";
        std::cout << line.dump() << std::endl;
        ++read_errors;
        continue;
      }
      ece::perception::DetectorConfig c = cfg;
      if (cloud.frame_id != c.world_frame && !c.frames.count(cloud.frame_id))
        c.gravity = ece::perception::DetectorConfig::Gravity::kScene;
      const ece::perception::Detector det(c);
      const ece::perception::Detection r = det.detect(cloud);
      const ece::perception::LabelScore sc = ece::perception::scoreAgainstLabels(cloud, labels, r, c);
      line["support_iou"] = sc.support_iou;
      line["support_precision"] = sc.support_precision;
      line["support_recall"] = sc.support_recall;
      line["walls"] = sc.walls;
      line["objects_found"] = sc.objects_found;
      line["objects_total"] = sc.objects_total;
      line["object_nodes"] = sc.object_nodes;
      line["time_ms"] = r.time_ms;
      line["error"] = ece::perception::toString(r.error);
      line["reason"] = r.reason;
      std::cout << line.dump() << std::endl;
      ++scenes;
      iou_ok += sc.support_iou >= 0.9;
      walls_total += sc.walls;
      scenes_with_walls += sc.walls > 0;
      found += sc.objects_found;
      total += sc.objects_total;
      ious.push_back(sc.support_iou);
      times.push_back(r.time_ms);
    }
    nlohmann::json s;
    s["summary"] = true;
    s["scenes"] = scenes;
    s["read_errors"] = read_errors;
    s["support_iou_min"] = ious.empty() ? 0.0 : *std::min_element(ious.begin(), ious.end());
    s["support_iou_median"] = median(ious);
    s["scenes_support_iou_ge_0_9"] = iou_ok;
    s["walls_total"] = walls_total;
    s["scenes_with_walls"] = scenes_with_walls;
    s["objects_found"] = found;
    s["objects_total"] = total;
    s["objects_found_fraction"] = total ? double(found) / total : 0.0;
    s["time_ms_median"] = median(times);
    std::cout << s.dump() << std::endl;
    return read_errors ? 1 : 0;
  } catch (const std::exception& e) {
    std::cerr << "perception_eval: " << e.what() << "\n";
    return 1;
  }
}
