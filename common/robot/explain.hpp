#pragma once
// Why a configuration is invalid, in words a user can act on: the joint outside its limit
// and by how much (in its unit), the link that penetrates or touches which obstacle, the two
// links that collide. The planners' start and goal checks and the executor's errors.
//
//   if (std::string why = explainInvalid(checker, q); !why.empty()) fail("q_goal: " + why);
#include "common/robot/collision.hpp"

#include <string>

namespace ece::robot {

// "" when q is valid.
std::string explainInvalid(CollisionChecker& checker, const Eigen::VectorXd& q);
// The unit of a joint's values: "rad" (revolute, continuous) or "m" (prismatic).
const char* jointUnit(const RobotModel& model, int dof_index);

}  // namespace ece::robot
