#include "common/policy/observation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

namespace ece::policy {

const char* toString(SensorKind k) {
  switch (k) {
    case SensorKind::kContactState: return "contact_state";
    case SensorKind::kTactile: return "tactile";
    case SensorKind::kForce: return "force";
  }
  return "unknown";
}

bool sensorKindFromString(const std::string& s, SensorKind* out) {
  for (auto k : {SensorKind::kContactState, SensorKind::kTactile, SensorKind::kForce})
    if (s == toString(k)) {
      *out = k;
      return true;
    }
  return false;
}

const std::string& SensorModel::patchOf(const std::string& link) const {
  const auto it = patches.find(link);
  return it == patches.end() ? link : it->second;
}

Status SensorModel::check() const {
  if (!(normal_tolerance_deg > 0.0 && normal_tolerance_deg < 180.0))
    return Status::fail("sensing.normal_tolerance_deg = " + std::to_string(normal_tolerance_deg) +
                        " must be in (0, 180)");
  for (const auto& [link, patch] : patches)
    if (link.empty() || patch.empty()) return Status::fail("sensing.patches: a link or patch name is empty");
  return Status::ok();
}

Status SensorModel::check(const std::vector<std::string>& sensing_links) const {
  if (auto s = check(); !s) return s;
  for (const auto& [link, patch] : patches) {
    if (std::find(sensing_links.begin(), sensing_links.end(), link) == sensing_links.end()) {
      std::string list;
      for (const auto& l : sensing_links) list += (list.empty() ? "" : ", ") + l;
      return Status::fail("sensing.patches." + link + ": '" + link + "' is not a sensing link (sensing links: " +
                          (list.empty() ? "none" : list) + ")");
    }
  }
  return Status::ok();
}

Observation observe(const SensorModel& s, const robot::NamedContacts& contacts) {
  Observation o;
  for (const auto& c : contacts) {
    Sensed x;
    switch (s.kind) {
      case SensorKind::kContactState:
        x.patch = s.patchOf(c.robot_link);
        x.surface = c.surface;
        break;
      case SensorKind::kTactile: x.patch = s.patchOf(c.robot_link); break;
      case SensorKind::kForce:
        x.patch = s.patchOf(c.robot_link);
        x.normal = c.normal_W.norm() > 1e-12 ? c.normal_W.normalized() : c.normal_W;
        break;
    }
    o.push_back(std::move(x));
  }
  std::sort(o.begin(), o.end(), [](const Sensed& a, const Sensed& b) {
    return std::tie(a.patch, a.surface) < std::tie(b.patch, b.surface);
  });
  if (s.kind == SensorKind::kContactState) {
    // A patch is one body: two of its links on one surface are one contact.
    o.erase(std::unique(o.begin(), o.end(),
                        [](const Sensed& a, const Sensed& b) { return a.patch == b.patch && a.surface == b.surface; }),
            o.end());
  }
  if (s.kind == SensorKind::kTactile) {
    // Binary per patch: two links of one patch, or one link on two surfaces, is one contact.
    o.erase(std::unique(o.begin(), o.end(), [](const Sensed& a, const Sensed& b) { return a.patch == b.patch; }),
            o.end());
  }
  return o;
}

namespace {
bool normalsClose(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol_deg) {
  const double c = std::clamp(a.dot(b), -1.0, 1.0);
  return std::acos(c) <= tol_deg * M_PI / 180.0;
}
}  // namespace

bool sameObservation(const SensorModel& s, const Observation& a, const Observation& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a[i].patch != b[i].patch || a[i].surface != b[i].surface) return false;
  if (s.kind != SensorKind::kForce) return true;
  // Force: the same patches (checked above, sorted); within each patch the normals must pair
  // up within the tolerance. A patch rarely touches more than two surfaces, so a greedy
  // pairing in order is enough (each normal of `a` takes the first unused close one of `b`).
  std::vector<char> used(b.size(), 0);
  for (std::size_t i = 0; i < a.size(); ++i) {
    bool found = false;
    for (std::size_t j = 0; j < b.size() && !found; ++j) {
      if (used[j] || b[j].patch != a[i].patch) continue;
      if (normalsClose(a[i].normal, b[j].normal, s.normal_tolerance_deg)) used[j] = found = true;
    }
    if (!found) return false;
  }
  return true;
}

int selectBranch(const SensorModel& s, const std::vector<Observation>& expected, const Observation& observed) {
  for (std::size_t i = 0; i < expected.size(); ++i)
    if (sameObservation(s, expected[i], observed)) return static_cast<int>(i);
  return -1;
}

std::string describe(const Observation& o) {
  if (o.empty()) return "no contact";
  std::string out = "{";
  for (std::size_t i = 0; i < o.size(); ++i) {
    if (i) out += ", ";
    out += o[i].patch;
    if (!o[i].surface.empty()) out += "/" + o[i].surface;
    if (!o[i].normal.isZero()) {
      char buf[64];
      std::snprintf(buf, sizeof buf, " (%.2g, %.2g, %.2g)", o[i].normal.x(), o[i].normal.y(), o[i].normal.z());
      out += buf;
    }
  }
  return out + "}";
}

std::vector<std::vector<int>> partitionByObservation(const SensorModel& s,
                                                     const std::vector<Observation>& observations) {
  std::vector<std::vector<int>> groups;
  for (std::size_t i = 0; i < observations.size(); ++i) {
    bool placed = false;
    for (auto& g : groups)
      if (sameObservation(s, observations[static_cast<std::size_t>(g.front())], observations[i])) {
        g.push_back(static_cast<int>(i));
        placed = true;
        break;
      }
    if (!placed) groups.push_back({static_cast<int>(i)});
  }
  return groups;
}

}  // namespace ece::policy
