#pragma once
// Motion-planning scenes: <dir>/problem.yaml naming a URDF, an environment YAML, start,
// goal, workspace and parameters (deploy/scenes/, services/motion_planner/README.md).
#include "common/core/result.hpp"
#include "common/planning/request.hpp"
#include "common/robot/collision.hpp"

#include <string>

namespace ece::planning {

struct Scene {
  std::string name;
  PlanRequest request;  // everything but planner / time limit / seed
};

// Loads <dir>/problem.yaml. The error names the file and the key path
// ("<dir>/problem.yaml: parameters.gamma: expected a number, got 'high'"); unknown keys in
// parameters are errors. Sizes against the robot are makePlanningProblem's check.
Result<Scene> loadScene(const std::string& dir);
// An environment YAML document ("obstacles: [{name, type: box|plane, position, size |
// extent, rpy}]").
Result<robot::Environment> parseEnvironmentYaml(const std::string& yaml_text);

}  // namespace ece::planning
