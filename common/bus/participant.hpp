#pragma once
// Vendor-neutral participant: the only interface the two backends (fastdds/, cyclonedds/)
// implement. It moves CDR bytes (with their 4-byte encapsulation header) — the typed API in
// bus.hpp serializes messages once, the same way for both vendors, so a Fast DDS build and a
// Cyclone DDS build put identical bytes on the wire.

#include "common/bus/qos.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace ece::bus {

// A received sample, valid only during the callback: the bytes are the vendor's (or a
// reused buffer), so large samples are not copied once more before they are decoded.
struct RawView {
  const std::uint8_t* data = nullptr;  // encapsulation header + CDR body
  std::size_t size = 0;
  std::int64_t source_timestamp_ns = 0;
};

using RawCallback = std::function<void(const RawView&)>;

class RawWriter {
 public:
  virtual ~RawWriter() = default;
  // Returns false (and never throws) when the vendor refuses the sample.
  virtual bool write(const std::uint8_t* data, std::size_t size) = 0;
  virtual std::size_t matchedReaders() const = 0;
};

class RawReader {
 public:
  virtual ~RawReader() = default;
  virtual std::size_t matchedWriters() const = 0;
};

// A writer or reader seen on the domain (discovery), for `ece topic list` and the logger.
struct EndpointInfo {
  std::string topic;
  std::string type;
  std::string vendor;  // "fastdds", "cyclonedds", "rti", ... from the GUID's vendor id
  std::string guid;
  bool is_writer = true;
  // The QoS the endpoint announced (a reader that asks for more than a writer offers does
  // not match it). Durability TRANSIENT and PERSISTENT count as kTransientLocal.
  Reliability reliability = Reliability::kBestEffort;
  Durability durability = Durability::kVolatile;
};

struct ParticipantOptions {
  // DDS domain id; -1: from $ECE_DOMAIN_ID, else $ROS_DOMAIN_ID, else 0 (like ROS 2).
  int domain_id = -1;
  std::string name = "ece";
  // Vendor profile file (Fast DDS XML / Cyclone XML). Empty: $FASTRTPS_DEFAULT_PROFILES_FILE /
  // $CYCLONEDDS_URI if set, else the system's default in deploy/dds/<ECE_DDS_PROFILE>/ where
  // ECE_DDS_PROFILE defaults to "local" (loopback, fast discovery).
  std::string profile_file;
};

class Participant {
 public:
  virtual ~Participant() = default;

  virtual const char* vendor() const = 0;  // "fastdds" or "cyclonedds"
  virtual int domainId() const = 0;

  // The callback runs on a vendor thread; it must not block for long.
  virtual std::unique_ptr<RawWriter> createWriter(const std::string& topic, const std::string& type,
                                                  const Qos& qos) = 0;
  virtual std::unique_ptr<RawReader> createReader(const std::string& topic, const std::string& type, const Qos& qos,
                                                  RawCallback on_sample) = 0;

  // Endpoints of other participants discovered so far (writers and readers).
  virtual std::vector<EndpointInfo> discoveredEndpoints() const = 0;
};

// Implemented by the linked backend (ece_bus_fastdds or ece_bus_cyclonedds).
// Throws std::runtime_error with the reason when the participant cannot be created.
std::shared_ptr<Participant> createParticipant(const ParticipantOptions& options = {});

// Domain id resolution shared by both backends (flag > $ECE_DOMAIN_ID > $ROS_DOMAIN_ID > 0).
// Throws std::invalid_argument naming the variable when a value is not an integer in [0, 232].
int resolveDomainId(int requested);

// Vendor name from the first two bytes of an RTPS GUID prefix.
std::string vendorFromGuidPrefix(std::uint8_t b0, std::uint8_t b1);

// The profile file a backend should load: options.profile_file, else the default under
// deploy/dds/<profile>/<file_name>. Returns "" when the vendor's own env variable is set
// (the user configured the vendor directly).
std::string defaultProfilePath(const ParticipantOptions& options, const char* vendor_env, const char* file_name);

}  // namespace ece::bus
