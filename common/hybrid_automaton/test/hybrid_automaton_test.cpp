#include "common/hybrid_automaton/hybrid_automaton.hpp"

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace ece {
namespace {

HybridAutomaton sample() {
  HybridAutomaton ha;
  ha.name = "sample";
  ha.initial_mode = "approach";

  HaControlMode approach;
  approach.name = "approach";
  approach.control_set_type = "NakamuraControlSet";
  approach.control_set_name = "nakamura_set";
  approach.control_set_matrices["js_kp"] = Eigen::Vector3d(300, 200, 150);
  HaController move;
  move.name = "go_to_pre_approach";
  move.type = "InterpolatedHTransformController";
  move.goal = Eigen::Matrix4d::Identity();
  move.goal(0, 3) = 0.1 + 0.2;  // not representable exactly: tests shortest round-trip text
  move.parameters["priority"] = 0;
  move.matrices["v_max"] = Eigen::Vector2d(0.1, 0.5);
  move.attributes["operational_frame"] = "EE";
  approach.controllers.push_back(move);
  ha.modes.push_back(approach);

  HaControlMode grasp;
  grasp.name = "grasp";
  HaController close;
  close.name = "close_hand";
  close.type = "SoftHandController";
  close.goal = Eigen::MatrixXd::Constant(6, 1, 1.0);
  grasp.controllers.push_back(close);
  ha.modes.push_back(grasp);

  HaControlMode safe;
  safe.name = "safety_stop";
  safe.is_safe = true;
  HaController hold;
  hold.name = "hold";
  hold.type = "JointVelocityController";
  hold.goal = Eigen::VectorXd::Zero(7);
  safe.controllers.push_back(hold);
  ha.modes.push_back(safe);

  HaControlSwitch reached;
  reached.name = "reached";
  reached.source = "approach";
  reached.target = "grasp";
  HaJumpCondition conv;
  conv.sensor_type = "FramePoseSensor";
  conv.sensor_frame = "EE";
  conv.sensor_reference_frame = "world";
  conv.criterion = JumpCriterion::kNormTransform;
  conv.controller = "go_to_pre_approach";
  conv.epsilon = 0.001;
  conv.norm_weights = Eigen::Vector2d(0.1, 1.0);
  reached.conditions.push_back(conv);
  ha.switches.push_back(reached);

  HaControlSwitch force;
  force.name = "approach_force_limit";
  force.source = "approach";
  force.target = "safety_stop";
  force.is_safety = true;
  HaJumpCondition f;
  f.sensor_type = "ForceTorqueSensor";
  f.sensor_frame = "world";
  f.sensor_transform = Eigen::Matrix4d::Identity();
  f.sensor_transform(0, 3) = 0.25;
  f.criterion = JumpCriterion::kNormL1;
  f.goal = Eigen::VectorXd::Zero(6);
  f.norm_weights = (Eigen::VectorXd(6) << 1, 1, 1, 0, 0, 0).finished();
  f.epsilon = 35.0;
  f.negate = true;
  force.conditions.push_back(f);
  ha.switches.push_back(force);
  return ha;
}

void expectEqual(const HybridAutomaton& a, const HybridAutomaton& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.initial_mode, b.initial_mode);
  ASSERT_EQ(a.modes.size(), b.modes.size());
  for (std::size_t i = 0; i < a.modes.size(); ++i) {
    EXPECT_EQ(a.modes[i].name, b.modes[i].name);
    EXPECT_EQ(a.modes[i].control_set_type, b.modes[i].control_set_type);
    EXPECT_EQ(a.modes[i].control_set_name, b.modes[i].control_set_name);
    EXPECT_EQ(a.modes[i].is_safe, b.modes[i].is_safe);
    EXPECT_EQ(a.modes[i].control_set_matrices, b.modes[i].control_set_matrices);
    ASSERT_EQ(a.modes[i].controllers.size(), b.modes[i].controllers.size());
    for (std::size_t k = 0; k < a.modes[i].controllers.size(); ++k) {
      const HaController& x = a.modes[i].controllers[k];
      const HaController& y = b.modes[i].controllers[k];
      EXPECT_EQ(x.name, y.name);
      EXPECT_EQ(x.type, y.type);
      EXPECT_EQ(x.goal, y.goal);  // exact: shortest round-trip formatting
      EXPECT_EQ(x.goal_is_relative, y.goal_is_relative);
      EXPECT_EQ(x.parameters, y.parameters);
      EXPECT_EQ(x.attributes, y.attributes);
      ASSERT_EQ(x.matrices.size(), y.matrices.size());
      for (const auto& [key, m] : x.matrices) {
        ASSERT_TRUE(y.matrices.count(key)) << key;
        EXPECT_EQ(m, y.matrices.at(key)) << key;
      }
    }
  }
  ASSERT_EQ(a.switches.size(), b.switches.size());
  for (std::size_t i = 0; i < a.switches.size(); ++i) {
    const HaControlSwitch& x = a.switches[i];
    const HaControlSwitch& y = b.switches[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.source, y.source);
    EXPECT_EQ(x.target, y.target);
    EXPECT_EQ(x.is_safety, y.is_safety);
    ASSERT_EQ(x.conditions.size(), y.conditions.size());
    for (std::size_t k = 0; k < x.conditions.size(); ++k) {
      const HaJumpCondition& p = x.conditions[k];
      const HaJumpCondition& q = y.conditions[k];
      EXPECT_EQ(p.sensor_type, q.sensor_type);
      EXPECT_EQ(p.sensor_frame, q.sensor_frame);
      EXPECT_EQ(p.sensor_reference_frame, q.sensor_reference_frame);
      EXPECT_EQ(p.sensor_transform, q.sensor_transform);
      EXPECT_EQ(p.criterion, q.criterion);
      EXPECT_EQ(p.goal, q.goal);
      EXPECT_EQ(p.goal_is_relative, q.goal_is_relative);
      EXPECT_EQ(p.controller, q.controller);
      EXPECT_EQ(p.norm_weights, q.norm_weights);
      EXPECT_EQ(p.epsilon, q.epsilon);
      EXPECT_EQ(p.negate, q.negate);
    }
  }
}

TEST(Matrix, FormatUsesSomaSyntax) {
  Eigen::MatrixXd m(2, 2);
  m << 1, 2.5, -3, 0.125;
  EXPECT_EQ(formatMatrix(m), "[2,2]1,2.5;-3,0.125");
  EXPECT_EQ(formatMatrix(Eigen::MatrixXd()), "[0,0]");
  EXPECT_EQ(formatMatrix(Eigen::Vector3d(1, 2, 3)), "[3,1]1;2;3");
}

TEST(Matrix, ParseAcceptsSomaTextAndRejectsGarbage) {
  const auto m = parseMatrix("[7,1]0.200000;0.2;0.2;0.2;0.2;0.2;0.2");
  ASSERT_TRUE(m.has_value());
  EXPECT_EQ(m->rows(), 7);
  EXPECT_EQ(m->cols(), 1);
  EXPECT_DOUBLE_EQ((*m)(0, 0), 0.2);
  const auto e = parseMatrix("[0,0]");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->size(), 0);
  EXPECT_FALSE(parseMatrix("[2,2]1,2;3").has_value());  // missing element
  EXPECT_FALSE(parseMatrix("[2,1]1;x").has_value());    // not a number
  EXPECT_FALSE(parseMatrix("2,1]1;2").has_value());     // no header
  EXPECT_FALSE(parseMatrix("[-1,1]").has_value());
  EXPECT_FALSE(parseMatrix("[1,1]1;2").has_value());  // extra row
}

TEST(Criterion, NamesAreTheSomaOnes) {
  EXPECT_STREQ(toString(JumpCriterion::kNormLInf), "NORM_L_INF");
  EXPECT_STREQ(toString(JumpCriterion::kThreshUpperBound), "THRESH_UPPER_BOUND");
  EXPECT_EQ(jumpCriterionFromString("NORM_TRANSFORM"), JumpCriterion::kNormTransform);
  EXPECT_FALSE(jumpCriterionFromString("NORM_L3").has_value());
}

TEST(HybridAutomaton, QueriesAndValidation) {
  const HybridAutomaton ha = sample();
  EXPECT_TRUE(validate(ha)) << validate(ha).error();
  EXPECT_EQ(ha.switchesFrom("approach").size(), 2u);
  EXPECT_EQ(ha.terminalModes(), (std::vector<std::string>{"grasp", "safety_stop"}));
  ASSERT_NE(ha.findMode("grasp"), nullptr);
  EXPECT_NE(ha.findMode("grasp")->findController("close_hand"), nullptr);
  EXPECT_EQ(ha.findMode("nope"), nullptr);
}

TEST(HybridAutomaton, ValidationNamesTheField) {
  HybridAutomaton ha = sample();
  ha.initial_mode = "nowhere";
  EXPECT_EQ(validate(ha).error(), "initial_mode \"nowhere\" is not a mode");
  ha = sample();
  ha.switches[1].target = "gone";
  EXPECT_EQ(validate(ha).error(), "switches[1].target \"gone\" is not a mode");
  ha = sample();
  ha.switches[0].conditions[0].controller = "ghost";
  EXPECT_EQ(validate(ha).error(),
            "switches[0].conditions[0].controller \"ghost\" is not a controller of mode \"approach\"");
  ha = sample();
  ha.modes[1].name = "approach";
  EXPECT_EQ(validate(ha).error(), "modes[1].name \"approach\" is not unique");
  ha = sample();
  ha.modes[0].controllers[0].goal(0, 0) = std::nan("");
  EXPECT_EQ(validate(ha).error(), "modes[0].controllers[0].goal is not finite");
  ha = sample();
  ha.switches[1].conditions[0].epsilon = -1;
  EXPECT_EQ(validate(ha).error(), "switches[1].conditions[0].epsilon must be finite and >= 0");
  ha = sample();
  ha.switches[1].is_safety = false;
  EXPECT_EQ(validate(ha).error(), "switches[1] leads to the safe mode \"safety_stop\" but is not a safety switch");
  ha = sample();
  ha.switches[0].is_safety = true;
  EXPECT_EQ(validate(ha).error(), "switches[0] is a safety switch but its target \"grasp\" is not the safe mode");
  ha = sample();
  ha.switches[1].conditions[0].sensor_frame = "tool0";  // the library would silently use EE
  EXPECT_EQ(validate(ha).error(),
            "switches[1].conditions[0].sensor_frame \"tool0\": a ForceTorqueSensor supports only EE or world");
  ha = sample();
  ha.switches[1].conditions[0].sensor_transform = Eigen::Matrix3d::Identity();
  EXPECT_EQ(validate(ha).error(), "switches[1].conditions[0].sensor_transform must be a finite 4x4 transform");
}

TEST(Xml, UsesSomaElementAndAttributeNames) {
  const std::string xml = toXml(sample());
  EXPECT_EQ(xml.rfind("<HybridAutomaton ", 0), 0u);  // no <?xml ...?> declaration: the library crashes on one
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(xml.c_str()), tinyxml2::XML_SUCCESS);
  const tinyxml2::XMLElement* root = doc.RootElement();
  ASSERT_STREQ(root->Name(), "HybridAutomaton");
  EXPECT_STREQ(root->Attribute("name"), "sample");
  EXPECT_STREQ(root->Attribute("current_control_mode"), "approach");
  const tinyxml2::XMLElement* mode = root->FirstChildElement("ControlMode");
  ASSERT_NE(mode, nullptr);
  EXPECT_STREQ(mode->Attribute("name"), "approach");
  const tinyxml2::XMLElement* set = mode->FirstChildElement("ControlSet");
  ASSERT_NE(set, nullptr);
  EXPECT_STREQ(set->Attribute("type"), "NakamuraControlSet");
  EXPECT_STREQ(set->Attribute("js_kp"), "[3,1]300;200;150");
  EXPECT_EQ(set->Attribute("role"), nullptr);
  const tinyxml2::XMLElement* ctrl = set->FirstChildElement("Controller");
  ASSERT_NE(ctrl, nullptr);
  EXPECT_STREQ(ctrl->Attribute("type"), "InterpolatedHTransformController");
  EXPECT_STREQ(ctrl->Attribute("v_max"), "[2,1]0.1;0.5");
  EXPECT_STREQ(ctrl->Attribute("operational_frame"), "EE");
  EXPECT_STREQ(ctrl->Attribute("goal_is_relative"), "0");
  EXPECT_EQ(std::string(ctrl->Attribute("goal")).rfind("[4,4]1,0,0,0.30000000000000004;", 0), 0u);
  const tinyxml2::XMLElement* sw = root->FirstChildElement("ControlSwitch");
  ASSERT_NE(sw, nullptr);
  EXPECT_STREQ(sw->Attribute("source"), "approach");
  EXPECT_STREQ(sw->Attribute("target"), "grasp");
  const tinyxml2::XMLElement* jc = sw->FirstChildElement("JumpCondition");
  ASSERT_NE(jc, nullptr);
  EXPECT_STREQ(jc->Attribute("jump_criterion"), "NORM_TRANSFORM");
  EXPECT_STREQ(jc->Attribute("epsilon"), "0.001");
  EXPECT_STREQ(jc->Attribute("negate"), "0");
  EXPECT_STREQ(jc->Attribute("controller"), "go_to_pre_approach");
  const tinyxml2::XMLElement* sensor = jc->FirstChildElement("Sensor");
  ASSERT_NE(sensor, nullptr);
  EXPECT_STREQ(sensor->Attribute("type"), "FramePoseSensor");
  EXPECT_STREQ(sensor->Attribute("frame_id"), "EE");
  EXPECT_STREQ(sensor->Attribute("reference_frame"), "world");
  EXPECT_EQ(sensor->Attribute("frame"), nullptr);  // only F/T sensors with a transform
  const tinyxml2::XMLElement* safety = sw->NextSiblingElement("ControlSwitch");
  ASSERT_NE(safety, nullptr);
  // Safety is not a switch attribute (the Soma library drops those when it writes the
  // file back) but the role of the safe mode's ControlSet, which it keeps.
  EXPECT_EQ(safety->Attribute("is_safety"), nullptr);
  EXPECT_STREQ(safety->FirstChildElement("JumpCondition")->Attribute("negate"), "1");
  EXPECT_STREQ(safety->FirstChildElement("JumpCondition")->FirstChildElement("Sensor")->Attribute("frame"),
               "[4,4]1,0,0,0.25;0,1,0,0;0,0,1,0;0,0,0,1");
  const tinyxml2::XMLElement* safe_mode = root->LastChildElement("ControlMode");
  EXPECT_STREQ(safe_mode->Attribute("name"), "safety_stop");
  EXPECT_STREQ(safe_mode->FirstChildElement("ControlSet")->Attribute("role"), "safety");
}

// What the Soma library writes back keeps the role of the safe mode's ControlSet (it
// keeps every ControlSet attribute) but no switch attributes other than its own: the
// safety switches are still known.
TEST(Xml, SafetySwitchesAreTheOnesIntoTheSafeMode) {
  const std::string xml = R"(<HybridAutomaton name="x" current_control_mode="a">
    <ControlMode name="a"><ControlSet type="rxControlSet" name="a_set"/></ControlMode>
    <ControlSwitch name="limit" source="a" target="stop"><JumpCondition jump_criterion="NORM_L1" goal="[1,1]0" epsilon="35" negate="1">
    <Sensor type="ClockSensor"/></JumpCondition></ControlSwitch>
    <ControlSwitch name="done" source="a" target="b"><JumpCondition jump_criterion="THRESH_UPPER_BOUND" goal="[1,1]1" epsilon="0" negate="0">
    <Sensor type="ClockSensor"/></JumpCondition></ControlSwitch>
    <ControlMode name="b"><ControlSet type="rxControlSet" name="b_set"/></ControlMode>
    <ControlMode name="stop"><ControlSet type="rxControlSet" name="stop_set" role="safety"/></ControlMode>
    </HybridAutomaton>)";
  const auto ha = fromXml(xml);
  ASSERT_TRUE(ha) << ha.error();
  EXPECT_TRUE(ha->switches[0].is_safety);
  EXPECT_FALSE(ha->switches[1].is_safety);
  EXPECT_TRUE(ha->findMode("stop")->is_safe);
  EXPECT_FALSE(ha->findMode("b")->is_safe);
}

TEST(Xml, RoundTripIsExact) {
  const HybridAutomaton ha = sample();
  const std::string xml = toXml(ha);
  const auto back = fromXml(xml);
  ASSERT_TRUE(back) << back.error();
  expectEqual(ha, *back);
  EXPECT_EQ(toXml(*back), xml);
}

// Written in the style of the Soma planner's output (attributes it uses that we do not
// produce, values with trailing zeros, a switch after its source mode, an empty set).
TEST(Xml, ReadsSomaStyleFile) {
  const std::string xml = R"(<HybridAutomaton current_control_mode="m0" name="Sequence">
  <ControlMode name="m0">
    <ControlSet type="rxControlSet">
      <Controller name="joints" type="InterpolatedJointController" goal="[3,1]0.10;0.50;0.0"
                  goal_is_relative="0" interpolation_type="cubic" kp="[3,1]300.0;200.0;150.0" priority="0"
                  a_max="[0,0]"/>
    </ControlSet>
  </ControlMode>
  <ControlSwitch source="m0" name="timeout" target="m1">
    <JumpCondition goal_is_relative="1" goal="[1,1]6.000000" epsilon="0" norm_weights="[0,0]" negate="0" jump_criterion="THRESH_UPPER_BOUND">
      <Sensor type="ClockSensor"/>
    </JumpCondition>
  </ControlSwitch>
  <ControlMode name="m1"><ControlSet type="rxControlSet"></ControlSet></ControlMode>
</HybridAutomaton>)";
  const auto r = fromXml(xml);
  ASSERT_TRUE(r) << r.error();
  const HybridAutomaton& ha = *r;
  EXPECT_EQ(ha.initial_mode, "m0");
  ASSERT_EQ(ha.modes.size(), 2u);
  const HaController& c = ha.modes[0].controllers.at(0);
  EXPECT_EQ(c.goal.rows(), 3);
  EXPECT_DOUBLE_EQ(c.goal(1, 0), 0.5);
  EXPECT_EQ(c.attributes.at("interpolation_type"), "cubic");
  EXPECT_EQ(c.parameters.at("priority"), 0.0);
  EXPECT_EQ(c.matrices.at("kp").rows(), 3);
  EXPECT_EQ(c.matrices.at("a_max").size(), 0);
  ASSERT_EQ(ha.switches.size(), 1u);
  EXPECT_FALSE(ha.switches[0].is_safety);
  EXPECT_EQ(ha.switches[0].conditions[0].sensor_type, "ClockSensor");
  EXPECT_TRUE(ha.switches[0].conditions[0].goal_is_relative);
  EXPECT_DOUBLE_EQ(ha.switches[0].conditions[0].goal(0, 0), 6.0);
  EXPECT_TRUE(ha.modes[1].controllers.empty());
  EXPECT_EQ(ha.modes[1].control_set_name, "");
}

// The demo's automaton as tu-rbo's hybrid-automaton-library writes it back after loading
// it (HybridAutomaton::deserialize, then serialize): criteria as enum numbers, 6-digit
// weights, a `port` and an identity `frame` on every F/T sensor, no extra switch attributes.
TEST(Xml, ReadsWhatTheSomaLibraryWritesBack) {
  std::ifstream f(std::string(ECE_SOURCE_DIR) + "/common/hybrid_automaton/test/data/soma_writeback_corner_grasp.xml");
  std::stringstream text;
  text << f.rdbuf();
  const auto ha = fromXml(text.str());
  ASSERT_TRUE(ha) << ha.error();
  EXPECT_EQ(ha->modes.size(), 7u);
  ASSERT_EQ(ha->switches.size(), 24u);
  int safety = 0;
  for (const HaControlSwitch& s : ha->switches) safety += s.is_safety ? 1 : 0;
  EXPECT_EQ(safety, 18);  // 3 per working mode: still known without an is_safety attribute
  EXPECT_EQ(ha->switches[0].conditions[0].criterion, JumpCriterion::kNormTransform);  // "4"
  EXPECT_EQ(ha->switches[1].conditions[0].criterion, JumpCriterion::kNormLInf);       // "2"
  EXPECT_EQ(ha->findMode("approach")->controllers[0].attributes.at("role"), "cartesian_move");
  EXPECT_EQ(ha->findMode("approach")->control_set_matrices.at("js_kp").rows(), 7);
  EXPECT_EQ(ha->switches[2].conditions[0].sensor_transform, Eigen::MatrixXd(Eigen::Matrix4d::Identity()));
}

TEST(Xml, RefusesWhatTheSomaLibraryWouldMisread) {
  const auto withCondition = [](const std::string& attrs) {
    return R"(<HybridAutomaton name="x" current_control_mode="a">
    <ControlMode name="a"><ControlSet type="rxControlSet"><Controller name="c" type="T" goal="[1,1]1"/></ControlSet></ControlMode>
    <ControlMode name="b"><ControlSet type="rxControlSet"/></ControlMode>
    <ControlSwitch name="s" source="a" target="b"><JumpCondition )" +
           attrs + R"(><Sensor type="ClockSensor"/></JumpCondition></ControlSwitch></HybridAutomaton>)";
  };
  // "true" reads as false in the library (operator>> without boolalpha): refuse it.
  EXPECT_EQ(fromXml(withCondition(R"(jump_criterion="5" goal="[1,1]2" goal_is_relative="true")")).error(),
            "ControlSwitch[0].JumpCondition[0] attribute goal_is_relative=\"true\" is not 0 or 1");
  // The library refuses a condition with both a goal and a controller.
  EXPECT_EQ(fromXml(withCondition(R"(jump_criterion="5" goal="[1,1]2" controller="c")")).error(),
            "invalid hybrid automaton: switches[0].conditions[0] has both a goal and a controller (the Soma "
            "library refuses that: use either)");
  // Numeric criteria and the library's default (NORM_L1) when the attribute is missing.
  EXPECT_EQ(fromXml(withCondition(R"(jump_criterion="5" goal="[1,1]2")"))->switches[0].conditions[0].criterion,
            JumpCriterion::kThreshUpperBound);
  EXPECT_EQ(fromXml(withCondition(R"(goal="[1,1]2")"))->switches[0].conditions[0].criterion, JumpCriterion::kNormL1);
  EXPECT_EQ(fromXml(withCondition(R"(jump_criterion="7" goal="[1,1]2")")).error(),
            "ControlSwitch[0].JumpCondition[0] jump_criterion=\"7\" is unknown");
}

TEST(Xml, BadInputNamesTheProblem) {
  EXPECT_NE(fromXml("<HybridAutomaton").error().find("XML parse error"), std::string::npos);
  EXPECT_EQ(fromXml("<Foo/>").error(), "root element is not <HybridAutomaton>");
  EXPECT_EQ(fromXml(R"(<HybridAutomaton name="x" current_control_mode="a"><ControlMode name="a"/></HybridAutomaton>)")
                .error(),
            "ControlMode[0] has no <ControlSet>");
  const std::string bad_criterion = R"(<HybridAutomaton name="x" current_control_mode="a">
    <ControlMode name="a"><ControlSet type="rxControlSet"/></ControlMode>
    <ControlSwitch name="s" source="a" target="a"><JumpCondition jump_criterion="NORM_FOO" epsilon="0" negate="0">
    <Sensor type="ClockSensor"/></JumpCondition></ControlSwitch></HybridAutomaton>)";
  EXPECT_EQ(fromXml(bad_criterion).error(), "ControlSwitch[0].JumpCondition[0] jump_criterion=\"NORM_FOO\" is unknown");
  const std::string bad_matrix = R"(<HybridAutomaton name="x" current_control_mode="a">
    <ControlMode name="a"><ControlSet type="rxControlSet"><Controller name="c" type="T" goal="[2,1]1"/></ControlSet></ControlMode>
    </HybridAutomaton>)";
  EXPECT_EQ(fromXml(bad_matrix).error(),
            "ControlMode[0].Controller[0] attribute goal=\"[2,1]1\" is not a [r,c] matrix");
  const std::string dangling = R"(<HybridAutomaton name="x" current_control_mode="a">
    <ControlMode name="a"><ControlSet type="rxControlSet"/></ControlMode>
    <ControlSwitch name="s" source="a" target="b"><JumpCondition jump_criterion="THRESH_UPPER_BOUND" goal="[1,1]1" epsilon="0" negate="0">
    <Sensor type="ClockSensor"/></JumpCondition></ControlSwitch></HybridAutomaton>)";
  EXPECT_EQ(fromXml(dangling).error(), "invalid hybrid automaton: switches[0].target \"b\" is not a mode");
}

}  // namespace
}  // namespace ece
