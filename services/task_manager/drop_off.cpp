// The drop-off automata (drop_off.hpp). Controllers, conditions, safety switches and the
// safe mode come from the shared Soma writer (common/hybrid_automaton/soma_conventions.hpp),
// the grasp planner's too, so an executor that runs a grasp plan runs these, and a Soma HA
// manager reads both the same way.
#include "services/task_manager/drop_off.hpp"

#include <Eigen/LU>

#include <cmath>
#include <utility>

namespace ece::task {

Status validate(const DropOffParams& p) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!std::isfinite(p.raise_m) || p.raise_m < 0.0) return Status::fail("drop_off.raise_m must be >= 0");
  if (!positive(p.move_speed_m_s)) return Status::fail("drop_off.move_speed_m_s must be > 0");
  if (!positive(p.hand_open_time_s)) return Status::fail("drop_off.hand_open_time_s must be > 0");
  if (!positive(p.home_tolerance_rad)) return Status::fail("drop_off.home_tolerance_rad must be > 0");
  if (Status s = soma::validate(p.hardware, soma::KeyPaths::under("hardware")); !s) return s;
  const std::size_t joints = p.hardware.safety.max_joint_speed_rad_s.size();
  if (!p.home_joint_config_rad.empty() && p.home_joint_config_rad.size() != joints) {
    return Status::fail("drop_off.home_joint_config_rad has " + std::to_string(p.home_joint_config_rad.size()) +
                        " values, the arm " + std::to_string(joints) + " joints (hardware.safety.max_joint_speed_rad_s)");
  }
  for (double v : p.home_joint_config_rad)
    if (!std::isfinite(v)) return Status::fail("drop_off.home_joint_config_rad must be finite");
  return Status::ok();
}

Status validate(const DropOffPlace& place) {
  const std::string key = "drop_off." + place.name;
  if (place.name.empty()) return Status::fail("drop-off place name is empty");
  if (!place.X_W_EE.allFinite()) return Status::fail(key + " pose is not finite");
  const Eigen::Matrix3d R = place.X_W_EE.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-6) || R.determinant() < 0.0) {
    return Status::fail(key + " pose: the rotation is not a rotation");
  }
  if (!place.X_W_EE.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1))) {
    return Status::fail(key + " pose: the last row is not [0, 0, 0, 1]");
  }
  return Status::ok();
}

namespace {

// raise, then home: the way out of the bin that both automata start with. `next` follows.
void addRaiseAndHome(const DropOffParams& params, const soma::Writer& w, const std::string& next,
                     std::vector<soma::Step>* steps) {
  const soma::ControllerTypes& types = params.hardware.controllers;
  const bool home = !params.home_joint_config_rad.empty();
  if (params.raise_m > 0.0) {
    // Straight up out of the bin: a relative Cartesian move (role cartesian_move, not
    // guarded_move): it leaves whatever the hand still touches, and a robot-side guard would
    // hold it while that contact's friction grows with the first step.
    const HaController up =
        w.relativeMove("raise_hand", types.cartesian_move, Eigen::Vector3d(0, 0, params.raise_m), params.move_speed_m_s);
    // Or after three times its nominal duration: at the edge of the arm's reach (a grasp by
    // the far wall, already lifted) the last centimetres may not come, and the joint move
    // home starts from there.
    const std::string after = home ? "home" : next;
    steps->push_back({w.mode("raise", {up}),
                      {{"raised", after, w.converged(up)},
                       {"raise_timed_out", after, soma::Writer::elapsed(3.0 * params.raise_m / params.move_speed_m_s + 1.0)}}});
  }
  if (home) {
    const HaController go = w.jointMove("go_home", types.hold, params.home_joint_config_rad);
    steps->push_back({w.mode("home", {go}), {{"home_reached", next, w.atJoints(go, params.home_tolerance_rad)}}});
  }
}

}  // namespace

HybridAutomaton buildDropOffAutomaton(const DropOffParams& params, const DropOffPlace& place) {
  const soma::Writer w(params.hardware);
  const soma::ControllerTypes& types = params.hardware.controllers;
  HybridAutomaton ha;
  ha.name = "drop_off_" + place.name;

  std::vector<soma::Step> steps;
  const bool home = !params.home_joint_config_rad.empty();
  addRaiseAndHome(params, w, "move_above", &steps);
  const HaController move = w.cartesianMove("go_above_place", place.X_W_EE, params.move_speed_m_s);
  steps.push_back({w.mode("move_above", {move}), {{"above_reached", "open_hand", w.converged(move)}}});
  steps.push_back({w.mode("open_hand", {w.hand("open_hand", false, params.hand_open_time_s)}),
                   {{"hand_opened", home ? "return" : "finished", soma::Writer::elapsed(params.hand_open_time_s)}}});
  if (home) {
    const HaController back = w.jointMove("go_back_home", types.hold, params.home_joint_config_rad);
    steps.push_back({w.mode("return", {back}), {{"returned", "finished", w.atJoints(back, params.home_tolerance_rad)}}});
  }
  steps.push_back({w.mode("finished", {w.hold("hold_pose")}), {}});
  w.finish(ha, std::move(steps));
  return ha;
}

HybridAutomaton buildRetreatAutomaton(const DropOffParams& params) {
  const soma::Writer w(params.hardware);
  HybridAutomaton ha;
  ha.name = "retreat";
  std::vector<soma::Step> steps;
  addRaiseAndHome(params, w, "finished", &steps);
  steps.push_back({w.mode("finished", {w.hold("hold_pose")}), {}});
  w.finish(ha, std::move(steps));
  return ha;
}

}  // namespace ece::task
