#include "common/bus/qos.hpp"
#include "common/bus/topics.hpp"

#include <array>

namespace ece::bus {

Qos qosFor(QosProfile profile) {
  switch (profile) {
    case QosProfile::Sensor:
      return {Reliability::BestEffort, Durability::Volatile, History::KeepLast, 1};
    case QosProfile::State:
      return {Reliability::Reliable, Durability::TransientLocal, History::KeepLast, 1};
    case QosProfile::Command:
      return {Reliability::Reliable, Durability::Volatile, History::KeepAll, 1};
    case QosProfile::Event:
      return {Reliability::Reliable, Durability::TransientLocal, History::KeepLast, kEventDepth};
  }
  return {};
}

const char* toString(QosProfile profile) {
  switch (profile) {
    case QosProfile::Sensor: return "sensor";
    case QosProfile::State: return "state";
    case QosProfile::Command: return "command";
    case QosProfile::Event: return "event";
  }
  return "?";
}

std::optional<QosProfile> qosProfileFromString(std::string_view name) {
  for (auto p : {QosProfile::Sensor, QosProfile::State, QosProfile::Command, QosProfile::Event}) {
    if (name == toString(p)) return p;
  }
  return std::nullopt;
}

namespace {
constexpr std::array kRegistry{
    topics::kPoints,       topics::kRosPoints,     topics::kDepth,        topics::kJointStates,
    topics::kWrench,       topics::kEceGraph,      topics::kBelief,       topics::kPolicy,
    topics::kPlanRequest,  topics::kPlanReply,     topics::kGraspRequest, topics::kGraspReply,
    topics::kRobotCommand, topics::kContactEvents, topics::kExecutionEvents, topics::kTaskOrder,
    topics::kTaskStatus,   topics::kHeartbeat,     topics::kHealth,
};
}  // namespace

std::span<const TopicSpec> topicRegistry() { return kRegistry; }

const TopicSpec* findTopic(std::string_view name) {
  for (const auto& t : kRegistry) {
    if (t.name == name) return &t;
  }
  return nullptr;
}

}  // namespace ece::bus
