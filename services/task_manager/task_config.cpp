#include "services/task_manager/task_config.hpp"

#include "common/core/pose.hpp"
#include "common/core/yaml.hpp"

#include <cmath>

namespace ece::task {

namespace {

// Fingers (hand x) down, palm normal (hand z) along world -y, towards the cell's arm: the
// orientation of the arm's home above the bin, so that carrying to a place and back keeps
// the wrist near home instead of flipping it (a palm-down hand with horizontal fingers put
// the Panda's wrist at its joint limit above the tote).
Eigen::Matrix4d fingersDownAt(const Eigen::Vector3d& p_W) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.topLeftCorner<3, 3>() = rotationFromRpy(Eigen::Vector3d(0, M_PI / 2, -M_PI / 2));
  X.topRightCorner<3, 1>() = p_W;
  return X;
}

Eigen::Matrix4d readPose(const YAML::Node& n, const std::string& where) {
  if (!n.IsMap()) yaml::fail(where, "expected a map {xyz: [x, y, z], rpy: [roll, pitch, yaw]}");
  yaml::onlyKeys(n, where, {"xyz", "rpy"});
  Eigen::Matrix4d X = Eigen::Matrix4d::Identity();
  X.topRightCorner<3, 1>() = yaml::vector3(yaml::required(n, where, "xyz"), yaml::child(where, "xyz"));
  if (n["rpy"]) X.topLeftCorner<3, 3>() = rotationFromRpy(yaml::vector3(n["rpy"], yaml::child(where, "rpy")));
  return X;
}

}  // namespace

TaskConfig::TaskConfig() {
  // The demo's bin (default_bin.yaml): inner 0.595 x 0.395 m at the origin, walls 0.19 m
  // high. Let go 0.40 m above its floor; the tote is the simulator's, beside the bin.
  bin.X_W_EE = fingersDownAt(Eigen::Vector3d(0.0, 0.0, 0.40));
  tote.X_W_EE = fingersDownAt(Eigen::Vector3d(0.5, -0.3, 0.50));
}

const std::vector<std::string>& taskConfigKeys() {
  static const std::vector<std::string> keys = {"grasp.end_effector",
                                                "grasp.mode",
                                                "grasp.min_probability",
                                                "grasp.check_motion",
                                                "grasp.alpha_deg",
                                                "grasp.beta_deg",
                                                "grasp.seed",
                                                "timeouts.detect_s",
                                                "timeouts.plan_s",
                                                "timeouts.execute_s",
                                                "timeouts.drop_off_s",
                                                "timeouts.held_s",
                                                "timeouts.held_settle_s",
                                                "timeouts.order_s",
                                                "max_attempts",
                                                "max_plan_failures",
                                                "execute_time_limit_s",
                                                "safety_stop_fails_order",
                                                "fresh_by",
                                                "scene_settle_s",
                                                "poll_s",
                                                "source",
                                                "destination",
                                                "max_order_id_chars",
                                                "drop_off.raise_m",
                                                "drop_off.move_speed_m_s",
                                                "drop_off.hand_open_time_s",
                                                "drop_off.home_joint_config_rad",
                                                "drop_off.home_tolerance_rad",
                                                "drop_off.tote_pose",
                                                "drop_off.bin_pose",
                                                "hardware.controllers.cartesian_move",
                                                "hardware.controllers.hand",
                                                "hardware.controllers.hand_valves",
                                                "hardware.controllers.hold",
                                                "hardware.controllers.control_set",
                                                "hardware.gains.joint_kp",
                                                "hardware.gains.joint_kv",
                                                "hardware.gains.joint_v_max_rad_s",
                                                "hardware.gains.cartesian_kp",
                                                "hardware.gains.cartesian_kv",
                                                "hardware.gains.control_set_js_kp",
                                                "hardware.gains.control_set_js_kd",
                                                "hardware.gains.joint_priority",
                                                "hardware.gains.cartesian_priority",
                                                "hardware.safety.max_joint_speed_rad_s",
                                                "hardware.safety.max_force_l1_n",
                                                "hardware.safety.max_torque_l1_nm",
                                                "hardware.safety.safe_mode",
                                                "hardware.operational_frame",
                                                "hardware.rotation_speed_rad_s",
                                                "hardware.convergence_epsilon"};
  return keys;
}

Result<TaskConfig> parseTaskConfig(const YAML::Node& root, const std::string& source) {
  TaskConfig c;
  try {
    if (root && !root.IsNull()) {
      if (!root.IsMap()) yaml::fail("", "the document must be a map");
      const std::string w;
      if (const YAML::Node g = yaml::section(root, w, "grasp"); g.size() > 0) {
        yaml::read(g, "grasp", "end_effector", &c.grasp.end_effector);
        yaml::read(g, "grasp", "mode", &c.grasp.mode);
        yaml::read(g, "grasp", "min_probability", &c.grasp.min_probability);
        yaml::read(g, "grasp", "check_motion", &c.grasp.check_motion);
        yaml::read(g, "grasp", "alpha_deg", &c.grasp.alpha_deg);
        yaml::read(g, "grasp", "beta_deg", &c.grasp.beta_deg);
        if (g["seed"]) {
          const long seed = yaml::integer(g["seed"], "grasp.seed");
          if (seed < 0) yaml::fail("grasp.seed", "must be >= 0");
          c.grasp.seed = static_cast<std::uint64_t>(seed);
        }
      }
      if (const YAML::Node t = yaml::section(root, w, "timeouts"); t.size() > 0) {
        yaml::read(t, "timeouts", "detect_s", &c.timeouts.detect_s);
        yaml::read(t, "timeouts", "plan_s", &c.timeouts.plan_s);
        yaml::read(t, "timeouts", "execute_s", &c.timeouts.execute_s);
        yaml::read(t, "timeouts", "drop_off_s", &c.timeouts.drop_off_s);
        yaml::read(t, "timeouts", "held_s", &c.timeouts.held_s);
        yaml::read(t, "timeouts", "held_settle_s", &c.timeouts.held_settle_s);
        yaml::read(t, "timeouts", "order_s", &c.timeouts.order_s);
      }
      yaml::read(root, w, "max_attempts", &c.max_attempts);
      yaml::read(root, w, "max_plan_failures", &c.max_plan_failures);
      yaml::read(root, w, "execute_time_limit_s", &c.execute_time_limit_s);
      yaml::read(root, w, "safety_stop_fails_order", &c.safety_stop_fails_order);
      if (root["fresh_by"]) {
        const std::string f = yaml::text(root["fresh_by"], "fresh_by");
        if (f == "stamp") {
          c.fresh_by = Freshness::kStamp;
        } else if (f == "receipt") {
          c.fresh_by = Freshness::kReceipt;
        } else {
          yaml::fail("fresh_by", "expected stamp or receipt, got '" + f + "'");
        }
      }
      yaml::read(root, w, "scene_settle_s", &c.scene_settle_s);
      yaml::read(root, w, "poll_s", &c.poll_s);
      yaml::read(root, w, "source", &c.source);
      yaml::read(root, w, "destination", &c.destination);
      if (root["max_order_id_chars"]) {
        const long n = yaml::integer(root["max_order_id_chars"], "max_order_id_chars");
        if (n < 1 || n > 4096) yaml::fail("max_order_id_chars", "must be in [1, 4096]");
        c.max_order_id_chars = static_cast<std::size_t>(n);
      }
      if (const YAML::Node d = yaml::section(root, w, "drop_off"); d.size() > 0) {
        yaml::read(d, "drop_off", "raise_m", &c.drop_off.raise_m);
        yaml::read(d, "drop_off", "move_speed_m_s", &c.drop_off.move_speed_m_s);
        yaml::read(d, "drop_off", "hand_open_time_s", &c.drop_off.hand_open_time_s);
        yaml::read(d, "drop_off", "home_joint_config_rad", &c.drop_off.home_joint_config_rad);
        yaml::read(d, "drop_off", "home_tolerance_rad", &c.drop_off.home_tolerance_rad);
        if (d["tote_pose"]) c.tote.X_W_EE = readPose(d["tote_pose"], "drop_off.tote_pose");
        if (d["bin_pose"]) c.bin.X_W_EE = readPose(d["bin_pose"], "drop_off.bin_pose");
      }
      if (const YAML::Node h = yaml::section(root, w, "hardware"); h.size() > 0) {
        soma::Conventions& hw = c.drop_off.hardware;
        // The same sections as the grasp planner's hardware file, read the same way.
        soma::readSections(h, "hardware", &hw.controllers, &hw.gains, &hw.safety);
        yaml::read(h, "hardware", "operational_frame", &hw.operational_frame);
        yaml::read(h, "hardware", "rotation_speed_rad_s", &hw.rotation_speed_rad_s);
        yaml::read(h, "hardware", "convergence_epsilon", &hw.convergence_epsilon);
      }
    }
  } catch (const ece::Error& e) {
    return Result<TaskConfig>::fail(source + ": " + e.what());
  } catch (const YAML::Exception& e) {
    return Result<TaskConfig>::fail(source + ": " + e.what());
  }
  if (Status ok = validate(c); !ok) return Result<TaskConfig>::fail(source + ": " + ok.error());
  return Result<TaskConfig>::ok(std::move(c));
}

Status validate(const TaskConfig& c) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  const auto nonNegative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (c.grasp.end_effector.empty()) return Status::fail("grasp.end_effector must not be empty");
  if (c.grasp.mode != "best" && c.grasp.mode != "random" && c.grasp.mode != "sample") {
    return Status::fail("grasp.mode: expected best, random or sample, got '" + c.grasp.mode + "'");
  }
  if (!(c.grasp.min_probability >= 0.0 && c.grasp.min_probability <= 1.0)) {
    return Status::fail("grasp.min_probability must be in [0, 1]");
  }
  if (!std::isfinite(c.grasp.alpha_deg)) return Status::fail("grasp.alpha_deg must be finite");
  if (!std::isfinite(c.grasp.beta_deg)) return Status::fail("grasp.beta_deg must be finite");
  // Bounded so that deadlines in ns cannot overflow (a year is plenty for any state).
  constexpr double kMaxS = 365.0 * 24 * 3600;
  for (const auto& [key, v] :
       {std::pair{"timeouts.detect_s", c.timeouts.detect_s}, std::pair{"timeouts.plan_s", c.timeouts.plan_s},
        std::pair{"timeouts.execute_s", c.timeouts.execute_s}, std::pair{"timeouts.drop_off_s", c.timeouts.drop_off_s},
        std::pair{"timeouts.held_s", c.timeouts.held_s}}) {
    if (!positive(v) || v > kMaxS) return Status::fail(std::string(key) + " must be in (0, 31536000]");
  }
  if (!nonNegative(c.timeouts.held_settle_s) || c.timeouts.held_settle_s >= c.timeouts.held_s) {
    return Status::fail("timeouts.held_settle_s must be >= 0 and less than timeouts.held_s");
  }
  if (!nonNegative(c.timeouts.order_s) || c.timeouts.order_s > kMaxS) {
    return Status::fail("timeouts.order_s must be in [0, 31536000] (0: no limit)");
  }
  if (c.max_attempts < 1 || c.max_attempts > 100000) return Status::fail("max_attempts must be in [1, 100000]");
  if (c.max_plan_failures < 1 || c.max_plan_failures > 100000) {
    return Status::fail("max_plan_failures must be in [1, 100000]");
  }
  if (!nonNegative(c.execute_time_limit_s) || c.execute_time_limit_s > kMaxS) {
    return Status::fail("execute_time_limit_s must be in [0, 31536000] (0: the executor's default)");
  }
  if (!nonNegative(c.scene_settle_s) || c.scene_settle_s > 3600)
    return Status::fail("scene_settle_s must be in [0, 3600]");
  if (!positive(c.poll_s) || c.poll_s > 1.0) return Status::fail("poll_s must be in (0, 1]");
  if (c.source.empty()) return Status::fail("source must not be empty");
  if (c.destination.empty()) return Status::fail("destination must not be empty");
  if (c.source == c.destination) return Status::fail("source and destination must differ");
  if (Status ok = validate(c.drop_off); !ok) return ok;
  if (Status ok = validate(DropOffPlace{"tote_pose", c.tote.X_W_EE}); !ok) return ok;
  if (Status ok = validate(DropOffPlace{"bin_pose", c.bin.X_W_EE}); !ok) return ok;
  return Status::ok();
}

}  // namespace ece::task
