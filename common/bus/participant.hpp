#pragma once
// Vendor-neutral participant: the only interface the two backends (fastdds/, cyclonedds/)
// implement. It moves CDR samples (with their 4-byte encapsulation header). The typed API in
// bus.hpp serializes messages the same way for both vendors, straight into the vendor's
// payload (SampleEncoder), and decodes them straight from it (SampleSink), so a Fast DDS
// build and a Cyclone DDS build put identical bytes on the wire and copy them once per hop.

#include "common/bus/qos.hpp"

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ece::bus {

// Where a received sample came from. The strings are views valid only during the callback.
// Fast DDS fills every field from its SampleInfo (sample_identity, source_timestamp). Cyclone
// 0.10's sample info has no sequence number: its backend reads the writerSN of the DATA /
// DATA_FRAG submessage the sample came in (Cyclone's ddsi headers, not its public API), and
// for a sample a writer of this process delivered locally it uses our writer's count of its
// samples. A local writer that is not ours (another sertype, e.g. idlc's) gives 0 there.
// The GUID comes from the sample's publication handle; "" when that writer has already left.
struct SampleSource {
  // The writer's RTPS GUID as EndpointInfo::guid spells it (guidToString), so a sample can be
  // matched to a discovered writer; "" when the vendor cannot say (see the backends).
  std::string_view writer_guid;
  // vendorFromGuidPrefix of that GUID, as discovery derives it; "" with no GUID.
  std::string_view vendor;
  // The writer's RTPS sequence number of this sample (1, 2, ... per writer); 0 when unknown.
  std::int64_t sequence_number = 0;
  // The writer's source timestamp [ns since the epoch]; 0 when unknown.
  std::int64_t source_timestamp_ns = 0;
};

// A received sample, valid only during the callback: the bytes are the vendor's (or a
// reused buffer), so large samples are not copied once more before they are used.
struct RawView : SampleSource {
  // Encapsulation header + CDR body, exactly as received: the wire may have padded the
  // body with up to 3 zero bytes to a multiple of 4.
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::string_view type;  // the registered type name the reader was created with
};

using RawCallback = std::function<void(const RawView&)>;

// A sample that writes itself into memory the backend provides (the vendor's payload), so a
// typed message is serialized once, in place, instead of into a buffer that is then copied.
class SampleEncoder {
 public:
  virtual ~SampleEncoder() = default;
  // Upper bound of encode()'s length, encapsulation header included.
  virtual std::size_t maxSize() const = 0;
  // Writes the encapsulation header and CDR body to dst (capacity >= maxSize()); returns the
  // length written, 0 on failure. Never throws.
  virtual std::size_t encode(std::uint8_t* dst, std::size_t capacity) const = 0;
};

// What a reader does with its samples. Fast DDS decodes inside its take, before it hands
// over the sample's info: it calls decode() with its payload, then deliver() with the
// source. Cyclone has both at once and calls onSample(). Calls for one reader never overlap.
class SampleSink {
 public:
  virtual ~SampleSink() = default;
  // The bytes are the vendor's and valid only during the call.
  virtual void decode(const std::uint8_t* data, std::size_t size) = 0;
  // After decode() (not called for samples without data).
  virtual void deliver(const SampleSource& source) = 0;
  virtual void onSample(const RawView& v) {
    decode(v.data, v.size);
    deliver(v);
  }
};

class RawWriter {
 public:
  virtual ~RawWriter() = default;
  // Returns false (and never throws) when the vendor refuses the sample.
  virtual bool write(const SampleEncoder& sample) = 0;
  // Bytes already serialized (encapsulation header + CDR body): copied once, into the payload.
  bool write(const std::uint8_t* data, std::size_t size);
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
  std::string guid;    // guidToString of the endpoint's GUID (RawView::writer_guid's form)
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

  virtual std::unique_ptr<RawWriter> createWriter(const std::string& topic, const std::string& type,
                                                  const Qos& qos) = 0;
  // The sink runs on a vendor thread; it must not block for long. It lives as long as the
  // reader; no call is made after the reader is destroyed.
  virtual std::unique_ptr<RawReader> createReader(const std::string& topic, const std::string& type, const Qos& qos,
                                                  std::unique_ptr<SampleSink> sink) = 0;
  // Raw samples (the logger, the CLI): the callback gets the bytes as received with their
  // source. On Fast DDS the bytes are copied once into a buffer the reader reuses (its
  // payload is only lent during decoding); on Cyclone they are the vendor's.
  std::unique_ptr<RawReader> createReader(const std::string& topic, const std::string& type, const Qos& qos,
                                          RawCallback on_sample);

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

// The text form of a 16-byte RTPS GUID (prefix, then entity id): 32 lowercase hex digits.
// The one spelling of a GUID on the bus API (EndpointInfo::guid, SampleSource::writer_guid).
std::string guidToString(const std::uint8_t (&guid)[16]);

// The profile file a backend should load: options.profile_file, else the default under
// deploy/dds/<profile>/<file_name>. Returns "" when the vendor's own env variable is set
// (the user configured the vendor directly).
std::string defaultProfilePath(const ParticipantOptions& options, const char* vendor_env, const char* file_name);

}  // namespace ece::bus
