#pragma once
// Service configuration: one YAML file per service, overridable from the command line with
// --set key.path=value. Typed getters name the offending key in their errors.

#include "common/core/result.hpp"

#include <yaml-cpp/yaml.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace ece::service {

class Config {
 public:
  Config() = default;
  // Throws ece::Error naming the file and line on a YAML syntax error.
  static Config fromFile(const std::string& path);
  static Config fromString(const std::string& yaml, const std::string& source = "<string>");

  // "a.b.c=value": sets the key (creating maps on the way); value parsed as YAML scalar.
  void applyOverride(const std::string& assignment);

  bool has(const std::string& path) const;
  // Value at a dotted path, or `fallback` when absent. Throws ece::Error when present but
  // not convertible, e.g. "perception.yaml: voxel_size_m: expected a number, got 'fine'".
  template <class T>
  T get(const std::string& path, const T& fallback) const {
    YAML::Node n = lookup(path);
    if (!n) return fallback;
    return convert<T>(n, path);
  }
  template <class T>
  T require(const std::string& path) const {
    YAML::Node n = lookup(path);
    if (!n) throw ece::Error(source_ + ": missing required key '" + path + "'");
    return convert<T>(n, path);
  }
  // Keys present in the file but not in `known` (dotted paths of leaves or maps), so that a
  // misspelt key is an error instead of silently ignored.
  void rejectUnknown(const std::vector<std::string>& known) const;

  const YAML::Node& root() const { return root_; }
  const std::string& source() const { return source_; }
  // The folder relative paths in the file are relative to: the file's own, symlinks resolved
  // (an installed config links to the source tree's, whose neighbours it names); the current
  // directory for a config that is not from a file.
  std::string directory() const;

 private:
  YAML::Node lookup(const std::string& path) const;
  template <class T>
  T convert(const YAML::Node& n, const std::string& path) const {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      throw ece::Error(source_ + ": " + path + ": expected " + expected<T>() + ", got '" +
                       (n.IsScalar() ? n.Scalar() : std::string(n.IsMap() ? "a map" : "a list")) + "'");
    }
  }
  template <class T>
  static const char* expected() {
    if constexpr (std::is_same_v<T, bool>)
      return "true or false";
    else if constexpr (std::is_integral_v<T>)
      return "an integer";
    else if constexpr (std::is_floating_point_v<T>)
      return "a number";
    else if constexpr (std::is_same_v<T, std::string>)
      return "a string";
    else
      return "a value of the right type";
  }
  YAML::Node root_{YAML::NodeType::Map};
  std::string source_ = "<defaults>";
};

}  // namespace ece::service
