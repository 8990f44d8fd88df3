// perception_bench [--scene FILE] [--known-bin] [--config FILE] [--runs N] [--baseline]
// Renders the scene once (default: the built-in Sec. 7.2.2 bin scene, 640 x 480), then runs
// the detector N times on the same organized cloud, printing one JSON object per run, and a
// last object with the medians. --baseline also times plain PCL RANSAC (SACMODEL_PLANE, no
// decimation, no gravity prior, as many planes as the detector's graph has planar ECs) on
// the same cloud in the same run, so the ratio is measured under the same machine load.
#include "common/render/depth_camera.hpp"
#include "services/perception/detector.hpp"
#include "tool_stats.hpp"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <ctime>
#include <iostream>
#include <vector>

namespace {

using ece::perception::tools::median;

// CPU time of this thread: on a shared, oversubscribed machine it is what "on one core"
// means; wall time (time_ms, from the detector) is printed as well.
double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) * 1e3 + double(ts.tv_nsec) * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ECE perception benchmark: rendered depth cloud -> ECE graph"};
  std::string scene_file, config_file;
  int runs = 20;
  bool known_bin = false, baseline = false;
  app.add_option("--scene", scene_file, "scene YAML (common/render/scene.hpp); default: built-in bin scene");
  app.add_option("--config", config_file, "perception YAML config");
  app.add_option("--runs", runs, "number of timed runs")->check(CLI::PositiveNumber);
  app.add_flag("--known-bin", known_bin, "known-bin mode (Sec. 7.2.2)");
  app.add_flag("--baseline", baseline, "also time plain PCL RANSAC on the same cloud");
  CLI11_PARSE(app, argc, argv);
  try {
    const ece::render::Scene scene =
        scene_file.empty() ? ece::render::defaultBinScene() : ece::render::loadSceneFile(scene_file).value();
    ece::perception::DetectorConfig cfg =
        config_file.empty() ? ece::perception::DetectorConfig{} : ece::perception::loadDetectorConfig(config_file);
    if (known_bin) {
      cfg.known_bin.enabled = true;
      if (!scene.bins.empty()) {  // the installation's bin: geometry from the scene
        const auto& b = scene.bins.front();
        cfg.known_bin.inner_length_m = std::max(b.inner_length, b.inner_width);
        cfg.known_bin.inner_width_m = std::min(b.inner_length, b.inner_width);
        cfg.known_bin.wall_height_m = b.wall_height;
        cfg.known_bin.floor_height_m = b.X_WB.translation().z();
      }
    }
    const ece::perception::Detector det(cfg);
    const ece::PointCloud cloud = ece::render::renderCloud(scene);
    const std::string name = scene_file.empty() ? "builtin_bin" : scene_file;
    std::vector<double> t, tb, tc, tbc;
    for (int i = 0; i < runs; ++i) {
      const double c0 = threadCpuMs();
      const ece::perception::Detection r = det.detect(cloud, scene.camera.X_WC);
      const double cpu = threadCpuMs() - c0;
      nlohmann::json j{{"run", i},
                       {"scene", name},
                       {"mode", known_bin ? "known_bin" : "general"},
                       {"width", cloud.width},
                       {"height", cloud.height},
                       {"ok", r.ok()},
                       {"error", ece::perception::toString(r.error)},
                       {"time_ms", r.time_ms},
                       {"cpu_ms", cpu},
                       {"nodes", r.graph ? r.graph->nodes.size() : 0},
                       {"edges", r.graph ? r.graph->edges.size() : 0}};
      t.push_back(r.time_ms);
      tc.push_back(cpu);
      if (baseline) {
        const int planes = r.graph ? int(1 + r.geometry.walls.size()) : 5;
        const double b0 = threadCpuMs();
        const auto b = ece::perception::runRansacBaseline(cloud, planes, det.config().plane_distance_m,
                                                          det.config().ransac_iterations);
        j["baseline_cpu_ms"] = threadCpuMs() - b0;
        tbc.push_back(threadCpuMs() - b0);
        j["baseline_time_ms"] = b.time_ms;
        j["baseline_planes"] = b.planes;
        tb.push_back(b.time_ms);
      }
      std::cout << j.dump() << "\n";
    }
    nlohmann::json s{{"summary", true},
                     {"runs", runs},
                     {"mode", known_bin ? "known_bin" : "general"},
                     {"median_time_ms", median(t)},
                     {"median_cpu_ms", median(tc)}};
    if (baseline) {
      s["median_baseline_time_ms"] = median(tb);
      s["median_baseline_cpu_ms"] = median(tbc);
    }
    std::cout << s.dump() << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "perception_bench: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
