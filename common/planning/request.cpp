#include "common/planning/request.hpp"

#include "common/core/format.hpp"

#include <cmath>

namespace ece::planning {

namespace {

Status checkConfiguration(const std::string& field, const Eigen::VectorXd& q, const robot::RobotModel& model) {
  const int dof = model.dof();
  if (q.size() == 0) return Status::fail(field + " is empty");
  if (q.size() != dof) {
    return Status::fail(field + " has " + std::to_string(q.size()) + " values, the robot has " + std::to_string(dof) +
                        " joints");
  }
  const auto names = model.jointNames();
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    const std::string f = field + "[" + std::to_string(i) + "]";
    if (std::isnan(q[i])) return Status::fail(f + " is NaN");
    if (!std::isfinite(q[i])) return Status::fail(f + " is not finite");
    if (model.isContinuous(static_cast<int>(i))) continue;
    const double lo = model.lowerLimits()[i], hi = model.upperLimits()[i];
    if (q[i] < lo - 1e-9 || q[i] > hi + 1e-9) {
      return Status::fail(f + " = " + formatNumber(q[i]) + " is outside the joint limits [" + formatNumber(lo) + ", " +
                          formatNumber(hi) + "] of joint '" + names[static_cast<std::size_t>(i)] + "'");
    }
  }
  return Status::ok();
}

}  // namespace

Result<PlanningProblem> makePlanningProblem(const PlanRequest& req) {
  using R = Result<PlanningProblem>;
  if (std::isnan(req.time_limit_s) || !(req.time_limit_s > 0)) {
    return R::fail("time_limit_s = " + formatNumber(req.time_limit_s) + " must be positive");
  }
  // The planner's deadline is a clock duration: keep it far from overflow.
  if (req.time_limit_s > 1e6) return R::fail("time_limit_s = " + formatNumber(req.time_limit_s) + " exceeds 1e6 s");

  std::shared_ptr<const robot::RobotModel> model = req.robot;
  if (!model) {
    const std::string what = req.robot_urdf.empty() ? "robot_urdf_path '" + req.robot_urdf_path + "'" : "robot_urdf";
    if (req.robot_urdf.empty() && req.robot_urdf_path.empty()) return R::fail("robot_urdf is empty");
    try {
      model = std::make_shared<const robot::RobotModel>(req.robot_urdf.empty()
                                                            ? robot::RobotModel::fromUrdfFile(req.robot_urdf_path)
                                                            : robot::RobotModel::fromUrdfString(req.robot_urdf));
    } catch (const std::exception& e) {
      return R::fail(what + " does not load: " + e.what());
    }
  }
  const int dof = model->dof();
  if (dof == 0) return R::fail("the robot has no movable joints");
  if (auto s = checkConfiguration("q_start", req.q_start, *model); !s) return R::fail(s);
  if (auto s = checkConfiguration("q_goal", req.q_goal, *model); !s) return R::fail(s);
  if (req.tool_link.empty()) return R::fail("tool_link is empty");
  if (model->linkIndex(req.tool_link) < 0)
    return R::fail("tool_link '" + req.tool_link + "' is not a link of the robot");
  for (std::size_t i = 0; i < req.sensing_links.size(); ++i) {
    if (model->linkIndex(req.sensing_links[i]) < 0) {
      return R::fail("sensing_links[" + std::to_string(i) + "] '" + req.sensing_links[i] +
                     "' is not a link of the robot");
    }
    if (model->links()[static_cast<std::size_t>(model->linkIndex(req.sensing_links[i]))].collision.empty()) {
      return R::fail("sensing_links[" + std::to_string(i) + "] '" + req.sensing_links[i] +
                     "' has no collision geometry, so it can never touch anything (name a link with <collision>)");
    }
  }
  if (auto s = req.sensing.check(req.sensing_links); !s) return R::fail(s);
  if (auto s = validate(req.params, dof); !s) return R::fail("parameters: " + s.error());
  for (std::size_t i = 0; i < req.environment.obstacles.size(); ++i) {
    const robot::Obstacle& o = req.environment.obstacles[i];
    const std::string f = "environment.obstacles[" + std::to_string(i) + "] '" + o.name + "'";
    if (!o.X_WO.matrix().allFinite() || !o.size.allFinite()) return R::fail(f + ": pose or size is not finite");
    if (o.size.head<2>().minCoeff() <= 0 || (o.kind == robot::Obstacle::Kind::kBox && o.size[2] <= 0)) {
      return R::fail(f + ": size must be positive");
    }
  }
  if (!req.workspace_min.allFinite() || !req.workspace_max.allFinite() ||
      (req.workspace_max - req.workspace_min).minCoeff() < 0) {
    return R::fail("workspace_min must be <= workspace_max on every axis, and both finite");
  }
  PlanningProblem p;
  p.model = std::move(model);
  p.environment = req.environment;
  p.sensing_links = req.sensing_links;
  p.tool_link = req.tool_link;
  p.q_start = req.q_start;
  p.q_goal = req.q_goal;
  p.workspace_min = req.workspace_min;
  p.workspace_max = req.workspace_max;
  p.params = req.params;
  p.sensing = req.sensing;
  p.progress = req.progress;
  p.trace = req.trace;
  return R::ok(std::move(p));
}

}  // namespace ece::planning
