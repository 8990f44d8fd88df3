#include "services/grasp_planner/grasp_model.hpp"
#include "common/core/object_catalog.hpp"
#include "services/grasp_planner/test/test_graphs.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

namespace ece::grasp {
namespace {

GraspModel loadDefault() {
  Result<GraspModel> m = loadGraspModel(test::configDir() + "/grasp_model.yaml");
  EXPECT_TRUE(m) << m.error();
  return m ? *m : GraspModel{};
}

double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

// Binomial maximum likelihood of sigmoid(a + b ln n) (Newton-Raphson): what the YAML's
// pile_alone numbers say they are.
std::pair<double, double> fitLogLogistic(const std::vector<std::pair<int, double>>& rate_by_n, int trials) {
  double a = 0.0, b = 0.0;
  for (int it = 0; it < 100; ++it) {
    double g0 = 0, g1 = 0, h00 = 0, h01 = 0, h11 = 0;
    for (const auto& [n, y] : rate_by_n) {
      const double x = std::log(static_cast<double>(n));
      const double p = sigmoid(a + b * x);
      const double w = trials * p * (1 - p);
      g0 += trials * (y - p);
      g1 += trials * (y - p) * x;
      h00 += w;
      h01 += w * x;
      h11 += w * x * x;
    }
    const double det = h00 * h11 - h01 * h01;
    a += (h11 * g0 - h01 * g1) / det;
    b += (h00 * g1 - h01 * g0) / det;
  }
  return {a, b};
}

// One-sided Fisher's exact test, P(X >= a) for a successes of n1 against c of n2.
double fisherGreater(int a, int n1, int c, int n2) {
  const auto logChoose = [](int n, int k) {
    return std::lgamma(n + 1.0) - std::lgamma(k + 1.0) - std::lgamma(n - k + 1.0);
  };
  const int k = a + c;
  double p = 0.0;
  for (int x = a; x <= std::min(n1, k); ++x) {
    if (k - x > n2) continue;
    p += std::exp(logChoose(n1, x) + logChoose(n2, k - x) - logChoose(n1 + n2, k));
  }
  return p;
}

// The pile_alone numbers are the fit they claim to be (grasp_model.yaml comments).
TEST(GraspModel, PileAloneIsTheFitToTable62) {
  const GraspModel m = loadDefault();
  // Table 6.2, P(GS), 180 g balls, 20 trials per row (Sec. 6.1.3).
  const auto [a, b] = fitLogLogistic({{1, 0.0}, {5, 0.2}, {10, 0.35}, {14, 0.65}, {18, 0.6}}, 20);
  EXPECT_NEAR(m.log_cardinality, b, 1e-3);
  ASSERT_EQ(m.pile_curves.size(), 2u);
  EXPECT_DOUBLE_EQ(m.pile_curves[1].mass_g, 180.0);
  EXPECT_NEAR(m.pile_curves[1].intercept, a, 1e-3);
  // Fig. 6.12: light vs heavy without walls, one-sided Fisher p = 0.32. 16 / 40 heavy
  // successes (Table 6.2 at 5 and 18) against 13 / 40 light is that p value...
  EXPECT_NEAR(fisherGreater(16, 40, 13, 40), 0.32, 0.005);
  EXPECT_GT(std::abs(fisherGreater(16, 40, 12, 40) - 0.32), 0.05);
  EXPECT_GT(std::abs(fisherGreater(16, 40, 14, 40) - 0.32), 0.05);
  // ... and the light intercept gives h(5) + h(18) = 13 / 20 with the same slope.
  const ObjectType& light = *m.objectType("tennis_ball_60g");
  EXPECT_DOUBLE_EQ(m.pile_curves[0].mass_g, 60.0);
  EXPECT_NEAR(m.pileAlone(light, 5) + m.pileAlone(light, 18), 13.0 / 20.0, 2e-3);
  // The fit against the table's rows.
  const ObjectType& heavy = *m.objectType("tennis_ball_180g");
  EXPECT_LT(m.pileAlone(heavy, 1), 0.02);
  EXPECT_NEAR(m.pileAlone(heavy, 5), 0.2, 0.05);
  EXPECT_NEAR(m.pileAlone(heavy, 10), 0.35, 0.07);
  EXPECT_NEAR(m.pileAlone(heavy, 18), 0.6, 0.07);
}

TEST(GraspModel, DefaultYamlFollowsSection61) {
  const GraspModel m = loadDefault();
  const ObjectType& light = *m.objectType("tennis_ball_60g");
  const ObjectType& heavy = *m.objectType("tennis_ball_180g");
  // Hypothesis 1 / Table 6.2: success grows with the pile; no "100 % above twenty".
  EXPECT_LT(m.pileAlone(light, 10), m.pileAlone(light, 14));
  EXPECT_LT(m.pileAlone(heavy, 20), 0.8);
  EXPECT_DOUBLE_EQ(m.pileAlone(light, 0), 0.0);
  // Fig. 6.12: without walls heavier is (insignificantly) easier, with walls lighter is.
  for (int n : {5, 18}) {
    EXPECT_LT(m.pileAlone(light, n), m.pileAlone(heavy, n)) << n;
    for (double angle : {90.0, 180.0, 270.0}) EXPECT_GE(m.supported(light, angle, n), m.supported(heavy, angle, n));
  }
  EXPECT_GT(m.supported(light, 180, 18), m.supported(heavy, 180, 18));
  // Fig. 6.9 for 18 light balls: none < 270 < 180 < 90.
  EXPECT_LT(m.pileAlone(light, 18), m.supported(light, 270, 18));
  EXPECT_LT(m.supported(light, 270, 18), m.supported(light, 180, 18));
  EXPECT_LT(m.supported(light, 180, 18), m.supported(light, 90, 18));
  // Heavy: none < 270 < 180 <= 90 (Sec. 6.1.4's 85 % corner caps the wall).
  EXPECT_LT(m.pileAlone(heavy, 18), m.supported(heavy, 270, 18));
  EXPECT_LT(m.supported(heavy, 270, 18), m.supported(heavy, 180, 18));
  EXPECT_DOUBLE_EQ(m.supported(heavy, 90, 18), 0.85);
  // Fig. 6.10: the hand by a wall, round objects, 95-100 % (the low end).
  EXPECT_DOUBLE_EQ(m.supported(light, 180, 18), 0.95);
  // Hypothesis 3: a wall enables small piles, from the smallest one the thesis tried (5).
  EXPECT_GT(m.supported(light, 180, 5), 0.9);
  EXPECT_DOUBLE_EQ(m.supported(light, 180, 4), m.pileAlone(light, 4));
  // A wall never makes a pile worse.
  for (int n = 1; n <= 200; n += 7) EXPECT_GE(m.supported(heavy, 270, n), m.pileAlone(heavy, n)) << n;
  // Mass between the two curves: linear (Fig. 6.12's segment-wise interpolation).
  ObjectType mid = light;
  mid.mass_g = 120.0;
  EXPECT_NEAR(m.supported(mid, 180, 18), (0.95 + 0.85) / 2, 1e-12);
  mid.mass_g = 720.0;  // heavier than any curve: the heaviest one
  EXPECT_DOUBLE_EQ(m.supported(mid, 180, 18), 0.85);
  // Shape (Figs. 6.10-6.11): cylinders as balls, cubes below half of them.
  EXPECT_DOUBLE_EQ(m.shapeFactor(ObjectShape::kCylinder), m.shapeFactor(ObjectShape::kSphere));
  EXPECT_LT(m.shapeFactor(ObjectShape::kCube), 0.5 / 0.8);
  EXPECT_LT(m.shapeFactor(ObjectShape::kCube), m.shapeFactor(ObjectShape::kIrregular));
  EXPECT_LT(m.shapeFactor(ObjectShape::kIrregular), m.shapeFactor(ObjectShape::kCylinder));
  EXPECT_DOUBLE_EQ(m.shapeFactor(ObjectShape::kFlat), 0.0);
  // Fig. 6.10: the shovel scoops light balls by a wall in 85 % and nothing else.
  const EndEffector& hand = *m.endEffector("rbo_hand2");
  const EndEffector& shovel = *m.endEffector("shovel");
  const GraspSituation wall18{GraspEc::kSupported, 18, 180.0, 0.0, 0.0};
  EXPECT_NEAR(m.probability(shovel, light, wall18), 0.85, 1e-3);
  EXPECT_NEAR(m.probability(hand, light, wall18), 0.95, 1e-12);
  for (const char* t : {"tennis_ball_180g", "cylinder", "cube", "apple", "lime_net_bag", "ticket"})
    EXPECT_FALSE(m.canGrasp(shovel, *m.objectType(t))) << t;
  for (const auto& [name, t] : m.object_types) EXPECT_TRUE(m.canGrasp(hand, t)) << name;
  EXPECT_TRUE(m.isHeavy(heavy));
  EXPECT_FALSE(m.isHeavy(light));
  EXPECT_DOUBLE_EQ(m.probability_tolerance, 0.01);
}

// Fig. 6.11: (alpha, beta) in {(0, 0), (30, -10), (30, 20), (45, -20)}, piles by a wall.
TEST(GraspModel, HandOrientationFollowsFig611) {
  const GraspModel m = loadDefault();
  const EndEffector& hand = *m.endEffector("rbo_hand2");
  const std::vector<std::pair<double, double>> tried = {{0, 0}, {30, -10}, {30, 20}, {45, -20}};
  const auto mean = [&](const char* type, int n) {
    double sum = 0;
    for (const auto& [alpha, beta] : tried)
      sum += m.probability(hand, *m.objectType(type), {GraspEc::kSupported, n, 180.0, alpha, beta});
    return sum / static_cast<double>(tried.size());
  };
  // Means >= 80 % for balls and cylinders (the lowest the text allows), < 50 % for cubes.
  EXPECT_NEAR(mean("tennis_ball_60g", 18), 0.8, 0.005);
  EXPECT_NEAR(mean("cylinder", 14), 0.8, 0.005);
  EXPECT_LT(mean("cube", 14), 0.5);
  // The factor: 1 at (0, 0), linear to the off-axis value at alpha 30 / |beta| 10, 0 past
  // what was tried; alpha's sign does not matter.
  EXPECT_DOUBLE_EQ(m.orientationFactor(ObjectShape::kSphere, 0, 0), 1.0);
  EXPECT_NEAR(m.orientationFactor(ObjectShape::kSphere, 15, 0), 1.0 - 0.21 / 2, 1e-12);
  EXPECT_NEAR(m.orientationFactor(ObjectShape::kSphere, 0, -5), 1.0 - 0.21 / 2, 1e-12);
  EXPECT_DOUBLE_EQ(m.orientationFactor(ObjectShape::kSphere, 45, -20), 0.79);
  EXPECT_DOUBLE_EQ(m.orientationFactor(ObjectShape::kSphere, -30, 0), 0.79);
  EXPECT_DOUBLE_EQ(m.orientationFactor(ObjectShape::kSphere, 46, 0), 0.0);
  EXPECT_DOUBLE_EQ(m.orientationFactor(ObjectShape::kSphere, 0, 21), 0.0);
  EXPECT_DOUBLE_EQ(m.orientationFactor(ObjectShape::kCube, 30, 0), 0.0);
  // Alpha turns wall and corner slides only (computeGeometry): a lone pile ignores it.
  const ObjectType& light = *m.objectType("tennis_ball_60g");
  EXPECT_DOUBLE_EQ(m.probability(hand, light, {GraspEc::kPileAlone, 18, 180.0, 40.0, 0.0}), m.pileAlone(light, 18));
  EXPECT_LT(m.probability(hand, light, {GraspEc::kPileAlone, 18, 180.0, 0.0, 10.0}), m.pileAlone(light, 18));
  // Single-object grasps do not use the pile findings at all.
  EXPECT_DOUBLE_EQ(m.probability(hand, light, {GraspEc::kSurface, 1, 180.0, 40.0, 19.0}), m.single_surface);
}

// Fig. 6.13: no change up to the hand's largest Sec. 6.1 object, 0 for one as wide as the palm.
TEST(GraspModel, SizeRatioFollowsFig613) {
  const GraspModel m = loadDefault();
  const EndEffector& hand = *m.endEffector("rbo_hand2");
  EXPECT_DOUBLE_EQ(m.sizeFactor(hand, *m.objectType("tennis_ball_180g")), 1.0);  // 54 mm
  EXPECT_DOUBLE_EQ(m.sizeFactor(hand, *m.objectType("cylinder")), 1.0);          // 50 mm
  EXPECT_NEAR(m.sizeFactor(hand, *m.objectType("apple")), 1.0 - (0.70 - 0.54) / 0.46, 1e-9);
  EXPECT_LT(m.sizeFactor(hand, *m.objectType("apple")), m.sizeFactor(hand, *m.objectType("lime_net_bag")));
  EndEffector small = hand;
  small.hand_width_m = 0.06;  // the apple is wider than its palm
  EXPECT_DOUBLE_EQ(m.sizeFactor(small, *m.objectType("apple")), 0.0);
  EXPECT_FALSE(m.canGrasp(small, *m.objectType("apple")));
  EXPECT_TRUE(m.canGrasp(small, *m.objectType("cube")));  // 45 mm of 60
  // The size factor scales single-object grasps too: the object must fit the hand.
  EXPECT_DOUBLE_EQ(m.probability(small, *m.objectType("apple"), {GraspEc::kSurface, 1}), 0.0);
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
  // The apple's 168 g put it close to the heavy curve: 0.9 of the way from 60 to 180 g.
  EXPECT_NEAR(m.supported(*m.objectType("apple"), 180, 14), 0.1 * 0.95 + 0.9 * 0.85, 1e-12);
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
  // Table 6.3 is the out-of-sample check, never an input: no number of it in the YAML.
  std::ifstream again(test::configDir() + "/grasp_model.yaml");
  const std::string text((std::istreambuf_iterator<char>(again)), std::istreambuf_iterator<char>());
  for (const char* r : {"4.3/4", "9/4", "5.6/4", "7.6/4", "7.6", "5.6"})
    EXPECT_EQ(text.find(r), std::string::npos) << r;
}

TEST(PiecewiseLinear, InterpolatesAndClamps) {
  PiecewiseLinear f{{{0, 0.0}, {10, 1.0}, {20, 0.5}}};
  EXPECT_DOUBLE_EQ(f(-5), 0.0);
  EXPECT_DOUBLE_EQ(f(5), 0.5);
  EXPECT_DOUBLE_EQ(f(15), 0.75);
  EXPECT_DOUBLE_EQ(f(100), 0.5);
}

constexpr const char* kMinimal = R"(
pile_alone:
  log_cardinality: 1.5
  intercepts: [[60, -5.0]]
supported:
  min_cardinality: 5
  by_mass:
    - {mass_g: 60, by_angle: [[90, 1.0], [270, 0.9]]}
shape_factor: {sphere: 1.0, cylinder: 1.0, cube: 0.5, irregular: 0.7, flat: 0.0}
orientation:
  full_alpha_deg: 30
  full_beta_deg: 10
  max_alpha_deg: 45
  max_beta_deg: 20
  off_axis_factor: {sphere: 0.8, cylinder: 0.8, cube: 0.0, irregular: 0.4, flat: 0.0}
single_object: {surface: 0.8, edge: 0.7}
heavy_mass_g: 120
probability_tolerance: 0.01
object_types:
  tennis_ball_60g: {shape: sphere}
end_effectors:
  hand:
    hand_width_m: 0.1
    finger_length_m: 0.1
    size_ratio: [[0.5, 1.0], [1.0, 0.0]]
    object_factor: {tennis_ball_60g: 1.0}
)";

TEST(GraspModel, ParsesMinimalYaml) {
  const Result<GraspModel> m = parseGraspModel(kMinimal);
  ASSERT_TRUE(m) << m.error();
  EXPECT_EQ(m->end_effectors.at("hand").object_factor.at("tennis_ball_60g"), 1.0);
  EXPECT_NEAR(m->object_types.at("tennis_ball_60g").mass_g, 60.0, 1e-9);
  const ObjectType& ball = m->object_types.at("tennis_ball_60g");
  EXPECT_NEAR(m->pileAlone(ball, 10), sigmoid(-5.0 + 1.5 * std::log(10.0)), 1e-12);
  EXPECT_DOUBLE_EQ(m->supported(ball, 180, 10), 0.95);
  EXPECT_DOUBLE_EQ(m->supported(ball, 180, 4), m->pileAlone(ball, 4));
  EXPECT_EQ(m->end_effectors.at("hand").multi_object_rate, 0.0);  // optional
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
  expectError(kMinimal, "[[60, -5.0]]", "[[60, -5.0, 3]]",
              "model.yaml: pile_alone.intercepts[0]: expected 2 numbers, got 3");
  expectError(kMinimal, "[[60, -5.0]]", "[[60, -5.0], [30, -4.0]]",
              "model.yaml: pile_alone.intercepts[1] mass_g must be strictly increasing");
  expectError(kMinimal, "log_cardinality: 1.5", "log_cardinality: -1.5",
              "model.yaml: pile_alone.log_cardinality must be >= 0 (Hypothesis 1: success grows with the pile)");
  expectError(kMinimal, "single_object: {surface: 0.8, edge: 0.7}", "single_object: 0.8",
              "model.yaml: single_object: expected a map");
  expectError(kMinimal, "[270, 0.9]", "[270, 1.5]",
              "model.yaml: supported.by_mass[0].by_angle[1] probability must be in [0, 1]");
  expectError(kMinimal, "[[90, 1.0], [270, 0.9]]", "[[270, 1.0], [90, 0.9]]",
              "model.yaml: supported.by_mass[0].by_angle[1] x must be strictly increasing");
  expectError(kMinimal, "min_cardinality: 5", "min_cardinality: 0",
              "model.yaml: supported.min_cardinality must be >= 1");
  expectError(kMinimal, "min_cardinality: 5", "min_cardinality: 4.5",
              "model.yaml: supported.min_cardinality: expected an integer, got '4.5'");
  expectError(kMinimal, "cube: 0.5, ", "", "model.yaml: shape_factor.cube: missing");
  expectError(kMinimal, "cube: 0.5, ", "cube: 1.5, ", "model.yaml: shape_factor.cube must be in [0, 1]");
  expectError(kMinimal, "flat: 0.0}\norientation", "flat: 0.0, blob: 1}\norientation",
              "model.yaml: shape_factor.blob: unknown key (known: sphere, cylinder, cube, irregular, flat)");
  expectError(kMinimal, "max_alpha_deg: 45", "max_alpha_deg: 20",
              "model.yaml: orientation.max_alpha_deg must be >= orientation.full_alpha_deg");
  expectError(kMinimal, "full_beta_deg: 10", "full_beta_deg: 0", "model.yaml: orientation.full_beta_deg must be > 0");
  expectError(kMinimal, "{sphere: 0.8,", "{sphere: -0.8,",
              "model.yaml: orientation.off_axis_factor.sphere must be in [0, 1]");
  expectError(kMinimal, "probability_tolerance: 0.01", "probability_tolerance: -0.01",
              "model.yaml: probability_tolerance must be in [0, 1)");
  expectError(kMinimal, "probability_tolerance: 0.01", "", "model.yaml: probability_tolerance: missing");
  expectError(kMinimal, "size_ratio: [[0.5, 1.0], [1.0, 0.0]]", "size_ratio: [[0.5, 1.0], [1.0, 2.0]]",
              "model.yaml: end_effectors.hand.size_ratio[1] probability must be in [0, 1]");
  // The key the size ratio replaced, and keys nobody reads, are errors rather than ignored.
  expectError(kMinimal, "size_ratio:", "max_object_size_mm: 150\n    size_ratio:",
              "model.yaml: end_effectors.hand.max_object_size_mm: was replaced by size_ratio (Fig. 6.13; README.md "
              "\"Grasp-success model\")");
  expectError(kMinimal, "heavy_mass_g: 120", "heavy_mass_g: 120\nsupported_by_angle: [[90, 1]]",
              "model.yaml: supported_by_angle: unknown key (known: pile_alone, supported, shape_factor, "
              "orientation, single_object, heavy_mass_g, probability_tolerance, object_types, end_effectors)");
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
  EXPECT_TRUE(
      parseHardwareConfig("safety: {max_joint_speed_rad_s: [3, 3, 3, 3, 3, 3]}\n"
                          "gains: {joint_kp: [1, 1, 1, 1, 1, 1], joint_kv: [1, 1, 1, 1, 1, 1],\n"
                          "        control_set_js_kp: [1, 1, 1, 1, 1, 1], control_set_js_kd: [1, 1, 1, 1, 1, 1]}"));
  // The hardware file of a planner configuration is read with ece::readFile too.
  EXPECT_EQ(loadPlannerConfig(test::configDir() + "/grasp_model.yaml", "/nonexistent/hw.yaml").error(),
            "/nonexistent/hw.yaml: cannot read (no such file)");
}

}  // namespace
}  // namespace ece::grasp
