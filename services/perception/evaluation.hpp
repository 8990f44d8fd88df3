#pragma once
// Scoring a detection against a labelled scan (mOSD convention: 0 invalid, 1-9 the
// supporting surface, 20-29 the first object, 30-39 the second, ...): perception_eval and
// the labelled-scan tests. No PCL.

#include "services/perception/detector.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace ece::perception {

struct LabelScore {
  double support_iou = 0;        // detected surface points vs labels 1-9
  double support_precision = 0;  // of the detected surface points, labelled 1-9
  double support_recall = 0;     // of the points labelled 1-9, detected as surface
  int walls = 0;                 // wall nodes
  int object_nodes = 0;          // object and pile nodes
  int objects_total = 0;         // labelled objects
  int objects_found = 0;         // ... with >= 50 % of their points in one object or pile node
};

// labels: one per point of `cloud` (the scan r was detected on). Points are assigned to
// nodes by assignPoints(); non-finite points and label 0 are left out.
LabelScore scoreAgainstLabels(const ece::PointCloud& cloud, const std::vector<std::uint32_t>& labels,
                              const Detection& r, const DetectorConfig& cfg);

// The `label` field of a PCD file, one per point; empty when the file has none. The file is
// checked as by loadPcd (pcd_io.cpp) and the field must be TYPE U, SIZE 1, 2 or 4, COUNT 1;
// throws ece::Error (a std::runtime_error) naming the file and the problem.
std::vector<std::uint32_t> loadPcdLabels(const std::string& path);

}  // namespace ece::perception
