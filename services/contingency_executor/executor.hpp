#pragma once
// The contingency executor (thesis Sec. 7.2.4, the hybrid automaton manager): runs an
// optional approach Policy, then a HybridAutomaton, on a RobotInterface, one control cycle
// per step(). Switches are evaluated by common/hybrid_automaton's HaModeMonitor, the one
// piece of code that says what a jump condition means.
//
//   Executor exec(setup, config, robot);
//   exec.setEventSink([](const ExecutionEventRecord& e) { publish(e); });
//   if (Status s = exec.start(plan, now); !s) refuse(s.error());
//   while (exec.running()) { wait_for_next_cycle(); exec.step(now()); }
//   RunResult r = *exec.result();
//
// Every run ends with exactly one EXEC_SUCCEEDED or EXEC_FAILED event; failures that stop
// the robot send CMD_STOP in the cycle that detects them.

#include "common/core/result.hpp"
#include "common/hybrid_automaton/evaluator.hpp"
#include "common/hybrid_automaton/hybrid_automaton.hpp"
#include "common/robot/robot_setup.hpp"
#include "common/policy/policy.hpp"
#include "services/contingency_executor/mode_program.hpp"
#include "services/contingency_executor/robot_interface.hpp"

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ece::executor {

struct ExecutorConfig {
  double control_rate_hz = 100.0;
  // No joint state or no wrench received for this long: CMD_STOP and fail.
  double sensor_timeout_s = 0.2;
  double default_time_limit_s = 60.0;  // a request's time_limit_s = 0
  double max_time_limit_s = 600.0;     // longer requests are clamped to it
  double guard_force_n = 0.0;          // RobotCommand.max_force of guarded moves, wrist rotations, slides (at least); 0 = none
  // Approach policies: joint speed of the interpolated set-points, how close "reached" is,
  // how long past the nominal duration the robot may take, and how long it rests at the
  // target before the contact state is observed (contact events are asynchronous).
  double policy_joint_speed_rad_s = 0.5;
  double policy_tolerance_rad = 0.01;
  double policy_settle_time_s = 2.0;
  double policy_observation_delay_s = 0.1;
};
// Ok, or the first bad key ("sensor_timeout_s = -1 must be > 0").
Status validate(const ExecutorConfig& config);

// What ends a guarded action of an approach policy: a change of the contact state as its
// planner saw it -- per patch under contact_state (a patch is one body there,
// robot::CollisionChecker's bodies), per (link, surface) under tactile and force, whose
// planners keep per-link contact states.
bool contactChanged(const policy::SensorModel& sensing, const ContactSet& now, const ContactSet& start);

struct ApproachEdge {
  int from = -1;
  int to = -1;
  policy::ActionType action = policy::ActionType::kConnect;
  Eigen::VectorXd target;  // joint_names order
  ContactSet expected;     // the observation that leads to `to` (compared under ApproachPolicy::sensing)
  double probability = 1.0;
};

// A motion Policy (chains today, DAGs later) in joint space; empty = no approach.
struct ApproachPolicy {
  std::vector<std::string> joint_names;
  int root = 0;
  int node_count = 0;
  // Per node (node_count entries; missing ones are neither): a goal, or a contingency the
  // planner left unsolved (the run fails there). Every other node needs an action.
  std::vector<policy::GraphNode> nodes;
  policy::SensorModel sensing;  // how an observation selects the edge to follow
  std::vector<ApproachEdge> edges;
  bool empty() const { return node_count == 0; }
  std::vector<int> outgoing(int node) const;  // edge indices
};

struct ExecutionPlan {
  std::string plan_id;
  HybridAutomaton automaton;
  ApproachPolicy approach;
  double time_limit_s = 0.0;  // 0: the configured default
};

struct RunResult {
  bool success = false;
  std::string final_mode;
  std::string error;
  std::vector<std::string> modes;  // visited, in order ("approach:node_<i>" for policy nodes)
  double duration_s = 0.0;
};

struct ExecutionEventRecord {
  enum class Type { kStarted, kModeSwitched, kSafetyStop, kSucceeded, kFailed };
  Type type = Type::kStarted;
  std::string mode;         // current mode after the event
  std::string switch_name;  // the switch (or policy edge) taken, if any
  ContactSet contacts;      // observed
  std::string detail;
  int policy_node = -1;  // >= 0 while the approach policy runs: the node now current
};

// The joints that move the TCP (see ArmJoints).
ArmJoints armJoints(const robot::RobotSetup& setup);

class Executor {
 public:
  using EventSink = std::function<void(const ExecutionEventRecord&)>;

  // `setup` and `robot` must outlive the executor; config must pass validate().
  Executor(const robot::RobotSetup& setup, ExecutorConfig config, RobotInterface& robot);

  void setEventSink(EventSink sink) { sink_ = std::move(sink); }

  // What can be checked before the robot moves: the automaton (ece::validate), every mode's
  // controllers (ModeProgram::compile), every switch condition against the arm's joint count
  // (evaluated once by HaModeMonitor on neutral readings, so a shape the evaluator cannot use
  // is refused now, not mid-motion), the policy against the URDF, the time limit.
  Status check(const ExecutionPlan& plan) const;
  // The robot-side guards of `mode`'s commands (guard_force_n; a slide's above its force switch).
  ModeOptions modeOptions(const HybridAutomaton& ha, const std::string& mode) const;

  // check(), then the run begins with this cycle (readings must be fresh). Fails without
  // touching the robot when a run is active or the plan is refused.
  Status start(ExecutionPlan plan, double now_s);

  // One control cycle.
  void step(double now_s);

  // CMD_STOP and fail the active run with `why` (shutdown, a dead command path).
  void abort(const std::string& why, double now_s);

  bool running() const { return phase_ != Phase::kIdle && phase_ != Phase::kDone; }
  const std::optional<RunResult>& result() const { return result_; }
  const std::string& currentMode() const { return mode_name_; }
  const std::string& planId() const { return plan_.plan_id; }
  const ArmJoints& arm() const { return arm_; }
  const ExecutorConfig& config() const { return config_; }

 private:
  enum class Phase { kIdle, kPolicyMove, kPolicyObserve, kAutomaton, kRest, kDone };

  Status checkPolicy(const ApproachPolicy& policy) const;
  HaReadings haReadings(const RobotReadings& r, double now_s) const;
  void emit(ExecutionEventRecord::Type type, const std::string& switch_name, const std::string& detail);
  void finish(bool success, const std::string& error, double now_s, bool stop);
  Status enterMode(const std::string& name, const HaReadings& at_entry, const RobotReadings& r, double now_s);
  void startPolicyNode(int node, const RobotReadings& r, double now_s);
  void stepPolicy(const RobotReadings& r, double now_s);
  void startAutomaton(const RobotReadings& r, double now_s);
  void stepAutomaton(const RobotReadings& r, double now_s);
  void send(const std::vector<RobotCommand>& commands);

  const robot::RobotSetup& setup_;
  ExecutorConfig config_;
  RobotInterface& robot_;
  ArmJoints arm_;
  EventSink sink_;

  Phase phase_ = Phase::kIdle;
  ExecutionPlan plan_;
  std::map<std::string, ModeProgram> programs_;
  std::vector<std::string> extra_frames_;  // link frames the automaton's sensors name
  double start_s_ = 0.0;
  double time_limit_s_ = 0.0;
  std::string mode_name_;
  std::optional<HaModeMonitor> monitor_;
  ModeProgram* program_ = nullptr;
  std::optional<RunResult> result_;
  std::vector<std::string> modes_;  // visited so far
  ContactSet contacts_;

  // Approach policy state.
  int policy_node_ = -1;
  std::vector<int> policy_dofs_;
  Eigen::VectorXd policy_q0_, policy_target_;
  double policy_edge_start_s_ = 0.0, policy_duration_s_ = 0.0, policy_observe_at_s_ = 0.0;
  ContactSet policy_start_contacts_;
};

}  // namespace ece::executor
