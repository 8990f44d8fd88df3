#pragma once
// Shared set-up of the simulator's unit tests: the Panda of config/simulator.yaml at its
// base pose beside the default bin, and helpers that stream commands like an executor.
#include "common/core/yaml.hpp"
#include "common/robot/inverse_kinematics.hpp"
#include "services/simulator/simulator.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>

namespace ece::simulator::test {

inline const std::string kConfigDir = std::string(ECE_SOURCE_DIR) + "/services/simulator/config";

inline robot::RobotSetup pandaSetup() {
  const YAML::Node root = yaml::loadFile(kConfigDir + "/simulator.yaml");
  return robot::loadRobotSetup(root["robot"], kConfigDir).value();
}

// Maps merge key by key, anything else replaces.
inline void merge(YAML::Node into, const YAML::Node& from) {
  for (const auto& kv : from) {
    const std::string key = kv.first.as<std::string>();
    if (kv.second.IsMap() && into[key] && into[key].IsMap()) {
      merge(into[key], kv.second);
    } else {
      into[key] = kv.second;
    }
  }
}

// The shipped config with `overrides` (YAML text) merged into it.
inline YAML::Node configRoot(const std::string& overrides = "") {
  YAML::Node root = yaml::loadFile(kConfigDir + "/simulator.yaml");
  if (!overrides.empty()) merge(root, yaml::load(overrides, "overrides"));
  return root;
}

inline std::unique_ptr<Simulator> makeSim(const std::string& overrides = "") {
  const YAML::Node root = configRoot(overrides);
  auto setup = robot::loadRobotSetup(root["robot"], kConfigDir);
  EXPECT_TRUE(setup) << setup.error();
  auto spec = parseSceneSpec(root["scene"], kConfigDir);
  EXPECT_TRUE(spec) << spec.error();
  auto scene = SimScene::create(*spec);
  EXPECT_TRUE(scene) << scene.error();
  auto config = parseSimulatorConfig(root);
  EXPECT_TRUE(config) << config.error();
  auto sim = Simulator::create(std::move(*setup), std::move(*scene), std::move(*config));
  EXPECT_TRUE(sim) << sim.error();
  return std::move(*sim);
}

inline Command pose(const Eigen::Isometry3d& X, double max_force = 0) {
  Command c;
  c.type = CommandType::kCartesianPose;
  c.frame_id = "world";
  c.position = X.translation();
  const Eigen::Quaterniond q(X.linear());
  c.orientation_xyzw = Eigen::Vector4d(q.x(), q.y(), q.z(), q.w());
  c.max_force = max_force;
  return c;
}

inline Command hand(double closure) {
  Command c;
  c.type = CommandType::kHand;
  c.positions = {closure};
  return c;
}

// Fingers down (TCP x = -z world), palm normal +x world.
inline Eigen::Isometry3d topDown(const Eigen::Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = Eigen::Vector3d(0, 0, -1);
  X.linear().col(1) = Eigen::Vector3d(0, 1, 0);
  X.linear().col(2) = Eigen::Vector3d(1, 0, 0);
  X.translation() = p;
  return X;
}

// Puts the arm at an IK solution of X (from the ready pose) so a test starts there.
inline void placeAt(Simulator& sim, const Eigen::Isometry3d& X) {
  robot::IkOptions o;
  o.max_iterations = 2000;
  const auto r = robot::solveIk(sim.setup(), sim.q(), X, o);
  ASSERT_TRUE(r.converged) << "pose not reachable: error " << r.position_error_m << " m";
  sim.teleport(r.q);
}

// The first bin's floor top under xy (the default bin is tilted).
inline double floorZ(const Simulator& sim, const Eigen::Vector2d& xy) {
  const render::Bin& b = sim.scene().renderScene().bins.front();
  const Eigen::Vector3d n = b.X_WB.linear().col(2), p0 = b.X_WB.translation();
  return p0.z() - (n.x() * (xy.x() - p0.x()) + n.y() * (xy.y() - p0.y())) / n.z();
}

// Streams `c` at 100 Hz for `seconds` (re-sending it every cycle, as an executor does).
inline void stream(Simulator& sim, const Command& c, double seconds, StepOutput* all = nullptr) {
  for (int i = 0; i < static_cast<int>(seconds * 100 + 0.5); ++i) {
    EXPECT_TRUE(sim.command(c));
    StepOutput o = sim.step(0.01);
    if (all) {
      all->contact_events.insert(all->contact_events.end(), o.contact_events.begin(), o.contact_events.end());
      all->health.insert(all->health.end(), o.health.begin(), o.health.end());
      all->held_changed |= o.held_changed;
      all->scene_changed |= o.scene_changed;
    }
  }
}

}  // namespace ece::simulator::test
