#include "services/logger/views.hpp"

#include "common/bus/cdr.hpp"
#include "common/bus/topics.hpp"
#include "common/convert/convert.hpp"
#include "common/convert/planning.hpp"
#include "common/convert/point_cloud.hpp"
#include "common/foxglove/schema.hpp"
#include "common/foxglove/views.hpp"
#include "foxglove/JointStates.pb.h"

#include <ece/msg/Common.h>
#include <ece/msg/EceGraph.h>
#include <ece/msg/Planning.h>

#include <algorithm>
#include <cmath>

namespace ece::logger {

namespace {

namespace topics = bus::topics;

constexpr std::string_view kGraph = "foxglove/ece_graph";
constexpr std::string_view kPoints = "foxglove/points";
constexpr std::string_view kTf = "foxglove/tf";
constexpr std::string_view kJoints = "foxglove/joint_states";
constexpr std::string_view kBelief = "foxglove/belief";
constexpr std::string_view kPolicy = "foxglove/policy";

template <class T>
Result<T> decode(std::string_view topic, std::string_view type, std::string_view expected, const std::uint8_t* data,
                 std::size_t size) {
  if (type != expected)
    return Result<T>::fail(std::string(topic) + ": type '" + std::string(type) + "', its view needs '" +
                           std::string(expected) + "'");
  T msg;
  if (std::string why = bus::fromCdr(data, size, msg); !why.empty())
    return Result<T>::fail(std::string(topic) + ": " + why);
  return Result<T>::ok(std::move(msg));
}

// The message's stamp, or `fallback` when it has none (0) or a malformed one.
std::int64_t stampNs(const ece::msg::Time& t, std::int64_t fallback) {
  const Result<std::int64_t> ns = convert::fromTimeMsg(t);
  return ns && *ns > 0 ? *ns : fallback;
}

template <class M>
View view(std::string_view topic, const M& msg) {
  return {std::string(topic), M::descriptor()->full_name(), msg.SerializeAsString()};
}

// The robot configuration of one joint vector, by the robot's dof names; names the first dof
// that is missing or not finite. Entries for other joints (a gripper the model lacks) are ignored.
// `dofs` = model.jointNames().
Result<Eigen::VectorXd> configuration(const robot::RobotModel& model, const std::vector<std::string>& dofs,
                                      const std::vector<std::string>& names, const std::vector<double>& values,
                                      const std::string& where) {
  if (names.size() != values.size())
    return Result<Eigen::VectorXd>::fail(where + ": " + std::to_string(names.size()) + " names for " +
                                         std::to_string(values.size()) + " positions");
  Eigen::VectorXd q(model.dof());
  for (int d = 0; d < model.dof(); ++d) {
    const auto it = std::find(names.begin(), names.end(), dofs[static_cast<std::size_t>(d)]);
    if (it == names.end())
      return Result<Eigen::VectorXd>::fail(where + ": no position for joint '" + dofs[static_cast<std::size_t>(d)] +
                                           "' of " + model.name());
    const double v = values[static_cast<std::size_t>(it - names.begin())];
    if (!std::isfinite(v))
      return Result<Eigen::VectorXd>::fail(where + ": joint '" + dofs[static_cast<std::size_t>(d)] + "' is not finite");
    q[d] = v;
  }
  return Result<Eigen::VectorXd>::ok(std::move(q));
}

}  // namespace

TopicInfo ViewChannel::topicInfo() const {
  TopicInfo t;
  t.topic = topic;
  t.type = schema_name;
  t.qos = "view of " + source;
  return t;
}

ViewMaker::ViewMaker(ViewOptions options)
    : options_(std::move(options)),
      dof_names_(options_.robot ? options_.robot->model.jointNames() : std::vector<std::string>()) {}

std::vector<ViewChannel> ViewMaker::channels() const {
  static const std::vector<ViewChannel> all = [] {
    auto channel = [](std::string_view topic, const google::protobuf::Descriptor* d, std::string_view source) {
      return ViewChannel{std::string(topic), d->full_name(), foxglove::fileDescriptorSet(d), std::string(source)};
    };
    return std::vector<ViewChannel>{
        channel(kGraph, ::foxglove::SceneUpdate::descriptor(), topics::kEceGraph.name),
        channel(kPoints, ::foxglove::PointCloud::descriptor(), topics::kPoints.name),
        channel(kTf, ::foxglove::FrameTransforms::descriptor(), topics::kJointStates.name),
        channel(kJoints, ::foxglove::JointStates::descriptor(), topics::kJointStates.name),
        channel(kBelief, ::foxglove::PointCloud::descriptor(), topics::kBelief.name),
        channel(kPolicy, ::foxglove::PointCloud::descriptor(), topics::kPolicy.name),
    };
  }();
  std::vector<ViewChannel> out;
  for (const ViewChannel& c : all)
    if (options_.robot || (c.topic != kTf && c.topic != kBelief && c.topic != kPolicy)) out.push_back(c);
  return out;
}

bool ViewMaker::hasView(std::string_view topic) const {
  return topic == topics::kEceGraph.name || topic == topics::kPoints.name || topic == topics::kJointStates.name ||
         (options_.robot && (topic == topics::kBelief.name || topic == topics::kPolicy.name));
}

Result<std::vector<View>> ViewMaker::make(std::string_view topic, std::string_view type, const std::uint8_t* data,
                                          std::size_t size, std::int64_t log_time_ns) const {
  using Views = Result<std::vector<View>>;
  std::vector<View> out;
  const std::string where(topic);
  if (topic == topics::kEceGraph.name) {
    auto msg = decode<ece::msg::EceGraph>(topic, type, topics::kEceGraph.type, data, size);
    if (!msg) return Views::fail(msg.error());
    auto graph = convert::fromMsg(*msg);
    if (!graph) return Views::fail(where + ": " + graph.error());
    ::foxglove::SceneUpdate scene = foxglove::graphScene(*graph);
    out.push_back(view(kGraph, scene));
  } else if (topic == topics::kPoints.name) {
    auto msg = decode<ece::msg::PointCloud>(topic, type, topics::kPoints.type, data, size);
    if (!msg) return Views::fail(msg.error());
    const std::string frame = msg->header().frame_id();
    const std::int64_t stamp = stampNs(msg->header().stamp(), log_time_ns);
    auto cloud = decodePointCloud2(convert::toLayout(std::move(*msg)));
    if (!cloud) return Views::fail(where + ": " + cloud.error());
    ::foxglove::PointCloud c = foxglove::cloud(*cloud);
    c.set_frame_id(frame.empty() ? options_.world_frame : frame);
    foxglove::setTimestamp(c.mutable_timestamp(), stamp);
    out.push_back(view(kPoints, c));
  } else if (topic == topics::kJointStates.name) {
    auto msg = decode<ece::msg::JointState>(topic, type, topics::kJointStates.type, data, size);
    if (!msg) return Views::fail(msg.error());
    const std::int64_t stamp = stampNs(msg->header().stamp(), log_time_ns);
    ::foxglove::JointStates js;
    foxglove::setTimestamp(js.mutable_timestamp(), stamp);
    for (std::size_t i = 0; i < msg->name().size(); ++i) {
      auto* j = js.add_joints();
      j->set_name(msg->name()[i]);
      if (i < msg->position().size()) j->set_position(msg->position()[i]);
      if (i < msg->velocity().size()) j->set_velocity(msg->velocity()[i]);
      if (i < msg->effort().size()) j->set_effort(msg->effort()[i]);
    }
    out.push_back(view(kJoints, js));
    if (options_.robot) {
      const robot::RobotSetup& r = *options_.robot;
      auto q = configuration(r.model, dof_names_, msg->name(), msg->position(), where);
      if (!q) return Views::fail(q.error());
      ::foxglove::FrameTransforms tf = foxglove::robotTransforms(r.model, *q, stamp, options_.world_frame, r.X_WB);
      for (const auto& [frame, X] : options_.frames)
        *tf.add_transforms() = foxglove::frameTransform(options_.world_frame, frame, X, stamp);
      out.push_back(view(kTf, tf));
    }
  } else if (options_.robot && (topic == topics::kBelief.name || topic == topics::kPolicy.name)) {
    const robot::RobotSetup& r = *options_.robot;
    // Each belief's particles (configurations in the robot's dof order) as TCP positions.
    std::vector<const ece::msg::Belief*> beliefs;
    std::vector<std::string> joint_names;  // of the particles' entries; empty: the robot's dof order
    std::vector<int> groups;
    ece::msg::Belief belief;
    ece::msg::Policy policy;
    std::int64_t stamp = log_time_ns;
    if (topic == topics::kBelief.name) {
      auto msg = decode<ece::msg::Belief>(topic, type, topics::kBelief.type, data, size);
      if (!msg) return Views::fail(msg.error());
      belief = std::move(*msg);
      beliefs.push_back(&belief);
      groups.push_back(0);
    } else {
      auto msg = decode<ece::msg::Policy>(topic, type, topics::kPolicy.type, data, size);
      if (!msg) return Views::fail(msg.error());
      policy = std::move(*msg);
      stamp = stampNs(policy.header().stamp(), log_time_ns);
      if (policy.joint_names() != dof_names_) joint_names = policy.joint_names();
      for (const auto& node : policy.nodes()) {
        beliefs.push_back(&node.belief());
        groups.push_back(static_cast<int>(node.id()));
      }
    }
    std::size_t total = 0;
    for (const auto* b : beliefs) total += b->particles().size();
    const std::size_t stride =
        total > options_.max_points ? (total + options_.max_points - 1) / options_.max_points : 1;
    std::vector<Eigen::Vector3d> points;
    std::vector<int> colours;
    std::size_t k = 0;
    for (std::size_t b = 0; b < beliefs.size(); ++b) {
      for (const auto& particle : beliefs[b]->particles()) {
        if (k++ % stride != 0) continue;
        auto q = joint_names.empty()
                     ? convert::fromMsg(particle, r.model.dof(), where + ": particle")
                     : configuration(r.model, dof_names_, joint_names, particle.q(), where + ": particle");
        if (!q) return Views::fail(q.error());
        points.push_back(r.tcpPose(*q).translation());
        colours.push_back(groups[b]);
      }
    }
    out.push_back(view(topic == topics::kBelief.name ? kBelief : kPolicy,
                       foxglove::groupedPoints(points, colours, options_.world_frame, stamp)));
  }
  return Views::ok(std::move(out));
}

}  // namespace ece::logger
