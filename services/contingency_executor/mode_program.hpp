#pragma once
// What one control mode makes the robot do: the mode's controllers, read by their `role`
// (services/grasp_planner/README.md "Controllers"), turned into set-points.
//
//   auto program = ModeProgram::compile(mode, arm, options);     // once per request
//   program->begin(X_W_EE, q_arm, now_s);                         // at mode entry
//   for (const RobotCommand& c : program->commands(now_s, wrench_EE)) robot.send(c);  // every cycle
//
// Roles: cartesian_move, guarded_move, wrist_rotation (TCP pose interpolation), slide
// (ForceHTransformController: move along a displacement, correct the press force), joint_move,
// hold (joint positions), hand_open / hand_close (CMD_HAND). A mode has at most one arm
// controller and one hand controller; without an arm controller the arm holds the joint
// configuration of mode entry. The safe mode (HaControlMode::is_safe) is CMD_STOP whatever
// its controllers are.

#include "common/core/result.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"
#include "services/contingency_executor/robot_interface.hpp"

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace ece::executor {

// The joints that move the TCP (the active joints on the URDF path from the root to the
// tcp link, in model order): the joint space of the automaton's joint sensors and joint
// controllers. Other active joints (a hand's fingers) are driven by CMD_HAND.
struct ArmJoints {
  std::vector<int> dofs;  // indices into the model's q
  std::vector<std::string> names;
  int size() const { return static_cast<int>(dofs.size()); }
  Eigen::VectorXd select(const Eigen::VectorXd& q_model) const;
};

struct ModeOptions {
  double guard_force_n = 0.0;        // max_force of guarded_move and wrist_rotation commands; 0 = none
  double slide_guard_force_n = 0.0;  // max_force of slide commands; 0 = none
};

class ModeProgram {
 public:
  // Errors name the mode and the controller (unknown or missing role, two arm or two hand
  // controllers, a parameter missing or of the wrong shape, a frame we cannot act in).
  static Result<ModeProgram> compile(const HaControlMode& mode, const ArmJoints& arm, const ModeOptions& options);

  // Mode entry: relative goals are resolved against the entry pose and configuration.
  // Fails when a motion cannot be timed (a component that must move has speed 0).
  Status begin(const Eigen::Isometry3d& X_W_EE, const Eigen::VectorXd& q_arm, double now_s);

  // This cycle's set-points (the arm's, then the hand's). wrench_EE is the latest
  // measurement (slides correct their press force with it).
  std::vector<RobotCommand> commands(double now_s, const Vector6d& wrench_EE);

  bool isSafe() const { return safe_; }
  const std::string& modeName() const { return mode_; }
  // The arm controller's name and role, "" / "hold" when the mode has none.
  const std::string& armController() const { return arm_controller_; }

 private:
  struct Hold {};
  struct Cartesian {
    Eigen::Isometry3d goal = Eigen::Isometry3d::Identity();
    bool relative = false;
    bool relative_to_world = false;  // reference_frame="world": X_goal = G X_entry
    double v_linear = 0.0, v_angular = 0.0;
    bool cubic = true;
    double max_force_n = 0.0;
    Eigen::Isometry3d X0 = Eigen::Isometry3d::Identity(), X1 = Eigen::Isometry3d::Identity();
    double duration_s = 0.0;
  };
  struct Slide {
    Eigen::Vector3d velocity_EE = Eigen::Vector3d::Zero();  // displacement per second
    double distance_m = 0.0;
    Eigen::Vector3d press_EE = Eigen::Vector3d::Zero();  // unit
    double min_force_n = 0.0, max_force_n = 0.0;
    Eigen::Vector3d gradient_EE = Eigen::Vector3d::Zero();  // correction per second
    double guard_force_n = 0.0;
    Eigen::Isometry3d X0 = Eigen::Isometry3d::Identity();
    Eigen::Vector3d offset_EE = Eigen::Vector3d::Zero();  // accumulated press correction
    double last_s = 0.0;
  };
  struct Joint {
    Eigen::VectorXd goal;
    bool relative = false;
    Eigen::VectorXd v_max;
    bool cubic = true;
    Eigen::VectorXd q0, q1;
    double duration_s = 0.0;
  };

  std::string mode_;
  bool safe_ = false;
  const ArmJoints* arm_ = nullptr;
  std::string arm_controller_;
  std::variant<Hold, Cartesian, Slide, Joint> motion_;
  std::optional<double> hand_closure_;
  double entry_s_ = 0.0;
  Eigen::VectorXd q_entry_;
};

// Interpolation progress in [0, 1] at t of duration T: linear, or cubic (3 tau^2 - 2 tau^3,
// the Soma interpolators' default, whose peak speed is 1.5 times the linear one).
double interpolationProgress(double t, double duration_s, bool cubic);

}  // namespace ece::executor
