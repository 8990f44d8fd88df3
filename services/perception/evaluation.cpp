#include "services/perception/evaluation.hpp"

#include "services/perception/point_labels.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace ece::perception {

LabelScore scoreAgainstLabels(const ece::PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                              const Detection& r, const DetectorConfig& cfg) {
  if (labels.size() != cloud.points.size()) {
    throw std::invalid_argument("scoreAgainstLabels: " + std::to_string(labels.size()) + " labels for " +
                                std::to_string(cloud.points.size()) + " points");
  }
  LabelScore s;
  const std::vector<int> node = assignPoints(cloud, r, cfg);
  std::vector<char> is_object_node(r.graph ? r.graph->nodes.size() : 0, 0);
  if (r.graph)
    for (std::size_t k = 0; k < r.graph->nodes.size(); ++k) {
      const ece::EcKind kind = r.graph->nodes[k].kind;
      s.walls += kind == ece::EcKind::kWall;
      is_object_node[k] = kind == ece::EcKind::kObject || kind == ece::EcKind::kPile;
      s.object_nodes += is_object_node[k];
    }
  std::size_t inter = 0, detected = 0, labelled = 0;
  std::map<std::uint32_t, std::map<int, std::size_t>> in_node;  // object -> node -> its points there
  std::map<std::uint32_t, std::size_t> points_of;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (!cloud.points[i].allFinite() || labels[i] == 0) continue;
    const bool support_l = labels[i] <= 9, support_d = node[i] == 0;
    inter += support_l && support_d;
    labelled += support_l;
    detected += support_d;
    if (labels[i] >= 20) {
      const std::uint32_t obj = labels[i] / 10;
      ++points_of[obj];
      if (node[i] >= 0 && is_object_node[std::size_t(node[i])]) ++in_node[obj][node[i]];
    }
  }
  for (const auto& [obj, n] : points_of) {
    std::size_t best = 0;
    for (const auto& [k, m] : in_node[obj]) best = std::max(best, m);
    s.objects_found += 2 * best >= n;
  }
  s.objects_total = int(points_of.size());
  const std::size_t uni = labelled + detected - inter;
  s.support_iou = uni ? double(inter) / double(uni) : 0.0;
  s.support_precision = detected ? double(inter) / double(detected) : 0.0;
  s.support_recall = labelled ? double(inter) / double(labelled) : 0.0;
  return s;
}

}  // namespace ece::perception
