#include "services/grasp_planner/motion_feasibility.hpp"

#include "common/robot/collision.hpp"
#include "common/robot/robot_model.hpp"
#include "services/grasp_planner/strategy_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <memory>
#include <set>
#include <sstream>

namespace ece::grasp {
namespace {

constexpr double kLimitPadding = 0.3;  // joint range beyond the obstacles and the phase ends [m]

// Half the extent of the hand box along unit direction u (its support function).
double handSupport(const Eigen::Matrix3d& R_WH, const MotionCheckParams& p, const Eigen::Vector3d& u) {
  const Eigen::Vector3d half(p.hand_length_m / 2, p.hand_width_m / 2, p.hand_thickness_m / 2);
  double s = 0.0;
  for (int i = 0; i < 3; ++i) s += std::abs(R_WH.col(i).dot(u)) * half[i];
  return s;
}

std::string fmtM(double v) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(3) << v << " m";
  return os.str();
}

}  // namespace

MotionPhase armApproach(const EceGraph& graph, const GraspStrategy& strategy, const GraspRequest& request,
                        const HardwareConfig& hw) {
  const robot::RobotSetup& setup = *hw.arm.robot;
  const robot::RobotModel& model = setup.model;
  MotionPhase ph;
  ph.name = kArmApproachPhase;
  planning::PlanRequest& r = ph.request;
  r.robot_urdf = hw.arm.urdf;
  r.tool_link = model.links()[static_cast<std::size_t>(setup.tcp_link)].name;
  r.environment = armEnvironment(graph, hw);
  // The base frame's workspace box: what the arm can reach, and every obstacle.
  r.workspace_min = Eigen::Vector3d::Constant(-2.0);
  r.workspace_max = Eigen::Vector3d::Constant(2.0);
  r.q_start = hw.arm.home();
  r.q_goal = Eigen::Map<const Eigen::VectorXd>(strategy.arm_q.data(), static_cast<Eigen::Index>(strategy.arm_q.size()));
  r.planner = hw.motion_check.arm_planner;
  r.params.particles = 1;
  r.params.sigma_init = Eigen::VectorXd::Zero(model.dof());
  r.params.sigma_motion = Eigen::VectorXd::Zero(model.dof());
  // No link may touch anything on the way: the arm check's clearance is the contact distance.
  r.params.contact_tolerance = std::max(hw.arm.clearance_m, 1e-3);
  r.params.epsilon_goal = 1e-3;
  r.time_limit_s = hw.motion_check.time_limit_s;
  r.seed = request.seed + 1;
  return ph;
}

std::string floatingHandUrdf(const Eigen::Matrix3d& R_WH, const MotionCheckParams& p, const Eigen::Vector3d& lower,
                             const Eigen::Vector3d& upper) {
  // URDF rpy is R = Rz(yaw) Ry(pitch) Rx(roll).
  const Eigen::Vector3d ypr = R_WH.eulerAngles(2, 1, 0);
  std::ostringstream os;
  os << std::setprecision(17);
  os << "<?xml version=\"1.0\"?>\n<robot name=\"floating_hand\">\n  <link name=\"world\"/>\n"
     << "  <link name=\"hand_x\"/>\n  <link name=\"hand_y\"/>\n"
     << "  <link name=\"hand\">\n    <collision>\n      <origin xyz=\"0 0 0\" rpy=\"" << ypr[2] << " " << ypr[1] << " "
     << ypr[0] << "\"/>\n      <geometry><box size=\"" << p.hand_length_m << " " << p.hand_width_m << " "
     << p.hand_thickness_m << "\"/></geometry>\n    </collision>\n  </link>\n";
  const char* names[3] = {"x", "y", "z"};
  const char* parents[3] = {"world", "hand_x", "hand_y"};
  const char* children[3] = {"hand_x", "hand_y", "hand"};
  const char* axes[3] = {"1 0 0", "0 1 0", "0 0 1"};
  for (int i = 0; i < 3; ++i) {
    os << "  <joint name=\"" << names[i] << "\" type=\"prismatic\">\n    <parent link=\"" << parents[i]
       << "\"/>\n    <child link=\"" << children[i] << "\"/>\n    <axis xyz=\"" << axes[i] << "\"/>\n"
       << "    <limit lower=\"" << lower[i] << "\" upper=\"" << upper[i] << "\" effort=\"100\" velocity=\"1\"/>\n"
       << "  </joint>\n";
  }
  os << "</robot>\n";
  return os.str();
}

MotionQueries motionQueries(const EceGraph& graph, const GraspStrategy& strategy, const GraspRequest& request,
                            const HardwareConfig& hw) {
  const MotionCheckParams& p = hw.motion_check;
  if (hw.arm.robot && !strategy.arm_q.empty()) return {{armApproach(graph, strategy, request, hw)}, ""};
  const StrategyGeometry geo = computeGeometry(graph, strategy, request, hw);
  MotionQueries out;
  const robot::Environment env = motionEnvironment(graph, p);
  const Eigen::Vector3d& up = geo.up_W;
  const double low = handSupport(geo.R_WH, p, up);  // box centre above its lowest point

  const Eigen::Vector3d q_pre = geo.p_pre_W + up * low;
  const Eigen::Vector3d q_touch = geo.p_touch_W + up * (low + p.approach_clearance_m);
  const Eigen::Vector3d q_slide0 = geo.p_touch_W + up * (low + p.contact_gap_m);
  const bool slides = geo.slide_m > 0.0 && strategy.kind != StrategyKind::kSurface;
  const Eigen::Vector3d q_slide_max = q_slide0 + geo.slide_dir_W * geo.slide_m;

  // Joint limits: everything the phases and the obstacles span, padded.
  Eigen::Vector3d lo = q_pre.cwiseMin(q_touch).cwiseMin(q_slide0).cwiseMin(q_slide_max);
  Eigen::Vector3d hi = q_pre.cwiseMax(q_touch).cwiseMax(q_slide0).cwiseMax(q_slide_max);
  for (const robot::Obstacle& o : env.obstacles) {
    for (int c = 0; c < 8; ++c) {
      const Eigen::Vector3d corner(c & 1 ? 0.5 : -0.5, c & 2 ? 0.5 : -0.5, c & 4 ? 0.5 : -0.5);
      const Eigen::Vector3d w = o.X_WO * corner.cwiseProduct(o.size);
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
  }
  lo.array() -= kLimitPadding;
  hi.array() += kLimitPadding;
  const std::string urdf = floatingHandUrdf(geo.R_WH, p, lo, hi);

  auto phase = [&](const std::string& name, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    MotionPhase ph;
    ph.name = name;
    planning::PlanRequest& r = ph.request;
    r.robot_urdf = urdf;
    r.sensing_links = {"hand"};
    r.tool_link = "hand";
    r.environment = env;
    r.workspace_min = lo;
    r.workspace_max = hi;
    r.q_start = a;
    r.q_goal = b;
    r.planner = p.planner;
    r.params.particles = p.particles;
    r.params.sigma_init = Eigen::Vector3d::Constant(p.sigma_init_m);
    r.params.sigma_motion = Eigen::Vector3d::Constant(p.sigma_motion_m);
    r.params.contact_tolerance = p.contact_tolerance_m;
    // Every particle within one sweep step of the phase's end.
    r.params.epsilon_goal = std::max(p.slide_step_m, 1e-3);
    r.params.delta_step = std::min(r.params.delta_step, p.slide_step_m * 2);
    r.time_limit_s = p.time_limit_s;
    r.seed = request.seed + out.phases.size() + 1;
    out.phases.push_back(std::move(ph));
  };
  auto model = std::make_shared<const robot::RobotModel>(robot::RobotModel::fromUrdfString(urdf));
  robot::CollisionChecker checker(model, env, {"hand"}, p.contact_tolerance_m);
  // Phase ends that are in collision need no planner to be rejected.
  for (const auto& [what, q] : {std::pair{"pre-approach point", q_pre}, std::pair{"touch-down point", q_touch}}) {
    const robot::StateCheck s = checker.check(q);
    if (!s.valid()) {
      std::ostringstream os;
      os << "approach: the hand at the " << what << " (" << q.x() << ", " << q.y() << ", " << q.z()
         << ") is invalid: " << robot::toString(s.reason);
      out.infeasible = os.str();
      return out;
    }
  }
  phase("approach", q_pre, q_touch);
  if (!slides) return out;

  // The straight slide: sweep until the hand meets a wall (contact or penetration).
  std::set<int> support_obstacles;
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    if (graph.nodes[i].kind != EcKind::kSurface) continue;
    for (std::size_t k = 0; k < env.obstacles.size(); ++k) {
      if (env.obstacles[k].name == graph.nodes[i].id) support_obstacles.insert(static_cast<int>(k));
    }
  }
  const auto wallMet = [&](const robot::StateCheck& s) -> std::string {
    for (const robot::Contact& c : s.contact.contacts) {
      const int obstacle = c.surface / 6;
      if (!support_obstacles.count(obstacle)) return env.obstacles[static_cast<std::size_t>(obstacle)].name;
    }
    return {};
  };
  const robot::StateCheck start = checker.check(q_slide0);
  if (!start.valid()) {
    out.infeasible =
        "slide: the hand cannot rest on the surface at touch-down (" + std::string(robot::toString(start.reason)) + ")";
    return out;
  }
  if (std::string w = wallMet(start);
      !w.empty() && strategy.kind != StrategyKind::kWall && strategy.kind != StrategyKind::kCorner) {
    out.infeasible = "slide: the hand touches " + w + " at touch-down";
    return out;
  }
  const int steps = static_cast<int>(std::ceil(geo.slide_m / p.slide_step_m));
  Eigen::Vector3d end = q_slide0;
  std::string met;
  for (int k = 1; k <= steps && met.empty(); ++k) {
    const Eigen::Vector3d q = q_slide0 + geo.slide_dir_W * std::min(geo.slide_m, k * p.slide_step_m);
    const robot::StateCheck s = checker.check(q);
    if (!s.valid()) {  // a step deeper than the contact tolerance: stop before it
      met = std::string("an obstacle (") + robot::toString(s.reason) + ")";
      break;
    }
    end = q;
    met = wallMet(s);
  }
  const double travelled = (end - q_slide0).norm();
  const bool uses_wall = strategy.kind == StrategyKind::kWall || strategy.kind == StrategyKind::kCorner;
  if (uses_wall && met.empty()) {
    out.infeasible = "slide: no wall within the slide distance of " + fmtM(geo.slide_m);
    return out;
  }
  if (!uses_wall && !met.empty()) {
    out.infeasible = "slide: blocked by " + met + " after " + fmtM(travelled) + " of " + fmtM(geo.slide_m);
    return out;
  }
  if (travelled < p.slide_step_m / 2) {
    out.infeasible = "slide: blocked at touch-down by " + met;
    return out;
  }
  phase("slide", q_slide0, end);
  return out;
}

}  // namespace ece::grasp
