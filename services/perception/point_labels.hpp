#pragma once
// Which ECE graph node each input point belongs to: for evaluation against labelled scans
// (ece_detect --labels-out, perception_eval) and the overlay picture. No PCL.

#include "services/perception/detector.hpp"

#include <vector>

namespace ece::perception {

// One entry per input point (row-major for organized clouds, input order otherwise): the
// index in r.graph->nodes of the node it belongs to, or -1 (no node, not finite, or no
// graph). The detector works on a decimated cloud, so every input point is classified by
// the geometry the graph was built from (decision): on the support plane (within 2 x
// planes.distance_m) inside its rectangle the surface node; else inside an object or pile
// box (3 mm margin) that node; else on a wall's face (within 2 x planes.distance_m, along
// its foot, up to its top + 1 cm) that wall. The support first: a round object's box takes
// in the table at its foot.
std::vector<int> assignPoints(const ece::PointCloud& cloud, const Detection& r, const DetectorConfig& cfg);

}  // namespace ece::perception
