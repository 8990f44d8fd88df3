#include "common/bus/participant.hpp"

#include "common/core/paths.hpp"

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace ece::bus {

namespace {
int parseDomain(const char* text, const char* what) {
  char* end = nullptr;
  long v = std::strtol(text, &end, 10);
  // 232 is the largest id whose RTPS ports fit in 16 bits with the default port mapping.
  if (end == text || *end != '\0' || v < 0 || v > 232) {
    throw std::invalid_argument(std::string(what) + "='" + text + "' is not a DDS domain id in [0, 232]");
  }
  return static_cast<int>(v);
}
}  // namespace

namespace {
// Bytes serialized elsewhere (Server replies, the CLI, replayed logs): one copy, into the payload.
class BytesEncoder final : public SampleEncoder {
 public:
  BytesEncoder(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::size_t maxSize() const override { return size_; }
  std::size_t encode(std::uint8_t* dst, std::size_t capacity) const override {
    if (size_ < 4 || capacity < size_) return 0;
    std::memcpy(dst, data_, size_);
    return size_;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
};

// Hands raw samples to a callback. Where the bytes and the source come together (onSample)
// they go straight through; in two steps the bytes are kept in a reused buffer meanwhile.
class CallbackSink final : public SampleSink {
 public:
  CallbackSink(RawCallback cb, std::string type) : cb_(std::move(cb)), type_(std::move(type)) {}
  void decode(const std::uint8_t* data, std::size_t size) override {
    buffer_.assign(data, data + size);
    pending_ = true;
  }
  void deliver(const SampleSource& source) override {
    if (!pending_) return;
    pending_ = false;
    RawView v;
    static_cast<SampleSource&>(v) = source;
    v.data = buffer_.data();
    v.size = buffer_.size();
    v.type = type_;
    cb_(v);
  }
  void onSample(const RawView& v) override {
    RawView w = v;
    w.type = type_;
    cb_(w);
  }

 private:
  RawCallback cb_;
  std::string type_;
  std::vector<std::uint8_t> buffer_;  // capacity kept: large samples cost no allocation
  bool pending_ = false;
};
}  // namespace

bool RawWriter::write(const std::uint8_t* data, std::size_t size) { return write(BytesEncoder(data, size)); }

std::unique_ptr<RawReader> Participant::createReader(const std::string& topic, const std::string& type,
                                                     const Qos& qos, RawCallback on_sample) {
  return createReader(topic, type, qos, std::make_unique<CallbackSink>(std::move(on_sample), type));
}

std::string guidToString(const std::uint8_t (&guid)[16]) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string s(32, '0');
  for (int i = 0; i < 16; ++i) {
    s[2 * i] = kHex[guid[i] >> 4];
    s[2 * i + 1] = kHex[guid[i] & 0xf];
  }
  return s;
}

int resolveDomainId(int requested) {
  if (requested >= 0) {
    if (requested > 232) throw std::invalid_argument("domain id " + std::to_string(requested) + " is not in [0, 232]");
    return requested;
  }
  if (const char* e = std::getenv("ECE_DOMAIN_ID"); e && *e) return parseDomain(e, "ECE_DOMAIN_ID");
  if (const char* r = std::getenv("ROS_DOMAIN_ID"); r && *r) return parseDomain(r, "ROS_DOMAIN_ID");
  return 0;
}

std::string vendorFromGuidPrefix(std::uint8_t b0, std::uint8_t b1) {
  // Vendor ids from the OMG DDS vendor id registry.
  if (b0 != 0x01) return "unknown";
  switch (b1) {
    case 0x01: return "rti";
    case 0x02: return "opensplice";
    case 0x0f: return "fastdds";
    case 0x10: return "cyclonedds";
    default: return "vendor-01." + std::to_string(b1);
  }
}

std::string defaultProfilePath(const ParticipantOptions& options, const char* vendor_env, const char* file_name) {
  if (!options.profile_file.empty()) {
    if (!std::filesystem::exists(options.profile_file)) {
      throw std::runtime_error("DDS profile file '" + options.profile_file + "' does not exist");
    }
    return options.profile_file;
  }
  if (const char* e = std::getenv(vendor_env); e && *e) return "";
  std::string profile = "local";
  if (const char* p = std::getenv("ECE_DDS_PROFILE"); p && *p) profile = p;
  const std::string dir = ece::dataPath("dds");
  std::string path = dir + "/" + profile + "/" + file_name;
  if (!std::filesystem::exists(path)) {
    throw std::runtime_error("ECE_DDS_PROFILE='" + profile + "': no " + file_name + " in " + dir);
  }
  return path;
}

}  // namespace ece::bus
