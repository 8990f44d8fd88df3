#include "common/ece_graph/ece_graph.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <unordered_map>

namespace ece {

namespace {

constexpr std::array<const char*, 6> kKindNames = {"surface", "wall", "corner", "edge", "pile", "object"};

bool finite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

// A rigid transform: orthonormal rotation with det +1 (tolerance for float round trips
// through quaternions on the wire).
bool isRigid(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  return (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 && R.determinant() > 0.0;
}

std::string fieldError(std::size_t i, const std::string& field, const std::string& what) {
  std::ostringstream os;
  os << "nodes[" << i << "]." << field << ' ' << what;
  return os.str();
}

}  // namespace

const char* toString(EcKind kind) {
  const auto i = static_cast<std::size_t>(kind);
  return i < kKindNames.size() ? kKindNames[i] : "unknown";
}

std::optional<EcKind> ecKindFromString(const std::string& name) {
  for (std::size_t i = 0; i < kKindNames.size(); ++i) {
    if (name == kKindNames[i]) return static_cast<EcKind>(i);
  }
  return std::nullopt;
}

// Separating-axis test for two OBBs (Gottschalk et al., "OBBTree", 1996): 15 candidate
// axes, the 3 face normals of each box and the 9 pairwise edge cross products. Works in
// a's frame. A small epsilon on |R| keeps near-parallel edges from producing spurious
// separating axes out of a numerically zero cross product.
bool intersects(const OrientedBox& a, const OrientedBox& b) {
  if (!finite(a.X_WB) || !finite(b.X_WB) || !a.half_extents_m.allFinite() || !b.half_extents_m.allFinite()) {
    return false;  // garbage never connects; validate() reports it with the field name
  }
  const Eigen::Matrix3d Ra = a.X_WB.linear();
  const Eigen::Matrix3d Rb = b.X_WB.linear();
  const Eigen::Matrix3d R = Ra.transpose() * Rb;  // b's axes in a's frame
  const Eigen::Vector3d t = Ra.transpose() * (b.X_WB.translation() - a.X_WB.translation());
  const Eigen::Matrix3d AbsR = R.cwiseAbs().array() + 1e-12;
  const Eigen::Vector3d& ea = a.half_extents_m;
  const Eigen::Vector3d& eb = b.half_extents_m;

  // Touching counts as overlap, so only a strict gap separates.
  for (int i = 0; i < 3; ++i) {  // a's face normals
    if (std::abs(t[i]) > ea[i] + AbsR.row(i).dot(eb)) return false;
  }
  for (int j = 0; j < 3; ++j) {  // b's face normals
    if (std::abs(t.dot(R.col(j))) > AbsR.col(j).dot(ea) + eb[j]) return false;
  }
  for (int i = 0; i < 3; ++i) {  // a_i x b_j
    const int i1 = (i + 1) % 3;
    const int i2 = (i + 2) % 3;
    for (int j = 0; j < 3; ++j) {
      const int j1 = (j + 1) % 3;
      const int j2 = (j + 2) % 3;
      const double ra = ea[i1] * AbsR(i2, j) + ea[i2] * AbsR(i1, j);
      const double rb = eb[j1] * AbsR(i, j2) + eb[j2] * AbsR(i, j1);
      const double dist = std::abs(t[i2] * R(i1, j) - t[i1] * R(i2, j));
      if (dist > ra + rb) return false;
    }
  }
  return true;
}

std::optional<std::size_t> EceGraph::find(const std::string& id) const {
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (nodes[i].id == id) return i;
  }
  return std::nullopt;
}

bool EceGraph::hasEdge(std::size_t from, std::size_t to) const {
  return std::any_of(edges.begin(), edges.end(), [&](const EceEdge& e) { return e.from == from && e.to == to; });
}

void buildEdges(EceGraph& graph, const HandParams& hand) {
  graph.edges.clear();
  const double inflate = std::max(0.0, hand.hand_width_m) / 2.0;
  std::vector<OrientedBox> inflated;
  inflated.reserve(graph.nodes.size());
  for (const EceNode& n : graph.nodes) {
    OrientedBox b = n.hand_region;
    b.half_extents_m.array() += inflate;
    inflated.push_back(b);
  }
  const auto orientationsOverlap = [](const std::vector<int>& a, const std::vector<int>& b) {
    // Both sorted (validate() checks it): a linear merge finds a common element.
    auto ia = a.begin();
    auto ib = b.begin();
    while (ia != a.end() && ib != b.end()) {
      if (*ia == *ib) return true;
      if (*ia < *ib)
        ++ia;
      else
        ++ib;
    }
    return false;
  };
  // Eq. 6.2 is symmetric, so each unordered pair is tested once and both directions added.
  // An empty R is taken literally: no admissible hand orientation, hence no transition.
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    for (std::size_t j = i + 1; j < graph.nodes.size(); ++j) {
      if (!intersects(inflated[i], inflated[j])) continue;
      if (!orientationsOverlap(graph.nodes[i].orientations_deg, graph.nodes[j].orientations_deg)) continue;
      graph.edges.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
      graph.edges.push_back({static_cast<std::uint32_t>(j), static_cast<std::uint32_t>(i)});
    }
  }
}

namespace {

// The first problem of `graph`, or "".
std::string problemOf(const EceGraph& graph) {
  if (graph.frame_id.empty()) return "frame_id is empty";
  for (std::size_t i = 0; i < graph.nodes.size(); ++i) {
    const EceNode& n = graph.nodes[i];
    if (n.id.empty()) return fieldError(i, "id", "is empty");
    for (std::size_t k = 0; k < i; ++k) {
      if (graph.nodes[k].id == n.id) {
        std::ostringstream os;
        os << "nodes[" << i << "].id \"" << n.id << "\" duplicates nodes[" << k << "].id";
        return os.str();
      }
    }
    if (static_cast<std::size_t>(n.kind) >= kKindNames.size()) {
      return fieldError(i, "kind", "= " + std::to_string(static_cast<int>(n.kind)) + " is not a known EC kind");
    }
    if (!finite(n.X_WN)) return fieldError(i, "X_WN", "is not finite");
    if (!isRigid(n.X_WN)) return fieldError(i, "X_WN", "rotation is not orthonormal");
    if (!finite(n.hand_region.X_WB)) return fieldError(i, "hand_region.X_WB", "is not finite");
    if (!isRigid(n.hand_region.X_WB)) return fieldError(i, "hand_region.X_WB", "rotation is not orthonormal");
    if (!n.hand_region.half_extents_m.allFinite()) return fieldError(i, "hand_region.half_extents_m", "is not finite");
    if ((n.hand_region.half_extents_m.array() < 0.0).any()) {
      return fieldError(i, "hand_region.half_extents_m", "has a negative component");
    }
    for (std::size_t k = 0; k < n.orientations_deg.size(); ++k) {
      const int deg = n.orientations_deg[k];
      if (deg < 0 || deg >= 360) {
        return fieldError(i, "orientations_deg[" + std::to_string(k) + "]",
                          "= " + std::to_string(deg) + " is outside [0, 360)");
      }
      if (k > 0 && deg <= n.orientations_deg[k - 1]) {
        return fieldError(i, "orientations_deg", "is not sorted and unique");
      }
    }
    // Kind-specific properties are checked only where they mean something: the header
    // allows NaN / 0 for "not applicable".
    if (n.kind == EcKind::kCorner &&
        (!std::isfinite(n.corner_angle_deg) || n.corner_angle_deg <= 0.0 || n.corner_angle_deg >= 360.0)) {
      return fieldError(i, "corner_angle_deg", "must be in (0, 360) for a corner");
    }
    const bool has_extent = n.kind == EcKind::kSurface || n.kind == EcKind::kWall || n.kind == EcKind::kEdge;
    if (has_extent && (!std::isfinite(n.extent_m) || n.extent_m < 0.0)) {
      return fieldError(i, "extent_m", "must be finite and >= 0 for a " + std::string(toString(n.kind)));
    }
    if (n.kind == EcKind::kWall && (!std::isfinite(n.height_m) || n.height_m < 0.0)) {
      return fieldError(i, "height_m", "must be finite and >= 0 for a wall");
    }
    if (n.kind == EcKind::kWall && (!std::isfinite(n.support_angle_deg) || n.support_angle_deg < 0.0 ||
                                    n.support_angle_deg >= 180.0)) {
      return fieldError(i, "support_angle_deg", "must be in [0, 180) for a wall (0 = unknown)");
    }
    if (n.kind == EcKind::kPile || n.kind == EcKind::kObject) {
      if (n.pile_cardinality < 1)
        return fieldError(i, "pile_cardinality", "must be >= 1 for a " + std::string(toString(n.kind)));
      if (n.kind == EcKind::kObject && n.pile_cardinality != 1) {
        return fieldError(i, "pile_cardinality", "must be 1 for a single object");
      }
      if (n.object_type.empty()) return fieldError(i, "object_type", "is empty for a " + std::string(toString(n.kind)));
    } else if (n.pile_cardinality < 0) {
      return fieldError(i, "pile_cardinality", "is negative");
    }
  }
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    const EceEdge& edge = graph.edges[e];
    for (const auto& [name, idx] : {std::pair{"from", edge.from}, std::pair{"to", edge.to}}) {
      if (idx >= graph.nodes.size()) {
        std::ostringstream os;
        os << "edges[" << e << "]." << name << " = " << idx << " refers to a missing node (graph has "
           << graph.nodes.size() << " nodes)";
        return os.str();
      }
    }
    if (edge.from == edge.to) {
      std::ostringstream os;
      os << "edges[" << e << "] is a self-loop on node " << edge.from << " (Eq. 6.2 requires i != j)";
      return os.str();
    }
  }
  // Eq. 6.2 defines a set of edges: a repeated (from, to) says nothing new, and a hostile
  // sender could multiply the search's work with copies.
  std::unordered_map<std::uint64_t, std::size_t> first;
  first.reserve(graph.edges.size());
  for (std::size_t e = 0; e < graph.edges.size(); ++e) {
    const EceEdge& edge = graph.edges[e];
    const std::uint64_t key = (static_cast<std::uint64_t>(edge.from) << 32) | edge.to;
    const auto [it, inserted] = first.emplace(key, e);
    if (!inserted) {
      std::ostringstream os;
      os << "edges[" << e << "] duplicates edges[" << it->second << "] (" << graph.nodes[edge.from].id << " -> "
         << graph.nodes[edge.to].id << ")";
      return os.str();
    }
  }
  return {};
}

}  // namespace

Status validate(const EceGraph& graph) {
  const std::string p = problemOf(graph);
  return p.empty() ? Status::ok() : Status::fail(p);
}

}  // namespace ece
