#include "common/robot/robot_setup.hpp"

#include "common/core/pose.hpp"
#include "common/core/yaml.hpp"

#include <algorithm>
#include <filesystem>
#include <optional>

namespace ece::robot {

Eigen::Isometry3d RobotSetup::tcpPose(const Eigen::VectorXd& q) const {
  return X_WB * model.linkPose(q, tcp_link) * X_LT;
}

Eigen::MatrixXd RobotSetup::tcpJacobian(const Eigen::VectorXd& q) const {
  const Eigen::Vector3d p_W = tcpPose(q).translation();
  // The model's Jacobian is in the URDF root frame: rotate both halves into the world.
  const Eigen::Vector3d p_B = X_WB.inverse() * p_W;
  Eigen::MatrixXd J = model.jacobianAtPoint(q, tcp_link, p_B);
  const Eigen::Matrix3d R = X_WB.linear();
  J.topRows(3) = R * J.topRows(3);
  J.bottomRows(3) = R * J.bottomRows(3);
  return J;
}

std::vector<int> RobotSetup::handLinks() const {
  const auto& links = model.links();
  const auto& joints = model.joints();
  std::vector<int> out;
  for (int l = 0; l < static_cast<int>(links.size()); ++l) {
    for (int x = l; x >= 0;) {
      if (x == tcp_link) {
        out.push_back(l);
        break;
      }
      const int j = links[static_cast<size_t>(x)].parent_joint;
      x = j < 0 ? -1 : joints[static_cast<size_t>(j)].parent_link;
    }
  }
  return out;
}

std::vector<int> RobotSetup::armDofs() const {
  const auto& links = model.links();
  const auto& joints = model.joints();
  std::vector<int> dofs;
  for (int link = tcp_link; link >= 0 && links[static_cast<std::size_t>(link)].parent_joint >= 0;) {
    const Joint& j = joints[static_cast<std::size_t>(links[static_cast<std::size_t>(link)].parent_joint)];
    if (j.dof >= 0) dofs.push_back(j.dof);
    link = j.parent_link;
  }
  std::sort(dofs.begin(), dofs.end());
  return dofs;
}

namespace {

Eigen::Isometry3d poseFrom(const YAML::Node& robot, const std::string& where, const char* xyz_key,
                           const char* rpy_key) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (const YAML::Node n = robot[xyz_key]) X.translation() = yaml::vector3(n, yaml::child(where, xyz_key));
  if (const YAML::Node n = robot[rpy_key]) X.linear() = rotationFromRpy(yaml::vector3(n, yaml::child(where, rpy_key)));
  return X;
}

}  // namespace

Result<RobotSetup> loadRobotSetup(const YAML::Node& robot, const std::string& base_dir, const std::string& where,
                                  const UrdfOptions& limits) {
  using R = Result<RobotSetup>;
  try {
    if (!robot || !robot.IsMap()) yaml::fail(where, "expected a map with urdf, tcp_link, ...");
    const std::string urdf = yaml::text(yaml::required(robot, where, "urdf"), yaml::child(where, "urdf"));
    std::filesystem::path path(urdf);
    if (path.is_relative()) path = std::filesystem::path(base_dir) / path;
    const std::string resolved = path.lexically_normal().string();
    std::optional<RobotModel> model;
    try {
      model.emplace(RobotModel::fromUrdfFile(resolved, limits));
    } catch (const Error& e) {
      yaml::fail(yaml::child(where, "urdf"), e.what());
    }
    RobotSetup s{std::move(*model), resolved, Eigen::Isometry3d::Identity(), -1, Eigen::Isometry3d::Identity()};
    s.X_WB = poseFrom(robot, where, "base_xyz", "base_rpy");
    s.X_LT = poseFrom(robot, where, "tcp_xyz", "tcp_rpy");
    const std::string link = yaml::text(yaml::required(robot, where, "tcp_link"), yaml::child(where, "tcp_link"));
    s.tcp_link = s.model.linkIndex(link);
    if (s.tcp_link < 0) {
      std::string names;
      for (const Link& l : s.model.links()) names += (names.empty() ? "" : ", ") + l.name;
      yaml::fail(yaml::child(where, "tcp_link"), "\"" + link + "\" is not a link of " + s.model.name() + " (links: " +
                                                     names + ")");
    }
    return R::ok(std::move(s));
  } catch (const Error& e) {
    return R::fail(e.what());
  }
}

}  // namespace ece::robot
