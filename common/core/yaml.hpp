#pragma once
// Typed reads from YAML with errors that name the key path ("parameters.delta_step: expected
// a number, got 'fast'"). Every reader throws ece::Error; a loader catches it at its boundary
// and returns Result (see result.hpp). `where` is the key path of `node` itself.
#include "common/core/result.hpp"

#include <yaml-cpp/yaml.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace ece::yaml {

[[noreturn]] void fail(const std::string& where, const std::string& what);

// Fails ("<where>.<key>: unknown key (known: a, b, c)") for a key of the map `node` that is
// not in `known`: a misspelt or removed key would otherwise be ignored, its value never used.
// A null node passes; any other non-map fails "<where>: expected a map".
void onlyKeys(const YAML::Node& node, const std::string& where, const std::vector<std::string>& known);

// "<where>.<key>" (or "<key>" when where is empty); "<where>[i]" for sequences.
std::string child(const std::string& where, const std::string& key);
std::string item(const std::string& where, std::size_t i);

// A file's document. Fails with the file name, and the line for syntax errors.
YAML::Node loadFile(const std::string& path);
YAML::Node load(const std::string& text, const std::string& source);

// Scalars: a finite number, an integer, a bool, a string.
double number(const YAML::Node& node, const std::string& where);
long integer(const YAML::Node& node, const std::string& where);
bool boolean(const YAML::Node& node, const std::string& where);
std::string text(const YAML::Node& node, const std::string& where);

// A sequence of finite numbers; with size >= 0 exactly that many.
std::vector<double> numbers(const YAML::Node& node, const std::string& where, int size = -1);
Eigen::VectorXd vector(const YAML::Node& node, const std::string& where, int size = -1);
Eigen::Vector3d vector3(const YAML::Node& node, const std::string& where);
std::vector<std::string> texts(const YAML::Node& node, const std::string& where);

// parent[key] read into *out when present (out unchanged otherwise). Returns whether it was.
bool read(const YAML::Node& parent, const std::string& where, const char* key, double* out);
bool read(const YAML::Node& parent, const std::string& where, const char* key, int* out);
bool read(const YAML::Node& parent, const std::string& where, const char* key, bool* out);
bool read(const YAML::Node& parent, const std::string& where, const char* key, std::string* out);
bool read(const YAML::Node& parent, const std::string& where, const char* key, std::vector<double>* out);

// parent[key] as a section of the file: absent or null is an empty map, anything else but a
// map fails ("<where>.<key>: expected a map").
YAML::Node section(const YAML::Node& parent, const std::string& where, const char* key);

// A frame's pose X_W<frame>: {xyz: [..], rpy_deg: [..]} | {xyz, quat_wxyz: [w, x, y, z]} |
// {xyz, look_at: [..]} (an optical frame at xyz looking at the point: z forward, x right, y
// down); xyz defaults to 0 and the rotation to identity.
Eigen::Isometry3d pose(const YAML::Node& node, const std::string& where);

// parent[key], which must be present.
YAML::Node required(const YAML::Node& parent, const std::string& where, const char* key);

}  // namespace ece::yaml
