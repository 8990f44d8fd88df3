#include "common/convert/convert.hpp"

#include "common/core/format.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

namespace ece::convert {

namespace {

// "is NaN" / "is not finite (inf)" for a bad number, "" for a good one.
std::string numberProblem(double v) {
  if (std::isnan(v)) return "is NaN";
  if (!std::isfinite(v)) return v > 0 ? "is not finite (inf)" : "is not finite (-inf)";
  return {};
}

template <class T>
Result<T> fail(std::string why) {
  return Result<T>::fail(std::move(why));
}


}  // namespace

// ---- time -----------------------------------------------------------------------------

ece::msg::Time toTimeMsg(std::int64_t stamp_ns) {
  constexpr std::int64_t kNs = 1'000'000'000;
  std::int64_t sec = stamp_ns / kNs;
  std::int64_t nsec = stamp_ns % kNs;
  if (nsec < 0) {  // floor division: nanosec is always in [0, 1e9)
    nsec += kNs;
    --sec;
  }
  ece::msg::Time t;
  if (sec > std::numeric_limits<std::int32_t>::max()) {
    t.sec(std::numeric_limits<std::int32_t>::max());
    t.nanosec(static_cast<std::uint32_t>(kNs - 1));
  } else if (sec < std::numeric_limits<std::int32_t>::min()) {
    t.sec(std::numeric_limits<std::int32_t>::min());
    t.nanosec(0);
  } else {
    t.sec(static_cast<std::int32_t>(sec));
    t.nanosec(static_cast<std::uint32_t>(nsec));
  }
  return t;
}

Result<std::int64_t> fromTimeMsg(const ece::msg::Time& msg, const std::string& field) {
  if (msg.nanosec() >= 1'000'000'000u) {
    return fail<std::int64_t>(field + ".nanosec = " + std::to_string(msg.nanosec()) + " is not in [0, 1e9)");
  }
  return Result<std::int64_t>::ok(static_cast<std::int64_t>(msg.sec()) * 1'000'000'000 + msg.nanosec());
}

// ---- geometry -------------------------------------------------------------------------

ece::msg::Vector3 toMsg(const Eigen::Vector3d& v) {
  ece::msg::Vector3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

Result<Eigen::Vector3d> fromMsg(const ece::msg::Vector3& msg, const std::string& field) {
  const std::pair<const char*, double> c[] = {{"x", msg.x()}, {"y", msg.y()}, {"z", msg.z()}};
  for (const auto& [name, v] : c) {
    if (auto p = numberProblem(v); !p.empty()) return fail<Eigen::Vector3d>(field + "." + name + " " + p);
  }
  return Result<Eigen::Vector3d>::ok(Eigen::Vector3d(msg.x(), msg.y(), msg.z()));
}

ece::msg::Quaternion toMsg(const Eigen::Quaterniond& q) {
  ece::msg::Quaternion m;
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  m.w(q.w());
  return m;
}

Result<Eigen::Quaterniond> fromMsg(const ece::msg::Quaternion& msg, const std::string& field) {
  const std::pair<const char*, double> c[] = {{"x", msg.x()}, {"y", msg.y()}, {"z", msg.z()}, {"w", msg.w()}};
  for (const auto& [name, v] : c) {
    if (auto p = numberProblem(v); !p.empty()) return fail<Eigen::Quaterniond>(field + "." + name + " " + p);
  }
  Eigen::Quaterniond q(msg.w(), msg.x(), msg.y(), msg.z());  // Eigen's constructor takes w first
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > kUnitQuaternionTolerance) {
    return fail<Eigen::Quaterniond>(field + " is not a unit quaternion (norm " + formatNumber(norm) + ")");
  }
  q.normalize();
  return Result<Eigen::Quaterniond>::ok(q);
}

ece::msg::Pose toMsg(const Eigen::Isometry3d& X) {
  ece::msg::Pose m;
  m.position(toMsg(Eigen::Vector3d(X.translation())));
  m.orientation(toMsg(Eigen::Quaterniond(X.linear())));
  return m;
}

Result<Eigen::Isometry3d> fromMsg(const ece::msg::Pose& msg, const std::string& field) {
  auto p = fromMsg(msg.position(), field + ".position");
  if (!p) return fail<Eigen::Isometry3d>(p.error());
  auto q = fromMsg(msg.orientation(), field + ".orientation");
  if (!q) return fail<Eigen::Isometry3d>(q.error());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q->toRotationMatrix();
  X.translation() = *p;
  return Result<Eigen::Isometry3d>::ok(X);
}

ece::msg::OrientedBox toMsg(const ece::OrientedBox& box) {
  ece::msg::OrientedBox m;
  m.pose(toMsg(box.X_WB));
  m.half_extents(toMsg(box.half_extents_m));
  return m;
}

Result<ece::OrientedBox> fromMsg(const ece::msg::OrientedBox& msg, const std::string& field) {
  auto X = fromMsg(msg.pose(), field + ".pose");
  if (!X) return fail<ece::OrientedBox>(X.error());
  auto h = fromMsg(msg.half_extents(), field + ".half_extents");
  if (!h) return fail<ece::OrientedBox>(h.error());
  const char* axes[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if ((*h)[i] < 0.0) {
      return fail<ece::OrientedBox>(field + ".half_extents." + axes[i] + " = " + formatNumber((*h)[i]) +
                                    " is negative");
    }
  }
  ece::OrientedBox b;
  b.X_WB = *X;
  b.half_extents_m = *h;
  return Result<ece::OrientedBox>::ok(b);
}

// ---- ECE graph ------------------------------------------------------------------------

ece::msg::EcKind toMsg(ece::EcKind kind) {
  switch (kind) {
    case ece::EcKind::kSurface: return ece::msg::EC_SURFACE;
    case ece::EcKind::kWall: return ece::msg::EC_WALL;
    case ece::EcKind::kCorner: return ece::msg::EC_CORNER;
    case ece::EcKind::kEdge: return ece::msg::EC_EDGE;
    case ece::EcKind::kPile: return ece::msg::EC_PILE;
    case ece::EcKind::kObject: return ece::msg::EC_OBJECT;
  }
  return ece::msg::EC_SURFACE;  // unreachable for valid enumerators
}

Result<ece::EcKind> fromMsg(ece::msg::EcKind kind, const std::string& field) {
  switch (kind) {
    case ece::msg::EC_SURFACE: return Result<ece::EcKind>::ok(ece::EcKind::kSurface);
    case ece::msg::EC_WALL: return Result<ece::EcKind>::ok(ece::EcKind::kWall);
    case ece::msg::EC_CORNER: return Result<ece::EcKind>::ok(ece::EcKind::kCorner);
    case ece::msg::EC_EDGE: return Result<ece::EcKind>::ok(ece::EcKind::kEdge);
    case ece::msg::EC_PILE: return Result<ece::EcKind>::ok(ece::EcKind::kPile);
    case ece::msg::EC_OBJECT: return Result<ece::EcKind>::ok(ece::EcKind::kObject);
  }
  return fail<ece::EcKind>(field + " = " + std::to_string(static_cast<std::uint32_t>(kind)) +
                           " is not a known EcKind (0..5)");
}

ece::msg::EceNode toMsg(const ece::EceNode& node) {
  ece::msg::EceNode m;
  m.id(node.id);
  m.kind(toMsg(node.kind));
  m.frame(toMsg(node.X_WN));
  m.hand_region(toMsg(node.hand_region));
  m.orientations_deg(std::vector<std::int32_t>(node.orientations_deg.begin(), node.orientations_deg.end()));
  m.corner_angle_deg(node.corner_angle_deg);
  m.pile_cardinality(node.pile_cardinality);
  m.object_type(node.object_type);
  m.extent(node.extent_m);
  m.height(node.height_m);
  m.support_angle_deg(node.support_angle_deg);
  return m;
}

Result<ece::EceNode> fromMsg(const ece::msg::EceNode& msg, const std::string& field) {
  ece::EceNode n;
  n.id = msg.id();
  auto kind = fromMsg(msg.kind(), field + ".kind");
  if (!kind) return fail<ece::EceNode>(kind.error());
  n.kind = *kind;
  auto frame = fromMsg(msg.frame(), field + ".frame");
  if (!frame) return fail<ece::EceNode>(frame.error());
  n.X_WN = *frame;
  auto region = fromMsg(msg.hand_region(), field + ".hand_region");
  if (!region) return fail<ece::EceNode>(region.error());
  n.hand_region = *region;
  n.orientations_deg.assign(msg.orientations_deg().begin(), msg.orientations_deg().end());
  // NaN means "not applicable" for the kind-specific numbers (ece_graph.hpp), so only the
  // kinds that use them are checked, by ece::validate().
  n.corner_angle_deg = msg.corner_angle_deg();
  n.pile_cardinality = msg.pile_cardinality();
  n.object_type = msg.object_type();
  n.extent_m = msg.extent();
  n.height_m = msg.height();
  n.support_angle_deg = msg.support_angle_deg();
  return Result<ece::EceNode>::ok(std::move(n));
}

ece::msg::EceGraph toMsg(const ece::EceGraph& graph) {
  ece::msg::EceGraph m;
  m.header().frame_id(graph.frame_id);
  m.header().stamp(toTimeMsg(graph.stamp_ns));
  m.nodes().reserve(graph.nodes.size());
  for (const ece::EceNode& n : graph.nodes) m.nodes().push_back(toMsg(n));
  m.edges().reserve(graph.edges.size());
  for (const ece::EceEdge& e : graph.edges) {
    ece::msg::EceEdge me;
    me.from_node(e.from);
    me.to_node(e.to);
    m.edges().push_back(me);
  }
  return m;
}

Result<ece::EceGraph> fromMsg(const ece::msg::EceGraph& msg) {
  ece::EceGraph g;
  if (msg.header().frame_id().empty()) return fail<ece::EceGraph>("header.frame_id is empty");
  g.frame_id = msg.header().frame_id();
  auto stamp = fromTimeMsg(msg.header().stamp(), "header.stamp");
  if (!stamp) return fail<ece::EceGraph>(stamp.error());
  g.stamp_ns = *stamp;
  g.nodes.reserve(msg.nodes().size());
  for (std::size_t i = 0; i < msg.nodes().size(); ++i) {
    auto n = fromMsg(msg.nodes()[i], indexed("nodes", i));
    if (!n) return fail<ece::EceGraph>(n.error());
    g.nodes.push_back(std::move(*n));
  }
  // Indices checked here under their wire names (validate() would call them from/to).
  g.edges.reserve(msg.edges().size());
  for (std::size_t e = 0; e < msg.edges().size(); ++e) {
    const ece::msg::EceEdge& me = msg.edges()[e];
    for (const auto& [name, idx] : {std::pair{"from_node", me.from_node()}, std::pair{"to_node", me.to_node()}}) {
      if (idx >= g.nodes.size()) {
        return fail<ece::EceGraph>(indexed("edges", e) + "." + name + " = " + std::to_string(idx) +
                                   " refers to a missing node (graph has " + std::to_string(g.nodes.size()) +
                                   " nodes)");
      }
    }
    g.edges.push_back({me.from_node(), me.to_node()});
  }
  if (Status err = ece::validate(g); !err) return fail<ece::EceGraph>(err.error());
  return Result<ece::EceGraph>::ok(std::move(g));
}

// ---- hybrid automaton -----------------------------------------------------------------

ece::msg::Matrix toMsg(const Eigen::MatrixXd& m) {
  ece::msg::Matrix out;
  out.rows(static_cast<std::uint32_t>(m.rows()));
  out.cols(static_cast<std::uint32_t>(m.cols()));
  std::vector<double> data;
  data.reserve(static_cast<std::size_t>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c) data.push_back(m(r, c));
  }
  out.data(std::move(data));
  return out;
}

Result<Eigen::MatrixXd> fromMsg(const ece::msg::Matrix& msg, const std::string& field) {
  const std::uint64_t expected = static_cast<std::uint64_t>(msg.rows()) * msg.cols();
  if (msg.data().size() != expected) {
    return fail<Eigen::MatrixXd>(field + ".data has " + std::to_string(msg.data().size()) +
                                 " values, rows x cols = " + std::to_string(msg.rows()) + " x " +
                                 std::to_string(msg.cols()) + " needs " + std::to_string(expected));
  }
  Eigen::MatrixXd m(static_cast<Eigen::Index>(msg.rows()), static_cast<Eigen::Index>(msg.cols()));
  std::size_t k = 0;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    for (Eigen::Index c = 0; c < m.cols(); ++c, ++k) {
      const double v = msg.data()[k];
      if (auto p = numberProblem(v); !p.empty()) return fail<Eigen::MatrixXd>(indexed(field + ".data", k) + " " + p);
      m(r, c) = v;
    }
  }
  return Result<Eigen::MatrixXd>::ok(std::move(m));
}

ece::msg::JumpCriterion toMsg(ece::JumpCriterion criterion) {
  switch (criterion) {
    case ece::JumpCriterion::kNormL1: return ece::msg::JUMP_NORM_L1;
    case ece::JumpCriterion::kNormL2: return ece::msg::JUMP_NORM_L2;
    case ece::JumpCriterion::kNormLInf: return ece::msg::JUMP_NORM_LINF;
    case ece::JumpCriterion::kNormRotation: return ece::msg::JUMP_NORM_ROTATION;
    case ece::JumpCriterion::kNormTransform: return ece::msg::JUMP_NORM_TRANSFORM;
    case ece::JumpCriterion::kThreshUpperBound: return ece::msg::JUMP_THRESH_UPPER_BOUND;
    case ece::JumpCriterion::kThreshLowerBound: return ece::msg::JUMP_THRESH_LOWER_BOUND;
  }
  return ece::msg::JUMP_NORM_L1;  // unreachable for valid enumerators
}

Result<ece::JumpCriterion> fromMsg(ece::msg::JumpCriterion criterion, const std::string& field) {
  using R = Result<ece::JumpCriterion>;
  switch (criterion) {
    case ece::msg::JUMP_NORM_L1: return R::ok(ece::JumpCriterion::kNormL1);
    case ece::msg::JUMP_NORM_L2: return R::ok(ece::JumpCriterion::kNormL2);
    case ece::msg::JUMP_NORM_LINF: return R::ok(ece::JumpCriterion::kNormLInf);
    case ece::msg::JUMP_NORM_ROTATION: return R::ok(ece::JumpCriterion::kNormRotation);
    case ece::msg::JUMP_NORM_TRANSFORM: return R::ok(ece::JumpCriterion::kNormTransform);
    case ece::msg::JUMP_THRESH_UPPER_BOUND: return R::ok(ece::JumpCriterion::kThreshUpperBound);
    case ece::msg::JUMP_THRESH_LOWER_BOUND: return R::ok(ece::JumpCriterion::kThreshLowerBound);
  }
  return fail<ece::JumpCriterion>(field + " = " + std::to_string(static_cast<std::uint32_t>(criterion)) +
                                  " is not a known JumpCriterion (0..6)");
}

ece::msg::Controller toMsg(const ece::HaController& c) {
  ece::msg::Controller m;
  m.name(c.name);
  m.type(c.type);
  m.goal(toMsg(c.goal));
  m.goal_is_relative(c.goal_is_relative);
  for (const auto& [name, value] : c.parameters) {
    ece::msg::Parameter p;
    p.name(name);
    p.value(value);
    m.parameters().push_back(std::move(p));
  }
  for (const auto& [name, value] : c.matrices) {
    ece::msg::NamedMatrix nm;
    nm.name(name);
    nm.value(toMsg(value));
    m.matrices().push_back(std::move(nm));
  }
  for (const auto& [name, value] : c.attributes) {
    ece::msg::NamedString ns;
    ns.name(name);
    ns.value(value);
    m.attributes().push_back(std::move(ns));
  }
  return m;
}

namespace {

// Names of a named-value sequence become map keys: each must be non-empty and unique.
template <class Item>
std::string checkNames(const std::vector<Item>& items, const std::string& field) {
  std::map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string& name = items[i].name();
    if (name.empty()) return indexed(field, i) + ".name is empty";
    auto [it, inserted] = seen.emplace(name, i);
    if (!inserted) {
      return indexed(field, i) + ".name \"" + name + "\" duplicates " + indexed(field, it->second) + ".name";
    }
  }
  return {};
}

}  // namespace

Result<ece::HaController> fromMsg(const ece::msg::Controller& msg, const std::string& field) {
  ece::HaController c;
  c.name = msg.name();
  c.type = msg.type();
  auto goal = fromMsg(msg.goal(), field + ".goal");
  if (!goal) return fail<ece::HaController>(goal.error());
  c.goal = std::move(*goal);
  c.goal_is_relative = msg.goal_is_relative();
  if (auto e = checkNames(msg.parameters(), field + ".parameters"); !e.empty()) return fail<ece::HaController>(e);
  for (std::size_t i = 0; i < msg.parameters().size(); ++i) {
    const ece::msg::Parameter& p = msg.parameters()[i];
    if (auto prob = numberProblem(p.value()); !prob.empty()) {
      return fail<ece::HaController>(indexed(field + ".parameters", i) + ".value (" + p.name() + ") " + prob);
    }
    c.parameters.emplace(p.name(), p.value());
  }
  if (auto e = checkNames(msg.matrices(), field + ".matrices"); !e.empty()) return fail<ece::HaController>(e);
  for (std::size_t i = 0; i < msg.matrices().size(); ++i) {
    auto v = fromMsg(msg.matrices()[i].value(), indexed(field + ".matrices", i) + ".value");
    if (!v) return fail<ece::HaController>(v.error());
    c.matrices.emplace(msg.matrices()[i].name(), std::move(*v));
  }
  if (auto e = checkNames(msg.attributes(), field + ".attributes"); !e.empty()) return fail<ece::HaController>(e);
  for (const ece::msg::NamedString& s : msg.attributes()) c.attributes.emplace(s.name(), s.value());
  return Result<ece::HaController>::ok(std::move(c));
}

ece::msg::ControlMode toMsg(const ece::HaControlMode& mode) {
  ece::msg::ControlMode m;
  m.name(mode.name);
  m.control_set_type(mode.control_set_type);
  m.control_set_name(mode.control_set_name);
  for (const ece::HaController& c : mode.controllers) m.controllers().push_back(toMsg(c));
  for (const auto& [name, value] : mode.control_set_matrices) {
    ece::msg::NamedMatrix nm;
    nm.name(name);
    nm.value(toMsg(value));
    m.control_set_matrices().push_back(std::move(nm));
  }
  m.is_safe(mode.is_safe);
  return m;
}

Result<ece::HaControlMode> fromMsg(const ece::msg::ControlMode& msg, const std::string& field) {
  ece::HaControlMode mode;
  mode.name = msg.name();
  mode.control_set_type = msg.control_set_type();
  mode.control_set_name = msg.control_set_name();
  for (std::size_t i = 0; i < msg.controllers().size(); ++i) {
    auto c = fromMsg(msg.controllers()[i], indexed(field + ".controllers", i));
    if (!c) return fail<ece::HaControlMode>(c.error());
    mode.controllers.push_back(std::move(*c));
  }
  if (auto e = checkNames(msg.control_set_matrices(), field + ".control_set_matrices"); !e.empty()) {
    return fail<ece::HaControlMode>(e);
  }
  for (std::size_t i = 0; i < msg.control_set_matrices().size(); ++i) {
    auto v = fromMsg(msg.control_set_matrices()[i].value(), indexed(field + ".control_set_matrices", i) + ".value");
    if (!v) return fail<ece::HaControlMode>(v.error());
    mode.control_set_matrices.emplace(msg.control_set_matrices()[i].name(), std::move(*v));
  }
  mode.is_safe = msg.is_safe();
  return Result<ece::HaControlMode>::ok(std::move(mode));
}

ece::msg::JumpCondition toMsg(const ece::HaJumpCondition& c) {
  ece::msg::JumpCondition m;
  m.sensor_type(c.sensor_type);
  m.sensor_frame(c.sensor_frame);
  m.sensor_reference_frame(c.sensor_reference_frame);
  m.sensor_transform(toMsg(c.sensor_transform));
  m.criterion(toMsg(c.criterion));
  m.goal(toMsg(c.goal));
  m.goal_is_relative(c.goal_is_relative);
  m.controller(c.controller);
  m.norm_weights(toMsg(c.norm_weights));
  m.epsilon(c.epsilon);
  m.negate(c.negate);
  return m;
}

Result<ece::HaJumpCondition> fromMsg(const ece::msg::JumpCondition& msg, const std::string& field) {
  ece::HaJumpCondition c;
  c.sensor_type = msg.sensor_type();
  c.sensor_frame = msg.sensor_frame();
  c.sensor_reference_frame = msg.sensor_reference_frame();
  auto transform = fromMsg(msg.sensor_transform(), field + ".sensor_transform");
  if (!transform) return fail<ece::HaJumpCondition>(transform.error());
  c.sensor_transform = std::move(*transform);
  auto criterion = fromMsg(msg.criterion(), field + ".criterion");
  if (!criterion) return fail<ece::HaJumpCondition>(criterion.error());
  c.criterion = *criterion;
  auto goal = fromMsg(msg.goal(), field + ".goal");
  if (!goal) return fail<ece::HaJumpCondition>(goal.error());
  c.goal = std::move(*goal);
  c.goal_is_relative = msg.goal_is_relative();
  c.controller = msg.controller();
  auto w = fromMsg(msg.norm_weights(), field + ".norm_weights");
  if (!w) return fail<ece::HaJumpCondition>(w.error());
  c.norm_weights = std::move(*w);
  if (auto p = numberProblem(msg.epsilon()); !p.empty()) return fail<ece::HaJumpCondition>(field + ".epsilon " + p);
  c.epsilon = msg.epsilon();
  c.negate = msg.negate();
  return Result<ece::HaJumpCondition>::ok(std::move(c));
}

ece::msg::ControlSwitch toMsg(const ece::HaControlSwitch& sw) {
  ece::msg::ControlSwitch m;
  m.name(sw.name);
  m.source(sw.source);
  m.target(sw.target);
  for (const ece::HaJumpCondition& c : sw.conditions) m.conditions().push_back(toMsg(c));
  m.is_safety(sw.is_safety);
  return m;
}

Result<ece::HaControlSwitch> fromMsg(const ece::msg::ControlSwitch& msg, const std::string& field) {
  ece::HaControlSwitch sw;
  sw.name = msg.name();
  sw.source = msg.source();
  sw.target = msg.target();
  for (std::size_t i = 0; i < msg.conditions().size(); ++i) {
    auto c = fromMsg(msg.conditions()[i], indexed(field + ".conditions", i));
    if (!c) return fail<ece::HaControlSwitch>(c.error());
    sw.conditions.push_back(std::move(*c));
  }
  sw.is_safety = msg.is_safety();
  return Result<ece::HaControlSwitch>::ok(std::move(sw));
}

ece::msg::HybridAutomaton toMsg(const ece::HybridAutomaton& ha) {
  ece::msg::HybridAutomaton m;
  m.name(ha.name);
  m.initial_mode(ha.initial_mode);
  for (const ece::HaControlMode& mode : ha.modes) m.modes().push_back(toMsg(mode));
  for (const ece::HaControlSwitch& sw : ha.switches) m.switches().push_back(toMsg(sw));
  return m;
}

Result<ece::HybridAutomaton> fromMsg(const ece::msg::HybridAutomaton& msg) {
  ece::HybridAutomaton ha;
  ha.name = msg.name();
  ha.initial_mode = msg.initial_mode();
  for (std::size_t i = 0; i < msg.modes().size(); ++i) {
    auto m = fromMsg(msg.modes()[i], indexed("modes", i));
    if (!m) return fail<ece::HybridAutomaton>(m.error());
    ha.modes.push_back(std::move(*m));
  }
  for (std::size_t i = 0; i < msg.switches().size(); ++i) {
    auto s = fromMsg(msg.switches()[i], indexed("switches", i));
    if (!s) return fail<ece::HybridAutomaton>(s.error());
    ha.switches.push_back(std::move(*s));
  }
  if (Status err = ece::validate(ha); !err) return fail<ece::HybridAutomaton>(err.error());
  return Result<ece::HybridAutomaton>::ok(std::move(ha));
}

// ---- grasp strategy -------------------------------------------------------------------

std::string describe(const ece::msg::GraspStrategy& strategy) {
  const auto action = [](ece::msg::StepAction a) {
    switch (a) {
      case ece::msg::STEP_MOVE_HAND: return "MoveHand";
      case ece::msg::STEP_CONNECT_PILE: return "ConnectPile";
      case ece::msg::STEP_GRASP_OBJECT: return "GraspObject";
    }
    return "Step?";
  };
  std::string out;
  for (const ece::msg::StrategyStep& step : strategy.steps()) {
    if (!out.empty()) out += ' ';
    out += action(step.action());
    out += '(';
    if (step.action() != ece::msg::STEP_CONNECT_PILE || !step.from_node().empty()) {
      out += step.from_node().empty() ? "free" : step.from_node();
      out += ',';
    }
    out += step.to_node() + ')';
  }
  return out;
}

}  // namespace ece::convert
