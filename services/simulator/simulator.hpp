#pragma once
// The simulated robot cell: a URDF arm with a hand (position-controlled, rigid, with motion
// noise), the wrist force/torque sensor and contact events of the contact model, the scene
// with its piles, and the pile outcome model. No DDS: main.cpp streams commands in and
// publishes what step() reports; tests call step(dt) without real time.
//
//   auto sim = Simulator::create(setup, SimScene::create(spec).value(), config).value();
//   Status s = sim->command(cmd);          // rejected with the reason (field named)
//   StepOutput out = sim->step(0.01);      // one control cycle
//   sim->q(), sim->wrench(), sim->contacts(), sim->held() ...
#include "common/core/result.hpp"
#include "common/robot/named_contact.hpp"
#include "common/robot/robot_setup.hpp"
#include "services/simulator/contact_model.hpp"
#include "services/simulator/pile_model.hpp"
#include "services/simulator/sim_scene.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <set>
#include <string>
#include <vector>

namespace ece::simulator {

enum class CommandType { kJointPosition, kJointVelocity, kCartesianPose, kHand, kStop };
const char* toString(CommandType t);

// A RobotCommand as it came off the wire, unvalidated (Simulator::command validates).
struct Command {
  CommandType type = CommandType::kStop;
  std::uint64_t sequence = 0;
  std::string frame_id;  // the header's; CMD_CARTESIAN_POSE needs "" or "world"
  std::vector<std::string> joint_names;
  std::vector<double> positions;
  std::vector<double> velocities;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector4d orientation_xyzw = Eigen::Vector4d(0, 0, 0, 1);
  double max_force = 0;  // [N], 0 = no guard
};

struct FaultSpec {
  enum class Kind { kForceSpike, kPhantomContact, kGraspCount };
  Kind kind = Kind::kForceSpike;
  std::string name;
  double at_s = -1;                                    // seconds after the first command (< 0: not time-triggered)
  bool on_contact = false;                             // force spike: starts when a contact is first made
  double duration_s = 0.05;                            // how long it lasts
  Eigen::Vector3d force_T = Eigen::Vector3d::Zero();   // force spike, added in the TCP frame [N]
  Eigen::Vector3d torque_T = Eigen::Vector3d::Zero();  // [N m]
  std::string link, surface;                           // phantom contact
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
  int grasp = 1;  // grasp count: the n-th closing of the hand in a pile (1-based) ...
  int count = 2;  // ... holds this many (at most the pile's), in place of the pile model's draw
};
// The `faults:` list (config or --faults FILE); errors name the entry and key.
Result<std::vector<FaultSpec>> parseFaults(const YAML::Node& list, const std::string& where = "faults");

struct SimulatorConfig {
  // Arm: URDF velocity limits x velocity_scale; default_joint_velocity where the URDF has none.
  double velocity_scale = 1.0;
  double default_joint_velocity = 1.0;
  std::map<std::string, double> joint_velocity_limits;  // overrides per joint
  std::map<std::string, double> initial_positions;      // others: 0 clamped into the limits
  double max_tcp_speed_m_s = 0.25;
  double max_tcp_angular_speed_rad_s = 1.0;
  double ik_damping = 0.05;
  double command_timeout_s = 0.5;
  double position_tolerance_m = 5e-4;  // a Cartesian target counts as reached within these
  double orientation_tolerance_rad = 5e-3;
  // Motion noise: each executed joint increment dq gets N(0, relative |dq| + absolute) added.
  double noise_relative = 0.02;
  double noise_absolute = 0.0;
  double wrench_noise_n = 0.0;  // sensor noise, N(0, sigma) per force component (torque: x 0.1 m)
  std::uint64_t seed = 1;
  // Hand: closure 0 (open) .. 1 (closed) drives hand_joints linearly from open to closed.
  std::vector<std::string> hand_joints;        // empty: the active joints below the TCP link
  std::vector<double> hand_open, hand_closed;  // empty: upper / lower joint limits
  double hand_speed_per_s = 1.0;
  double grasp_closure = 0.6;    // closing past it draws the pile outcome
  double release_closure = 0.3;  // opening below it releases what the hand holds
  // Contact model (contact_model.hpp); links: empty = the TCP link and the links below it.
  ContactParams contact;
  std::vector<std::string> contact_links;
  // Pile outcomes (pile_model.hpp).
  PileOutcomeParams pile;
  EndEffector end_effector = EndEffector::kRboHand2;
  double capture_radius_m = 0.07;    // objects this close to the TCP are in the hand's reach
  double support_distance_m = 0.08;  // walls this close to the TCP support the pile
  std::vector<FaultSpec> faults;
};
// Reads every key the domain knows from the service config (all optional) and rejects
// unknown ones under `arm`, `hand`, `contact`, `pile_model`, `noise`.
Result<SimulatorConfig> parseSimulatorConfig(const YAML::Node& root);


struct ContactEventOut {
  bool made = false;
  robot::NamedContacts contacts;  // after the event
  Wrench6 wrench;                         // measured at the event, TCP frame
};

struct HealthOut {
  bool error = false;  // else a warning / information
  std::string source, message;
};

struct Held {
  std::optional<ObjectType> type;
  int count = 0;
};

struct StepOutput {
  std::vector<ContactEventOut> contact_events;
  bool held_changed = false;
  bool scene_changed = false;
  std::vector<HealthOut> health;
};

class Simulator {
 public:
  static Result<std::unique_ptr<Simulator>> create(robot::RobotSetup setup, SimScene scene, SimulatorConfig config);

  // Validates and applies a command; the error names the field ("positions[1] = nan is not finite").
  Status command(const Command& c);
  StepOutput step(double dt);

  double time() const { return t_; }
  const robot::RobotSetup& setup() const { return setup_; }
  std::vector<std::string> jointNames() const { return setup_.model.jointNames(); }
  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qd() const { return qd_; }
  const Eigen::VectorXd& velocityLimits() const { return vmax_; }
  Eigen::Isometry3d tcpPose() const { return setup_.tcpPose(q_); }
  double closure() const { return closure_; }
  const Wrench6& wrench() const { return wrench_; }  // measured: contact + faults + noise
  const robot::NamedContacts& contacts() const { return reported_; }
  const std::vector<SimContact>& physicalContacts() const { return contacts_; }
  const Held& held() const { return held_; }
  int delivered() const { return delivered_; }
  const SimScene& scene() const { return scene_; }
  bool moving() const;
  bool guardHolding() const { return guard_holding_; }
  const std::vector<int>& handLinks() const { return hand_links_; }
  std::size_t faultCount() const { return faults_.size(); }
  // Tests: put the arm somewhere (targets follow, contacts are recomputed at the next step).
  void teleport(const Eigen::VectorXd& q);

 private:
  Simulator(robot::RobotSetup setup, SimScene scene, SimulatorConfig config);
  enum class ArmMode { kHold, kJoint, kVelocity, kCartesian };
  Eigen::VectorXd armIncrement(double dt) const;
  void setHandJoints(Eigen::VectorXd* q, double closure) const;
  Wrench6 measure(const std::vector<SimContact>& contacts, const Eigen::Isometry3d& X_WT);
  void graspOrRelease(double previous_closure, StepOutput* out);
  std::vector<Eigen::Isometry3d> linkPoses(const Eigen::VectorXd& q) const;
  void hold();

  robot::RobotSetup setup_;
  SimScene scene_;
  SimulatorConfig config_;
  PileOutcomeModel pile_model_;
  std::unique_ptr<ContactModel> contact_model_;
  std::vector<int> hand_links_, hand_dofs_;
  Eigen::VectorXd hand_open_, hand_closed_;  // per hand dof
  Eigen::VectorXd vmax_;
  std::mt19937_64 rng_;          // motion and wrench noise: one draw per control cycle
  // The pile draws, one per grasp, in a stream of their own: the number of control cycles
  // before a grasp depends on timing, and would otherwise change what the same seed holds.
  std::mt19937_64 outcome_rng_;

  double t_ = 0;
  Eigen::VectorXd q_, qd_;
  ArmMode mode_ = ArmMode::kHold;
  Eigen::VectorXd q_target_, v_target_;
  Eigen::Isometry3d X_target_ = Eigen::Isometry3d::Identity();
  double max_force_ = 0;
  double closure_ = 0, closure_target_ = 0;
  double last_command_t_ = 0;
  bool watchdog_fired_ = false;
  bool guard_holding_ = false;
  std::optional<double> first_command_t_;

  std::vector<SimContact> contacts_;
  std::set<std::pair<int, int>> contact_pairs_;
  std::vector<Eigen::Isometry3d> X_WL_prev_;
  robot::NamedContacts reported_;
  Wrench6 contact_wrench_, wrench_;
  bool any_contact_made_ = false;

  struct ActiveFault {
    FaultSpec spec;
    double start = -1;  // < 0: not started
    bool done = false;
  };
  std::vector<ActiveFault> faults_;
  int grasps_ = 0;  // closings of the hand in a pile so far

  std::vector<render::Object> held_objects_;
  Held held_;
  int delivered_ = 0;
};

}  // namespace ece::simulator
