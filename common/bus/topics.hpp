#pragma once
// The topic registry: every topic of the system with its wire type and QoS profile.
// Services, the logger and the `ece` tool all look topics up here, so a name is spelled once.

#include "common/bus/qos.hpp"

#include <span>
#include <string_view>

namespace ece::bus {

struct TopicSpec {
  std::string_view name;  // DDS topic name
  std::string_view type;  // registered type name, identical for both vendors
  QosProfile qos;
  std::string_view description;
};

namespace topics {
// Sensor data
inline constexpr TopicSpec kPoints{"ece/points", "ece::msg::PointCloud", QosProfile::kSensor,
                                   "camera / simulator point cloud (PointCloud2 layout)"};
inline constexpr TopicSpec kRosPoints{"rt/points", "sensor_msgs::msg::dds_::PointCloud2_", QosProfile::kSensor,
                                      "a ROS 2 driver's /points topic, as ROS 2 names it on DDS"};
inline constexpr TopicSpec kDepth{"ece/depth", "ece::msg::DepthImage", QosProfile::kSensor,
                                  "depth image with pinhole intrinsics"};
inline constexpr TopicSpec kJointStates{"ece/joint_states", "ece::msg::JointState", QosProfile::kSensor,
                                        "measured joint positions/velocities/efforts"};
inline constexpr TopicSpec kWrench{"ece/wrench", "ece::msg::WrenchStamped", QosProfile::kSensor,
                                   "measured wrist force/torque"};
// Perception and planning state
inline constexpr TopicSpec kEceGraph{"ece/ece_graph", "ece::msg::EceGraph", QosProfile::kState,
                                     "latest ECE graph from perception"};
inline constexpr TopicSpec kBelief{"ece/belief", "ece::msg::Belief", QosProfile::kState, "executor's current belief"};
inline constexpr TopicSpec kPolicy{"ece/policy", "ece::msg::Policy", QosProfile::kState, "policy being executed"};
// Request/reply pairs
inline constexpr TopicSpec kPlanRequest{"ece/plan/request", "ece::msg::PlanRequest", QosProfile::kCommand,
                                        "motion planning requests"};
inline constexpr TopicSpec kPlanReply{"ece/plan/reply", "ece::msg::PlanResult", QosProfile::kCommand,
                                      "motion planning results"};
inline constexpr TopicSpec kPlanProgress{"ece/plan/progress", "ece::msg::PlanProgress", QosProfile::kState,
                                         "contingent planning progress: iterations, best P(pi), each better policy"};
inline constexpr TopicSpec kGraspRequest{"ece/grasp/request", "ece::msg::GraspRequest", QosProfile::kCommand,
                                         "grasp planning requests"};
inline constexpr TopicSpec kGraspReply{"ece/grasp/reply", "ece::msg::GraspPlan", QosProfile::kCommand, "grasp plans"};
// Execution
inline constexpr TopicSpec kRobotCommand{"ece/robot_command", "ece::msg::RobotCommand", QosProfile::kCommand,
                                         "commands to the robot (or simulator)"};
inline constexpr TopicSpec kContactEvents{"ece/contact_events", "ece::msg::ContactEvent", QosProfile::kEvent,
                                          "contact made/lost events"};
inline constexpr TopicSpec kExecutionEvents{"ece/execution_events", "ece::msg::ExecutionEvent", QosProfile::kEvent,
                                            "executor mode switches, safety stops, outcomes"};
inline constexpr TopicSpec kExecuteRequest{"ece/execute/request", "ece::msg::ExecuteRequest", QosProfile::kCommand,
                                           "hybrid automata (and approach policies) to run on the robot"};
inline constexpr TopicSpec kExecuteReply{"ece/execute/reply", "ece::msg::ExecuteResult", QosProfile::kCommand,
                                         "outcome of each execution"};
inline constexpr TopicSpec kHeldObjects{"ece/held_objects", "ece::msg::HeldObjects", QosProfile::kState,
                                        "what the hand holds (simulator, or a scale at the drop-off)"};
// Tasks
inline constexpr TopicSpec kTaskOrder{"ece/task/order", "ece::msg::TaskOrder", QosProfile::kCommand,
                                      "orders such as 'pick 4 from bin'"};
inline constexpr TopicSpec kTaskStatus{"ece/task/status", "ece::msg::TaskStatus", QosProfile::kState,
                                       "task manager state"};
// Health
inline constexpr TopicSpec kHeartbeat{"ece/heartbeat", "ece::msg::Heartbeat", QosProfile::kSensor,
                                      "1 Hz liveliness of every process"};
inline constexpr TopicSpec kHealth{"ece/health", "ece::msg::Health", QosProfile::kEvent,
                                   "rejected input and health changes, with reasons"};
}  // namespace topics

std::span<const TopicSpec> topicRegistry();
const TopicSpec* findTopic(std::string_view name);

}  // namespace ece::bus
