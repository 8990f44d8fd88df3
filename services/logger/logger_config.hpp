#pragma once
// The logger's configuration (config/logger.yaml). Every key is optional; README.md
// "Configuration" lists them with their defaults and bounds.
#include "common/core/result.hpp"
#include "services/logger/recorder.hpp"

#include <yaml-cpp/yaml.h>
#include <Eigen/Geometry>

#include <map>
#include <string>
#include <vector>

namespace ece::logger {

struct LoggerConfig {
  std::string output_dir = ".";  // relative: to the current directory
  std::string prefix = "ece";
  std::string compression = "zstd";  // zstd | lz4 | none
  double chunk_mb = 1.0;             // MiB (2^20 bytes) of uncompressed records per chunk
  double flush_interval_s = 1.0;
  double rotate_mb = 0.0;           // 0: off
  double rotate_s = 0.0;            // 0: off
  std::vector<std::string> topics;  // empty: every topic (registry and discovered)
  double discover_s = 1.0;          // 0: no discovery, registry topics only
  double stop_drain_s = 5.0;        // at a stop, go on recording this long at most while behind
  bool views = true;                // the foxglove/* view channels (views.hpp), in the file and live
  // X_W<frame> of sensor frames (yaml::pose), for the views' foxglove/tf.
  std::map<std::string, Eigen::Isometry3d> frames;
  // The `robot:` section (common/robot/robot_setup.hpp) is read by the service, which knows
  // the file's folder; its presence is all the parser checks.
  bool has_robot = false;
  int live_port = 8765;  // Foxglove WebSocket live view; 0: off
  // Loopback by default: the live view serves every topic without authentication, so it is
  // opened to the network (0.0.0.0) only when asked.
  std::string live_host = "127.0.0.1";
  double live_queue_mb = 64;  // per client: messages past this are dropped for that client
};

// Every key parseLoggerConfig() reads, for the service runner's unknown-key check.
const std::vector<std::string>& loggerConfigKeys();

// The YAML document (a map; null = all defaults). Errors name the source and the key
// ("logger.yaml: chunk_mb must be > 0 and <= 1024, got -1").
Result<LoggerConfig> parseLoggerConfig(const YAML::Node& root, const std::string& source = "<config>");
// The first bad value, by its key.
Status validate(const LoggerConfig& config);
// Whether a topic is recorded under config.topics.
bool wanted(const LoggerConfig& config, const std::string& topic);

RecorderOptions toRecorderOptions(const LoggerConfig& config);

}  // namespace ece::logger
