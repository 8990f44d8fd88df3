#pragma once
// The world's pile outcome model: how many objects the hand holds when it closes in a pile.
// It stands in for pile physics the simulator does not compute, and is fitted to the
// thesis' grasp experiments (Sec. 6.1.4: Table 6.2, Figs. 6.7-6.13), never to Table 6.3
// (the out-of-sample check). It is separate from the grasp planner's success model on
// purpose: the planner must not be judged against itself. README.md ("Pile outcome model")
// lists the data, the fitted parameters and the residuals.
//
//   logit P(at least one object) = intercept + log_cardinality * ln(n)
//                                  + wall | wall + corner_extra        (support)
//                                  + heavy_supported * m * [supported] (mass, see massFactor)
//                                  + cylinder | cube                   (shape)
//                                  + shovel                            (end-effector)
//   P(more than one | success) = multi_rate of the end-effector, then 2 .. capacity uniformly.
#include "common/core/object_catalog.hpp"
#include "common/core/result.hpp"

#include <yaml-cpp/yaml.h>

#include <random>
#include <string>
#include <vector>

namespace ece::simulator {

enum class Support { kNone, kWall, kCorner };
enum class EndEffector { kRboHand2, kShovel };
const char* toString(Support s);
const char* toString(EndEffector e);
Result<EndEffector> endEffectorFromString(const std::string& name, const std::string& where);

struct PileOutcomeParams {
  // Fitted (fitPileModel on thesisObservations(), corner_extra fixed): config/simulator.yaml.
  double intercept = -4.46;
  double log_cardinality = 1.77;
  double wall = 3.00;
  double heavy_supported = -2.59;
  double cylinder = 0.45;
  double cube = -3.31;
  double shovel = -1.93;
  // Not fitted (the text orders the cases but gives no number): a corner adds this to a wall.
  double corner_extra = 0.5;
  // Sec. 6.1.4: more than one object in 15 % of 600 successful hand grasps, 8.75 % of 160 shovel grasps.
  double multi_rate_hand = 0.15;
  double multi_rate_shovel = 0.0875;
  // End-effector widths that bound how many objects fit (capacity()).
  double hand_width_m = 0.10;
  double shovel_width_m = 0.12;
};

struct PileSituation {
  int cardinality = 0;  // objects in the pile the hand is in
  Support support = Support::kNone;
  ObjectType type = ObjectType::kTennisBall;
  EndEffector end_effector = EndEffector::kRboHand2;
};

// (mass - 60 g) / 120 g clamped to [0, 2]: 0 for the light ball (and lighter), 1 for the
// 180 g ball; Fig. 6.12 finds heavier objects harder only when walls support the pile.
double massFactor(ObjectType type);

class PileOutcomeModel {
 public:
  explicit PileOutcomeModel(PileOutcomeParams p = {}) : p_(p) {}
  const PileOutcomeParams& params() const { return p_; }
  double logit(const PileSituation& s) const;
  double successProbability(const PileSituation& s) const;  // 0 for cardinality < 1
  // Most objects of this type the end-effector holds at once: max(2, floor(pi/4 (w/width)^2)),
  // width = the object's horizontal diameter:
  // 2 tennis balls, 4 cylinders (Sec. 6.1.4: "two tennis balls and more than three cylinders").
  int capacity(ObjectType type, EndEffector ee) const;
  // P(k held), k = 0 .. capacity (bounded by the cardinality).
  std::vector<double> countDistribution(const PileSituation& s) const;
  int draw(const PileSituation& s, std::mt19937_64& rng) const;

 private:
  PileOutcomeParams p_;
};

// A grasp experiment of the thesis as the model sees it: the situation, trials, success rate.
struct GraspObservation {
  PileSituation situation;
  int trials = 20;
  double success_rate = 0;
  std::string source;
};
// The data points of README.md, from Sec. 6.1.4's text and Table 6.2 (20 trials each, as
// the protocol states for the real robot).
const std::vector<GraspObservation>& thesisObservations();

struct PileFit {
  PileOutcomeParams params;
  std::vector<double> predicted;  // per observation
  double deviance = 0;
  int iterations = 0;
  bool converged = false;
};
// Binomial maximum likelihood (Newton-Raphson) of the fitted parameters; corner_extra and
// the multi-object rates are taken from `fixed`.
PileFit fitPileModel(const std::vector<GraspObservation>& data, const PileOutcomeParams& fixed = {});

// The `pile_model:` config section (every key optional); errors name the key.
Result<PileOutcomeParams> parsePileParams(const YAML::Node& node, const std::string& where = "pile_model");

}  // namespace ece::simulator
