// Hardware YAML (config/hardware.yaml) and the combined planner configuration.
#include "services/grasp_planner/config.hpp"

#include "common/core/file.hpp"
#include "common/core/yaml.hpp"

#include <cmath>
#include <filesystem>

namespace ece::grasp {

ArmReach readArm(const YAML::Node& root, const std::string& base_dir);

namespace {

// The strategy: section's keys present in root, over *p.
void readStrategy(const YAML::Node& root, StrategyParams* out) {
  const YAML::Node s = yaml::section(root, "", "strategy");
  StrategyParams& p = *out;
  const std::pair<const char*, double*> strategy_numbers[] = {{"hand_speed_m_s", &p.hand_speed_m_s},
                                                              {"heavy_hand_speed_m_s", &p.heavy_hand_speed_m_s},
                                                              {"grasp_force_n", &p.grasp_force_n},
                                                              {"heavy_grasp_force_n", &p.heavy_grasp_force_n},
                                                              {"slide_distance_m", &p.slide_distance_m},
                                                              {"finger_slope_deg", &p.finger_slope_deg},
                                                              {"finger_slope_bin_deg", &p.finger_slope_bin_deg},
                                                              {"contact_force_n", &p.contact_force_n},
                                                              {"slide_press_force_n", &p.slide_press_force_n},
                                                              {"slide_press_tolerance_n", &p.slide_press_tolerance_n},
                                                              {"slide_force_gradient_m", &p.slide_force_gradient_m},
                                                              {"approach_height_m", &p.approach_height_m},
                                                              {"approach_above_m", &p.approach_above_m},
                                                              {"approach_standoff_m", &p.approach_standoff_m},
                                                              {"descent_overshoot_m", &p.descent_overshoot_m},
                                                              {"wall_overshoot_m", &p.wall_overshoot_m},
                                                              {"edge_overhang_m", &p.edge_overhang_m},
                                                              {"connect_pile_retreat_m", &p.connect_pile_retreat_m},
                                                              {"hand_close_time_s", &p.hand_close_time_s},
                                                              {"wrist_pitch_deg", &p.wrist_pitch_deg},
                                                              {"lift_height_m", &p.lift_height_m},
                                                              {"rotation_speed_rad_s", &p.rotation_speed_rad_s},
                                                              {"convergence_epsilon", &p.convergence_epsilon}};
  for (const auto& [key, v] : strategy_numbers) yaml::read(s, "strategy", key, v);
}

HardwareConfig parse(const YAML::Node& root, const std::string& base_dir) {
  HardwareConfig hw;  // every key is optional: the defaults are the thesis / Soma values
  readStrategy(root, &hw.strategy);
  soma::readSections(root, "", &hw.controllers, &hw.gains, &hw.safety);
  const YAML::Node mc = yaml::section(root, "", "motion_check");
  MotionCheckParams& m = hw.motion_check;
  const std::pair<const char*, double*> motion_numbers[] = {
      {"hand_length_m", &m.hand_length_m},       {"hand_width_m", &m.hand_width_m},
      {"hand_thickness_m", &m.hand_thickness_m}, {"wall_height_m", &m.wall_height_m},
      {"slab_thickness_m", &m.slab_thickness_m}, {"approach_clearance_m", &m.approach_clearance_m},
      {"contact_gap_m", &m.contact_gap_m},       {"contact_tolerance_m", &m.contact_tolerance_m},
      {"slide_step_m", &m.slide_step_m},         {"time_limit_s", &m.time_limit_s},
      {"sigma_init_m", &m.sigma_init_m},         {"sigma_motion_m", &m.sigma_motion_m},
      {"server_wait_s", &m.server_wait_s}};
  for (const auto& [key, v] : motion_numbers) yaml::read(mc, "motion_check", key, v);
  yaml::read(mc, "motion_check", "planner", &m.planner);
  yaml::read(mc, "motion_check", "arm_planner", &m.arm_planner);
  yaml::read(mc, "motion_check", "particles", &m.particles);
  yaml::read(root, "", "home_joint_config_rad", &hw.home_joint_config_rad);
  yaml::read(root, "", "wall_clearance_m", &hw.wall_clearance_m);
  yaml::read(root, "", "operational_frame", &hw.operational_frame);
  yaml::read(root, "", "force_frame", &hw.force_frame);
  hw.arm = readArm(root, base_dir);
  return hw;
}

}  // namespace

ArmReach readArm(const YAML::Node& root, const std::string& base_dir) {
  ArmReach out;
  const YAML::Node arm = yaml::section(root, "", "arm");
  if (arm.size() == 0) return out;
  auto setup = robot::loadRobotSetup(yaml::required(arm, "arm", "robot"), base_dir, "arm.robot");
  if (!setup) throw Error(setup.error());
  Result<std::string> urdf = readFile(setup->urdf_path);
  if (!urdf) throw Error("arm.robot.urdf: " + urdf.error());
  out.urdf = std::move(*urdf);
  out.robot = std::make_shared<const robot::RobotSetup>(std::move(*setup));
  yaml::read(arm, "arm", "seed_rad", &out.seed_rad);
  yaml::read(arm, "arm", "position_tolerance_m", &out.position_tolerance_m);
  yaml::read(arm, "arm", "orientation_tolerance_rad", &out.orientation_tolerance_rad);
  yaml::read(arm, "arm", "clearance_m", &out.clearance_m);
  yaml::read(arm, "arm", "path_step_m", &out.path_step_m);
  yaml::read(arm, "arm", "ik_attempts", &out.ik_attempts);
  return out;
}

Eigen::VectorXd ArmReach::home() const {
  if (seed_rad.empty()) return Eigen::VectorXd::Zero(robot->model.dof());
  return Eigen::Map<const Eigen::VectorXd>(seed_rad.data(), static_cast<Eigen::Index>(seed_rad.size()));
}

soma::Conventions somaConventions(const HardwareConfig& hw) {
  return {hw.controllers, hw.gains, hw.safety, hw.operational_frame, hw.strategy.rotation_speed_rad_s,
          hw.strategy.convergence_epsilon};
}

Status validate(const HardwareConfig& hw) {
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
    if (!std::isfinite(v) || v <= 0.0) return Status::fail(std::string(key) + " must be > 0");
  }
  const std::pair<const char*, double> non_negative[] = {
      {"strategy.slide_press_force_n", s.slide_press_force_n},
      {"strategy.slide_press_tolerance_n", s.slide_press_tolerance_n},
      {"strategy.slide_force_gradient_m", s.slide_force_gradient_m},
      {"strategy.approach_standoff_m", s.approach_standoff_m},
      {"strategy.approach_above_m", s.approach_above_m},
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
    if (!std::isfinite(v) || v < 0.0) return Status::fail(std::string(key) + " must be >= 0");
  }
  const std::pair<const char*, double> angles[] = {
      {"strategy.finger_slope_deg", s.finger_slope_deg},
      {"strategy.finger_slope_bin_deg", s.finger_slope_bin_deg},
      {"strategy.wrist_pitch_deg", s.wrist_pitch_deg},
  };
  for (const auto& [key, v] : angles) {
    if (!std::isfinite(v) || v < 0.0 || v >= 90.0) return Status::fail(std::string(key) + " must be in [0, 90)");
  }
  // The controllers:, gains: and safety: sections and the values the automaton writer reads.
  const soma::KeyPaths keys{"", "operational_frame", "strategy.rotation_speed_rad_s", "strategy.convergence_epsilon"};
  if (Status ok = soma::validate(somaConventions(hw), keys); !ok) return ok;
  for (std::size_t i = 0; i < hw.home_joint_config_rad.size(); ++i) {
    if (!std::isfinite(hw.home_joint_config_rad[i]))
      return Status::fail("home_joint_config_rad[" + std::to_string(i) + "] is not finite");
  }
  if (!hw.home_joint_config_rad.empty() && hw.home_joint_config_rad.size() != hw.safety.max_joint_speed_rad_s.size()) {
    return Status::fail("home_joint_config_rad has " + std::to_string(hw.home_joint_config_rad.size()) +
                        " joints but safety.max_joint_speed_rad_s has " +
                        std::to_string(hw.safety.max_joint_speed_rad_s.size()));
  }
  if (hw.arm.robot) {
    if (!hw.arm.seed_rad.empty() && static_cast<int>(hw.arm.seed_rad.size()) != hw.arm.robot->model.dof()) {
      return Status::fail("arm.seed_rad has " + std::to_string(hw.arm.seed_rad.size()) + " values but the arm has " +
                          std::to_string(hw.arm.robot->model.dof()) + " joints");
    }
    if (!(hw.arm.position_tolerance_m > 0.0) || !(hw.arm.orientation_tolerance_rad > 0.0)) {
      return Status::fail("arm.position_tolerance_m and arm.orientation_tolerance_rad must be > 0");
    }
    if (!(hw.arm.clearance_m >= 0.0) || !(hw.arm.path_step_m > 0.0)) {
      return Status::fail("arm.clearance_m must be >= 0 and arm.path_step_m > 0");
    }
    if (hw.arm.ik_attempts < 1 || hw.arm.ik_attempts > 1000) return Status::fail("arm.ik_attempts must be in [1, 1000]");
  }
  if (hw.force_frame != "world" && hw.force_frame != "EE") {
    return Status::fail("force_frame \"" + hw.force_frame + "\" must be world or EE (what a ForceTorqueSensor supports)");
  }
  if (s.slide_press_tolerance_n > s.slide_press_force_n) {
    return Status::fail("strategy.slide_press_tolerance_n must be <= strategy.slide_press_force_n (the hand must keep pressing)");
  }
  const std::pair<const char*, const std::string*> names[] = {
      {"force_frame", &hw.force_frame},
      {"motion_check.planner", &hw.motion_check.planner},
      {"motion_check.arm_planner", &hw.motion_check.arm_planner},
  };
  for (const auto& [key, v] : names) {
    if (v->empty()) return Status::fail(std::string(key) + " is empty");
  }
  const MotionCheckParams& m = hw.motion_check;
  if (m.particles < 1) return Status::fail("motion_check.particles must be >= 1");
  if (m.contact_gap_m >= m.contact_tolerance_m) {
    return Status::fail(
        "motion_check.contact_gap_m must be < motion_check.contact_tolerance_m (the sliding hand must be in contact)");
  }
  return Status::ok();
}

Result<HardwareConfig> parseHardwareConfig(const std::string& yaml_text, const std::string& source_name) {
  using R = Result<HardwareConfig>;
  YAML::Node root;
  try {
    root = yaml::load(yaml_text, source_name + ": YAML syntax error");
  } catch (const Error& e) {
    return R::fail(e.what());
  }
  if (!root.IsMap() && !root.IsNull()) return R::fail(source_name + ": top level must be a map");
  HardwareConfig hw;
  try {
    // A relative arm.robot.urdf is relative to the hardware file's folder.
    hw = parse(root, std::filesystem::is_regular_file(source_name) ? realDirectoryOf(source_name) : std::string("."));
  } catch (const Error& e) {
    return R::fail(source_name + ": " + e.what());
  } catch (const YAML::Exception& e) {
    return R::fail(source_name + ": " + e.what());
  }
  if (Status v = validate(hw); !v) return R::fail(source_name + ": " + v.error());
  return R::ok(std::move(hw));
}

Result<PlannerConfig> loadPlannerConfig(const std::string& model_yaml_path, const std::string& hardware_yaml_path,
                                        const std::string& arm_yaml_path) {
  using R = Result<PlannerConfig>;
  Result<GraspModel> model = loadGraspModel(model_yaml_path);
  if (!model) return R::fail(model.error());
  const Result<std::string> text = readFile(hardware_yaml_path);
  if (!text) return R::fail(text.error());
  Result<HardwareConfig> hw = parseHardwareConfig(*text, hardware_yaml_path);
  if (!hw) return R::fail(hw.error());
  if (!arm_yaml_path.empty()) {
    // The robot cell's arm: section, in place of the hardware file's.
    const Result<std::string> arm_text = readFile(arm_yaml_path);
    if (!arm_text) return R::fail(arm_text.error());
    try {
      const YAML::Node root = yaml::load(*arm_text, arm_yaml_path + ": YAML syntax error");
      if (!root.IsMap() || !root["arm"]) return R::fail(arm_yaml_path + ": expected a map with an arm: section");
      for (const auto& kv : root) {
        const std::string key = kv.first.as<std::string>();
        if (key != "arm" && key != "strategy")
          return R::fail(arm_yaml_path + ": unknown section '" + key + "' (an arm file has arm: and strategy:)");
      }
      hw->arm = readArm(root, realDirectoryOf(arm_yaml_path));
      // What the arm needs of the strategies (Sec. 6.2.3 raised theta "due to kinematic and
      // environmental limitations"): these keys override the hardware file's.
      readStrategy(root, &hw->strategy);
    } catch (const Error& e) {
      return R::fail(arm_yaml_path + ": " + e.what());
    } catch (const YAML::Exception& e) {
      return R::fail(arm_yaml_path + ": " + e.what());
    }
    if (Status v = validate(*hw); !v) return R::fail(arm_yaml_path + ": " + v.error());
  }
  return R::ok(PlannerConfig{std::move(*model), std::move(*hw)});
}

}  // namespace ece::grasp
