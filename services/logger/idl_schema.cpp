#include "services/logger/idl_schema.hpp"

#include "common/core/file.hpp"

#include <algorithm>
#include <filesystem>
#include <functional>
#include <set>
#include <sstream>

namespace ece::logger {

namespace {

bool isPreprocessorLine(const std::string& line) {
  const auto first = line.find_first_not_of(" \t");
  return first != std::string::npos && line[first] == '#';
}

// The file names of `#include "x.idl"` lines, in order.
std::vector<std::string> includesOf(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!isPreprocessorLine(line)) continue;
    const auto hash = line.find('#');
    if (line.compare(hash, 8, "#include") != 0) continue;
    const auto q1 = line.find('"'), q2 = line.rfind('"');
    if (q1 != std::string::npos && q2 > q1) out.push_back(line.substr(q1 + 1, q2 - q1 - 1));
  }
  return out;
}

}  // namespace

std::string concatenateIdl(const std::vector<std::pair<std::string, std::string>>& name_and_text) {
  std::string out;
  for (const auto& [name, text] : name_and_text) {
    out += "// ---- " + name + " ----\n";
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) {
      if (!isPreprocessorLine(line)) out += line + "\n";
    }
  }
  return out;
}

Result<IdlSchemas> IdlSchemas::fromDirectory(const std::string& dir) {
  using R = Result<IdlSchemas>;
  IdlSchemas s;
  s.dir_ = dir;
  std::error_code ec;
  std::vector<std::filesystem::path> paths;
  for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
    if (e.path().extension() == ".idl") paths.push_back(e.path());
  }
  if (ec) return R::fail("IDL directory '" + dir + "': " + ec.message());
  std::sort(paths.begin(), paths.end());
  for (const auto& p : paths) {
    auto text = readFile(p.string());
    if (!text) return R::fail(text.error());
    File f;
    f.includes = includesOf(*text);
    f.text = std::move(*text);
    s.files_.emplace(p.filename().string(), std::move(f));
  }
  for (const auto& [name, f] : s.files_) {
    for (const auto& inc : f.includes) {
      if (!s.files_.count(inc)) return R::fail(dir + "/" + name + ": includes '" + inc + "', which is not in " + dir);
    }
  }

  // Which file defines each type: the registry knows each type's source text.
  std::shared_ptr<const idl::TypeRegistry> all;
  try {
    all = std::make_shared<const idl::TypeRegistry>(idl::TypeRegistry::fromDirectory(dir));
  } catch (const ece::Error& e) {
    return R::fail(e.what());
  }
  s.registry_ = all;
  for (const std::string& type : all->structNames()) {
    const std::string source = all->sourceOf(type);
    for (const auto& [name, f] : s.files_) {
      if (f.text == source) {
        s.defining_file_[type] = name;
        break;
      }
    }
    if (!s.defining_file_.count(type)) s.problems_[type] = "no file of " + dir + " has the text that defines it";
  }

  // One text per defining file; each is parsed alone once, and must define its types.
  std::map<std::string, std::string> text_of_file;
  std::map<std::string, std::string> problem_of_file;
  std::map<std::string, std::set<std::string>> types_of_file;
  for (const auto& [type, file] : s.defining_file_) {
    if (!text_of_file.count(file) && !problem_of_file.count(file)) {
      std::vector<std::pair<std::string, std::string>> parts;
      for (const auto& name : s.filesOf(type)) parts.emplace_back(name, s.files_.at(name).text);
      std::string text = concatenateIdl(parts);
      try {
        idl::TypeRegistry alone;
        alone.parseText(text, "<omgidl schema of " + file + ">");
        for (const auto& t : alone.structNames()) types_of_file[file].insert(t);
        text_of_file[file] = std::move(text);
      } catch (const ece::Error& e) {
        problem_of_file[file] = std::string("its schema text does not parse alone: ") + e.what();
      }
    }
    if (auto p = problem_of_file.find(file); p != problem_of_file.end()) {
      s.problems_[type] = p->second;
    } else if (!types_of_file[file].count(type)) {
      s.problems_[type] = "its schema text (from " + file + ") does not define it";
    } else {
      s.schemas_[type] = text_of_file[file];
    }
  }
  return R::ok(std::move(s));
}

std::optional<std::string> IdlSchemas::schemaText(const std::string& type) const {
  auto it = schemas_.find(type);
  if (it == schemas_.end()) return std::nullopt;
  return it->second;
}

const idl::Type* IdlSchemas::type(const std::string& name) const { return registry_ ? registry_->find(name) : nullptr; }

std::string IdlSchemas::why(const std::string& type) const {
  if (schemas_.count(type)) return "";
  if (auto it = problems_.find(type); it != problems_.end()) return "type '" + type + "': " + it->second;
  return "type '" + type + "' is not defined in the IDL (" + dir_ + ")";
}

std::vector<std::string> IdlSchemas::filesOf(const std::string& type) const {
  auto it = defining_file_.find(type);
  if (it == defining_file_.end()) return {};
  std::vector<std::string> order;
  std::set<std::string> seen;
  // Post-order: a file comes after everything it includes; each file once.
  std::function<void(const std::string&)> visit = [&](const std::string& name) {
    if (!seen.insert(name).second) return;
    for (const auto& inc : files_.at(name).includes) visit(inc);
    order.push_back(name);
  };
  visit(it->second);
  return order;
}

}  // namespace ece::logger
