#pragma once
// The simulated world around the robot: a common/render scene (bins, tables, walls, objects,
// camera) plus what the simulator adds -- a tilted bin, piles generated at seeded random
// positions, a tote where released objects count as delivered -- and the environment the
// contact model touches (robot::Environment, the planners' geometry types).
//
// Scene section (config/simulator.yaml, README "Scene"):
//   scene:
//     file: FILE.yaml          # optional common/render scene; its keys are read first
//     camera/noise/ground_z/bins/tables/walls/objects: ...   common/render format
//     bin_tilt_deg: 5          # tilt the first bin (Sec. 6.2.3) so that ...
//     bin_tilt_toward: -x      # ... this wall (+x, -x, +y, -y of the bin) is the low one
//     seed: 1                  # pile positions and returned objects
//     piles: [{type: tennis_ball_60g, count: 15, at: wall | corner | centre, side: -x | [-x, -y]}]
//     tote: {xyz: [..], size: [..]}   # box region (centre, full extents) of the delivery tote
//
// Obstacle (surface) names: "<bin>_floor", "<bin>_wall_0..3" (the bin's +x, -x, +y, -y
// walls), "<table>", "<wall>", "ground".
#include "common/core/result.hpp"
#include "common/render/scene.hpp"
#include "common/robot/collision.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>

#include <optional>
#include <random>
#include <string>
#include <vector>

namespace ece::simulator {

struct PileSpec {
  ObjectType type = ObjectType::kTennisBall;
  int count = 0;
  std::string at = "centre";   // "wall", "corner", "centre"
  int wall_a = 1, wall_b = 3;  // bin walls (0 +x, 1 -x, 2 +y, 3 -y) the pile leans on
};

struct Tote {
  Eigen::Vector3d centre_W = Eigen::Vector3d(0.0, 0.6, 0.2);
  Eigen::Vector3d size = Eigen::Vector3d(0.3, 0.3, 0.4);
  bool contains(const Eigen::Vector3d& p_W) const {
    return ((p_W - centre_W).cwiseAbs() - 0.5 * size).maxCoeff() <= 0.0;
  }
};

struct SceneSpec {
  render::Scene base;
  double bin_tilt_deg = 0;
  int bin_tilt_toward = 1;  // wall index
  std::uint64_t seed = 1;
  std::vector<PileSpec> piles;
  std::optional<Tote> tote;
};

// The `scene:` section; relative file paths against base_dir. Errors name the key.
Result<SceneSpec> parseSceneSpec(const YAML::Node& node, const std::string& base_dir,
                                 const std::string& where = "scene");

enum class DropOutcome { kReturned, kDelivered, kLost };
const char* toString(DropOutcome o);

class SimScene {
 public:
  // Builds the scene (tilts the bin, places the piles); fails naming the pile that does not fit.
  static Result<SimScene> create(const SceneSpec& spec);

  const render::Scene& renderScene() const { return scene_; }  // the objects in the world now
  const robot::Environment& environment() const { return env_; }
  const std::optional<Tote>& tote() const { return tote_; }
  // Environment surfaces that count as walls for the pile model (bin walls, scene walls).
  bool isWall(int obstacle) const { return wall_obstacle_[static_cast<size_t>(obstacle)]; }

  // Objects of the pile the point is in: the objects within `radius` of p_W, every object
  // of the same type touching them and every object of their named piles (transitively).
  // Empty when none is near.
  std::vector<int> pileAt(const Eigen::Vector3d& p_W, double radius) const;
  // The open hand sliding along a bin floor from tcp_from to tcp_to pushes the objects in
  // its way ahead of it (see push() in sim_scene.cpp); returns how many moved.
  int push(const Eigen::Vector3d& tcp_from, const Eigen::Vector3d& tcp_to, double hand_width_m);
  // Removes objects (indices into renderScene().objects) and returns them.
  std::vector<render::Object> take(std::vector<int> indices);
  // Released at p_W: into the tote (delivered), back into a bin (placed near the drop
  // point, settling towards the low wall of a tilted bin), or elsewhere (lost).
  DropOutcome drop(std::vector<render::Object> objects, const Eigen::Vector3d& p_W);

 private:
  // Places one object in the first bin's frame near (x, y), avoiding others; false if no room.
  bool place(ObjectType type, const Eigen::Vector2d& near_B, double spread, const std::string& pile);
  int binAt(const Eigen::Vector3d& p_W) const;

  render::Scene scene_;
  robot::Environment env_;
  std::vector<bool> wall_obstacle_;
  std::optional<Tote> tote_;
  std::mt19937_64 rng_;
  int tilt_toward_ = -1;  // wall index of the first bin's low side, -1 untilted
};

}  // namespace ece::simulator
