#pragma once
// Motion-planning scenes: <dir>/problem.yaml naming a URDF, an environment YAML, start,
// goal, workspace and parameters (deploy/scenes/, services/motion_planner/README.md).
#include "common/core/result.hpp"
#include "common/planning/request.hpp"
#include "common/robot/collision.hpp"

#include <yaml-cpp/yaml.h>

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
// One parameter from "NAME=VALUE", VALUE in the YAML syntax of a scene's parameters
// ("gamma=0.5", "sigma_motion=[0.1, 0.1]", "gamma_schedule=beta"): what a benchmark's
// command line overrides. The error names the parameter and what is wrong.
Status setParameter(PlannerParams& params, const std::string& assignment, int dof);
// A `sensing:` section ({model: contact_state | tactile | force, patches: {link: patch},
// normal_tolerance_deg}); throws ece::Error naming the key. Links are checked against the
// sensing links by makePlanningProblem.
policy::SensorModel sensingFromNode(const YAML::Node& sensing);
// An environment YAML document ("obstacles: [{name, type: box|plane, position, size |
// extent, rpy}]").
Result<robot::Environment> parseEnvironmentYaml(const std::string& yaml_text);

}  // namespace ece::planning
