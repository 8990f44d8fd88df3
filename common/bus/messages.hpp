#pragma once
// Every wire message type (fastddsgen classes generated from idl/) with its registered type
// name. The name is the IDL's fully scoped name, the string both vendors must agree on.

#include <ece/msg/Bench.h>
#include <ece/msg/Common.h>
#include <ece/msg/EceGraph.h>
#include <ece/msg/Execution.h>
#include <ece/msg/Grasp.h>
#include <ece/msg/Health.h>
#include <ece/msg/Planning.h>
#include <ece/msg/Task.h>
#include <ece/msg/ros2.h>

// X-macro: X(C++ type) for every top-level message type.
#define ECE_BUS_MESSAGE_TYPES(X) \
  X(ece::msg::PointCloud)        \
  X(ece::msg::DepthImage)        \
  X(ece::msg::JointState)        \
  X(ece::msg::WrenchStamped)     \
  X(ece::msg::PoseStamped)       \
  X(ece::msg::EceGraph)          \
  X(ece::msg::Belief)            \
  X(ece::msg::Policy)            \
  X(ece::msg::PlanRequest)       \
  X(ece::msg::PlanResult)        \
  X(ece::msg::PlanProgress)      \
  X(ece::msg::GraspRequest)      \
  X(ece::msg::GraspPlan)         \
  X(ece::msg::GraspStrategy)     \
  X(ece::msg::HybridAutomaton)   \
  X(ece::msg::RobotCommand)      \
  X(ece::msg::ContactEvent)      \
  X(ece::msg::ExecutionEvent)    \
  X(ece::msg::ExecuteRequest)    \
  X(ece::msg::ExecuteResult)     \
  X(ece::msg::HeldObjects)       \
  X(ece::msg::TaskOrder)         \
  X(ece::msg::TaskStatus)        \
  X(ece::msg::Heartbeat)         \
  X(ece::msg::Health)            \
  X(ece::msg::BenchPing)         \
  X(sensor_msgs::msg::dds_::PointCloud2_)

namespace ece::bus {

template <class T>
struct MessageName;  // specialised below for every wire type

#define ECE_BUS_DECLARE_NAME(T)              \
  template <>                                \
  struct MessageName<T> {                    \
    static constexpr const char* value = #T; \
  };
ECE_BUS_MESSAGE_TYPES(ECE_BUS_DECLARE_NAME)
#undef ECE_BUS_DECLARE_NAME

template <class T>
inline constexpr const char* kMessageName = MessageName<T>::value;

}  // namespace ece::bus
