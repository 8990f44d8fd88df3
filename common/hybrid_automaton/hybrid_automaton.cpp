#include "common/hybrid_automaton/hybrid_automaton.hpp"

#include <tinyxml2.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>

namespace ece {

namespace {

constexpr std::array<std::pair<JumpCriterion, const char*>, 7> kCriteria = {{
    {JumpCriterion::kNormL1, "NORM_L1"},
    {JumpCriterion::kNormL2, "NORM_L2"},
    {JumpCriterion::kNormLInf, "NORM_L_INF"},
    {JumpCriterion::kNormRotation, "NORM_ROTATION"},
    {JumpCriterion::kNormTransform, "NORM_TRANSFORM"},
    {JumpCriterion::kThreshUpperBound, "THRESH_UPPER_BOUND"},
    {JumpCriterion::kThreshLowerBound, "THRESH_LOWER_BOUND"},
}};

std::string formatDouble(double v) {
  if (v == 0.0) v = 0.0;  // no "-0" in the files (the value compares equal either way)
  std::array<char, 64> buf{};
  const auto res = std::to_chars(buf.data(), buf.data() + buf.size(), v);  // shortest round trip
  return std::string(buf.data(), res.ptr);
}

std::optional<double> parseDouble(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\n')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\n')) s.remove_suffix(1);
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return std::nullopt;
  double v = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  if (res.ec != std::errc() || res.ptr != s.data() + s.size()) return std::nullopt;
  return v;
}

std::vector<std::string_view> split(std::string_view s, char sep) {
  std::vector<std::string_view> out;
  std::size_t start = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == sep) {
      out.push_back(s.substr(start, i - start));
      start = i + 1;
    }
  }
  return out;
}

const char* boolText(bool b) { return b ? "1" : "0"; }

// The library reads booleans with operator>> (no boolalpha): only 1 and 0 mean what they
// say, "true" reads as false. Anything but 1/0 is refused rather than misread.
std::optional<bool> parseBool(const char* text) {
  const std::string s = text;
  if (s == "1") return true;
  if (s == "0") return false;
  return std::nullopt;
}

// The attributes each element interprets itself; all others of a Controller are parameters.
const std::set<std::string> kControllerReserved = {"name", "type", "goal", "goal_is_relative"};

}  // namespace

const HaController* HaControlMode::findController(const std::string& controller_name) const {
  for (const HaController& c : controllers) {
    if (c.name == controller_name) return &c;
  }
  return nullptr;
}

const char* toString(JumpCriterion criterion) {
  for (const auto& [c, name] : kCriteria) {
    if (c == criterion) return name;
  }
  return "UNKNOWN";
}

std::optional<JumpCriterion> jumpCriterionFromString(const std::string& name) {
  for (const auto& [c, n] : kCriteria) {
    if (name == n) return c;
  }
  // The library writes the criterion back as its enum value (0 NORM_L1 .. 6 THRESH_LOWER_BOUND).
  if (name.size() == 1 && name[0] >= '0' && name[0] < static_cast<char>('0' + kCriteria.size())) {
    return kCriteria[static_cast<std::size_t>(name[0] - '0')].first;
  }
  return std::nullopt;
}

const HaControlMode* HybridAutomaton::findMode(const std::string& mode_name) const {
  for (const HaControlMode& m : modes) {
    if (m.name == mode_name) return &m;
  }
  return nullptr;
}

std::vector<const HaControlSwitch*> HybridAutomaton::switchesFrom(const std::string& mode_name) const {
  std::vector<const HaControlSwitch*> out;
  for (const HaControlSwitch& s : switches) {
    if (s.source == mode_name) out.push_back(&s);
  }
  return out;
}

std::vector<std::string> HybridAutomaton::terminalModes() const {
  std::vector<std::string> out;
  for (const HaControlMode& m : modes) {
    if (switchesFrom(m.name).empty()) out.push_back(m.name);
  }
  return out;
}

namespace {

// The first problem of `ha`, or "".
std::string problemOf(const HybridAutomaton& ha) {
  if (ha.name.empty()) return "name is empty";
  if (ha.modes.empty()) return "modes is empty";
  std::set<std::string> names;
  for (std::size_t i = 0; i < ha.modes.size(); ++i) {
    const HaControlMode& m = ha.modes[i];
    const std::string where = "modes[" + std::to_string(i) + "]";
    if (m.name.empty()) return where + ".name is empty";
    if (!names.insert(m.name).second) return where + ".name \"" + m.name + "\" is not unique";
    for (const auto& [key, value] : m.control_set_matrices) {
      if (key.empty() || key == "name" || key == "type" || key == "role") {
        return where + ".control_set_matrices[" + key + "] uses a reserved name";
      }
      if (!value.allFinite()) return where + ".control_set_matrices[" + key + "] is not finite";
    }
    std::set<std::string> controller_names;
    for (std::size_t k = 0; k < m.controllers.size(); ++k) {
      const HaController& c = m.controllers[k];
      const std::string cw = where + ".controllers[" + std::to_string(k) + "]";
      if (c.name.empty()) return cw + ".name is empty";
      if (c.type.empty()) return cw + ".type is empty";
      if (!controller_names.insert(c.name).second) return cw + ".name \"" + c.name + "\" is not unique in the mode";
      if (!c.goal.allFinite()) return cw + ".goal is not finite";
      for (const auto& [key, value] : c.parameters) {
        if (!std::isfinite(value)) return cw + ".parameters[" + key + "] is not finite";
        if (kControllerReserved.count(key) || c.matrices.count(key) || c.attributes.count(key)) {
          return cw + ".parameters[" + key + "] clashes with another attribute of the same name";
        }
      }
      for (const auto& [key, value] : c.matrices) {
        if (!value.allFinite()) return cw + ".matrices[" + key + "] is not finite";
        if (kControllerReserved.count(key) || c.attributes.count(key)) {
          return cw + ".matrices[" + key + "] clashes with another attribute of the same name";
        }
      }
      for (const auto& [key, value] : c.attributes) {
        if (kControllerReserved.count(key)) return cw + ".attributes[" + key + "] uses a reserved name";
      }
    }
  }
  if (!ha.findMode(ha.initial_mode)) return "initial_mode \"" + ha.initial_mode + "\" is not a mode";
  for (std::size_t i = 0; i < ha.switches.size(); ++i) {
    const HaControlSwitch& s = ha.switches[i];
    const std::string where = "switches[" + std::to_string(i) + "]";
    if (s.name.empty()) return where + ".name is empty";
    const HaControlMode* source = ha.findMode(s.source);
    if (!source) return where + ".source \"" + s.source + "\" is not a mode";
    const HaControlMode* target = ha.findMode(s.target);
    if (!target) return where + ".target \"" + s.target + "\" is not a mode";
    if (s.is_safety != target->is_safe) {
      return where + (s.is_safety ? " is a safety switch but its target \"" + s.target + "\" is not the safe mode"
                                  : " leads to the safe mode \"" + s.target + "\" but is not a safety switch");
    }
    if (s.conditions.empty()) return where + ".conditions is empty";
    for (std::size_t k = 0; k < s.conditions.size(); ++k) {
      const HaJumpCondition& c = s.conditions[k];
      const std::string cw = where + ".conditions[" + std::to_string(k) + "]";
      if (c.sensor_type.empty()) return cw + ".sensor_type is empty";
      if (!std::isfinite(c.epsilon) || c.epsilon < 0.0) return cw + ".epsilon must be finite and >= 0";
      if (!c.goal.allFinite()) return cw + ".goal is not finite";
      if (!c.norm_weights.allFinite()) return cw + ".norm_weights is not finite";
      if (c.sensor_transform.size() > 0 &&
          (c.sensor_transform.rows() != 4 || c.sensor_transform.cols() != 4 || !c.sensor_transform.allFinite())) {
        return cw + ".sensor_transform must be a finite 4x4 transform";
      }
      // The library falls back to EE (with a warning) for any other F/T frame: refuse it.
      if (c.sensor_type == "ForceTorqueSensor" && !c.sensor_frame.empty() && c.sensor_frame != "EE" &&
          c.sensor_frame != "world") {
        return cw + ".sensor_frame \"" + c.sensor_frame + "\": a ForceTorqueSensor supports only EE or world";
      }
      if (c.controller.empty() && c.goal.size() == 0) return cw + " has neither a goal nor a controller";
      if (!c.controller.empty() && c.goal.size() > 0) {
        return cw + " has both a goal and a controller (the Soma library refuses that: use either)";
      }
      if (!c.controller.empty() && !source->findController(c.controller)) {
        return cw + ".controller \"" + c.controller + "\" is not a controller of mode \"" + s.source + "\"";
      }
    }
  }
  return {};
}

}  // namespace

Status validate(const HybridAutomaton& ha) {
  const std::string p = problemOf(ha);
  return p.empty() ? Status::ok() : Status::fail(p);
}

std::string formatMatrix(const Eigen::MatrixXd& m) {
  std::string out = "[" + std::to_string(m.rows()) + "," + std::to_string(m.cols()) + "]";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    if (r > 0) out += ';';
    for (Eigen::Index c = 0; c < m.cols(); ++c) {
      if (c > 0) out += ',';
      out += formatDouble(m(r, c));
    }
  }
  return out;
}

std::optional<Eigen::MatrixXd> parseMatrix(const std::string& text) {
  const std::string_view s(text);
  if (s.empty() || s.front() != '[') return std::nullopt;
  const std::size_t close = s.find(']');
  if (close == std::string_view::npos) return std::nullopt;
  const auto dims = split(s.substr(1, close - 1), ',');
  if (dims.size() != 2) return std::nullopt;
  long rows = -1;
  long cols = -1;
  for (int k = 0; k < 2; ++k) {
    long v = -1;
    const auto d = dims[static_cast<std::size_t>(k)];
    const auto res = std::from_chars(d.data(), d.data() + d.size(), v);
    if (res.ec != std::errc() || res.ptr != d.data() + d.size() || v < 0) return std::nullopt;
    (k == 0 ? rows : cols) = v;
  }
  const std::string_view body = s.substr(close + 1);
  Eigen::MatrixXd m(rows, cols);
  if (rows == 0 || cols == 0) {
    if (!body.empty()) return std::nullopt;
    return m;
  }
  const auto row_texts = split(body, ';');
  if (static_cast<long>(row_texts.size()) != rows) return std::nullopt;
  for (long r = 0; r < rows; ++r) {
    const auto cells = split(row_texts[static_cast<std::size_t>(r)], ',');
    if (static_cast<long>(cells.size()) != cols) return std::nullopt;
    for (long c = 0; c < cols; ++c) {
      const auto v = parseDouble(cells[static_cast<std::size_t>(c)]);
      if (!v) return std::nullopt;
      m(r, c) = *v;
    }
  }
  return m;
}

std::string toXml(const HybridAutomaton& ha) {
  tinyxml2::XMLDocument doc;
  tinyxml2::XMLElement* root = doc.NewElement("HybridAutomaton");
  root->SetAttribute("name", ha.name.c_str());
  root->SetAttribute("current_control_mode", ha.initial_mode.c_str());
  doc.InsertEndChild(root);

  // The Soma files interleave each mode with the switches leaving it; we keep that order
  // (readers do not depend on it, humans do).
  std::vector<bool> written(ha.switches.size(), false);
  const auto writeSwitch = [&](const HaControlSwitch& s) {
    tinyxml2::XMLElement* se = doc.NewElement("ControlSwitch");
    se->SetAttribute("name", s.name.c_str());
    se->SetAttribute("source", s.source.c_str());
    se->SetAttribute("target", s.target.c_str());
    for (const HaJumpCondition& c : s.conditions) {
      tinyxml2::XMLElement* je = doc.NewElement("JumpCondition");
      je->SetAttribute("jump_criterion", toString(c.criterion));
      je->SetAttribute("epsilon", formatDouble(c.epsilon).c_str());
      je->SetAttribute("negate", boolText(c.negate));
      je->SetAttribute("goal_is_relative", boolText(c.goal_is_relative));
      if (c.goal.size() > 0) je->SetAttribute("goal", formatMatrix(c.goal).c_str());
      if (!c.controller.empty()) je->SetAttribute("controller", c.controller.c_str());
      if (c.norm_weights.size() > 0) je->SetAttribute("norm_weights", formatMatrix(c.norm_weights).c_str());
      tinyxml2::XMLElement* sensor = doc.NewElement("Sensor");
      sensor->SetAttribute("type", c.sensor_type.c_str());
      if (!c.sensor_frame.empty()) sensor->SetAttribute("frame_id", c.sensor_frame.c_str());
      if (!c.sensor_reference_frame.empty()) {
        sensor->SetAttribute("reference_frame", c.sensor_reference_frame.c_str());
      }
      if (c.sensor_transform.size() > 0) sensor->SetAttribute("frame", formatMatrix(c.sensor_transform).c_str());
      je->InsertEndChild(sensor);
      se->InsertEndChild(je);
    }
    root->InsertEndChild(se);
  };
  for (const HaControlMode& m : ha.modes) {
    tinyxml2::XMLElement* me = doc.NewElement("ControlMode");
    me->SetAttribute("name", m.name.c_str());
    tinyxml2::XMLElement* set = doc.NewElement("ControlSet");
    set->SetAttribute("type", m.control_set_type.c_str());
    set->SetAttribute("name", m.control_set_name.c_str());
    if (m.is_safe) set->SetAttribute("role", "safety");
    for (const auto& [key, value] : m.control_set_matrices) set->SetAttribute(key.c_str(), formatMatrix(value).c_str());
    for (const HaController& c : m.controllers) {
      tinyxml2::XMLElement* ce = doc.NewElement("Controller");
      ce->SetAttribute("name", c.name.c_str());
      ce->SetAttribute("type", c.type.c_str());
      if (c.goal.size() > 0) ce->SetAttribute("goal", formatMatrix(c.goal).c_str());
      ce->SetAttribute("goal_is_relative", boolText(c.goal_is_relative));
      for (const auto& [key, value] : c.parameters) ce->SetAttribute(key.c_str(), formatDouble(value).c_str());
      for (const auto& [key, value] : c.matrices) ce->SetAttribute(key.c_str(), formatMatrix(value).c_str());
      for (const auto& [key, value] : c.attributes) ce->SetAttribute(key.c_str(), value.c_str());
      set->InsertEndChild(ce);
    }
    me->InsertEndChild(set);
    root->InsertEndChild(me);
    for (std::size_t i = 0; i < ha.switches.size(); ++i) {
      if (!written[i] && ha.switches[i].source == m.name) {
        writeSwitch(ha.switches[i]);
        written[i] = true;
      }
    }
  }
  for (std::size_t i = 0; i < ha.switches.size(); ++i) {
    if (!written[i]) writeSwitch(ha.switches[i]);  // dangling source: keep it visible
  }
  tinyxml2::XMLPrinter printer;
  doc.Print(&printer);
  return printer.CStr();
}

Result<HybridAutomaton> fromXml(const std::string& xml) {
  using R = Result<HybridAutomaton>;
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    return R::fail(std::string("XML parse error: ") + (doc.ErrorStr() ? doc.ErrorStr() : "unknown"));
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "HybridAutomaton") {
    return R::fail("root element is not <HybridAutomaton>");
  }
  const auto attr = [](const tinyxml2::XMLElement* e, const char* key) -> std::string {
    const char* v = e->Attribute(key);
    return v ? v : "";
  };
  HybridAutomaton ha;
  ha.name = attr(root, "name");
  ha.initial_mode = attr(root, "current_control_mode");
  std::string error;
  const auto matrixAttr = [&](const tinyxml2::XMLElement* e, const char* key, const std::string& where,
                              Eigen::MatrixXd& out) {
    const char* v = e->Attribute(key);
    if (!v) return true;
    auto m = parseMatrix(v);
    if (!m) {
      error = where + " attribute " + key + "=\"" + v + "\" is not a [r,c] matrix";
      return false;
    }
    out = *m;
    return true;
  };
  const auto boolAttr = [&](const tinyxml2::XMLElement* e, const char* key, const std::string& where, bool& out) {
    const char* v = e->Attribute(key);
    if (!v) return true;
    auto b = parseBool(v);
    if (!b) {
      error = where + " attribute " + key + "=\"" + v + "\" is not 0 or 1";
      return false;
    }
    out = *b;
    return true;
  };

  std::size_t mode_index = 0;
  std::size_t switch_index = 0;
  for (const tinyxml2::XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string tag = e->Name();
    if (tag == "ControlMode") {
      const std::string where = "ControlMode[" + std::to_string(mode_index++) + "]";
      HaControlMode mode;
      mode.name = attr(e, "name");
      const tinyxml2::XMLElement* set = e->FirstChildElement("ControlSet");
      if (!set) {
        return R::fail(where + " has no <ControlSet>");
      }
      mode.control_set_type = attr(set, "type");
      mode.control_set_name = attr(set, "name");
      for (const tinyxml2::XMLAttribute* a = set->FirstAttribute(); a; a = a->Next()) {
        const std::string key = a->Name();
        const std::string value = a->Value();
        if (key == "type" || key == "name") continue;
        if (key == "role") {
          mode.is_safe = value == "safety";
        } else if (!value.empty() && value.front() == '[') {
          auto m = parseMatrix(value);
          if (!m) return R::fail(where + ".ControlSet attribute " + key + "=\"" + value + "\" is not a [r,c] matrix");
          mode.control_set_matrices[key] = *m;
        }
        // Other ControlSet attributes are the manager's business; we keep what we model.
      }
      std::size_t ci = 0;
      for (const tinyxml2::XMLElement* c = set->FirstChildElement("Controller"); c;
           c = c->NextSiblingElement("Controller")) {
        const std::string cw = where + ".Controller[" + std::to_string(ci++) + "]";
        HaController ctrl;
        ctrl.name = attr(c, "name");
        ctrl.type = attr(c, "type");
        if (!matrixAttr(c, "goal", cw, ctrl.goal) || !boolAttr(c, "goal_is_relative", cw, ctrl.goal_is_relative)) {
          return R::fail(error);
        }
        for (const tinyxml2::XMLAttribute* a = c->FirstAttribute(); a; a = a->Next()) {
          const std::string key = a->Name();
          if (kControllerReserved.count(key)) continue;
          const std::string value = a->Value();
          if (!value.empty() && value.front() == '[') {
            auto m = parseMatrix(value);
            if (!m) {
              return R::fail(cw + " attribute " + key + "=\"" + value + "\" is not a [r,c] matrix");
            }
            ctrl.matrices[key] = *m;
          } else if (auto d = parseDouble(value)) {
            ctrl.parameters[key] = *d;
          } else {
            ctrl.attributes[key] = value;
          }
        }
        mode.controllers.push_back(std::move(ctrl));
      }
      ha.modes.push_back(std::move(mode));
    } else if (tag == "ControlSwitch") {
      const std::string where = "ControlSwitch[" + std::to_string(switch_index++) + "]";
      HaControlSwitch sw;
      sw.name = attr(e, "name");
      sw.source = attr(e, "source");
      sw.target = attr(e, "target");
      std::size_t ji = 0;
      for (const tinyxml2::XMLElement* j = e->FirstChildElement("JumpCondition"); j;
           j = j->NextSiblingElement("JumpCondition")) {
        const std::string jw = where + ".JumpCondition[" + std::to_string(ji++) + "]";
        HaJumpCondition jc;
        // Missing: the library's default, NORM_L1.
        const auto crit = j->Attribute("jump_criterion") ? jumpCriterionFromString(attr(j, "jump_criterion"))
                                                         : std::optional<JumpCriterion>(JumpCriterion::kNormL1);
        if (!crit) {
          return R::fail(jw + " jump_criterion=\"" + attr(j, "jump_criterion") + "\" is unknown");
        }
        jc.criterion = *crit;
        if (j->Attribute("epsilon")) {
          const auto eps = parseDouble(attr(j, "epsilon"));
          if (!eps) {
            return R::fail(jw + " epsilon=\"" + attr(j, "epsilon") + "\" is not a number");
          }
          jc.epsilon = *eps;
        }
        if (!boolAttr(j, "negate", jw, jc.negate) || !boolAttr(j, "goal_is_relative", jw, jc.goal_is_relative) ||
            !matrixAttr(j, "goal", jw, jc.goal) || !matrixAttr(j, "norm_weights", jw, jc.norm_weights)) {
          return R::fail(error);
        }
        jc.controller = attr(j, "controller");
        const tinyxml2::XMLElement* sensor = j->FirstChildElement("Sensor");
        if (!sensor) {
          return R::fail(jw + " has no <Sensor>");
        }
        jc.sensor_type = attr(sensor, "type");
        jc.sensor_frame = attr(sensor, "frame_id");
        jc.sensor_reference_frame = attr(sensor, "reference_frame");
        if (!matrixAttr(sensor, "frame", jw + ".Sensor", jc.sensor_transform)) return R::fail(error);
        sw.conditions.push_back(std::move(jc));
      }
      ha.switches.push_back(std::move(sw));
    }
    // Other elements (comments, vendor extensions) are ignored, like the Soma reader does.
  }
  for (HaControlSwitch& sw : ha.switches) {
    const HaControlMode* target = ha.findMode(sw.target);
    sw.is_safety = target && target->is_safe;
  }
  if (Status v = validate(ha); !v) return R::fail("invalid hybrid automaton: " + v.error());
  return R::ok(std::move(ha));
}

}  // namespace ece
