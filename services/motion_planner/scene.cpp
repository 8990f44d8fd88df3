#include "services/motion_planner/motion_planner.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>

namespace ece::motion_planner {
namespace {

std::vector<double> readVector(const YAML::Node& n, const std::string& field) {
  if (!n || !n.IsSequence()) throw SceneError(field + ": expected a list of numbers");
  std::vector<double> v;
  for (const auto& x : n) {
    try {
      v.push_back(x.as<double>());
    } catch (const YAML::Exception&) {
      throw SceneError(field + ": '" + YAML::Dump(x) + "' is not a number");
    }
  }
  return v;
}

Eigen::VectorXd readEigen(const YAML::Node& n, const std::string& field) {
  const auto v = readVector(n, field);
  return Eigen::Map<const Eigen::VectorXd>(v.data(), static_cast<Eigen::Index>(v.size()));
}

Eigen::Vector3d read3(const YAML::Node& n, const std::string& field) {
  const auto v = readVector(n, field);
  if (v.size() != 3) throw SceneError(field + ": expected 3 numbers");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

template <typename T>
void readScalar(const YAML::Node& params, const char* key, T* out) {
  if (!params[key]) return;
  try {
    *out = params[key].as<T>();
  } catch (const YAML::Exception&) {
    throw SceneError(std::string("parameters.") + key + ": wrong type");
  }
}

robot::Environment environmentFromNode(const YAML::Node& root) {
  robot::Environment env;
  const auto obstacles = root["obstacles"];
  if (!obstacles || !obstacles.IsSequence()) throw SceneError("obstacles: expected a list");
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const auto o = obstacles[i];
    const std::string where = "obstacles[" + std::to_string(i) + "]";
    robot::Obstacle ob;
    if (!o["name"]) throw SceneError(where + ".name: missing");
    ob.name = o["name"].as<std::string>();
    const std::string type = o["type"] ? o["type"].as<std::string>() : "box";
    if (type == "box") {
      ob.kind = robot::Obstacle::Kind::kBox;
      ob.size = read3(o["size"], where + ".size");
    } else if (type == "plane") {
      ob.kind = robot::Obstacle::Kind::kPlane;
      const auto e = readVector(o["extent"], where + ".extent");
      if (e.size() != 2) throw SceneError(where + ".extent: expected 2 numbers");
      ob.size = Eigen::Vector3d(e[0], e[1], 0.0);
    } else {
      throw SceneError(where + ".type: '" + type + "' (expected box or plane)");
    }
    ob.X_WO.translation() = read3(o["position"], where + ".position");
    if (o["rpy"]) {
      const Eigen::Vector3d rpy = read3(o["rpy"], where + ".rpy");
      ob.X_WO.linear() = (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
                          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
                             .toRotationMatrix();
    }
    if (!ob.size.allFinite() || ob.size.head<2>().minCoeff() <= 0 || (ob.kind == robot::Obstacle::Kind::kBox && ob.size[2] <= 0))
      throw SceneError(where + ".size: must be positive");
    env.obstacles.push_back(ob);
  }
  return env;
}

PlannerParams paramsFromNode(const YAML::Node& p, int dof_hint) {
  PlannerParams out;
  if (!p) return out;
  readScalar(p, "particles", &out.particles);
  readScalar(p, "delta_step", &out.delta_step);
  readScalar(p, "epsilon_goal", &out.epsilon_goal);
  if (p["goal_space"]) {
    const auto g = p["goal_space"].as<std::string>();
    if (g != "joint" && g != "tool") throw SceneError("parameters.goal_space: '" + g + "' (expected joint or tool)");
    out.goal_in_tool_space = g == "tool";
  }
  readScalar(p, "gamma", &out.gamma);
  readScalar(p, "beta_init", &out.beta_init);
  readScalar(p, "alpha", &out.alpha);
  readScalar(p, "contact_tolerance", &out.contact_tolerance);
  readScalar(p, "goal_bias", &out.goal_bias);
  readScalar(p, "range", &out.range);
  readScalar(p, "epsilon_ec", &out.epsilon_ec);
  readScalar(p, "epsilon_position", &out.epsilon_position);
  readScalar(p, "epsilon_angle", &out.epsilon_angle);
  readScalar(p, "singularity_threshold", &out.singularity_threshold);
  readScalar(p, "orientation_weight", &out.orientation_weight);
  readScalar(p, "min_sphere_radius", &out.min_sphere_radius);
  readScalar(p, "robot_radius", &out.robot_radius);
  readScalar(p, "sphere_samples", &out.sphere_samples);
  readScalar(p, "max_steer_steps", &out.max_steer_steps);
  readScalar(p, "restart_iterations", &out.restart_iterations);
  readScalar(p, "guard_overshoot", &out.guard_overshoot);
  readScalar(p, "acceptance_runs", &out.acceptance_runs);
  readScalar(p, "acceptance_threshold", &out.acceptance_threshold);
  readScalar(p, "belief_inflation", &out.belief_inflation);
  readScalar(p, "threads", &out.threads);
  // sigma_* may be a list (per joint) or one number for every joint.
  auto sigma = [&](const char* key) -> Eigen::VectorXd {
    const auto n = p[key];
    if (!n) throw SceneError(std::string("parameters.") + key + ": missing");
    if (n.IsScalar()) return Eigen::VectorXd::Constant(dof_hint, n.as<double>());
    return readEigen(n, std::string("parameters.") + key);
  };
  out.sigma_init = sigma("sigma_init");
  out.sigma_motion = sigma("sigma_motion");
  return out;
}

}  // namespace

robot::Environment parseEnvironmentYaml(const std::string& yaml_text) {
  try {
    return environmentFromNode(YAML::Load(yaml_text));
  } catch (const YAML::Exception& e) {
    throw SceneError(std::string("environment YAML: ") + e.what());
  }
}

Scene loadScene(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path root(dir);
  const fs::path problem_file = root / "problem.yaml";
  Scene scene;
  scene.name = root.filename().string();
  try {
    const YAML::Node p = YAML::LoadFile(problem_file.string());
    auto& r = scene.request;
    if (!p["robot"]) throw SceneError("robot: missing");
    r.robot_urdf_path = (root / p["robot"].as<std::string>()).string();
    if (!p["environment"]) throw SceneError("environment: missing");
    r.environment = environmentFromNode(YAML::LoadFile((root / p["environment"].as<std::string>()).string()));
    if (!p["tool_link"]) throw SceneError("tool_link: missing");
    r.tool_link = p["tool_link"].as<std::string>();
    if (p["sensing_links"])
      for (const auto& l : p["sensing_links"]) r.sensing_links.push_back(l.as<std::string>());
    if (!p["workspace"]) throw SceneError("workspace: missing");
    r.workspace_min = read3(p["workspace"]["min"], "workspace.min");
    r.workspace_max = read3(p["workspace"]["max"], "workspace.max");
    r.q_start = readEigen(p["q_start"], "q_start");
    r.q_goal = readEigen(p["q_goal"], "q_goal");
    r.params = paramsFromNode(p["parameters"], static_cast<int>(r.q_start.size()));
    if (p["name"]) scene.name = p["name"].as<std::string>();
  } catch (const SceneError& e) {
    throw SceneError(problem_file.string() + ": " + e.what());
  } catch (const YAML::Exception& e) {
    throw SceneError(problem_file.string() + ": " + e.what());
  }
  return scene;
}

}  // namespace ece::motion_planner
