#include "common/core/file.hpp"
#include "common/core/yaml.hpp"
#include "services/perception/detector.hpp"

#include <cmath>

namespace ece::perception {
namespace {

[[noreturn]] void bad(const std::string& key, const std::string& what) { ece::yaml::fail(key, what); }

// Reads parent[key] into v if present; the error names "section.key".
template <typename T>
void get(const YAML::Node& parent, const std::string& section, const char* key, T& v) {
  ece::yaml::read(parent, section, key, &v);
}

// Counts: ece::yaml reads ints; a count may not be negative.
void get(const YAML::Node& parent, const std::string& section, const char* key, std::size_t& v) {
  int n = 0;
  if (!ece::yaml::read(parent, section, key, &n)) return;
  if (n < 0) bad(ece::yaml::child(section, key), "must be >= 0");
  v = std::size_t(n);
}

// A section of the file: absent, empty or a map.
YAML::Node section(const YAML::Node& root, const char* key) {
  YAML::Node n = root[key];
  if (n && !n.IsNull() && !n.IsMap()) bad(key, "expected a map");
  return n;
}

void positive(double v, const std::string& key) {
  if (!(v > 0) || !std::isfinite(v)) bad(key, "must be > 0");
}

DetectorConfig parse(const YAML::Node& root) {
  DetectorConfig c;
  if (root.IsNull()) return c;
  if (!root.IsMap()) bad("perception config", "expected a map at the top level");
  get(root, "", "world_frame", c.world_frame);
  if (const YAML::Node f = root["frames"]) {
    if (!f.IsMap()) bad("frames", "expected a map frame_id -> pose");
    for (const auto& kv : f) {
      const std::string name = ece::yaml::text(kv.first, "frames");
      c.frames[name] = ece::yaml::pose(kv.second, "frames." + name);
    }
  }
  if (root["gravity"]) {
    const std::string g = ece::yaml::text(root["gravity"], "gravity");
    if (g == "frame")
      c.gravity = DetectorConfig::Gravity::kFrame;
    else if (g == "scene")
      c.gravity = DetectorConfig::Gravity::kScene;
    else
      bad("gravity", "'" + g + "' is not 'frame' or 'scene'");
  }
  if (root["up_hint"] && !(root["up_hint"].IsSequence() && root["up_hint"].size() == 0)) {
    c.up_hint = ece::yaml::vector3(root["up_hint"], "up_hint");
    if (!c.up_hint->allFinite() || c.up_hint->norm() < 1e-9)
      bad("up_hint", "must be a finite, non-zero vector (or [])");
  }
  if (const YAML::Node n = section(root, "input")) {
    get(n, "input", "organized_stride", c.organized_stride);
    get(n, "input", "voxel_leaf_m", c.voxel_leaf_m);
    get(n, "input", "max_range_m", c.max_range_m);
    if (n["crop_min"]) c.crop_min_W = ece::yaml::vector3(n["crop_min"], "input.crop_min");
    if (n["crop_max"]) c.crop_max_W = ece::yaml::vector3(n["crop_max"], "input.crop_max");
    if (c.organized_stride < 1) bad("input.organized_stride", "must be >= 1");
    if (c.voxel_leaf_m < 0) bad("input.voxel_leaf_m", "must be >= 0");
    positive(c.max_range_m, "input.max_range_m");
    if ((c.crop_min_W.array() >= c.crop_max_W.array()).any())
      bad("input.crop_min", "must be below crop_max in every axis");
  }
  if (const YAML::Node n = section(root, "planes")) {
    const std::string s = "planes";
    get(n, s, "ransac_points", c.ransac_points);
    get(n, s, "ransac_iterations", c.ransac_iterations);
    get(n, s, "distance_m", c.plane_distance_m);
    get(n, s, "horizontal_tolerance_deg", c.horizontal_tolerance_deg);
    get(n, s, "vertical_tolerance_deg", c.vertical_tolerance_deg);
    get(n, s, "max_horizontal_planes", c.max_horizontal_planes);
    get(n, s, "min_support_fraction", c.min_support_fraction);
    get(n, s, "min_platform_m", c.support_min_platform_m);
    get(n, s, "max_walls", c.max_walls);
    get(n, s, "min_wall_points", c.min_wall_points);
    get(n, s, "min_wall_height_m", c.min_wall_height_m);
    get(n, s, "min_wall_length_m", c.min_wall_length_m);
    get(n, s, "max_wall_gap_m", c.max_wall_gap_m);
    get(n, s, "max_wall_thickness_m", c.max_wall_thickness_m);
    get(n, s, "connect_cell_m", c.connect_cell_m);
    get(n, s, "corner_max_gap_m", c.corner_max_gap_m);
    get(n, s, "side_tolerance_m", c.side_tolerance_m);
    get(n, s, "edge_drop_m", c.edge_drop_m);
    get(n, s, "edge_min_points", c.edge_min_points);
    positive(c.plane_distance_m, "planes.distance_m");
    positive(c.connect_cell_m, "planes.connect_cell_m");
    positive(c.support_min_platform_m, "planes.min_platform_m");
    positive(c.max_wall_thickness_m, "planes.max_wall_thickness_m");
    positive(c.horizontal_tolerance_deg, "planes.horizontal_tolerance_deg");
    positive(c.vertical_tolerance_deg, "planes.vertical_tolerance_deg");
    if (c.ransac_points < 10) bad("planes.ransac_points", "must be >= 10");
    if (c.ransac_iterations < 1) bad("planes.ransac_iterations", "must be >= 1");
  }
  if (const YAML::Node n = section(root, "objects")) {
    const std::string s = "objects";
    get(n, s, "min_height_m", c.object_min_height_m);
    get(n, s, "max_height_m", c.max_object_height_m);
    get(n, s, "wall_clearance_m", c.wall_clearance_m);
    get(n, s, "cluster_tolerance_m", c.cluster_tolerance_m);
    get(n, s, "min_cluster_points", c.min_cluster_points);
    get(n, s, "heightmap_cell_m", c.heightmap_cell_m);
    get(n, s, "object_type", c.object_type);
    get(n, s, "pile_cardinality", c.pile_cardinality);
    positive(c.cluster_tolerance_m, "objects.cluster_tolerance_m");
    positive(c.heightmap_cell_m, "objects.heightmap_cell_m");
    if (c.pile_cardinality < 0) bad("objects.pile_cardinality", "must be >= 0 (0 = estimate)");
  }
  if (const YAML::Node n = section(root, "graph")) {
    const std::string s = "graph";
    get(n, s, "hand_width_m", c.graph.hand.hand_width_m);
    get(n, s, "finger_length_m", c.graph.hand.finger_length_m);
    get(n, s, "orientation_step_deg", c.graph.orientation_step_deg);
    get(n, s, "wall_yaw_tolerance_deg", c.graph.wall_yaw_tolerance_deg);
    get(n, s, "corner_yaw_tolerance_deg", c.graph.corner_yaw_tolerance_deg);
    get(n, s, "edge_yaw_tolerance_deg", c.graph.edge_yaw_tolerance_deg);
    get(n, s, "wall_region_depth_m", c.graph.wall_region_depth_m);
    get(n, s, "corner_region_size_m", c.graph.corner_region_size_m);
    positive(c.graph.hand.hand_width_m, "graph.hand_width_m");
    positive(c.graph.hand.finger_length_m, "graph.finger_length_m");
    if (c.graph.orientation_step_deg <= 0 || 360 % c.graph.orientation_step_deg != 0)
      bad("graph.orientation_step_deg", "must divide 360");
  }
  if (const YAML::Node n = section(root, "known_bin")) {
    const std::string s = "known_bin";
    KnownBinConfig& k = c.known_bin;
    get(n, s, "enabled", k.enabled);
    if (n["inner_size"]) {
      const std::vector<double> v = ece::yaml::numbers(n["inner_size"], "known_bin.inner_size", 2);  // [length, width]
      k.inner_length_m = v[0];
      k.inner_width_m = v[1];
      if (!(k.inner_length_m >= k.inner_width_m && k.inner_width_m > 0))
        bad("known_bin.inner_size", "need length >= width > 0");
    }
    get(n, s, "wall_height_m", k.wall_height_m);
    get(n, s, "floor_height_m", k.floor_height_m);
    get(n, s, "stride", k.stride);
    get(n, s, "pile_stride", k.pile_stride);
    positive(k.wall_height_m, "known_bin.wall_height_m");
    if (k.stride < 1 || k.pile_stride < 1) bad("known_bin.stride", "must be >= 1");
  }
  return c;
}

}  // namespace

DetectorConfig parseDetectorConfig(const std::string& text) {
  return parse(ece::yaml::load(text, "perception config"));
}

DetectorConfig loadDetectorConfig(const std::string& path) {
  const ece::Result<std::string> text = ece::readFile(path);
  if (!text) throw ece::Error(text.error());
  const YAML::Node root = ece::yaml::load(*text, path);
  try {
    return parse(root);
  } catch (const ece::Error& e) {
    throw ece::Error(path + ": " + e.what());
  }
}

}  // namespace ece::perception
