#pragma once
// What Foxglove's 3D panel shows of the system, as Foxglove's own messages (protobuf): the
// ECE graph as a SceneUpdate, clouds and belief particles as PointClouds, the robot's links as
// FrameTransforms. The logger and the live view publish these beside the raw CDR topics.
//
//   foxglove::SceneUpdate s = ece::foxglove::graphScene(graph);        // boxes, normals, edges
//   foxglove::PointCloud c = ece::foxglove::cloud(points);             // x, y, z float32
//   foxglove::FrameTransforms t = ece::foxglove::robotTransforms(model, q, stamp_ns, "world");
#include "common/ece_graph/ece_graph.hpp"
#include "common/pointcloud/point_cloud.hpp"
#include "common/robot/robot_model.hpp"
#include "foxglove/FrameTransforms.pb.h"
#include "foxglove/PointCloud.pb.h"
#include "foxglove/SceneUpdate.pb.h"

#include <Eigen/Geometry>

#include <cstdint>
#include <string>
#include <vector>

namespace ece::foxglove {

// One SceneEntity "ece_graph" in the graph's frame: per node its hand region as a translucent
// cube coloured by kind (surface grey, wall blue, corner green, edge yellow, pile/object
// orange), its normal (the z axis of X_WN) as a 0.1 m arrow, and a text "id (kind)" with the
// corner angle or pile cardinality; the edges as one line list between the hand regions'
// centres, each with a text "from -> to" at its middle. A graph without nodes gives an entity
// without primitives (Foxglove then clears what it showed).
::foxglove::SceneUpdate graphScene(const EceGraph& graph);

// The finite points of a cloud, packed x, y, z as float32 (12 bytes per point).
::foxglove::PointCloud cloud(const PointCloud& points);

// Points with a colour per group (belief particles as tool-frame points coloured by belief
// node): x, y, z float32 and red, green, blue, alpha uint8 (16 bytes per point). group[i]
// picks the colour of point i from a fixed palette; groups.size() must equal points.size().
::foxglove::PointCloud groupedPoints(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& groups,
                                     const std::string& frame_id, std::int64_t stamp_ns);

// A Foxglove timestamp from ns since the Unix epoch (nanos in [0, 1e9) also before 1970).
void setTimestamp(google::protobuf::Timestamp* t, std::int64_t ns);

// One transform: the child frame's pose X_PC in the parent frame.
::foxglove::FrameTransform frameTransform(const std::string& parent, const std::string& child,
                                          const Eigen::Isometry3d& X_PC, std::int64_t stamp_ns);

// One FrameTransform per joint of the model (parent link -> child link at q), with
// `world_frame` -> the root link (at X_W_root, where the robot's base stands) as the first
// one; Foxglove's URDF layer draws the links from these.
::foxglove::FrameTransforms robotTransforms(const robot::RobotModel& model, const Eigen::VectorXd& q,
                                            std::int64_t stamp_ns, const std::string& world_frame = "world",
                                            const Eigen::Isometry3d& X_W_root = Eigen::Isometry3d::Identity());

}  // namespace ece::foxglove
