#pragma once
// Wire messages (idl/, fastddsgen classes) <-> domain types (Eigen, ece::EceGraph,
// ece::HybridAutomaton). Pure functions, no DDS: services call these at the boundary.
//
//   ece::msg::EceGraph wire = ece::convert::toMsg(graph);          // never fails
//   auto g = ece::convert::fromMsg(wire);                          // validates
//   if (!g) report(g.error());   // e.g. "nodes[3].frame.orientation is not a unit quaternion (norm 0.5)"
//   else use(*g);
//
// toMsg() trusts its (domain, already valid) input. fromMsg() trusts nothing: every number,
// enum value, index and size is checked, and the error names the offending field with its
// wire path. Where a domain validate() exists (graph, automaton) it runs last, so a
// successful fromMsg() always yields a value the domain code accepts.

#include "common/core/result.hpp"
#include "common/ece_graph/ece_graph.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"

#include <ece/msg/Common.h>
#include <ece/msg/EceGraph.h>
#include <ece/msg/Grasp.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <optional>
#include <cstddef>
#include <string>
#include <utility>

namespace ece::convert {

// "field[i]": the path of a sequence element in error messages.
inline std::string indexed(const std::string& field, std::size_t i) { return field + "[" + std::to_string(i) + "]"; }

// A quaternion counts as unit when | |q| - 1 | <= this; it is normalised on the way in.
inline constexpr double kUnitQuaternionTolerance = 1e-4;

// ---- time: domain int64 nanoseconds since the epoch <-> ece::msg::Time ---------------
// Seconds outside int32 saturate (the wire type is builtin_interfaces/Time).
ece::msg::Time toTimeMsg(std::int64_t stamp_ns);
Result<std::int64_t> fromTimeMsg(const ece::msg::Time& msg, const std::string& field = "stamp");

// ---- geometry -----------------------------------------------------------------------
ece::msg::Vector3 toMsg(const Eigen::Vector3d& v);
Result<Eigen::Vector3d> fromMsg(const ece::msg::Vector3& msg, const std::string& field = "vector");
ece::msg::Quaternion toMsg(const Eigen::Quaterniond& q);
Result<Eigen::Quaterniond> fromMsg(const ece::msg::Quaternion& msg, const std::string& field = "orientation");
// X's linear part must be a rotation (domain types guarantee it).
ece::msg::Pose toMsg(const Eigen::Isometry3d& X);
Result<Eigen::Isometry3d> fromMsg(const ece::msg::Pose& msg, const std::string& field = "pose");
ece::msg::OrientedBox toMsg(const ece::OrientedBox& box);
// Half extents must be finite and >= 0.
Result<ece::OrientedBox> fromMsg(const ece::msg::OrientedBox& msg, const std::string& field = "box");

// ---- ECE graph ----------------------------------------------------------------------
ece::msg::EcKind toMsg(ece::EcKind kind);
Result<ece::EcKind> fromMsg(ece::msg::EcKind kind, const std::string& field = "kind");
ece::msg::EceNode toMsg(const ece::EceNode& node);
// Field-level checks only; graph-level rules (unique ids, ...) are checked by fromMsg(EceGraph).
Result<ece::EceNode> fromMsg(const ece::msg::EceNode& msg, const std::string& field = "node");
ece::msg::EceGraph toMsg(const ece::EceGraph& graph);
// Every field checked, edge indices against the node count, then ece::validate().
Result<ece::EceGraph> fromMsg(const ece::msg::EceGraph& msg);

// ---- hybrid automaton ---------------------------------------------------------------
// Row-major; 0x0 for an empty matrix.
ece::msg::Matrix toMsg(const Eigen::MatrixXd& m);
// data.size() must equal rows * cols, every value finite.
Result<Eigen::MatrixXd> fromMsg(const ece::msg::Matrix& msg, const std::string& field = "matrix");
ece::msg::JumpCriterion toMsg(ece::JumpCriterion criterion);
Result<ece::JumpCriterion> fromMsg(ece::msg::JumpCriterion criterion, const std::string& field = "criterion");
ece::msg::Controller toMsg(const ece::HaController& controller);
// parameters / matrices / attributes: names must be non-empty and unique.
Result<ece::HaController> fromMsg(const ece::msg::Controller& msg, const std::string& field = "controller");
ece::msg::ControlMode toMsg(const ece::HaControlMode& mode);
Result<ece::HaControlMode> fromMsg(const ece::msg::ControlMode& msg, const std::string& field = "mode");
ece::msg::JumpCondition toMsg(const ece::HaJumpCondition& condition);
Result<ece::HaJumpCondition> fromMsg(const ece::msg::JumpCondition& msg, const std::string& field = "condition");
ece::msg::ControlSwitch toMsg(const ece::HaControlSwitch& sw);
Result<ece::HaControlSwitch> fromMsg(const ece::msg::ControlSwitch& msg, const std::string& field = "switch");
ece::msg::HybridAutomaton toMsg(const ece::HybridAutomaton& ha);
// Every field checked, then ece::validate() (mode names, switch endpoints, ...).
Result<ece::HybridAutomaton> fromMsg(const ece::msg::HybridAutomaton& msg);

// ---- grasp strategy -----------------------------------------------------------------
// As the grasp planner's GraspStrategy::describe() writes it, for status lines and pictures:
// "MoveHand(free,S) MoveHand(S,W) GraspObject(P,W)" (an empty from_node is "free", except
// that a ConnectPile without one is "ConnectPile(P)").
std::string describe(const ece::msg::GraspStrategy& strategy);

}  // namespace ece::convert
