#pragma once
// The task manager's configuration (config/task_manager.yaml): how it asks for grasps, how
// long each state may take, how many attempts an order gets, and where the drop-off places
// are. Every key is optional; the defaults run the embedded demo's bin (common/render/scenes
// default_bin.yaml: the bin at the world origin). README.md "Configuration" lists them.

#include "common/core/result.hpp"
#include "services/task_manager/drop_off.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ece::task {

struct GraspSettings {
  std::string end_effector = "rbo_hand2";
  std::string mode = "best";  // best | random | sample
  double min_probability = 0.0;
  bool check_motion = false;
  double alpha_deg = 0.0;
  double beta_deg = 0.0;
  std::uint64_t seed = 0;  // random / sample modes: seed + attempt number
};

// Seconds; each bounds one state (README "States").
struct Timeouts {
  double detect_s = 10.0;      // for a graph newer than the last scene change
  double plan_s = 15.0;        // for the grasp planner's reply
  double execute_s = 90.0;     // for the executor's reply to a grasp
  double drop_off_s = 60.0;    // for the executor's reply to a drop-off
  double held_s = 3.0;         // for ece/held_objects to settle after a motion
  double held_settle_s = 0.5;  // unchanged this long = settled
  double order_s = 0.0;        // the whole order; 0 = no limit
};

enum class Freshness { kStamp, kReceipt };

struct TaskConfig {
  GraspSettings grasp;
  Timeouts timeouts;
  int max_attempts = 20;                // grasp executions per order
  int max_plan_failures = 10;           // planner failures in a row end the order
  double execute_time_limit_s = 0.0;    // ExecuteRequest.time_limit_s (0: the executor's default)
  bool safety_stop_fails_order = true;  // Sec. 7.2.3: a safety switch sends the system to idle
  // A graph counts as a new look at the scene when its stamp (or our receipt of it) is
  // later than the end of our last execution plus scene_settle_s (objects still rolling).
  Freshness fresh_by = Freshness::kStamp;
  double scene_settle_s = 0.5;
  double poll_s = 0.02;              // how often waits look at their source
  std::string source = "bin";        // the only source an order may name ("" = this)
  std::string destination = "tote";  // the only destination ("" = this)
  std::size_t max_order_id_chars = 128;
  DropOffParams drop_off;
  DropOffPlace tote{"tote", Eigen::Matrix4d::Identity()};
  DropOffPlace bin{"bin", Eigen::Matrix4d::Identity()};

  TaskConfig();  // the default poses (fingers down above the simulator's bin and tote)
};

// Every key parseTaskConfig() reads (dotted), for the service runner's unknown-key check.
const std::vector<std::string>& taskConfigKeys();

// The YAML document (a map; null = all defaults). Errors name the file and key
// ("task_manager.yaml: timeouts.plan_s must be > 0").
Result<TaskConfig> parseTaskConfig(const YAML::Node& root, const std::string& source = "<config>");
// The first out-of-range value, by its key.
Status validate(const TaskConfig& config);

}  // namespace ece::task
