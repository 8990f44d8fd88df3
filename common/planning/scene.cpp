#include "common/planning/scene.hpp"

#include "common/core/pose.hpp"
#include "common/core/yaml.hpp"

#include <filesystem>

namespace ece::planning {

namespace {

robot::Environment environmentFromNode(const YAML::Node& root) {
  robot::Environment env;
  const YAML::Node obstacles = ece::yaml::required(root, "", "obstacles");
  if (!obstacles.IsSequence()) ece::yaml::fail("obstacles", "expected a list");
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const YAML::Node o = obstacles[i];
    const std::string where = ece::yaml::item("obstacles", i);
    robot::Obstacle ob;
    ob.name = ece::yaml::text(ece::yaml::required(o, where, "name"), where + ".name");
    std::string type = "box";
    ece::yaml::read(o, where, "type", &type);
    if (type == "box") {
      ob.kind = robot::Obstacle::Kind::kBox;
      ob.size = ece::yaml::vector3(o["size"], where + ".size");
    } else if (type == "plane") {
      ob.kind = robot::Obstacle::Kind::kPlane;
      const Eigen::VectorXd e = ece::yaml::vector(o["extent"], where + ".extent", 2);
      ob.size = Eigen::Vector3d(e[0], e[1], 0.0);
    } else {
      ece::yaml::fail(where + ".type", "'" + type + "' (expected box or plane)");
    }
    ob.X_WO.translation() = ece::yaml::vector3(o["position"], where + ".position");
    if (o["rpy"]) ob.X_WO.linear() = rotationFromRpy(ece::yaml::vector3(o["rpy"], where + ".rpy"));
    if (ob.size.head<2>().minCoeff() <= 0 || (ob.kind == robot::Obstacle::Kind::kBox && ob.size[2] <= 0)) {
      ece::yaml::fail(where + ".size", "must be positive");
    }
    env.obstacles.push_back(ob);
  }
  return env;
}

// One parameter through its ParamField (throws ece::Error naming `where`); a joint vector may
// be one number for every joint.
void setParameter(PlannerParams& out, const std::string& key, const YAML::Node& v, int dof, const std::string& where) {
  const ParamField* f = findParamField(key);
  if (!f) ece::yaml::fail(where, "not a known parameter (known: " + paramNames() + ")");
  switch (f->kind) {
    case ParamField::Kind::kJointVector:
      out.*(f->vector) =
          v.IsScalar() ? Eigen::VectorXd::Constant(dof, ece::yaml::number(v, where)) : ece::yaml::vector(v, where);
      break;
    case ParamField::Kind::kChoice: {
      const std::string name = ece::yaml::text(v, where);
      std::size_t index = 0;
      while (index < f->choices.size() && f->choices[index] != name) ++index;
      if (index == f->choices.size()) ece::yaml::fail(where, "'" + name + "' (expected " + f->bounds() + ")");
      f->set(out, static_cast<double>(index));
      break;
    }
    case ParamField::Kind::kInteger:
    case ParamField::Kind::kReal: {
      const double x = f->kind == ParamField::Kind::kInteger ? static_cast<double>(ece::yaml::integer(v, where))
                                                             : ece::yaml::number(v, where);
      if (auto p = f->problem(x); !p.empty()) ece::yaml::fail(where, p);
      f->set(out, x);
      break;
    }
  }
}

// Every key of `parameters` (dof from q_start).
PlannerParams paramsFromNode(const YAML::Node& node, int dof) {
  PlannerParams out;
  if (!node) return out;
  if (!node.IsMap()) ece::yaml::fail("parameters", "expected a map");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    setParameter(out, key, kv.second, dof, "parameters." + key);
  }
  for (const char* key : {"sigma_init", "sigma_motion"}) ece::yaml::required(node, "parameters", key);
  return out;
}

}  // namespace

Result<robot::Environment> parseEnvironmentYaml(const std::string& yaml_text) {
  try {
    return Result<robot::Environment>::ok(environmentFromNode(ece::yaml::load(yaml_text, "environment YAML")));
  } catch (const Error& e) {
    return Result<robot::Environment>::fail(e.what());
  }
}

policy::SensorModel sensingFromNode(const YAML::Node& s) {
  policy::SensorModel m;
  ece::yaml::onlyKeys(s, "sensing", {"model", "patches", "normal_tolerance_deg"});
  const std::string model = ece::yaml::text(ece::yaml::required(s, "sensing", "model"), "sensing.model");
  if (!policy::sensorKindFromString(model, &m.kind))
    throw Error("sensing.model: '" + model + "' is not a sensor model (contact_state, tactile or force)");
  for (const auto& kv : ece::yaml::section(s, "sensing", "patches")) {
    const std::string link = kv.first.as<std::string>();
    m.patches[link] = ece::yaml::text(kv.second, "sensing.patches." + link);
  }
  ece::yaml::read(s, "sensing", "normal_tolerance_deg", &m.normal_tolerance_deg);
  return m;
}

Status setParameter(PlannerParams& params, const std::string& assignment, int dof) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    return Status::fail("'" + assignment + "': expected NAME=VALUE (known names: " + paramNames() + ")");
  }
  const std::string key = assignment.substr(0, eq);
  try {
    setParameter(params, key, ece::yaml::load(assignment.substr(eq + 1), key), dof, key);
  } catch (const Error& e) {
    return Status::fail(e.what());
  }
  return Status::ok();
}

Result<Scene> loadScene(const std::string& dir) {
  namespace fs = std::filesystem;
  const fs::path root(dir);
  const std::string problem_file = (root / "problem.yaml").string();
  Scene scene;
  scene.name = root.filename().string();
  std::string file = problem_file;  // the file an error is about
  try {
    const YAML::Node p = ece::yaml::loadFile(problem_file);
    PlanRequest& r = scene.request;
    r.robot_urdf_path = (root / ece::yaml::text(ece::yaml::required(p, "", "robot"), "robot")).string();
    const std::string env_file =
        (root / ece::yaml::text(ece::yaml::required(p, "", "environment"), "environment")).string();
    file = env_file;
    r.environment = environmentFromNode(ece::yaml::loadFile(env_file));
    file = problem_file;
    r.tool_link = ece::yaml::text(ece::yaml::required(p, "", "tool_link"), "tool_link");
    if (p["sensing_links"]) r.sensing_links = ece::yaml::texts(p["sensing_links"], "sensing_links");
    if (p["sensing"]) r.sensing = sensingFromNode(ece::yaml::section(p, "", "sensing"));
    const YAML::Node ws = ece::yaml::required(p, "", "workspace");
    r.workspace_min = ece::yaml::vector3(ws["min"], "workspace.min");
    r.workspace_max = ece::yaml::vector3(ws["max"], "workspace.max");
    r.q_start = ece::yaml::vector(p["q_start"], "q_start");
    r.q_goal = ece::yaml::vector(p["q_goal"], "q_goal");
    r.params = paramsFromNode(p["parameters"], static_cast<int>(r.q_start.size()));
    if (p["name"]) scene.name = ece::yaml::text(p["name"], "name");
  } catch (const Error& e) {
    const std::string what = e.what();
    return Result<Scene>::fail(what.rfind(file, 0) == 0 ? what : file + ": " + what);  // loadFile names it already
  }
  return Result<Scene>::ok(std::move(scene));
}

}  // namespace ece::planning
