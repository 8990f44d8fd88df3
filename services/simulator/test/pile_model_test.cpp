// The pile outcome model: its fit to the thesis' Sec. 6.1.4 data, the draws' statistics,
// and the directions the thesis reports.
#include "services/simulator/pile_model.hpp"
#include "services/simulator/test/test_util.hpp"

#include <gtest/gtest.h>

#include <cstdio>

namespace ece::simulator {
namespace {

using T = ObjectType;
using S = Support;

TEST(PileModel, FitReproducesTheConfig) {
  const PileFit fit = fitPileModel(thesisObservations());
  ASSERT_TRUE(fit.converged);
  // The README's fit table (printed here, so it can be regenerated).
  std::printf(
      "intercept %.3f log_cardinality %.3f wall %.3f heavy_supported %.3f cylinder %.3f cube %.3f shovel %.3f "
      "deviance %.3f\n",
      fit.params.intercept, fit.params.log_cardinality, fit.params.wall, fit.params.heavy_supported,
      fit.params.cylinder, fit.params.cube, fit.params.shovel, fit.deviance);
  for (std::size_t i = 0; i < fit.predicted.size(); ++i)
    std::printf("  %-70s observed %.3f fitted %.3f residual %+.3f\n", thesisObservations()[i].source.c_str(),
                thesisObservations()[i].success_rate, fit.predicted[i],
                thesisObservations()[i].success_rate - fit.predicted[i]);
  // The shipped parameters are this fit, rounded to 2 decimals.
  const auto root = test::configRoot();
  const PileOutcomeParams shipped = parsePileParams([&] {
                                      YAML::Node p = YAML::Clone(root["pile_model"]);
                                      p.remove("capture_radius_m");
                                      p.remove("support_distance_m");
                                      return p;
                                    }())
                                        .value();
  EXPECT_NEAR(shipped.intercept, fit.params.intercept, 0.006);
  EXPECT_NEAR(shipped.log_cardinality, fit.params.log_cardinality, 0.006);
  EXPECT_NEAR(shipped.wall, fit.params.wall, 0.006);
  EXPECT_NEAR(shipped.heavy_supported, fit.params.heavy_supported, 0.006);
  EXPECT_NEAR(shipped.cylinder, fit.params.cylinder, 0.006);
  EXPECT_NEAR(shipped.cube, fit.params.cube, 0.006);
  EXPECT_NEAR(shipped.shovel, fit.params.shovel, 0.006);
  // The defaults in pile_model.hpp are the shipped ones.
  const PileOutcomeParams d;
  EXPECT_NEAR(d.intercept, shipped.intercept, 1e-12);
  EXPECT_NEAR(d.wall, shipped.wall, 1e-12);
  EXPECT_NEAR(d.heavy_supported, shipped.heavy_supported, 1e-12);
  // Table 6.2 is matched within 0.12 at every cardinality.
  for (int i = 0; i < 5; ++i)
    EXPECT_NEAR(fit.predicted[static_cast<size_t>(i)], thesisObservations()[static_cast<size_t>(i)].success_rate, 0.12);
}

TEST(PileModel, DrawsMatchTheModelOverManySeededDraws) {
  const PileOutcomeModel model;
  std::mt19937_64 rng(5);
  for (const GraspObservation& o : thesisObservations()) {
    const int n = 20000;
    int success = 0, multi = 0;
    for (int i = 0; i < n; ++i) {
      const int k = model.draw(o.situation, rng);
      ASSERT_GE(k, 0);
      ASSERT_LE(k, model.capacity(o.situation.type, o.situation.end_effector));
      ASSERT_LE(k, o.situation.cardinality);
      success += k > 0;
      multi += k > 1;
    }
    const double p = model.successProbability(o.situation);
    EXPECT_NEAR(success / double(n), p, 4 * std::sqrt(p * (1 - p) / n) + 1e-9) << o.source;
    // Against the thesis' number: within the fit's residual (README) plus sampling noise.
    EXPECT_NEAR(success / double(n), o.success_rate, 0.25) << o.source;
    if (o.situation.cardinality > 1 && success > 1000) {
      const double rate = o.situation.end_effector == EndEffector::kShovel ? 0.0875 : 0.15;
      EXPECT_NEAR(multi / double(success), rate, 0.02) << o.source;
    }
  }
}

TEST(PileModel, EffectsPointTheThesisWay) {
  const PileOutcomeModel m;
  auto p = [&](int n, S s, T t = T::kTennisBall, EndEffector e = EndEffector::kRboHand2) {
    return m.successProbability({n, s, t, e});
  };
  // Table 6.2 / Fig. 6.7: larger piles, more success; a single object without walls: ~0.
  for (int n = 1; n < 30; ++n) EXPECT_LT(p(n, S::kNone), p(n + 1, S::kNone));
  EXPECT_LT(p(1, S::kNone), 0.05);
  // Fig. 6.9: none < wall < corner; a wall enables grasping from small piles.
  for (int n : {3, 5, 10, 18}) {
    EXPECT_LT(p(n, S::kNone), p(n, S::kWall));
    EXPECT_LT(p(n, S::kWall), p(n, S::kCorner));
  }
  EXPECT_GT(p(5, S::kWall), 0.8);
  // Fig. 6.12: lighter is easier when supported, no different without walls.
  EXPECT_GT(p(18, S::kWall, T::kTennisBall), p(18, S::kWall, T::kTennisBallHeavy));
  EXPECT_NEAR(p(18, S::kNone, T::kTennisBall), p(18, S::kNone, T::kTennisBallHeavy), 1e-12);
  // Figs. 6.10-6.11: cubes are hard, the shovel worse than the hand.
  EXPECT_LT(p(14, S::kWall, T::kCube), 0.5);
  EXPECT_LT(p(18, S::kWall, T::kTennisBall, EndEffector::kShovel), p(18, S::kWall));
  // Capacity: two tennis balls, more than three cylinders (Sec. 6.1.4).
  EXPECT_EQ(m.capacity(T::kTennisBall, EndEffector::kRboHand2), 2);
  EXPECT_GT(m.capacity(T::kCylinder, EndEffector::kRboHand2), 3);
  // The distribution sums to one and caps at the pile size.
  const auto dist = m.countDistribution({1, S::kWall, T::kCylinder, EndEffector::kRboHand2});
  EXPECT_EQ(dist.size(), 2u);
  EXPECT_NEAR(dist[0] + dist[1], 1.0, 1e-12);
}

TEST(PileModel, ConfigErrorsNameTheKey) {
  EXPECT_EQ(parsePileParams(yaml::load("{walls: 1}", "t"))
                .error()
                .rfind("pile_model.walls: unknown key (known: intercept, ", 0),
            0u);
  EXPECT_EQ(parsePileParams(yaml::load("{multi_rate_hand: 2}", "t")).error(),
            "pile_model.multi_rate_hand: must be in [0, 1]");
  EXPECT_NE(parsePileParams(yaml::load("{wall: high}", "t")).error().find("pile_model.wall"), std::string::npos);
}

}  // namespace
}  // namespace ece::simulator
