#include "common/bus/participant.hpp"

#include "common/core/paths.hpp"

#include <cstdlib>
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
