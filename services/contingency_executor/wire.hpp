#pragma once
// The executor's wire adapter: ExecuteRequest -> ExecutionPlan, RunResult / events /
// commands -> messages, and the robot's sensor messages -> readings. No DDS, only the
// generated message classes. fromMsg() trusts nothing: sizes, enums and numbers are checked
// and errors name the field; the automaton goes through common/convert (which runs
// ece::validate); Executor::check() then judges the plan against the robot.

#include "common/core/result.hpp"
#include "services/contingency_executor/executor.hpp"

#include <ece/msg/Common.h>
#include <ece/msg/Execution.h>
#include <ece/msg/Planning.h>

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace ece::executor {

// Sizes checked before any conversion work (the config keys of the same names).
struct WireLimits {
  std::size_t max_modes = 1000;
  std::size_t max_switches = 20000;
  std::size_t max_policy_nodes = 10000;
  std::size_t max_policy_edges = 20000;
};

// An empty plan_id becomes "<client_id>#<sequence_number>", so events always name the run.
Result<ExecutionPlan> fromMsg(const ece::msg::ExecuteRequest& msg, const WireLimits& limits = {});

ece::msg::ExecuteResult toMsg(const RunResult& result, const std::string& plan_id);
ece::msg::ExecuteResult failedResultMsg(const std::string& plan_id, const std::string& error);
ece::msg::ExecutionEvent toMsg(const ExecutionEventRecord& event, const std::string& plan_id);
// header.frame_id "world" (the pose's frame); stamp and sequence_number are the caller's.
ece::msg::RobotCommand toMsg(const RobotCommand& command);


struct JointSample {
  Eigen::VectorXd q;     // model order
  Eigen::VectorXd qdot;  // empty when the message has no velocities
  std::int64_t stamp_ns = 0;
};
// Every joint of `model_joints` must be named (any order; other names are ignored, a name
// twice is an error); position (and velocity, when given) as long as name, finite.
Result<JointSample> fromMsg(const ece::msg::JointState& msg, const std::vector<std::string>& model_joints);
// header.frame_id must be "EE" (README "Robot interface"); values finite. [force; torque].
Result<Vector6d> fromMsg(const ece::msg::WrenchStamped& msg);

}  // namespace ece::executor
