#include "common/foxglove/views.hpp"

#include <array>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace ece::foxglove {

void setTimestamp(google::protobuf::Timestamp* t, std::int64_t ns) {
  // Foxglove reads nanos in [0, 1e9): floor division for stamps before the epoch.
  std::int64_t sec = ns / 1000000000;
  std::int64_t nsec = ns % 1000000000;
  if (nsec < 0) {
    nsec += 1000000000;
    --sec;
  }
  t->set_seconds(sec);
  t->set_nanos(static_cast<std::int32_t>(nsec));
}

namespace {

void setPose(::foxglove::Pose* p, const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  p->mutable_position()->set_x(X.translation().x());
  p->mutable_position()->set_y(X.translation().y());
  p->mutable_position()->set_z(X.translation().z());
  p->mutable_orientation()->set_x(q.x());
  p->mutable_orientation()->set_y(q.y());
  p->mutable_orientation()->set_z(q.z());
  p->mutable_orientation()->set_w(q.w());
}

void setColor(::foxglove::Color* c, double r, double g, double b, double a) {
  c->set_r(r);
  c->set_g(g);
  c->set_b(b);
  c->set_a(a);
}

void kindColor(EcKind k, ::foxglove::Color* c) {
  switch (k) {
    case EcKind::kSurface: setColor(c, 0.6, 0.6, 0.6, 0.35); break;
    case EcKind::kWall: setColor(c, 0.2, 0.4, 0.9, 0.35); break;
    case EcKind::kCorner: setColor(c, 0.1, 0.7, 0.2, 0.45); break;
    case EcKind::kEdge: setColor(c, 0.9, 0.8, 0.1, 0.45); break;
    case EcKind::kPile:
    case EcKind::kObject: setColor(c, 1.0, 0.5, 0.0, 0.55); break;
  }
}

void addText(::foxglove::SceneEntity* e, const Eigen::Vector3d& at, const std::string& text) {
  auto* t = e->add_texts();
  setPose(t->mutable_pose(), Eigen::Isometry3d(Eigen::Translation3d(at)));
  t->set_billboard(true);
  t->set_font_size(12);
  t->set_scale_invariant(true);
  setColor(t->mutable_color(), 1, 1, 1, 1);
  t->set_text(text);
}

std::string nodeLabel(const EceNode& n) {
  std::string s = n.id + " (" + toString(n.kind);
  if (n.kind == EcKind::kCorner) s += ", " + std::to_string(static_cast<int>(std::lround(n.corner_angle_deg))) + " deg";
  if (n.kind == EcKind::kPile || n.kind == EcKind::kObject) s += ", " + std::to_string(n.pile_cardinality);
  return s + ")";
}

void addField(::foxglove::PointCloud* c, const char* name, std::uint32_t offset,
              ::foxglove::PackedElementField::NumericType type) {
  auto* f = c->add_fields();
  f->set_name(name);
  f->set_offset(offset);
  f->set_type(type);
}

void identityPose(::foxglove::PointCloud* c) { setPose(c->mutable_pose(), Eigen::Isometry3d::Identity()); }

}  // namespace

::foxglove::SceneUpdate graphScene(const EceGraph& graph) {
  ::foxglove::SceneUpdate update;
  auto* e = update.add_entities();
  setTimestamp(e->mutable_timestamp(), graph.stamp_ns);
  e->set_frame_id(graph.frame_id);
  e->set_id("ece_graph");
  for (const EceNode& n : graph.nodes) {
    auto* cube = e->add_cubes();
    setPose(cube->mutable_pose(), n.hand_region.X_WB);
    const Eigen::Vector3d size = 2.0 * n.hand_region.half_extents_m;
    cube->mutable_size()->set_x(size.x());
    cube->mutable_size()->set_y(size.y());
    cube->mutable_size()->set_z(size.z());
    kindColor(n.kind, cube->mutable_color());
    // Foxglove's arrows point along their pose's x axis; the EC normal is z of X_WN.
    auto* arrow = e->add_arrows();
    const Eigen::Isometry3d X_arrow = n.X_WN * Eigen::AngleAxisd(-M_PI / 2, Eigen::Vector3d::UnitY());  // x_arrow = z_N
    setPose(arrow->mutable_pose(), X_arrow);
    arrow->set_shaft_length(0.07);
    arrow->set_shaft_diameter(0.008);
    arrow->set_head_length(0.03);
    arrow->set_head_diameter(0.02);
    kindColor(n.kind, arrow->mutable_color());
    arrow->mutable_color()->set_a(1.0);
    addText(e, n.hand_region.X_WB.translation() + Eigen::Vector3d(0, 0, n.hand_region.half_extents_m.z() + 0.02),
            nodeLabel(n));
  }
  if (!graph.edges.empty()) {
    auto* lines = e->add_lines();
    lines->set_type(::foxglove::LinePrimitive::LINE_LIST);
    setPose(lines->mutable_pose(), Eigen::Isometry3d::Identity());
    lines->set_thickness(3);
    lines->set_scale_invariant(true);
    setColor(lines->mutable_color(), 1.0, 0.2, 0.6, 1.0);
    for (const EceEdge& edge : graph.edges) {
      if (edge.from >= graph.nodes.size() || edge.to >= graph.nodes.size())
        throw std::invalid_argument("graphScene: edge " + std::to_string(edge.from) + " -> " + std::to_string(edge.to) +
                                    " names a node the graph does not have (" + std::to_string(graph.nodes.size()) +
                                    " nodes)");
      const Eigen::Vector3d a = graph.nodes[edge.from].hand_region.X_WB.translation();
      const Eigen::Vector3d b = graph.nodes[edge.to].hand_region.X_WB.translation();
      for (const Eigen::Vector3d& p : {a, b}) {
        auto* pt = lines->add_points();
        pt->set_x(p.x());
        pt->set_y(p.y());
        pt->set_z(p.z());
      }
      addText(e, 0.5 * (a + b), graph.nodes[edge.from].id + " -> " + graph.nodes[edge.to].id);
    }
  }
  return update;
}

::foxglove::PointCloud cloud(const PointCloud& points) {
  ::foxglove::PointCloud c;
  setTimestamp(c.mutable_timestamp(), points.stamp_ns);
  c.set_frame_id(points.frame_id);
  identityPose(&c);
  c.set_point_stride(12);
  addField(&c, "x", 0, ::foxglove::PackedElementField::FLOAT32);
  addField(&c, "y", 4, ::foxglove::PackedElementField::FLOAT32);
  addField(&c, "z", 8, ::foxglove::PackedElementField::FLOAT32);
  std::string* data = c.mutable_data();
  data->reserve(points.countFinite() * 12);
  for (const Eigen::Vector3f& p : points.points) {
    if (!p.allFinite()) continue;
    char buf[12];
    std::memcpy(buf, p.data(), 12);  // little-endian float32 x, y, z (Eigen stores them contiguously)
    data->append(buf, 12);
  }
  return c;
}

::foxglove::PointCloud groupedPoints(const std::vector<Eigen::Vector3d>& points, const std::vector<int>& groups,
                                     const std::string& frame_id, std::int64_t stamp_ns) {
  if (groups.size() != points.size())
    throw std::invalid_argument("groupedPoints: " + std::to_string(groups.size()) + " groups for " +
                                std::to_string(points.size()) + " points");
  static constexpr std::array<std::array<std::uint8_t, 3>, 8> kPalette{{{230, 25, 75},
                                                                        {60, 180, 75},
                                                                        {255, 225, 25},
                                                                        {0, 130, 200},
                                                                        {245, 130, 48},
                                                                        {145, 30, 180},
                                                                        {70, 240, 240},
                                                                        {240, 50, 230}}};
  ::foxglove::PointCloud c;
  setTimestamp(c.mutable_timestamp(), stamp_ns);
  c.set_frame_id(frame_id);
  identityPose(&c);
  c.set_point_stride(16);
  addField(&c, "x", 0, ::foxglove::PackedElementField::FLOAT32);
  addField(&c, "y", 4, ::foxglove::PackedElementField::FLOAT32);
  addField(&c, "z", 8, ::foxglove::PackedElementField::FLOAT32);
  addField(&c, "red", 12, ::foxglove::PackedElementField::UINT8);
  addField(&c, "green", 13, ::foxglove::PackedElementField::UINT8);
  addField(&c, "blue", 14, ::foxglove::PackedElementField::UINT8);
  addField(&c, "alpha", 15, ::foxglove::PackedElementField::UINT8);
  std::string* data = c.mutable_data();
  data->reserve(points.size() * 16);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3f p = points[i].cast<float>();
    const auto& rgb = kPalette[static_cast<std::size_t>(std::abs(groups[i])) % kPalette.size()];
    char buf[16];
    std::memcpy(buf, p.data(), 12);
    buf[12] = static_cast<char>(rgb[0]);
    buf[13] = static_cast<char>(rgb[1]);
    buf[14] = static_cast<char>(rgb[2]);
    buf[15] = static_cast<char>(255);
    data->append(buf, 16);
  }
  return c;
}

::foxglove::FrameTransform frameTransform(const std::string& parent, const std::string& child,
                                          const Eigen::Isometry3d& X_PC, std::int64_t stamp_ns) {
  ::foxglove::FrameTransform t;
  setTimestamp(t.mutable_timestamp(), stamp_ns);
  t.set_parent_frame_id(parent);
  t.set_child_frame_id(child);
  t.mutable_translation()->set_x(X_PC.translation().x());
  t.mutable_translation()->set_y(X_PC.translation().y());
  t.mutable_translation()->set_z(X_PC.translation().z());
  const Eigen::Quaterniond r(X_PC.linear());
  t.mutable_rotation()->set_x(r.x());
  t.mutable_rotation()->set_y(r.y());
  t.mutable_rotation()->set_z(r.z());
  t.mutable_rotation()->set_w(r.w());
  return t;
}

::foxglove::FrameTransforms robotTransforms(const robot::RobotModel& model, const Eigen::VectorXd& q,
                                            std::int64_t stamp_ns, const std::string& world_frame,
                                            const Eigen::Isometry3d& X_W_root) {
  const std::vector<Eigen::Isometry3d> X_WL = model.forwardKinematics(q);
  ::foxglove::FrameTransforms out;
  auto add = [&](const std::string& parent, const std::string& child, const Eigen::Isometry3d& X_PC) {
    *out.add_transforms() = frameTransform(parent, child, X_PC, stamp_ns);
  };
  for (std::size_t l = 0; l < model.links().size(); ++l)
    if (model.links()[l].parent_joint < 0 && model.links()[l].name != world_frame)
      add(world_frame, model.links()[l].name, X_W_root * X_WL[l]);
  for (const auto& j : model.joints()) {
    const auto p = static_cast<std::size_t>(j.parent_link), c = static_cast<std::size_t>(j.child_link);
    add(model.links()[p].name, model.links()[c].name, X_WL[p].inverse() * X_WL[c]);
  }
  return out;
}

}  // namespace ece::foxglove
