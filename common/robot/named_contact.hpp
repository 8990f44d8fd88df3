#pragma once
// A contact as processes exchange it (ContactEvent, ExecutionEvent, the executor's policy
// observations): by robot link and environment surface *name*. robot::Contact
// (collision.hpp) is the same contact by indices into one model and one environment.
// Wire form: common/convert/planning.hpp.
#include <Eigen/Core>

#include <string>
#include <tuple>
#include <vector>

namespace ece::robot {

struct NamedContact {
  std::string robot_link;
  std::string surface;
  Eigen::Vector3d normal_W = Eigen::Vector3d::Zero();  // outward, world frame: carried, not compared
  // By (robot_link, surface): the normal is the surface's.
  bool operator<(const NamedContact& o) const { return std::tie(robot_link, surface) < std::tie(o.robot_link, o.surface); }
};

using NamedContacts = std::vector<NamedContact>;

}  // namespace ece::robot
