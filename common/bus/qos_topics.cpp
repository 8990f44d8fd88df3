#include "common/bus/qos.hpp"
#include "common/bus/topics.hpp"

#include <array>

namespace ece::bus {

Qos qosFor(QosProfile profile) {
  switch (profile) {
    case QosProfile::kSensor: return {Reliability::kBestEffort, Durability::kVolatile, History::kKeepLast, 1};
    case QosProfile::kState: return {Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, 1};
    case QosProfile::kCommand: return {Reliability::kReliable, Durability::kVolatile, History::kKeepAll, 1};
    case QosProfile::kEvent:
      return {Reliability::kReliable, Durability::kTransientLocal, History::kKeepLast, kEventDepth};
  }
  return {};
}

const char* toString(QosProfile profile) {
  switch (profile) {
    case QosProfile::kSensor: return "sensor";
    case QosProfile::kState: return "state";
    case QosProfile::kCommand: return "command";
    case QosProfile::kEvent: return "event";
  }
  return "?";
}

std::optional<QosProfile> qosProfileFromString(std::string_view name) {
  for (auto p : {QosProfile::kSensor, QosProfile::kState, QosProfile::kCommand, QosProfile::kEvent}) {
    if (name == toString(p)) return p;
  }
  return std::nullopt;
}

namespace {
constexpr std::array kRegistry{
    topics::kPoints,       topics::kRosPoints,  topics::kDepth,        topics::kJointStates,   topics::kWrench,
    topics::kEceGraph,     topics::kBelief,     topics::kPolicy,       topics::kPlanRequest,   topics::kPlanReply,   topics::kPlanProgress,
    topics::kGraspRequest, topics::kGraspReply, topics::kRobotCommand, topics::kContactEvents, topics::kExecutionEvents,
    topics::kExecuteRequest, topics::kExecuteReply, topics::kHeldObjects,
    topics::kTaskOrder,    topics::kTaskStatus, topics::kHeartbeat,    topics::kHealth,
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
