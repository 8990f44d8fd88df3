#pragma once
// The logger's Foxglove views: from the samples it records, the Foxglove messages that show
// them in Foxglove's 3D panel (common/foxglove/views.hpp), written beside the raw topics and
// served live. No DDS here; the samples are CDR as received.
//
//   ViewMaker views(options);                       // options.robot: for frames and beliefs
//   for (const ViewChannel& c : views.channels()) recorder.addTopic(c.topicInfo(), c.schema);
//   Result<std::vector<View>> v = views.make("ece/ece_graph", "ece::msg::EceGraph", data, size, now_ns);
//
// Views (channel <- source topic):
//   foxglove/ece_graph    foxglove.SceneUpdate     <- ece/ece_graph: nodes as boxes, normals, edges
//   foxglove/points       foxglove.PointCloud      <- ece/points, in the cloud's frame
//   foxglove/tf           foxglove.FrameTransforms <- ece/joint_states: world -> robot base ->
//                                                     every link, and world -> each frame of
//                                                     options.frames (the camera)
//   foxglove/joint_states foxglove.JointStates     <- ece/joint_states
//   foxglove/belief       foxglove.PointCloud      <- ece/belief: particles as TCP points
//   foxglove/policy       foxglove.PointCloud      <- ece/policy: every node's particles as TCP
//                                                     points, coloured by node
// Without a robot (options.robot empty) there are no tf, belief or policy views; joint states
// still are. A sample that does not decode, or whose joints are not the robot's, gives an
// error naming the topic and the reason; the raw sample is recorded all the same.
#include "common/core/result.hpp"
#include "common/robot/robot_setup.hpp"
#include "services/logger/recorder.hpp"

#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ece::logger {

struct ViewOptions {
  std::optional<robot::RobotSetup> robot;
  std::string world_frame = "world";
  // X_W<frame> of sensor frames (the camera's optical frame), published on foxglove/tf.
  std::map<std::string, Eigen::Isometry3d> frames;
  // Belief and policy views draw at most this many points (particles spread evenly).
  std::size_t max_points = 100000;
};

struct ViewChannel {
  std::string topic;                 // "foxglove/ece_graph"
  std::string schema_name;           // "foxglove.SceneUpdate"
  std::vector<std::uint8_t> schema;  // FileDescriptorSet
  std::string source;                // the topic it is made from
  TopicInfo topicInfo() const;       // for Recorder::addTopic, with `schema`
};

struct View {
  std::string topic;  // one of channels()
  std::string type;   // its schema_name
  std::string data;   // the serialized protobuf message
};

class ViewMaker {
 public:
  explicit ViewMaker(ViewOptions options);

  // The view channels this maker writes, in the order above (without a robot: ece_graph,
  // points, joint_states).
  std::vector<ViewChannel> channels() const;
  // Whether `topic` has a view (cheap: the callback skips the rest otherwise).
  bool hasView(std::string_view topic) const;
  // The views of one sample (none for a topic without a view). `log_time_ns` stamps views
  // whose source carries no time of its own.
  Result<std::vector<View>> make(std::string_view topic, std::string_view type, const std::uint8_t* data,
                                 std::size_t size, std::int64_t log_time_ns) const;

 private:
  ViewOptions options_;
  std::vector<std::string> dof_names_;  // the robot's, in dof order (none without a robot)
};

}  // namespace ece::logger
