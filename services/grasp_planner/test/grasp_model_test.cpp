#include "services/grasp_planner/grasp_model.hpp"
#include "common/core/object_catalog.hpp"
#include "services/grasp_planner/test/test_graphs.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace ece::grasp {
namespace {

GraspModel loadDefault() {
  Result<GraspModel> m = loadGraspModel(test::configDir() + "/grasp_model.yaml");
  EXPECT_TRUE(m) << m.error();
  return m ? *m : GraspModel{};
}

TEST(GraspModel, DefaultYamlFollowsTheThesis) {
  const GraspModel m = loadDefault();
  // Sec. 6.2.2: h linear, 100 % above twenty objects; Table 6.2: 0 for a single object.
  EXPECT_DOUBLE_EQ(m.pileAlone(1), 0.0);
  EXPECT_NEAR(m.pileAlone(5), 0.2, 0.02);  // Table 6.2 P(GS | 5) = 0.2
  EXPECT_DOUBLE_EQ(m.pileAlone(20), 1.0);
  EXPECT_DOUBLE_EQ(m.pileAlone(25), 1.0);
  EXPECT_LT(m.pileAlone(10), m.pileAlone(14));
  // Fig. 6.9 ordering for 18 light balls: none < 270 < 180 < 90.
  const double none = m.pileAlone(18);
  EXPECT_LT(none, m.supported(270, 18));
  EXPECT_LT(m.supported(270, 18), m.supported(180, 18));
  EXPECT_LT(m.supported(180, 18), m.supported(90, 18));
  // A wall enables small piles (Hypothesis 3) and never hurts a big one.
  EXPECT_GT(m.supported(180, 5), 0.9);
  EXPECT_DOUBLE_EQ(m.supported(180, 25), 1.0);
  // Figs. 6.10-6.11: round easier than cubes; the shovel only handles light balls.
  const EndEffector& hand = *m.endEffector("rbo_hand2");
  const EndEffector& shovel = *m.endEffector("shovel");
  EXPECT_GT(m.objectFactor(hand, *m.objectType("cylinder")), m.objectFactor(hand, *m.objectType("cube")));
  EXPECT_LT(m.objectFactor(hand, *m.objectType("cube")), 0.5);
  EXPECT_DOUBLE_EQ(m.objectFactor(shovel, *m.objectType("tennis_ball_60g")), 0.85);
  EXPECT_LT(m.objectFactor(shovel, *m.objectType("tennis_ball_180g")), 0.5);
  // The shovel cannot take an apple: it has no factor for it (Fig. 6.10: light balls only).
  // Its 120 mm size limit (Fig. 6.13) no longer decides that, with the catalog's 70 mm apple.
  EXPECT_DOUBLE_EQ(m.objectFactor(shovel, *m.objectType("apple")), 0.0);
  EXPECT_LT(m.objectType("apple")->size_mm, shovel.max_object_size_mm);
  // ... but the size limit still applies: a hand for objects up to 60 mm gets nothing.
  EndEffector small = hand;
  small.max_object_size_mm = 60.0;
  EXPECT_DOUBLE_EQ(m.objectFactor(small, *m.objectType("apple")), 0.0);
  EXPECT_DOUBLE_EQ(m.objectFactor(small, *m.objectType("tennis_ball_60g")), 1.0);
  EXPECT_TRUE(m.isHeavy(*m.objectType("tennis_ball_180g")));
  EXPECT_FALSE(m.isHeavy(*m.objectType("tennis_ball_60g")));
}

// Mass and size come from the object catalog (common/core/object_catalog.hpp), not the YAML.
TEST(GraspModel, MassAndSizeComeFromTheObjectCatalog) {
  const GraspModel m = loadDefault();
  EXPECT_EQ(m.object_types.size(), 7u);
  for (const auto& [name, t] : m.object_types) {
    const auto id = ece::objectTypeFromString(name);
    ASSERT_TRUE(id) << name;
    EXPECT_DOUBLE_EQ(t.mass_g, 1000.0 * ece::objectSpec(*id).mass_kg) << name;
    EXPECT_DOUBLE_EQ(t.size_mm, 1000.0 * ece::objectSpec(*id).size_m()) << name;
  }
  EXPECT_NEAR(m.objectType("tennis_ball_60g")->size_mm, 54.0, 1e-9);
  EXPECT_NEAR(m.objectType("cylinder")->size_mm, 50.0, 1e-9);  // its height
  EXPECT_NEAR(m.objectType("cube")->size_mm, 45.0, 1e-9);      // a side, not the diagonal
  // The catalog reads Table 6.1's apple / lime "r" as a width: 70 and 68 mm (not 140 and 98).
  EXPECT_NEAR(m.objectType("apple")->size_mm, 70.0, 1e-9);
  EXPECT_NEAR(m.objectType("lime_net_bag")->size_mm, 68.0, 1e-9);
  EXPECT_NEAR(m.objectType("apple")->mass_g, 168.0, 1e-9);
  EXPECT_EQ(m.objectType("ticket")->shape, ObjectShape::kFlat);  // the shape class stays in the YAML
  // Neither reading of the apple and lime sizes reaches the RBO Hand 2's 150 mm limit.
  const EndEffector& hand = *m.endEffector("rbo_hand2");
  EXPECT_DOUBLE_EQ(m.objectFactor(hand, *m.objectType("apple")), 0.57);
  EXPECT_DOUBLE_EQ(m.objectFactor(hand, *m.objectType("lime_net_bag")), 0.77);
}

// Review rule: every number in the model YAML says where it comes from, on its line or in
// a comment just above it.
TEST(GraspModel, EveryNumberInTheYamlIsDocumented) {
  std::ifstream in(test::configDir() + "/grasp_model.yaml");
  ASSERT_TRUE(in.good());
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  const auto trimmed = [](const std::string& l) {
    const auto b = l.find_first_not_of(' ');
    return b == std::string::npos ? std::string() : l.substr(b);
  };
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string t = trimmed(lines[i]);
    if (t.empty() || t[0] == '#') continue;
    const std::string value = t.substr(0, t.find('#'));
    const auto colon = value.find(':');
    const std::string rhs = colon == std::string::npos ? value : value.substr(colon + 1);
    if (rhs.find_first_of("0123456789") == std::string::npos) continue;
    bool documented = t.find('#') != std::string::npos;
    for (std::size_t k = i >= 3 ? i - 3 : 0; k < i && !documented; ++k)
      documented = trimmed(lines[k]).rfind('#', 0) == 0;
    EXPECT_TRUE(documented) << "grasp_model.yaml:" << i + 1 << " has an undocumented number: " << lines[i];
  }
}

TEST(PiecewiseLinear, InterpolatesAndClamps) {
  PiecewiseLinear f{{{0, 0.0}, {10, 1.0}, {20, 0.5}}};
  EXPECT_DOUBLE_EQ(f(-5), 0.0);
  EXPECT_DOUBLE_EQ(f(5), 0.5);
  EXPECT_DOUBLE_EQ(f(15), 0.75);
  EXPECT_DOUBLE_EQ(f(100), 0.5);
}

constexpr const char* kMinimal = R"(
pile_alone: [[1, 0.0], [20, 1.0]]
supported_by_angle: [[90, 1.0], [270, 0.9]]
single_object: {surface: 0.8, edge: 0.7}
heavy_mass_g: 120
object_types:
  tennis_ball_60g: {shape: sphere}
end_effectors:
  hand:
    hand_width_m: 0.1
    finger_length_m: 0.1
    object_factor: {tennis_ball_60g: 1.0}
)";

TEST(GraspModel, ParsesMinimalYaml) {
  const Result<GraspModel> m = parseGraspModel(kMinimal);
  ASSERT_TRUE(m) << m.error();
  EXPECT_EQ(m->end_effectors.at("hand").object_factor.at("tennis_ball_60g"), 1.0);
  EXPECT_NEAR(m->object_types.at("tennis_ball_60g").mass_g, 60.0, 1e-9);
}

void expectError(std::string yaml, const std::string& from, const std::string& to, const std::string& message) {
  const auto pos = yaml.find(from);
  ASSERT_NE(pos, std::string::npos) << from;
  yaml.replace(pos, from.size(), to);
  const Result<GraspModel> m = parseGraspModel(yaml, "model.yaml");
  EXPECT_FALSE(m);
  EXPECT_EQ(m.error(), message);
}

// Reading errors are ece::yaml's ("<key>: <problem>", with the offending value shown);
// range errors are validate()'s ("<key> must be ...").
TEST(GraspModel, BadYamlNamesTheKey) {
  expectError(kMinimal, "heavy_mass_g: 120", "heavy_mass_g: heavy",
              "model.yaml: heavy_mass_g: expected a number, got 'heavy'");
  expectError(kMinimal, "heavy_mass_g: 120", "", "model.yaml: heavy_mass_g: missing");
  expectError(kMinimal, "[20, 1.0]", "[20, 1.0, 3]", "model.yaml: pile_alone[1]: expected 2 numbers, got 3");
  expectError(kMinimal, "single_object: {surface: 0.8, edge: 0.7}", "single_object: 0.8",
              "model.yaml: single_object: expected a map");
  expectError(kMinimal, "[20, 1.0]", "[20, 1.5]", "model.yaml: pile_alone[1] probability must be in [0, 1]");
  expectError(kMinimal, "[[90, 1.0], [270, 0.9]]", "[[270, 1.0], [90, 0.9]]",
              "model.yaml: supported_by_angle[1] x must be strictly increasing");
  // cube is in the catalog but not in this model.
  expectError(kMinimal, "{tennis_ball_60g: 1.0}", "{cube: 1.0}",
              "model.yaml: end_effectors.hand.object_factor.cube names an unknown object type");
  expectError(
      kMinimal, "shape: sphere", "shape: blob",
      "model.yaml: object_types.tennis_ball_60g.shape \"blob\" is not one of sphere, cylinder, cube, irregular, flat");
  // Object types come from the catalog: one it lacks is an error naming it, and mass or size
  // in the YAML would be an ignored second copy.
  expectError(kMinimal, "tennis_ball_60g: {shape: sphere}", "banana: {shape: sphere}",
              "model.yaml: object_types.banana: not in the object catalog (common/core/object_catalog.hpp: "
              "tennis_ball_60g, tennis_ball_180g, cylinder, cube, apple, lime_net_bag, ticket)");
  expectError(kMinimal, "{shape: sphere}", "{mass_g: 60, shape: sphere}",
              "model.yaml: object_types.tennis_ball_60g.mass_g: comes from the object catalog "
              "(common/core/object_catalog.hpp); remove it");
  expectError(kMinimal, "{shape: sphere}", "{size_mm: 54, shape: sphere}",
              "model.yaml: object_types.tennis_ball_60g.size_mm: comes from the object catalog "
              "(common/core/object_catalog.hpp); remove it");
  expectError(kMinimal, "{shape: sphere}", "{}", "model.yaml: object_types.tennis_ball_60g.shape: missing");
  const Result<GraspModel> syntax = parseGraspModel("pile_alone: [[1, 0", "x.yaml");
  EXPECT_NE(syntax.error().find("x.yaml: YAML syntax error"), std::string::npos) << syntax.error();
  // ece::readFile says why the file cannot be read.
  EXPECT_EQ(loadGraspModel("/nonexistent/model.yaml").error(), "/nonexistent/model.yaml: cannot read (no such file)");
  EXPECT_EQ(loadGraspModel("/").error(), "/: cannot read (a directory, not a file)");
}

TEST(HardwareConfig, DefaultsAndErrors) {
  const Result<HardwareConfig> empty = parseHardwareConfig("{}");
  ASSERT_TRUE(empty) << empty.error();
  EXPECT_DOUBLE_EQ(empty->strategy.grasp_force_n, 17.0);
  EXPECT_DOUBLE_EQ(empty->strategy.slide_distance_m, 0.30);
  EXPECT_EQ(empty->safety.max_joint_speed_rad_s.back(), 4.0);
  EXPECT_TRUE(parseHardwareConfig("", "hw.yaml")) << "an empty file means all defaults";
  const Result<HardwareConfig> bad = parseHardwareConfig("strategy: {grasp_force_n: -3}", "hw.yaml");
  EXPECT_EQ(bad.error(), "hw.yaml: strategy.grasp_force_n must be > 0");
  // Wrong types: ece::yaml names the key and shows the value (it used to append yaml-cpp's
  // "bad conversion" instead).
  EXPECT_EQ(parseHardwareConfig("safety: {max_joint_speed_rad_s: fast}", "hw.yaml").error(),
            "hw.yaml: safety.max_joint_speed_rad_s: expected a list of numbers, got 'fast'");
  EXPECT_EQ(parseHardwareConfig("strategy: 5", "hw.yaml").error(), "hw.yaml: strategy: expected a map");
  EXPECT_EQ(parseHardwareConfig("operational_frame: [a, b]", "hw.yaml").error(),
            "hw.yaml: operational_frame: expected a string, got a sequence");
  const Result<HardwareConfig> home = parseHardwareConfig("home_joint_config_rad: [0, 1]", "hw.yaml");
  EXPECT_EQ(home.error(), "hw.yaml: home_joint_config_rad has 2 joints but safety.max_joint_speed_rad_s has 7");
  // motion_check section.
  EXPECT_EQ(empty->motion_check.planner, "rrt_connect");
  EXPECT_EQ(parseHardwareConfig("motion_check: {particles: 0}", "hw.yaml").error(),
            "hw.yaml: motion_check.particles must be >= 1");
  EXPECT_EQ(parseHardwareConfig("motion_check: {hand_width_m: 0}", "hw.yaml").error(),
            "hw.yaml: motion_check.hand_width_m must be > 0");
  EXPECT_NE(parseHardwareConfig("motion_check: {contact_gap_m: 0.02}", "hw.yaml")
                .error()
                .find("motion_check.contact_gap_m must be < motion_check.contact_tolerance_m"),
            std::string::npos);
  EXPECT_EQ(parseHardwareConfig("motion_check: {particles: many}", "hw.yaml").error(),
            "hw.yaml: motion_check.particles: expected an integer, got 'many'");
  // Hybrid-automaton export: the hand type, the safe mode, gains per joint, F/T frames.
  EXPECT_EQ(empty->controllers.hand, "SoftHandController");
  EXPECT_EQ(empty->safety.safe_mode, SafeMode::kHold);
  EXPECT_EQ(parseHardwareConfig("safety: {safe_mode: gravity_compensation}")->safety.safe_mode,
            SafeMode::kGravityCompensation);
  EXPECT_EQ(parseHardwareConfig("safety: {safe_mode: float}", "hw.yaml").error(),
            "hw.yaml: safety.safe_mode: \"float\" is not hold or gravity_compensation");
  EXPECT_EQ(parseHardwareConfig("controllers: {hand: RBOHandController}", "hw.yaml").error(),
            "hw.yaml: controllers.hand \"RBOHandController\" is not a hand controller we can write goals for "
            "(SoftHandController, SimpleRBOHandController)");
  EXPECT_EQ(parseHardwareConfig("controllers: {hand_valves: 0}", "hw.yaml").error(),
            "hw.yaml: controllers.hand_valves must be in [1, 64]");
  EXPECT_EQ(parseHardwareConfig("gains: {joint_kp: [1, 2, 3]}", "hw.yaml").error(),
            "hw.yaml: gains.joint_kp has 3 values but safety.max_joint_speed_rad_s has 7 joints");
  EXPECT_EQ(parseHardwareConfig("gains: {cartesian_kv: [1, 2, 3]}", "hw.yaml").error(),
            "hw.yaml: gains.cartesian_kv must have 6 values (x, y, z, roll, pitch, yaw)");
  EXPECT_EQ(parseHardwareConfig("gains: {joint_kv: [1, 1, 1, -1, 1, 1, 1]}", "hw.yaml").error(),
            "hw.yaml: gains.joint_kv[3] must be >= 0");
  EXPECT_EQ(parseHardwareConfig("force_frame: tool0", "hw.yaml").error(),
            "hw.yaml: force_frame \"tool0\" must be world or EE (what a ForceTorqueSensor supports)");
  // A 6-joint arm: the joint gains follow the joint count.
  EXPECT_TRUE(parseHardwareConfig("safety: {max_joint_speed_rad_s: [3, 3, 3, 3, 3, 3]}\n"
                                  "gains: {joint_kp: [1, 1, 1, 1, 1, 1], joint_kv: [1, 1, 1, 1, 1, 1],\n"
                                  "        control_set_js_kp: [1, 1, 1, 1, 1, 1], control_set_js_kd: [1, 1, 1, 1, 1, 1]}"));
  // The hardware file of a planner configuration is read with ece::readFile too.
  EXPECT_EQ(loadPlannerConfig(test::configDir() + "/grasp_model.yaml", "/nonexistent/hw.yaml").error(),
            "/nonexistent/hw.yaml: cannot read (no such file)");
}

}  // namespace
}  // namespace ece::grasp
