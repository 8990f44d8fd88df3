#include "services/logger/logger_config.hpp"

#include "common/core/yaml.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace ece::logger {

namespace {

constexpr double kMaxSeconds = 365.0 * 24 * 3600;  // deadlines in ns stay far from overflow
constexpr double kMaxChunkMb = 1024.0;             // the reader refuses chunks over 1 GiB
constexpr double kMaxRotateMb = 1024.0 * 1024.0;   // 1 TiB

std::string shown(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

Status inRange(const char* key, double v, double lo, bool lo_open, double hi) {
  const bool ok = std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi;
  if (ok) return Status::ok();
  return Status::fail(std::string(key) + " must be " + (lo_open ? "> " : ">= ") + shown(lo) + " and <= " + shown(hi) +
                      ", got " + shown(v));
}

}  // namespace

const std::vector<std::string>& loggerConfigKeys() {
  static const std::vector<std::string> keys = {
      "output_dir",    "prefix",        "compression", "chunk_mb",       "flush_interval_s", "rotate_mb",
      "rotate_s",      "topics",        "discover_s",  "views",          "frames",           "live_port",
      "live_host",     "live_queue_mb", "robot.urdf",  "robot.base_xyz", "robot.base_rpy",   "robot.tcp_link",
      "robot.tcp_xyz", "robot.tcp_rpy", "stop_drain_s"};
  return keys;
}

Result<LoggerConfig> parseLoggerConfig(const YAML::Node& root, const std::string& source) {
  LoggerConfig c;
  try {
    if (root && !root.IsNull()) {
      if (!root.IsMap()) yaml::fail("", "the document must be a map");
      std::vector<std::string> top_level{"robot"};  // robot.* are read from its section
      for (const std::string& k : loggerConfigKeys())
        if (k.find('.') == std::string::npos) top_level.push_back(k);
      yaml::onlyKeys(root, "", top_level);
      const std::string w;
      yaml::read(root, w, "output_dir", &c.output_dir);
      yaml::read(root, w, "prefix", &c.prefix);
      yaml::read(root, w, "compression", &c.compression);
      yaml::read(root, w, "chunk_mb", &c.chunk_mb);
      yaml::read(root, w, "flush_interval_s", &c.flush_interval_s);
      yaml::read(root, w, "rotate_mb", &c.rotate_mb);
      yaml::read(root, w, "rotate_s", &c.rotate_s);
      yaml::read(root, w, "discover_s", &c.discover_s);
      yaml::read(root, w, "stop_drain_s", &c.stop_drain_s);
      if (const YAML::Node t = root["topics"]; t && !t.IsNull()) c.topics = yaml::texts(t, "topics");
      yaml::read(root, w, "views", &c.views);
      for (const auto& kv : yaml::section(root, w, "frames")) {
        const std::string name = yaml::text(kv.first, "frames");
        c.frames[name] = yaml::pose(kv.second, "frames." + name);
      }
      c.has_robot = root["robot"] && !root["robot"].IsNull();
      yaml::read(root, w, "live_port", &c.live_port);
      yaml::read(root, w, "live_host", &c.live_host);
      yaml::read(root, w, "live_queue_mb", &c.live_queue_mb);
    }
  } catch (const ece::Error& e) {
    return Result<LoggerConfig>::fail(source + ": " + e.what());
  } catch (const YAML::Exception& e) {
    return Result<LoggerConfig>::fail(source + ": " + e.what());
  }
  if (Status ok = validate(c); !ok) return Result<LoggerConfig>::fail(source + ": " + ok.error());
  return Result<LoggerConfig>::ok(std::move(c));
}

Status validate(const LoggerConfig& c) {
  if (c.output_dir.empty()) return Status::fail("output_dir must not be empty (\".\" is the current directory)");
  if (c.prefix.empty()) return Status::fail("prefix must not be empty");
  if (c.prefix.find('/') != std::string::npos || c.prefix.find('\0') != std::string::npos) {
    return Status::fail("prefix must be a file name without '/', got '" + c.prefix + "'");
  }
  if (c.compression != "zstd" && c.compression != "lz4" && c.compression != "none") {
    return Status::fail("compression: expected zstd, lz4 or none, got '" + c.compression + "'");
  }
  if (Status s = inRange("chunk_mb", c.chunk_mb, 0.0, true, kMaxChunkMb); !s) return s;
  if (Status s = inRange("flush_interval_s", c.flush_interval_s, 0.001, false, kMaxSeconds); !s) return s;
  if (Status s = inRange("rotate_mb", c.rotate_mb, 0.0, false, kMaxRotateMb); !s) return s;
  if (Status s = inRange("rotate_s", c.rotate_s, 0.0, false, kMaxSeconds); !s) return s;
  if (Status s = inRange("discover_s", c.discover_s, 0.0, false, kMaxSeconds); !s) return s;
  if (Status s = inRange("stop_drain_s", c.stop_drain_s, 0.0, false, 3600.0); !s) return s;
  if (c.live_port < 0 || c.live_port > 65535)
    return Status::fail("live_port must be >= 0 and <= 65535 (0: no live view), got " + std::to_string(c.live_port));
  if (c.live_port > 0 && c.live_host.empty()) return Status::fail("live_host must not be empty");
  if (Status s = inRange("live_queue_mb", c.live_queue_mb, 0.0, true, kMaxChunkMb); !s) return s;
  if (c.chunk_mb * 1048576.0 < 1.0) return Status::fail("chunk_mb must be at least one byte, got " + shown(c.chunk_mb));
  std::set<std::string> seen;
  for (std::size_t i = 0; i < c.topics.size(); ++i) {
    const std::string key = "topics[" + std::to_string(i) + "]";
    if (c.topics[i].empty()) return Status::fail(key + " must not be empty");
    if (!seen.insert(c.topics[i]).second) return Status::fail(key + ": '" + c.topics[i] + "' is listed twice");
  }
  return Status::ok();
}

bool wanted(const LoggerConfig& c, const std::string& topic) {
  return c.topics.empty() || std::find(c.topics.begin(), c.topics.end(), topic) != c.topics.end();
}

RecorderOptions toRecorderOptions(const LoggerConfig& c) {
  RecorderOptions o;
  o.output_dir = c.output_dir;
  o.prefix = c.prefix;
  o.compression = c.compression == "lz4"    ? mcap::Compression::kLz4
                  : c.compression == "none" ? mcap::Compression::kNone
                                            : mcap::Compression::kZstd;
  o.chunk_bytes = static_cast<std::uint64_t>(std::llround(c.chunk_mb * 1048576.0));
  o.flush_interval_ns = static_cast<std::int64_t>(std::llround(c.flush_interval_s * 1e9));
  o.rotate_bytes = static_cast<std::uint64_t>(std::llround(c.rotate_mb * 1048576.0));
  o.rotate_ns = static_cast<std::int64_t>(std::llround(c.rotate_s * 1e9));
  return o;
}

}  // namespace ece::logger
