#pragma once
// Contact sensor models (thesis Sec. 4.1) and the one branch rule of a policy: what the
// sensors report for a contact set, when two reports are the same observation, and which
// policy edge an observation selects. The planners partition beliefs with it, the
// Monte-Carlo validator and the contingency executor follow policies with it.
//
//   SensorModel s{SensorKind::kTactile, {{"fingertip_left", "left"}, {"finger_left", "left"}}};
//   Observation o = observe(s, contacts);             // the patches in contact
//   int e = selectBranch(s, {o_edge0, o_edge1}, o);   // index of the matching edge, -1: none
//
// - contact_state: the set of (patch, surface) pairs -- what the conformant planners and the
//   executor compared before sensor models existed; needs a world model's surface names.
//   Here a patch is a body that senses as one (a hand with its fingers, through a wrist
//   force-torque sensor or joint torques): the planners' contact states are per patch too
//   (robot::CollisionChecker's bodies). Without patches every sensing link is its own.
// - tactile: binary contact per patch; the observation is the set of patches in contact.
//   A patch is a named group of sensing links; a link not assigned to one is its own patch.
// - force: each patch in contact with its contact normal; two observations are the same when
//   they have the same patches and, patch by patch, normals within normal_tolerance_deg
//   (thesis: 15 degrees).
// Sensing is uncertainty-free for planning (the thesis' assumption); an observation no edge
// expects is what an executor must report ("unexpected observation").
#include "common/core/result.hpp"
#include "common/robot/named_contact.hpp"

#include <Eigen/Core>

#include <map>
#include <string>
#include <vector>

namespace ece::policy {

enum class SensorKind { kContactState, kTactile, kForce };
const char* toString(SensorKind k);  // "contact_state", "tactile", "force"
bool sensorKindFromString(const std::string& s, SensorKind* out);

struct SensorModel {
  SensorKind kind = SensorKind::kContactState;
  std::map<std::string, std::string> patches;  // sensing link -> patch name
  double normal_tolerance_deg = 15.0;          // force model
  const std::string& patchOf(const std::string& link) const;
  // Names non-empty, the tolerance in (0, 180). The error names
  // the entry ("sensing.normal_tolerance_deg = 200 must be in (0, 180)").
  Status check() const;
  // check(), and every patch link is one of `sensing_links`
  // ("sensing.patches.palm: 'palm' is not a sensing link (sensing links: ...)").
  Status check(const std::vector<std::string>& sensing_links) const;
};

// One sensed contact: the patch, the surface (contact_state only, else empty) and the
// outward normal (force only, else zero). Sorted by (patch, surface); a tactile patch
// touching two surfaces is one entry.
struct Sensed {
  std::string patch;
  std::string surface;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};
using Observation = std::vector<Sensed>;

Observation observe(const SensorModel& s, const robot::NamedContacts& contacts);
bool sameObservation(const SensorModel& s, const Observation& a, const Observation& b);
// The first of `expected` that `observed` matches, -1 when none does.
int selectBranch(const SensorModel& s, const std::vector<Observation>& expected, const Observation& observed);
// "no contact", "{left, right}", "{rod (0, 0, 1)}", "{finger/floor/+z}".
std::string describe(const Observation& o);

// Belief partitioning (Sec. 4.2.3, line 6): groups items by observation. Leader clustering:
// an item joins the first group whose first item it matches (the 15-degree rule is not
// transitive, so a group is defined by its first member). Returns the groups as indices
// into `observations`, in order of their first member.
std::vector<std::vector<int>> partitionByObservation(const SensorModel& s, const std::vector<Observation>& observations);

}  // namespace ece::policy
