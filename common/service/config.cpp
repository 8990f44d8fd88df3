#include "common/service/config.hpp"

#include "common/core/file.hpp"

#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

namespace ece::service {

namespace {
std::vector<std::string> split(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  for (std::string p; std::getline(ss, p, '.');) parts.push_back(p);
  return parts;
}
}  // namespace

std::string Config::directory() const {
  if (source_ == "<defaults>" || source_ == "<string>") return std::filesystem::current_path().string();
  return realDirectoryOf(source_);
}

Config Config::fromFile(const std::string& path) {
  Config c;
  c.source_ = path;
  try {
    c.root_ = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ece::Error("cannot read config file '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw ece::Error(path + ": " + e.what());
  }
  if (c.root_.IsNull()) c.root_ = YAML::Node(YAML::NodeType::Map);
  if (!c.root_.IsMap()) throw ece::Error(path + ": the top level must be a map of keys");
  return c;
}

Config Config::fromString(const std::string& yaml, const std::string& source) {
  Config c;
  c.source_ = source;
  try {
    c.root_ = YAML::Load(yaml);
  } catch (const YAML::Exception& e) {
    throw ece::Error(source + ": " + e.what());
  }
  if (c.root_.IsNull()) c.root_ = YAML::Node(YAML::NodeType::Map);
  if (!c.root_.IsMap()) throw ece::Error(source + ": the top level must be a map of keys");
  return c;
}

void Config::applyOverride(const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ece::Error("--set '" + assignment + "': expected key.path=value");
  }
  const auto parts = split(assignment.substr(0, eq));
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ece::Error("--set '" + assignment + "': " + e.what());
  }
  // yaml-cpp nodes are handles: walk with fresh handles so the tree itself is edited.
  std::function<void(YAML::Node, std::size_t)> set = [&](YAML::Node node, std::size_t i) {
    if (i + 1 == parts.size()) {
      node[parts[i]] = value;
      return;
    }
    if (!node[parts[i]] || !node[parts[i]].IsMap()) node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    set(node[parts[i]], i + 1);
  };
  set(root_, 0);
}

namespace {
// Recursion with fresh handles: yaml-cpp's Node::operator= writes through to the node it
// refers to, so a "cursor" variable would edit the tree.
YAML::Node lookupIn(const YAML::Node& node, const std::vector<std::string>& parts, std::size_t i) {
  if (i == parts.size()) return node;
  if (!node.IsMap()) return YAML::Node(YAML::NodeType::Undefined);
  const YAML::Node child = node[parts[i]];
  if (!child) return YAML::Node(YAML::NodeType::Undefined);
  return lookupIn(child, parts, i + 1);
}
}  // namespace

YAML::Node Config::lookup(const std::string& path) const { return lookupIn(root_, split(path), 0); }

bool Config::has(const std::string& path) const { return static_cast<bool>(lookup(path)); }

void Config::rejectUnknown(const std::vector<std::string>& known) const {
  const std::set<std::string> k(known.begin(), known.end());
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n,
                                                                        const std::string& prefix) {
    for (const auto& kv : n) {
      const std::string key = prefix.empty() ? kv.first.as<std::string>() : prefix + "." + kv.first.as<std::string>();
      if (k.count(key)) continue;
      if (kv.second.IsMap()) {
        bool any_child = false;
        for (const auto& name : k) any_child |= name.rfind(key + ".", 0) == 0;
        if (any_child) {
          walk(kv.second, key);
          continue;
        }
      }
      throw ece::Error(source_ + ": unknown key '" + key + "'");
    }
  };
  walk(root_, "");
}

}  // namespace ece::service
