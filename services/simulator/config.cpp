// The simulator's config sections that the domain reads (README "Configuration").
#include "common/core/yaml.hpp"
#include "services/simulator/simulator.hpp"

#include <algorithm>

namespace ece::simulator {

namespace {

double positive(const YAML::Node& parent, const std::string& where, const char* key, double def) {
  double v = def;
  yaml::read(parent, where, key, &v);
  if (!(v > 0)) yaml::fail(yaml::child(where, key), "must be > 0");
  return v;
}

double nonNegative(const YAML::Node& parent, const std::string& where, const char* key, double def) {
  double v = def;
  yaml::read(parent, where, key, &v);
  if (!(v >= 0)) yaml::fail(yaml::child(where, key), "must be >= 0");
  return v;
}

std::map<std::string, double> numberMap(const YAML::Node& n, const std::string& where) {
  std::map<std::string, double> out;
  if (!n) return out;
  if (!n.IsMap()) yaml::fail(where, "expected a map {joint: value}");
  for (const auto& kv : n) {
    const std::string key = kv.first.as<std::string>();
    out[key] = yaml::number(kv.second, yaml::child(where, key));
  }
  return out;
}

Eigen::Vector3d vec3Or(const YAML::Node& parent, const std::string& where, const char* key,
                       const Eigen::Vector3d& def) {
  return parent[key] ? yaml::vector3(parent[key], yaml::child(where, key)) : def;
}

}  // namespace

Result<std::vector<FaultSpec>> parseFaults(const YAML::Node& list, const std::string& where) {
  using R = Result<std::vector<FaultSpec>>;
  std::vector<FaultSpec> out;
  if (!list || list.IsNull()) return R::ok(out);
  try {
    if (!list.IsSequence()) yaml::fail(where, "expected a list of faults");
    for (std::size_t i = 0; i < list.size(); ++i) {
      const YAML::Node f = list[i];
      const std::string w = yaml::item(where, i);
      if (!f.IsMap()) yaml::fail(w, "expected a map {type: force_spike | phantom_contact | grasp_count, ...}");
      FaultSpec s;
      const std::string type = yaml::text(yaml::required(f, w, "type"), yaml::child(w, "type"));
      if (type == "force_spike") {
        s.kind = FaultSpec::Kind::kForceSpike;
        yaml::onlyKeys(f, w, {"type", "name", "at_s", "on_contact", "duration_s", "force", "torque"});
        s.force_T = vec3Or(f, w, "force", Eigen::Vector3d(0, 0, 50));
        s.torque_T = vec3Or(f, w, "torque", Eigen::Vector3d::Zero());
        yaml::read(f, w, "on_contact", &s.on_contact);
      } else if (type == "phantom_contact") {
        s.kind = FaultSpec::Kind::kPhantomContact;
        yaml::onlyKeys(f, w, {"type", "name", "at_s", "duration_s", "link", "surface", "normal"});
        s.link = yaml::text(yaml::required(f, w, "link"), yaml::child(w, "link"));
        s.surface = yaml::text(yaml::required(f, w, "surface"), yaml::child(w, "surface"));
        s.normal_W = vec3Or(f, w, "normal", Eigen::Vector3d::UnitZ());
        if (!(s.normal_W.norm() > 0)) yaml::fail(yaml::child(w, "normal"), "must not be zero");
        s.normal_W.normalize();
        s.duration_s = 0.5;
      } else if (type == "grasp_count") {
        s.kind = FaultSpec::Kind::kGraspCount;
        yaml::onlyKeys(f, w, {"type", "name", "grasp", "count"});
        yaml::read(f, w, "grasp", &s.grasp);
        if (s.grasp < 1) yaml::fail(yaml::child(w, "grasp"), "must be >= 1 (the first grasp is 1)");
        yaml::read(f, w, "count", &s.count);
        if (s.count < 0) yaml::fail(yaml::child(w, "count"), "must be >= 0");
      } else {
        yaml::fail(yaml::child(w, "type"), "expected force_spike, phantom_contact or grasp_count, got '" + type + "'");
      }
      if (s.kind != FaultSpec::Kind::kGraspCount) {  // triggered by time or contact
        yaml::read(f, w, "at_s", &s.at_s);
        if (f["at_s"] && !(s.at_s >= 0)) yaml::fail(yaml::child(w, "at_s"), "must be >= 0");
        if (!f["at_s"] && !s.on_contact)
          yaml::fail(w, "needs at_s (seconds after the first command) or on_contact: true");
        yaml::read(f, w, "duration_s", &s.duration_s);
        if (!(s.duration_s >= 0)) yaml::fail(yaml::child(w, "duration_s"), "must be >= 0 (0 = until the end)");
      }
      s.name = type + " #" + std::to_string(i);
      yaml::read(f, w, "name", &s.name);
      out.push_back(s);
    }
    return R::ok(out);
  } catch (const Error& e) {
    return R::fail(e.what());
  }
}

Result<SimulatorConfig> parseSimulatorConfig(const YAML::Node& root) {
  using R = Result<SimulatorConfig>;
  SimulatorConfig c;
  try {
    c.command_timeout_s = positive(root, "", "command_timeout_s", c.command_timeout_s);
    const YAML::Node arm = root["arm"];
    yaml::onlyKeys(
        arm, "arm",
        {"velocity_scale", "default_joint_velocity", "joint_velocity_limits", "initial_positions", "max_tcp_speed_m_s",
         "max_tcp_angular_speed_rad_s", "ik_damping", "position_tolerance_m", "orientation_tolerance_rad"});
    if (arm) {
      c.velocity_scale = positive(arm, "arm", "velocity_scale", c.velocity_scale);
      c.default_joint_velocity = positive(arm, "arm", "default_joint_velocity", c.default_joint_velocity);
      c.joint_velocity_limits = numberMap(arm["joint_velocity_limits"], "arm.joint_velocity_limits");
      c.initial_positions = numberMap(arm["initial_positions"], "arm.initial_positions");
      c.max_tcp_speed_m_s = positive(arm, "arm", "max_tcp_speed_m_s", c.max_tcp_speed_m_s);
      c.max_tcp_angular_speed_rad_s =
          positive(arm, "arm", "max_tcp_angular_speed_rad_s", c.max_tcp_angular_speed_rad_s);
      c.ik_damping = positive(arm, "arm", "ik_damping", c.ik_damping);
      c.position_tolerance_m = positive(arm, "arm", "position_tolerance_m", c.position_tolerance_m);
      c.orientation_tolerance_rad = positive(arm, "arm", "orientation_tolerance_rad", c.orientation_tolerance_rad);
    }
    const YAML::Node noise = root["noise"];
    yaml::onlyKeys(noise, "noise", {"relative", "absolute", "wrench_n", "seed"});
    if (noise) {
      c.noise_relative = nonNegative(noise, "noise", "relative", c.noise_relative);
      c.noise_absolute = nonNegative(noise, "noise", "absolute", c.noise_absolute);
      c.wrench_noise_n = nonNegative(noise, "noise", "wrench_n", c.wrench_noise_n);
      if (noise["seed"]) c.seed = static_cast<std::uint64_t>(yaml::integer(noise["seed"], "noise.seed"));
    }
    const YAML::Node hand = root["hand"];
    yaml::onlyKeys(hand, "hand", {"joints", "open", "closed", "speed_per_s", "grasp_closure", "release_closure"});
    if (hand) {
      if (hand["joints"]) c.hand_joints = yaml::texts(hand["joints"], "hand.joints");
      if (hand["open"]) c.hand_open = yaml::numbers(hand["open"], "hand.open");
      if (hand["closed"]) c.hand_closed = yaml::numbers(hand["closed"], "hand.closed");
      c.hand_speed_per_s = positive(hand, "hand", "speed_per_s", c.hand_speed_per_s);
      yaml::read(hand, "hand", "grasp_closure", &c.grasp_closure);
      yaml::read(hand, "hand", "release_closure", &c.release_closure);
      if (!(c.grasp_closure > 0 && c.grasp_closure <= 1)) yaml::fail("hand.grasp_closure", "must be in (0, 1]");
      if (!(c.release_closure >= 0 && c.release_closure < c.grasp_closure))
        yaml::fail("hand.release_closure", "must be in [0, hand.grasp_closure)");
    }
    const YAML::Node contact = root["contact"];
    yaml::onlyKeys(contact, "contact", {"stiffness_n_per_m", "friction", "tolerance_m", "slip_velocity_m_s", "links"});
    if (contact) {
      c.contact.stiffness_n_per_m = positive(contact, "contact", "stiffness_n_per_m", c.contact.stiffness_n_per_m);
      c.contact.friction = nonNegative(contact, "contact", "friction", c.contact.friction);
      c.contact.tolerance_m = positive(contact, "contact", "tolerance_m", c.contact.tolerance_m);
      c.contact.slip_velocity_m_s = positive(contact, "contact", "slip_velocity_m_s", c.contact.slip_velocity_m_s);
      if (contact["links"]) c.contact_links = yaml::texts(contact["links"], "contact.links");
    }
    if (const YAML::Node pile = root["pile_model"]) {
      YAML::Node params = YAML::Clone(pile);
      std::string ee = "rbo_hand2";
      yaml::read(pile, "pile_model", "end_effector", &ee);
      auto e = endEffectorFromString(ee, "pile_model.end_effector");
      if (!e) yaml::fail("pile_model.end_effector", e.error().substr(e.error().find(": ") + 2));
      c.end_effector = *e;
      if (params.IsMap()) {
        c.capture_radius_m = positive(pile, "pile_model", "capture_radius_m", c.capture_radius_m);
        c.support_distance_m = positive(pile, "pile_model", "support_distance_m", c.support_distance_m);
        params.remove("capture_radius_m");
        params.remove("support_distance_m");
      }
      auto p = parsePileParams(params, "pile_model");
      if (!p) return R::fail(p.error());
      c.pile = *p;
    }
    auto faults = parseFaults(root["faults"], "faults");
    if (!faults) return R::fail(faults.error());
    c.faults = *faults;
    return R::ok(c);
  } catch (const Error& e) {
    return R::fail(e.what());
  }
}

}  // namespace ece::simulator
