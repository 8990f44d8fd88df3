// Hardware YAML (config/hardware.yaml) and the combined planner configuration.
#include "services/grasp_planner/config.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace ece::grasp {

namespace {

std::optional<std::string> readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return std::nullopt;
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string validate(const HardwareConfig& hw) {
  const StrategyParams& s = hw.strategy;
  const std::pair<const char*, double> positive[] = {
      {"strategy.hand_speed_m_s", s.hand_speed_m_s},
      {"strategy.heavy_hand_speed_m_s", s.heavy_hand_speed_m_s},
      {"strategy.grasp_force_n", s.grasp_force_n},
      {"strategy.heavy_grasp_force_n", s.heavy_grasp_force_n},
      {"strategy.slide_distance_m", s.slide_distance_m},
      {"strategy.contact_force_n", s.contact_force_n},
      {"strategy.approach_height_m", s.approach_height_m},
      {"strategy.hand_close_time_s", s.hand_close_time_s},
      {"strategy.lift_height_m", s.lift_height_m},
      {"strategy.rotation_speed_rad_s", s.rotation_speed_rad_s},
      {"strategy.convergence_epsilon", s.convergence_epsilon},
      {"safety.max_force_l1_n", hw.safety.max_force_l1_n},
      {"safety.max_torque_l1_nm", hw.safety.max_torque_l1_nm},
      {"motion_check.hand_length_m", hw.motion_check.hand_length_m},
      {"motion_check.hand_width_m", hw.motion_check.hand_width_m},
      {"motion_check.hand_thickness_m", hw.motion_check.hand_thickness_m},
      {"motion_check.wall_height_m", hw.motion_check.wall_height_m},
      {"motion_check.slab_thickness_m", hw.motion_check.slab_thickness_m},
      {"motion_check.contact_tolerance_m", hw.motion_check.contact_tolerance_m},
      {"motion_check.slide_step_m", hw.motion_check.slide_step_m},
      {"motion_check.time_limit_s", hw.motion_check.time_limit_s},
  };
  for (const auto& [key, v] : positive) {
    if (!std::isfinite(v) || v <= 0.0) return std::string(key) + " must be > 0";
  }
  const std::pair<const char*, double> non_negative[] = {
      {"strategy.slide_press_force_n", s.slide_press_force_n},
      {"strategy.approach_standoff_m", s.approach_standoff_m},
      {"strategy.descent_overshoot_m", s.descent_overshoot_m},
      {"strategy.wall_overshoot_m", s.wall_overshoot_m},
      {"strategy.edge_overhang_m", s.edge_overhang_m},
      {"strategy.connect_pile_retreat_m", s.connect_pile_retreat_m},
      {"wall_clearance_m", hw.wall_clearance_m},
      {"motion_check.approach_clearance_m", hw.motion_check.approach_clearance_m},
      {"motion_check.contact_gap_m", hw.motion_check.contact_gap_m},
      {"motion_check.sigma_init_m", hw.motion_check.sigma_init_m},
      {"motion_check.sigma_motion_m", hw.motion_check.sigma_motion_m},
      {"motion_check.server_wait_s", hw.motion_check.server_wait_s},
  };
  for (const auto& [key, v] : non_negative) {
    if (!std::isfinite(v) || v < 0.0) return std::string(key) + " must be >= 0";
  }
  const std::pair<const char*, double> angles[] = {
      {"strategy.finger_slope_deg", s.finger_slope_deg},
      {"strategy.finger_slope_bin_deg", s.finger_slope_bin_deg},
      {"strategy.wrist_pitch_deg", s.wrist_pitch_deg},
  };
  for (const auto& [key, v] : angles) {
    if (!std::isfinite(v) || v < 0.0 || v >= 90.0) return std::string(key) + " must be in [0, 90)";
  }
  if (hw.safety.max_joint_speed_rad_s.empty()) return "safety.max_joint_speed_rad_s is empty";
  for (std::size_t i = 0; i < hw.safety.max_joint_speed_rad_s.size(); ++i) {
    const double v = hw.safety.max_joint_speed_rad_s[i];
    if (!std::isfinite(v) || v <= 0.0) return "safety.max_joint_speed_rad_s[" + std::to_string(i) + "] must be > 0";
  }
  for (std::size_t i = 0; i < hw.home_joint_config_rad.size(); ++i) {
    if (!std::isfinite(hw.home_joint_config_rad[i])) return "home_joint_config_rad[" + std::to_string(i) + "] is not finite";
  }
  if (!hw.home_joint_config_rad.empty() && hw.home_joint_config_rad.size() != hw.safety.max_joint_speed_rad_s.size()) {
    return "home_joint_config_rad has " + std::to_string(hw.home_joint_config_rad.size()) +
           " joints but safety.max_joint_speed_rad_s has " + std::to_string(hw.safety.max_joint_speed_rad_s.size());
  }
  const std::pair<const char*, const std::string*> names[] = {
      {"controllers.joint_move", &hw.controllers.joint_move}, {"controllers.cartesian_move", &hw.controllers.cartesian_move},
      {"controllers.guarded_move", &hw.controllers.guarded_move}, {"controllers.slide", &hw.controllers.slide},
      {"controllers.hand", &hw.controllers.hand}, {"controllers.hold", &hw.controllers.hold},
      {"controllers.control_set", &hw.controllers.control_set}, {"operational_frame", &hw.operational_frame},
      {"force_frame", &hw.force_frame}, {"motion_check.planner", &hw.motion_check.planner},
  };
  for (const auto& [key, v] : names) {
    if (v->empty()) return std::string(key) + " is empty";
  }
  const MotionCheckParams& m = hw.motion_check;
  if (m.particles < 1) return "motion_check.particles must be >= 1";
  if (m.contact_gap_m >= m.contact_tolerance_m) {
    return "motion_check.contact_gap_m must be < motion_check.contact_tolerance_m (the sliding hand must be in contact)";
  }
  return {};
}

HardwareConfigLoad parseHardwareConfig(const std::string& yaml_text, const std::string& source_name) {
  HardwareConfigLoad out;
  HardwareConfig hw;  // every key is optional: the defaults are the thesis / Soma values
  std::string key;
  try {
    const YAML::Node root = YAML::Load(yaml_text);
    if (!root.IsMap() && !root.IsNull()) {
      out.error = source_name + ": top level must be a map";
      return out;
    }
    const auto num = [&](const YAML::Node& parent, const std::string& path, const char* name, double& v) {
      key = path + name;
      if (parent && parent[name]) v = parent[name].as<double>();
    };
    const auto str = [&](const YAML::Node& parent, const std::string& path, const char* name, std::string& v) {
      key = path + name;
      if (parent && parent[name]) v = parent[name].as<std::string>();
    };
    const auto list = [&](const YAML::Node& parent, const std::string& path, const char* name, std::vector<double>& v) {
      key = path + name;
      if (parent && parent[name]) v = parent[name].as<std::vector<double>>();
    };
    const YAML::Node s = root["strategy"];
    StrategyParams& p = hw.strategy;
    const std::string sp = "strategy.";
    num(s, sp, "hand_speed_m_s", p.hand_speed_m_s);
    num(s, sp, "heavy_hand_speed_m_s", p.heavy_hand_speed_m_s);
    num(s, sp, "grasp_force_n", p.grasp_force_n);
    num(s, sp, "heavy_grasp_force_n", p.heavy_grasp_force_n);
    num(s, sp, "slide_distance_m", p.slide_distance_m);
    num(s, sp, "finger_slope_deg", p.finger_slope_deg);
    num(s, sp, "finger_slope_bin_deg", p.finger_slope_bin_deg);
    num(s, sp, "contact_force_n", p.contact_force_n);
    num(s, sp, "slide_press_force_n", p.slide_press_force_n);
    num(s, sp, "approach_height_m", p.approach_height_m);
    num(s, sp, "approach_standoff_m", p.approach_standoff_m);
    num(s, sp, "descent_overshoot_m", p.descent_overshoot_m);
    num(s, sp, "wall_overshoot_m", p.wall_overshoot_m);
    num(s, sp, "edge_overhang_m", p.edge_overhang_m);
    num(s, sp, "connect_pile_retreat_m", p.connect_pile_retreat_m);
    num(s, sp, "hand_close_time_s", p.hand_close_time_s);
    num(s, sp, "wrist_pitch_deg", p.wrist_pitch_deg);
    num(s, sp, "lift_height_m", p.lift_height_m);
    num(s, sp, "rotation_speed_rad_s", p.rotation_speed_rad_s);
    num(s, sp, "convergence_epsilon", p.convergence_epsilon);
    const YAML::Node safety = root["safety"];
    list(safety, "safety.", "max_joint_speed_rad_s", hw.safety.max_joint_speed_rad_s);
    num(safety, "safety.", "max_force_l1_n", hw.safety.max_force_l1_n);
    num(safety, "safety.", "max_torque_l1_nm", hw.safety.max_torque_l1_nm);
    const YAML::Node c = root["controllers"];
    const std::string cp = "controllers.";
    str(c, cp, "joint_move", hw.controllers.joint_move);
    str(c, cp, "cartesian_move", hw.controllers.cartesian_move);
    str(c, cp, "guarded_move", hw.controllers.guarded_move);
    str(c, cp, "slide", hw.controllers.slide);
    str(c, cp, "hand", hw.controllers.hand);
    str(c, cp, "hold", hw.controllers.hold);
    str(c, cp, "control_set", hw.controllers.control_set);
    const YAML::Node mc = root["motion_check"];
    const std::string mp = "motion_check.";
    MotionCheckParams& m = hw.motion_check;
    num(mc, mp, "hand_length_m", m.hand_length_m);
    num(mc, mp, "hand_width_m", m.hand_width_m);
    num(mc, mp, "hand_thickness_m", m.hand_thickness_m);
    num(mc, mp, "wall_height_m", m.wall_height_m);
    num(mc, mp, "slab_thickness_m", m.slab_thickness_m);
    num(mc, mp, "approach_clearance_m", m.approach_clearance_m);
    num(mc, mp, "contact_gap_m", m.contact_gap_m);
    num(mc, mp, "contact_tolerance_m", m.contact_tolerance_m);
    num(mc, mp, "slide_step_m", m.slide_step_m);
    str(mc, mp, "planner", m.planner);
    num(mc, mp, "time_limit_s", m.time_limit_s);
    key = mp + "particles";
    if (mc && mc["particles"]) m.particles = mc["particles"].as<int>();
    num(mc, mp, "sigma_init_m", m.sigma_init_m);
    num(mc, mp, "sigma_motion_m", m.sigma_motion_m);
    num(mc, mp, "server_wait_s", m.server_wait_s);
    list(root, "", "home_joint_config_rad", hw.home_joint_config_rad);
    num(root, "", "wall_clearance_m", hw.wall_clearance_m);
    str(root, "", "operational_frame", hw.operational_frame);
    str(root, "", "force_frame", hw.force_frame);
  } catch (const YAML::Exception& e) {
    out.error = source_name + ": " + (key.empty() ? std::string("YAML error") : key + " has the wrong type") + ": " + e.what();
    return out;
  }
  if (std::string v = validate(hw); !v.empty()) {
    out.error = source_name + ": " + v;
    return out;
  }
  out.config = std::move(hw);
  return out;
}

PlannerConfigLoad loadPlannerConfig(const std::string& model_yaml_path, const std::string& hardware_yaml_path) {
  PlannerConfigLoad out;
  GraspModelLoad model = loadGraspModel(model_yaml_path);
  if (!model.model) {
    out.error = model.error;
    return out;
  }
  const auto text = readFile(hardware_yaml_path);
  if (!text) {
    out.error = hardware_yaml_path + ": cannot open file";
    return out;
  }
  HardwareConfigLoad hw = parseHardwareConfig(*text, hardware_yaml_path);
  if (!hw.config) {
    out.error = hw.error;
    return out;
  }
  out.config = PlannerConfig{std::move(*model.model), std::move(*hw.config)};
  return out;
}

}  // namespace ece::grasp
