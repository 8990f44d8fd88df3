#include "services/simulator/pile_model.hpp"

#include "common/core/yaml.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace ece::simulator {

const char* toString(Support s) {
  switch (s) {
    case Support::kNone: return "none";
    case Support::kWall: return "wall";
    case Support::kCorner: return "corner";
  }
  return "?";
}

const char* toString(EndEffector e) { return e == EndEffector::kShovel ? "shovel" : "rbo_hand2"; }

Result<EndEffector> endEffectorFromString(const std::string& name, const std::string& where) {
  if (name == "rbo_hand2") return Result<EndEffector>::ok(EndEffector::kRboHand2);
  if (name == "shovel") return Result<EndEffector>::ok(EndEffector::kShovel);
  return Result<EndEffector>::fail(where + ": unknown end-effector '" + name + "' (known: rbo_hand2, shovel)");
}

double massFactor(ObjectType type) { return std::clamp((objectSpec(type).mass_kg - 0.060) / 0.120, 0.0, 2.0); }

namespace {

constexpr int kFitted = 7;  // intercept, log_cardinality, wall, heavy_supported, cylinder, cube, shovel

Eigen::Matrix<double, kFitted, 1> features(const PileSituation& s) {
  const bool supported = s.support != Support::kNone;
  Eigen::Matrix<double, kFitted, 1> x;
  x << 1.0, std::log(std::max(1, s.cardinality)), supported ? 1.0 : 0.0, supported ? massFactor(s.type) : 0.0,
      s.type == ObjectType::kCylinder ? 1.0 : 0.0, s.type == ObjectType::kCube ? 1.0 : 0.0,
      s.end_effector == EndEffector::kShovel ? 1.0 : 0.0;
  return x;
}

Eigen::Matrix<double, kFitted, 1> vectorOf(const PileOutcomeParams& p) {
  Eigen::Matrix<double, kFitted, 1> b;
  b << p.intercept, p.log_cardinality, p.wall, p.heavy_supported, p.cylinder, p.cube, p.shovel;
  return b;
}

double offset(const PileSituation& s, const PileOutcomeParams& p) {
  return s.support == Support::kCorner ? p.corner_extra : 0.0;
}

double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

}  // namespace

double PileOutcomeModel::logit(const PileSituation& s) const { return vectorOf(p_).dot(features(s)) + offset(s, p_); }

double PileOutcomeModel::successProbability(const PileSituation& s) const {
  return s.cardinality < 1 ? 0.0 : sigmoid(logit(s));
}

int PileOutcomeModel::capacity(ObjectType type, EndEffector ee) const {
  const double w = ee == EndEffector::kShovel ? p_.shovel_width_m : p_.hand_width_m;
  const double ratio = w / (2 * objectSpec(type).radius_m);  // width across the hand
  return std::max(2, static_cast<int>(std::floor(0.7853981633974483 * ratio * ratio)));
}

std::vector<double> PileOutcomeModel::countDistribution(const PileSituation& s) const {
  const int cap = std::min(capacity(s.type, s.end_effector), std::max(0, s.cardinality));
  std::vector<double> p(static_cast<size_t>(std::max(cap, 0) + 1), 0.0);
  const double success = successProbability(s);
  p[0] = 1.0 - success;
  if (cap < 1) {
    p[0] = 1.0;
    return p;
  }
  const double multi =
      cap >= 2 ? (s.end_effector == EndEffector::kShovel ? p_.multi_rate_shovel : p_.multi_rate_hand) : 0.0;
  p[1] = success * (1.0 - multi);
  for (int k = 2; k <= cap; ++k) p[static_cast<size_t>(k)] = success * multi / (cap - 1);
  return p;
}

int PileOutcomeModel::draw(const PileSituation& s, std::mt19937_64& rng) const {
  const std::vector<double> p = countDistribution(s);
  const double u = std::uniform_real_distribution<double>(0.0, 1.0)(rng);
  double acc = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    acc += p[k];
    if (u < acc) return static_cast<int>(k);
  }
  return static_cast<int>(p.size()) - 1;
}

const std::vector<GraspObservation>& thesisObservations() {
  using T = ObjectType;
  using S = Support;
  const auto hand = EndEffector::kRboHand2;
  static const std::vector<GraspObservation> data = {
      {{1, S::kNone, T::kTennisBallHeavy, hand}, 20, 0.00, "Table 6.2, |Pile| = 1 (180 g, no wall)"},
      {{5, S::kNone, T::kTennisBallHeavy, hand}, 20, 0.20, "Table 6.2, |Pile| = 5"},
      {{10, S::kNone, T::kTennisBallHeavy, hand}, 20, 0.35, "Table 6.2, |Pile| = 10"},
      {{14, S::kNone, T::kTennisBallHeavy, hand}, 20, 0.65, "Table 6.2, |Pile| = 14"},
      {{18, S::kNone, T::kTennisBallHeavy, hand}, 20, 0.60, "Table 6.2, |Pile| = 18"},
      {{18, S::kWall, T::kTennisBall, hand}, 20, 0.975, "Fig. 6.10 text: hand, round objects by a wall, 95-100 %"},
      {{18, S::kWall, T::kTennisBallHeavy, hand}, 20, 0.975, "Fig. 6.10 text: same, heavy balls"},
      {{14, S::kWall, T::kCylinder, hand}, 20, 0.975, "Fig. 6.10 text: same, 14 cylinders"},
      {{18, S::kCorner, T::kTennisBallHeavy, hand}, 20, 0.60, "Sec. 6.1.4: 18 heavy balls in a corner, 60 %"},
      {{14, S::kWall, T::kCube, hand}, 20, 0.45, "Fig. 6.11 text: cubes by a wall, mean < 50 %"},
      {{18, S::kWall, T::kTennisBall, EndEffector::kShovel}, 20, 0.85, "Fig. 6.10 text: shovel, light balls, 85 %"},
  };
  return data;
}

PileFit fitPileModel(const std::vector<GraspObservation>& data, const PileOutcomeParams& fixed) {
  using Vec = Eigen::Matrix<double, kFitted, 1>;
  using Mat = Eigen::Matrix<double, kFitted, kFitted>;
  PileFit fit;
  Vec b = Vec::Zero();
  for (fit.iterations = 0; fit.iterations < 100; ++fit.iterations) {
    Vec g = Vec::Zero();
    Mat H = Mat::Zero();
    for (const GraspObservation& o : data) {
      const Vec x = features(o.situation);
      const double p = sigmoid(b.dot(x) + offset(o.situation, fixed));
      g += o.trials * (o.success_rate - p) * x;
      H += o.trials * p * (1 - p) * x * x.transpose();
    }
    // A tiny ridge keeps the step defined while the n = 1 point (0 of 20) pulls the
    // intercept down; it changes the optimum by far less than the reported digits.
    const Vec step = (H + 1e-9 * Mat::Identity()).ldlt().solve(g);
    b += step;
    if (step.cwiseAbs().maxCoeff() < 1e-10) {
      fit.converged = true;
      break;
    }
  }
  fit.params = fixed;
  fit.params.intercept = b[0];
  fit.params.log_cardinality = b[1];
  fit.params.wall = b[2];
  fit.params.heavy_supported = b[3];
  fit.params.cylinder = b[4];
  fit.params.cube = b[5];
  fit.params.shovel = b[6];
  const PileOutcomeModel model(fit.params);
  for (const GraspObservation& o : data) {
    const double p = model.successProbability(o.situation);
    fit.predicted.push_back(p);
    const double y = o.success_rate;
    auto term = [](double obs, double pred) { return obs > 0 ? obs * std::log(obs / pred) : 0.0; };
    fit.deviance += 2 * o.trials * (term(y, p) + term(1 - y, 1 - p));
  }
  return fit;
}

Result<PileOutcomeParams> parsePileParams(const YAML::Node& node, const std::string& where) {
  PileOutcomeParams p;
  if (!node) return Result<PileOutcomeParams>::ok(p);
  try {
    if (!node.IsMap()) yaml::fail(where, "expected a map");
    const std::vector<std::pair<const char*, double*>> keys = {{"intercept", &p.intercept},
                                                               {"log_cardinality", &p.log_cardinality},
                                                               {"wall", &p.wall},
                                                               {"corner_extra", &p.corner_extra},
                                                               {"heavy_supported", &p.heavy_supported},
                                                               {"cylinder", &p.cylinder},
                                                               {"cube", &p.cube},
                                                               {"shovel", &p.shovel},
                                                               {"multi_rate_hand", &p.multi_rate_hand},
                                                               {"multi_rate_shovel", &p.multi_rate_shovel},
                                                               {"hand_width_m", &p.hand_width_m},
                                                               {"shovel_width_m", &p.shovel_width_m}};
    std::vector<std::string> known;
    for (const auto& k : keys) known.emplace_back(k.first);
    known.emplace_back("end_effector");
    yaml::onlyKeys(node, where, known);
    for (const auto& [key, out] : keys) yaml::read(node, where, key, out);
    for (const auto& [key, value] : {std::pair<const char*, double>{"multi_rate_hand", p.multi_rate_hand},
                                     {"multi_rate_shovel", p.multi_rate_shovel}})
      if (value < 0 || value > 1) yaml::fail(yaml::child(where, key), "must be in [0, 1]");
    if (!(p.hand_width_m > 0)) yaml::fail(yaml::child(where, "hand_width_m"), "must be > 0");
    if (!(p.shovel_width_m > 0)) yaml::fail(yaml::child(where, "shovel_width_m"), "must be > 0");
    return Result<PileOutcomeParams>::ok(p);
  } catch (const Error& e) {
    return Result<PileOutcomeParams>::fail(e.what());
  }
}

}  // namespace ece::simulator
