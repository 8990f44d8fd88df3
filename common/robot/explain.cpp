#include "common/robot/explain.hpp"

#include "common/core/format.hpp"

#include <cmath>

namespace ece::robot {
namespace {

std::string linkName(const RobotModel& model, int link) { return model.links()[static_cast<size_t>(link)].name; }

std::string explainLimits(const RobotModel& model, const Eigen::VectorXd& q) {
  for (int i = 0; i < model.dof(); ++i) {
    if (model.isContinuous(i)) continue;
    const double lo = model.lowerLimits()[i], hi = model.upperLimits()[i];
    if (q[i] >= lo - 1e-9 && q[i] <= hi + 1e-9) continue;
    const char* unit = jointUnit(model, i);
    return "joint '" + model.dofJoint(i).name + "' = " + formatNumber(q[i]) + " " + unit + " is outside [" +
           formatNumber(lo) + ", " + formatNumber(hi) + "] by " + formatNumber(q[i] < lo ? lo - q[i] : q[i] - hi) +
           " " + unit;
  }
  return "outside the joint limits";
}

// The first (link, obstacle) pair that penetrates, or a non-sensing link within the contact
// tolerance of an obstacle.
std::string explainContact(CollisionChecker& checker, const Eigen::VectorXd& q, bool penetration) {
  const RobotModel& model = checker.model();
  const Environment& env = checker.environment();
  for (int l = 0; l < static_cast<int>(model.links().size()); ++l) {
    if (model.links()[static_cast<size_t>(l)].collision.empty()) continue;
    if (!penetration && checker.isSensing(l)) continue;
    for (size_t o = 0; o < env.obstacles.size(); ++o) {
      bool penetrating = false;
      const double d = checker.linkSurfaceDistance(q, l, static_cast<int>(o) * 6, nullptr, nullptr, &penetrating);
      if (penetration && penetrating)
        return "link '" + linkName(model, l) + "' penetrates obstacle '" + env.obstacles[o].name + "'";
      if (!penetration && d <= checker.contactTolerance()) {
        return "link '" + linkName(model, l) + "' touches obstacle '" + env.obstacles[o].name + "' (" +
               formatNumber(d) + " m away, contact_tolerance " + formatNumber(checker.contactTolerance()) +
               " m) but is not a sensing link";
      }
    }
  }
  return penetration ? "penetration" : "a non-sensing link is in contact";
}

}  // namespace

const char* jointUnit(const RobotModel& model, int dof_index) {
  return model.dofJoint(dof_index).type == JointType::kPrismatic ? "m" : "rad";
}

std::string explainInvalid(CollisionChecker& checker, const Eigen::VectorXd& q) {
  const StateCheck c = checker.check(q);
  switch (c.reason) {
    case Validity::kValid: return "";
    case Validity::kNotFinite: return "not finite, or not one value per joint";
    case Validity::kJointLimits: return explainLimits(checker.model(), q);
    case Validity::kPenetration: return explainContact(checker, q, true);
    case Validity::kNonSensingContact: return explainContact(checker, q, false);
    case Validity::kSelfCollision: {
      const auto [a, b] = checker.selfCollidingLinks(q);
      if (a < 0) return "self-collision";
      return "links '" + linkName(checker.model(), a) + "' and '" + linkName(checker.model(), b) + "' collide";
    }
  }
  return toString(c.reason);
}

}  // namespace ece::robot
