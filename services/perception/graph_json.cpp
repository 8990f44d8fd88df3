#include "services/perception/graph_json.hpp"

#include <nlohmann/json.hpp>

namespace ece::perception {
namespace {

nlohmann::json pose(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d t = X.translation();
  return {{"xyz", {t.x(), t.y(), t.z()}}, {"quat_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

}  // namespace

std::string toJson(const ece::EceGraph& g, int indent) {
  nlohmann::json j;
  j["frame_id"] = g.frame_id;
  j["stamp_ns"] = g.stamp_ns;
  j["nodes"] = nlohmann::json::array();
  for (const ece::EceNode& n : g.nodes) {
    nlohmann::json o;
    o["id"] = n.id;
    o["kind"] = ece::toString(n.kind);
    o["frame"] = pose(n.X_WN);
    nlohmann::json box = pose(n.hand_region.X_WB);
    const Eigen::Vector3d& h = n.hand_region.half_extents_m;
    box["half_extents"] = {h.x(), h.y(), h.z()};
    o["hand_region"] = box;
    o["orientations_deg"] = n.orientations_deg;
    if (n.kind == ece::EcKind::kCorner || n.kind == ece::EcKind::kWall) o["corner_angle_deg"] = n.corner_angle_deg;
    if (n.kind == ece::EcKind::kPile || n.kind == ece::EcKind::kObject) {
      o["pile_cardinality"] = n.pile_cardinality;
      o["object_type"] = n.object_type;
    }
    if (n.extent_m > 0) o["extent_m"] = n.extent_m;
    if (n.height_m > 0) o["height_m"] = n.height_m;
    if (n.support_angle_deg > 0) o["support_angle_deg"] = n.support_angle_deg;
    j["nodes"].push_back(o);
  }
  j["edges"] = nlohmann::json::array();
  for (const ece::EceEdge& e : g.edges) j["edges"].push_back({e.from, e.to});
  return j.dump(indent);
}

}  // namespace ece::perception
